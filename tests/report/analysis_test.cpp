// The report's analysis on synthetic sweeps whose answers are known: Pareto fronts and the
// cheapest point (against a brute-force definition and a hand-made case), the cost model
// (exact coefficients recovered, held-out points predicted), observed orders, and the
// readers (JSON and CSV of the same sweep give the same report).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "io/result_table.hpp"
#include "report/convergence.hpp"
#include "report/cost_model.hpp"
#include "report/pareto.hpp"
#include "report/report.hpp"
#include "report/sweep_source.hpp"
#include "test_support.hpp"

namespace sphbim::report {
namespace {

using test::near;

ReportOptions with_target(double target) {
  ReportOptions o;
  o.target = target;
  return o;
}
ReportOptions with_fig2_point(std::int64_t index) {
  ReportOptions o;
  o.fig2_point = index;
  return o;
}

// --- Pareto front and cheapest point --------------------------------------------------------

/// The definition: p is on the front unless some q is at most as costly and as accurate, and
/// better in one of them, or equal in both and earlier.
std::vector<std::size_t> brute_force_front(const std::vector<double>& cost,
                                           const std::vector<double>& error) {
  std::vector<std::size_t> front;
  for (std::size_t p = 0; p < cost.size(); ++p) {
    bool beaten = false;
    for (std::size_t q = 0; q < cost.size() && !beaten; ++q) {
      if (q == p) continue;
      const bool no_worse = cost[q] <= cost[p] && error[q] <= error[p];
      const bool better = cost[q] < cost[p] || error[q] < error[p];
      beaten = no_worse && (better || q < p);
    }
    if (!beaten) front.push_back(p);
  }
  std::sort(front.begin(), front.end(), [&](auto a, auto b) { return cost[a] < cost[b]; });
  return front;
}

TEST(Pareto, HandMadeSweep) {
  //                          0    1    2    3    4    5
  const std::vector<double> cost = {1, 2, 2, 3, 4, 4};
  const std::vector<double> error = {0.5, 0.4, 0.3, 0.3, 0.1, 0.1};
  EXPECT_EQ(pareto_front(cost, error), (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_EQ(cheapest_meeting(cost, error, 0.35), 2u);  // 1 is as cheap but misses the target
  EXPECT_EQ(cheapest_meeting(cost, error, 0.5), 0u);   // the target is met with equality
  EXPECT_EQ(cheapest_meeting(cost, error, 0.1), 4u);   // tie in cost and error: the first
  EXPECT_FALSE(cheapest_meeting(cost, error, 0.05).has_value());
}

TEST(Pareto, MissingValuesTakeNoPart) {
  const std::vector<double> cost = {1, kMissing, 3};
  const std::vector<double> error = {kMissing, 0.1, 0.2};
  EXPECT_EQ(pareto_front(cost, error), (std::vector<std::size_t>{2}));
  EXPECT_EQ(cheapest_meeting(cost, error, 1.0), 2u);
}

TEST(Pareto, AgreesWithTheDefinitionOnRandomSweeps) {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<int> level(0, 9);  // coarse values: many ties
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> cost(40), error(40);
    for (std::size_t i = 0; i < cost.size(); ++i) cost[i] = level(rng), error[i] = level(rng);
    EXPECT_EQ(pareto_front(cost, error), brute_force_front(cost, error)) << "trial " << trial;
  }
}

// --- a synthetic sweep through the whole report -------------------------------------------------

// The cost model the sweep is built from: per particle, face, sum, and run of lattice sites.
constexpr double kA = 3e-9, kB = 7e-9, kC = 2e-7, kR = 3e-8;

/// A flat row as io::flatten_result gives it, with a known error and a known time.
Json flat_row(double rdx, double rdl, double d, double noise) {
  const double particles = std::round(1.5 * rdx * rdx * (1 + d));
  const double faces = std::round(2 * rdl * std::sqrt(1 - d * d)) + 1;
  const double runs = std::round(rdx * (1 + d));
  const double E = std::pow(rdx, -2) + 0.5 * std::pow(rdl, -4);  // wall error, known
  Json row = {{"d_over_R", d},
              {"E_dx", std::pow(rdx, -2)},
              {"E_dl", 0.5 * std::pow(rdl, -4)},
              {"E_discr", -E * (1 + d)},
              {"particles", particles},
              {"faces", faces},
              {"runs", runs},
              {"realizations", 1}};
  const double t = (kA * particles + kR * runs + kB * faces + kC) * (1 + noise);
  row["fluid_seconds"] = 0.6 * t;
  row["boundary_seconds"] = 0.4 * t;
  return row;
}

/// R/dx in {2, 4, ..., 2^6}, R/dl in {1, 2, ..., 8}, probes d/R = 0, 0.5; a deterministic
/// +-`noise` on every time.
SweepRows synthetic_sweep(double noise) {
  SweepRows sweep;
  sweep.source = "synthetic";
  sweep.axis_keys = {"particles.R_over_dx", "faces.R_over_dl"};
  std::int64_t index = 0;
  for (int i = 1; i <= 6; ++i) {
    for (int j = 1; j <= 8; ++j, ++index) {
      const double rdx = std::pow(2.0, i), rdl = j;
      const double n = noise * static_cast<double>((index * 7919) % 11 - 5) / 5.0;
      // Integral axis values as integers, the way a spec's list writes them (and a CSV reads).
      add_point(sweep, index, {{"particles.R_over_dx", 1 << i}, {"faces.R_over_dl", j}},
                {flat_row(rdx, rdl, 0.0, n), flat_row(rdx, rdl, 0.5, -n)});
    }
  }
  sweep.total_points = index;
  return sweep;
}

TEST(Report, ParetoAndCheapestOfASyntheticSweep) {
  const SweepRows sweep = synthetic_sweep(0.0);
  const Json report = build_report(sweep, with_target(0.01));
  const Json& table = report["point_table"];
  const std::vector<double> wall = table["wall"], seconds = table["seconds"],
                            interactions = table["interactions"];
  // The wall error is |E_discr| at d/R = 0; the max over probes is the d/R = 0.5 one.
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    const double E =
        std::pow(sweep.points[p].R_over_dx, -2) + 0.5 * std::pow(sweep.points[p].R_over_dl, -4);
    EXPECT_TRUE(near(wall[p], E, 0, 1e-15));
    EXPECT_TRUE(near(table["max_probe"][p].get<double>(), 1.5 * E, 0, 1e-15));
  }
  EXPECT_EQ(report["pareto"]["wall"]["seconds"].get<std::vector<std::size_t>>(),
            brute_force_front(seconds, wall));
  EXPECT_EQ(report["pareto"]["wall"]["interactions"].get<std::vector<std::size_t>>(),
            brute_force_front(interactions, wall));
  // Target 0.01 at the wall: 1/R_dx^2 + 0.5/R_dl^4 <= 0.01 needs R/dx >= 16; the cheapest is
  // R/dx = 16 with the coarsest R/dl that still fits: 0.5/R_dl^4 <= 0.01 - 1/256 -> R/dl = 4
  // (R/dl = 3 gives 0.00617 > 0.00609; R/dx = 32, R/dl = 3 meets it with 4x the particles).
  const Json& wall_best = report["cheapest"]["by_measure"]["wall"];
  ASSERT_TRUE(wall_best["met"].get<bool>());
  EXPECT_EQ(wall_best["interactions"]["R_over_dx"].get<double>(), 16.0);
  EXPECT_EQ(wall_best["interactions"]["R_over_dl"].get<double>(), 4.0);
  EXPECT_EQ(wall_best["seconds"]["R_over_dx"].get<double>(), 16.0);
  EXPECT_EQ(wall_best["seconds"]["R_over_dl"].get<double>(), 4.0);
  EXPECT_FALSE(report["pareto"].contains("disorder_rms"));  // no disorder in this sweep
  // No point reaches 1e-6.
  const Json none = build_report(sweep, with_target(1e-6));
  EXPECT_FALSE(none["cheapest"]["by_measure"]["wall"]["met"].get<bool>());
  EXPECT_NE(none["cheapest"]["by_measure"]["wall"]["message"].get<std::string>().find("no point"),
            std::string::npos);
}

TEST(Report, RefusesABadTargetAndAnUnknownFig2Point) {
  const SweepRows sweep = synthetic_sweep(0.0);
  EXPECT_THROW(build_report(sweep, with_target(-1.0)), io::InputError);
  EXPECT_THROW(build_report(sweep, with_fig2_point(999)), io::InputError);
  EXPECT_EQ(build_report(sweep, with_fig2_point(5))["figures"]["fig2"]["index"].get<int>(), 5);
}

TEST(Report, WastedFacesBeyondTheTableIMatch) {
  // Default scene, R/dx = 4: the match is R/dl* = 1.77 (paper 1.77); swept R/dl 1..8 reaches
  // it at 2, and 3..8 are wasted.
  const Json report = build_report(synthetic_sweep(0.0));
  for (const Json& g : report["table1_matches"]) {
    if (g["R_over_dx"].get<double>() != 4.0) continue;
    EXPECT_TRUE(near(g["R_over_dl_match"].get<double>(), 1.77, 0.02, 0));
    EXPECT_EQ(g["at_match"]["R_over_dl"].get<double>(), 2.0);
    EXPECT_EQ(g["wasted"].size(), 6u);
    // Extra time of R/dl = 8 over R/dl = 2: b (faces(8) - faces(2)) per probe, averaged.
    const double faces8 = (17 + std::round(16 * std::sqrt(0.75)) + 1) / 2.0;
    const double faces2 = (5 + std::round(4 * std::sqrt(0.75)) + 1) / 2.0;
    EXPECT_TRUE(
        near(g["wasted"].back()["extra_seconds"].get<double>(), kB * (faces8 - faces2), 0, 1e-9));
    return;
  }
  FAIL() << "no group with R/dx = 4";
}

TEST(Report, TheCheapestPointIsAnsweredByABoundNoCancellationCanHide) {
  // One probe at the wall. Point 0 is cheap, and its E_dx and E_dl (each 6e-3) cancel there
  // to |E_discr| = 5.4e-4; point 1 costs more and has no such luck: each error is small.
  SweepRows sweep;
  sweep.source = "cancellation";
  sweep.axis_keys = {"particles.R_over_dx"};
  const auto row = [](double E_dx, double E_dl, double E_discr, double particles) {
    return Json{{"d_over_R", 0.0},
                {"position_x", 0.0},
                {"position_y", 0.0},
                {"E_dx", E_dx},
                {"E_dl", E_dl},
                {"E_discr", E_discr},
                {"particles", particles},
                {"faces", 3},
                {"runs", 3},
                {"fluid_seconds", 1e-6 * particles},
                {"boundary_seconds", 1e-6},
                {"realizations", 1}};
  };
  add_point(sweep, 0, {{"particles.R_over_dx", 10}}, {row(6e-3, -6e-3, 5.4e-4, 100)});
  add_point(sweep, 1, {{"particles.R_over_dx", 40}}, {row(5e-4, 4e-4, 9e-4, 1600)});
  sweep.total_points = 2;
  const Json cheapest = build_report(sweep, with_target(1e-3))["cheapest"];
  EXPECT_EQ(cheapest["measure"], "bound");
  EXPECT_NE(cheapest["measure_label"].get<std::string>().find("|E_dx| + |E_dl|"),
            std::string::npos);
  // |E_discr| at the wall is fooled by the cancellation; the bound is not.
  EXPECT_EQ(cheapest["by_measure"]["wall"]["seconds"]["index"], 0);
  EXPECT_EQ(cheapest["by_measure"]["bound"]["seconds"]["index"], 1);
  EXPECT_EQ(cheapest["by_measure"]["bound"]["interactions"]["index"], 1);
  EXPECT_DOUBLE_EQ(cheapest["by_measure"]["bound"]["seconds"]["bound"].get<double>(), 9e-4);
}

TEST(Report, TimeDifferencesBelowTheResolutionAreNeverNegativeCosts) {
  // +-30 % noise on every time: some finer R/dl measure faster than the match.
  const Json report = build_report(synthetic_sweep(0.3));
  std::size_t below = 0, resolved = 0;
  for (const Json& g : report["table1_matches"]) {
    double sum = 0;
    for (const Json& w : g["wasted"]) {
      if (w["below_resolution"].get<bool>()) {
        EXPECT_TRUE(w["extra_seconds"].is_null()) << w.dump();
        ++below;
      } else {
        ASSERT_TRUE(w["extra_seconds"].is_number()) << w.dump();
        EXPECT_GT(w["extra_seconds"].get<double>(), 0.0) << w.dump();
        sum += w["extra_seconds"].get<double>();
        ++resolved;
      }
    }
    EXPECT_DOUBLE_EQ(g["wasted_seconds"].get<double>(), sum);
  }
  EXPECT_GT(below, 0u);
  EXPECT_GT(resolved, 0u);
}

TEST(Report, ThePapersScenesAndItsTableIOnlyWhereTheSweepIsThePapers) {
  const Json plane = build_report(synthetic_sweep(0.0));
  EXPECT_TRUE(plane["paper_scene"].get<bool>());
  EXPECT_EQ(plane["wall_probe"]["name"], "at the wall (d/R = 0)");
  EXPECT_TRUE(plane["figures"]["fig4"]["paper_table1"].is_object());
  EXPECT_TRUE(plane["table1"][0]["paper_R_over_dl"].is_number());
  EXPECT_FALSE(plane["table1"][0].contains("faces_used"));
  // The 90-degree corner of the issue: segments of length 4R, probes on the diagonal.
  SweepRows corner;
  corner.source = "corner";
  corner.axis_keys = {"particles.R_over_dx", "faces.R_over_dl"};
  corner.base_scene = Json::parse(R"({"wall": {"type": "polygon",
      "vertices": [[0, 4], [0, 0], [4, 0]]}, "probes": {"segment": {
      "from": [0, 0], "to": [0.5, 0.5], "count": 2}}})");
  corner.base_scene_known = true;
  std::int64_t index = 0;
  for (const int rdx : {4, 8}) {
    for (const int rdl : {2, 4, 8}) {
      Json near_corner = flat_row(rdx, rdl, 0.0, 0.0), inside = flat_row(rdx, rdl, 0.5, 0.0);
      near_corner["position_x"] = 0.0, near_corner["position_y"] = 0.0;
      inside["position_x"] = 0.5, inside["position_y"] = 0.5;
      add_point(corner, index++, {{"particles.R_over_dx", rdx}, {"faces.R_over_dl", rdl}},
                {near_corner, inside});
    }
  }
  corner.total_points = index;
  const Json report = build_report(corner);
  EXPECT_FALSE(report["paper_scene"].get<bool>());
  EXPECT_EQ(report["wall_probe"]["name"], "at the probe (0, 0), d/R = 0");
  EXPECT_TRUE(report["figures"]["fig4"]["paper_table1"].is_null());
  std::size_t solved = 0;
  for (const Json& row : report["table1"]) {
    EXPECT_TRUE(row["paper_R_over_dl"].is_null());
    if (!row["R_over_dl"].is_number()) continue;
    ++solved;
    // Each segment of length 4R is tiled with ceil(4 R/dl) equal faces: the faces used.
    ASSERT_EQ(row["faces_used"].size(), 2u) << row.dump();
    for (const Json& used : row["faces_used"]) {
      const double faces = std::max(1.0, std::ceil(4 * row["R_over_dl"].get<double>() - 1e-9));
      EXPECT_EQ(used["faces"].get<double>(), faces);
      EXPECT_DOUBLE_EQ(used["R_over_dl_used"].get<double>(), faces / 4);
    }
  }
  // The matches of the sweep's own R/dx carry the faces they were solved on too.
  for (const Json& g : report["table1_matches"]) {
    if (!g["R_over_dl_match"].is_number()) continue;
    ++solved;
    ASSERT_EQ(g["faces_used"].size(), 2u) << g.dump();
    const double faces = std::max(1.0, std::ceil(4 * g["R_over_dl_match"].get<double>() - 1e-9));
    EXPECT_EQ(g["faces_used"][0]["faces"].get<double>(), faces);
  }
  EXPECT_GT(solved, 0u) << report["table1"].dump() << report["table1_matches"].dump();
  // 6 points, one held out: no check is presented as a validation.
  const Json& validation = report["cost_model"]["validation"];
  ASSERT_TRUE(validation.contains("error")) << validation.dump();
  EXPECT_NE(validation["error"].get<std::string>().find("too few"), std::string::npos);
}

// --- the cost model ---------------------------------------------------------------------------

TEST(CostModel, RecoversExactCoefficients) {
  std::vector<CostSample> samples;
  for (double p : {10.0, 100.0, 1000.0, 5000.0}) {
    for (double f : {2.0, 20.0, 200.0}) samples.push_back({p, f, kA * p + kB * f + kC});
  }
  const CostModel m = fit_cost_model(samples);
  EXPECT_FALSE(m.with_runs);  // the samples do not count their runs
  EXPECT_TRUE(near(m.seconds_per_particle, kA, 0, 1e-10));
  EXPECT_TRUE(near(m.seconds_per_face, kB, 0, 1e-10));
  EXPECT_TRUE(near(m.seconds_constant, kC, 0, 1e-10));
  EXPECT_EQ(m.samples, samples.size());
}

TEST(CostModel, RecoversTheRunsTermWhenEverySampleCountsRuns) {
  // Runs of a 2D support grow as sqrt(particles): not proportional, so r is identifiable.
  std::vector<CostSample> samples;
  for (double p : {10.0, 100.0, 1000.0, 5000.0}) {
    for (double f : {2.0, 20.0, 200.0}) {
      const double n = std::round(std::sqrt(p) + f / 50);
      samples.push_back({p, f, kA * p + kR * n + kB * f + kC, n});
    }
  }
  const CostModel m = fit_cost_model(samples);
  ASSERT_TRUE(m.with_runs);
  EXPECT_TRUE(near(m.seconds_per_particle, kA, 0, 1e-9));
  EXPECT_TRUE(near(m.seconds_per_run, kR, 0, 1e-9));
  EXPECT_TRUE(near(m.seconds_per_face, kB, 0, 1e-9));
  EXPECT_TRUE(near(m.seconds_constant, kC, 0, 1e-9));
  EXPECT_TRUE(near(m.predict(samples[5]), samples[5].seconds, 0, 1e-12));
  // One sample without its runs: the model is fitted without that term, from the rest.
  samples[0].runs = std::nan("");
  EXPECT_FALSE(fit_cost_model(samples).with_runs);
}

TEST(CostModel, RefusesWhatCannotBeFitted) {
  EXPECT_THROW(fit_cost_model({{1, 1, 1e-6}, {2, 2, 2e-6}}), std::invalid_argument);
  // Faces proportional to particles: a and b cannot be told apart.
  EXPECT_THROW(fit_cost_model({{1, 2, 1e-6}, {2, 4, 2e-6}, {3, 6, 3e-6}, {4, 8, 4e-6}}),
               std::invalid_argument);
  // Runs proportional to particles: a and r cannot be told apart.
  EXPECT_THROW(
      fit_cost_model(
          {{1, 1, 1e-6, 2}, {2, 5, 2e-6, 4}, {3, 2, 3e-6, 6}, {4, 7, 5e-6, 8}, {5, 3, 4e-6, 10}}),
      std::invalid_argument);
}

TEST(CostModel, PredictsHeldOutPointsOfANoisySweep) {
  const SweepRows sweep = synthetic_sweep(0.05);  // +-5 % on every time
  const Json cost = build_report(sweep)["cost_model"];
  const Json& v = cost["validation"];
  ASSERT_FALSE(v.contains("error")) << v.dump();
  // R/dx and R/dl both split: held out are the points whose R/dx and R/dl are both held out.
  EXPECT_EQ(v["held_out_points"].get<int>(), 2 * 3);  // R/dx 4, 32; R/dl 2, 5, 8
  EXPECT_EQ(v["training_points"].get<int>(), 4 * 5);
  EXPECT_LE(v["max_relative_error"].get<double>(), 0.10);
  EXPECT_TRUE(v["within_bound"].get<bool>());
  EXPECT_TRUE(near(cost["model"]["seconds_per_particle"].get<double>(), kA, 0, 0.05));
  EXPECT_TRUE(near(cost["model"]["seconds_per_face"].get<double>(), kB, 0, 0.10));
  EXPECT_TRUE(near(cost["model"]["seconds_per_run"].get<double>(), kR, 0, 0.15));
}

// --- orders --------------------------------------------------------------------------------------

TEST(Orders, FitsTheAsymptoticRange) {
  // E = x^-2 beyond 8, but a pre-asymptotic bump below: the fit over x >= 8 sees order 2.
  std::vector<double> x, E;
  for (double v : {2.0, 4.0, 8.0, 16.0, 32.0, 64.0})
    x.push_back(v), E.push_back(v < 8 ? 0.3 : 1 / (v * v));
  const OrderFit fit = fit_order(x, E, 8.0);
  ASSERT_TRUE(fit.ok);
  EXPECT_TRUE(near(fit.order, 2.0, 1e-12, 0));
  EXPECT_EQ(fit.used, 4u);
  EXPECT_TRUE(near(fit.predict(16.0), 1.0 / 256, 0, 1e-12));
  // Fewer than 3 values in range: all of them.
  EXPECT_EQ(fit_order(x, E, 40.0).used, 6u);
}

// --- readers -------------------------------------------------------------------------------------

TEST(Readers, JsonAndCsvOfOneSweepGiveTheSameReport) {
  // A results document and its CSV, as `sphbim sweep` writes them (io::csv_row of the flat rows).
  const SweepRows synthetic = synthetic_sweep(0.02);
  Json points = Json::array();
  std::vector<std::string> columns = synthetic.axis_keys;
  for (const auto& c : io::result_columns({})) columns.push_back(c);
  std::string csv = io::csv_header(columns);
  for (const Point& p : synthetic.points) {
    Json probes = Json::array();
    for (const Row& r : synthetic.rows) {
      if (synthetic.points[r.point].index != p.index) continue;
      // Every probe has its position: (d, 0) on the plane's normal line, with R = 1.
      probes.push_back({{"d_over_R", r.d_over_R},
                        {"position", {r.d_over_R, 0.0}},
                        {"errors", {{"E_dx", r.E_dx}, {"E_dl", r.E_dl}, {"E_discr", r.E_discr}}},
                        {"cost",
                         {{"particles", r.particles},
                          {"faces", r.faces},
                          {"fluid_seconds", r.fluid_seconds},
                          {"boundary_seconds", r.boundary_seconds},
                          {"realizations", 1}}}});
    }
    const Json result = {{"probes", probes}};
    for (const Json& flat : io::flatten_result(p.parameters, result, {}))
      csv += io::csv_row(columns, flat);
    points.push_back({{"index", p.index}, {"parameters", p.parameters}, {"result", result}});
  }
  const Json spec = {{"base", Json::object()},
                     {"axes", {{{"key", "particles.R_over_dx"}}, {{"key", "faces.R_over_dl"}}}}};
  const SweepRows from_json =
      sweep_from_results_json({{"spec", spec}, {"points", points}}, "x.json");
  const SweepRows from_csv = sweep_from_csv(csv, "x.csv");
  ASSERT_EQ(from_csv.points.size(), synthetic.points.size());
  ASSERT_EQ(from_csv.rows.size(), synthetic.rows.size());
  EXPECT_EQ(from_csv.axis_keys, synthetic.axis_keys);  // the coordinates are no axes
  EXPECT_NE(csv.find(",d_over_R,position_x,position_y,"), std::string::npos);
  Json a = build_report(from_json, with_target(0.01)),
       b = build_report(from_csv, with_target(0.01));
  for (const char* key : {"point_table", "pareto", "cheapest", "cost_model", "figures"}) {
    EXPECT_EQ(a[key].dump(), b[key].dump()) << key;  // dump: a missing value (NaN) is null
  }
}

TEST(Readers, RefuseMalformedInput) {
  EXPECT_THROW(sweep_from_csv("", "x.csv"), io::InputError);
  EXPECT_THROW(sweep_from_csv("a,b\n1,2\n", "x.csv"), io::InputError);  // no result column
  EXPECT_THROW(sweep_from_csv("d_over_R,E_discr\n0\n", "x.csv"), io::InputError);  // short row
  EXPECT_THROW(sweep_from_results_json({{"nope", 1}}, "x.json"), io::InputError);
  EXPECT_THROW(load_sweep("/nonexistent/x.json"), io::InputError);
  EXPECT_THROW(load_sweep("x.txt"), io::InputError);
}

// --- size: a 10^5-row sweep
// -----------------------------------------------------------------------

TEST(Report, HandlesAHundredThousandRows) {
  SweepRows sweep;
  sweep.source = "large";
  std::int64_t index = 0;
  for (int i = 0; i < 250; ++i) {
    for (int j = 0; j < 200; ++j, ++index) {
      const double rdx = 2 + 0.25 * i, rdl = 1 + 0.05 * j;
      add_point(sweep, index, {{"particles.R_over_dx", rdx}, {"faces.R_over_dl", rdl}},
                {flat_row(rdx, rdl, 0.0, 0.01 * (j % 3)), flat_row(rdx, rdl, 0.5, 0.0)});
    }
  }
  ASSERT_EQ(sweep.rows.size(), 100'000u);
  const auto start = std::chrono::steady_clock::now();
  const Json report = build_report(sweep, with_target(1e-3));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("report of %zu rows (%zu points, %zu R/dx for Table I): %.3f s\n", sweep.rows.size(),
              sweep.points.size(), report["table1_matches"].size(), seconds);
  EXPECT_EQ(report["point_table"]["index"].size(), 50'000u);
}

}  // namespace
}  // namespace sphbim::report
