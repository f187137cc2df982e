#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "io/scene_json.hpp"
#include "report/convergence.hpp"
#include "report/cost_model.hpp"
#include "report/pareto.hpp"
#include "sphbim/table1.hpp"

namespace sphbim::report {
namespace {

constexpr int kReportVersion = 1;
/// A probe this close to d/R = 0 is the wall probe.
constexpr double kWallTolerance = 1e-12;
/// The acceptance bound for the cost model on held-out points.
constexpr double kCostBound = 0.30;
/// Fewer held-out points than this check too little to be called a validation: with a grid
/// split, 4 is two held-out values of each swept axis, the least that tests the model across
/// both its terms.
constexpr std::size_t kMinHeldOut = 4;
/// Two timings of the engine (each the minimum over its repetitions) that differ by less than
/// this fraction of the larger are not told apart: a difference below it is no cost.
constexpr double kTimingResolution = 0.05;
/// The measure --target and the page answer with unless asked otherwise.
constexpr const char* kDefaultMeasure = "bound";

/// What the report knows of each point, from its rows.
struct PointSummary {
  double seconds = kMissing;       ///< mean over probes, one realization
  double interactions = kMissing;  ///< mean over probes of particles + faces
  double particles = kMissing, faces = kMissing;
  double runs = kMissing;       ///< mean over probes, when every probe counts them
  double wall = kMissing;       ///< |E_discr| at d/R = 0
  double max_probe = kMissing;  ///< max over probes of |E_discr|
  double bound = kMissing;      ///< max over probes of |E_dx| + |E_dl|
  double disorder_rms = kMissing;
  double wall_E_dx = kMissing, wall_E_dl = kMissing;
  std::size_t first_row = 0, row_count = 0;
};

/// An error measure; "%s" in the label is where the probe at d/R = 0 is named.
struct Measure {
  const char* key;
  const char* label;
  double PointSummary::*member;
};
constexpr Measure kMeasures[] = {
    {"bound",
     "max over probes of |E_dx| + |E_dl|: a bound on |E_discr| that no cancellation between "
     "the two errors can hide",
     &PointSummary::bound},
    {"wall", "|E_discr| %s", &PointSummary::wall},
    {"max_probe", "max over probes of |E_discr|", &PointSummary::max_probe},
    {"disorder_rms", "RMS over realizations of E_discr %s", &PointSummary::disorder_rms},
};

std::string measure_label(const Measure& m, const std::string& probe_name) {
  std::string label = m.label;
  if (const auto at = label.find("%s"); at != std::string::npos) label.replace(at, 2, probe_name);
  return label;
}

struct CostKind {
  const char* key;
  const char* label;
  double PointSummary::*member;
};
constexpr CostKind kCosts[] = {
    {"seconds", "measured time of one evaluation (s)", &PointSummary::seconds},
    {"interactions", "interactions: particles + faces in the support", &PointSummary::interactions},
};

/// One probe evaluation's time for one realization.
double row_seconds(const Row& r) {
  return r.fluid_seconds / std::max(r.realizations, 1.0) + r.boundary_seconds;
}

std::vector<PointSummary> summarize(const SweepRows& sweep) {
  std::vector<PointSummary> out(sweep.points.size());
  std::vector<double> seconds(out.size(), 0), work(out.size(), 0), particles(out.size(), 0),
      faces(out.size(), 0), runs(out.size(), 0);
  std::vector<int> timed(out.size(), 0), counted(out.size(), 0);
  for (std::size_t i = 0; i < sweep.rows.size(); ++i) {
    const Row& r = sweep.rows[i];
    PointSummary& s = out[r.point];
    if (s.row_count++ == 0) s.first_row = i;
    const double t = row_seconds(r);
    if (std::isfinite(t)) seconds[r.point] += t, ++timed[r.point];
    if (std::isfinite(r.particles + r.faces)) {
      work[r.point] += r.particles + r.faces;
      particles[r.point] += r.particles;
      faces[r.point] += r.faces;
      runs[r.point] += r.runs;  // NaN for the whole point if one probe lacks them
      ++counted[r.point];
    }
    const double e = std::abs(r.E_discr);
    if (std::isfinite(e)) s.max_probe = std::isnan(s.max_probe) ? e : std::max(s.max_probe, e);
    const double b = std::abs(r.E_dx) + std::abs(r.E_dl);
    if (std::isfinite(b)) s.bound = std::isnan(s.bound) ? b : std::max(s.bound, b);
    if (std::abs(r.d_over_R) <= kWallTolerance) {
      s.wall = e;
      s.disorder_rms = r.E_discr_rms;
      s.wall_E_dx = r.E_dx;
      s.wall_E_dl = r.E_dl;
    }
  }
  for (std::size_t p = 0; p < out.size(); ++p) {
    if (timed[p] > 0) out[p].seconds = seconds[p] / timed[p];
    if (counted[p] > 0) {
      out[p].interactions = work[p] / counted[p];
      out[p].particles = particles[p] / counted[p];
      out[p].faces = faces[p] / counted[p];
      out[p].runs = runs[p] / counted[p];
    }
  }
  return out;
}

template <class T>
std::vector<double> column(const std::vector<T>& items, double T::*member) {
  std::vector<double> values;
  values.reserve(items.size());
  for (const T& item : items) values.push_back(item.*member);
  return values;
}

std::vector<double> distinct_sorted(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

std::size_t rank_of(const std::vector<double>& sorted, double v) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), v) -
                                  sorted.begin());
}

bool any_known(const std::vector<PointSummary>& s, double PointSummary::*m) {
  return std::any_of(s.begin(), s.end(),
                     [m](const PointSummary& p) { return std::isfinite(p.*m); });
}

Json point_ref(const SweepRows& sweep, const std::vector<PointSummary>& s, std::size_t p) {
  const Point& point = sweep.points[p];
  return {{"position", p},
          {"index", point.index},
          {"parameters", point.parameters},
          {"R_over_dx", point.R_over_dx},
          {"R_over_dl", point.R_over_dl},
          {"seconds", s[p].seconds},
          {"interactions", s[p].interactions},
          {"wall", s[p].wall},
          {"max_probe", s[p].max_probe},
          {"bound", s[p].bound},
          {"disorder_rms", s[p].disorder_rms}};
}

// --- 1. the cost model ----------------------------------------------------------------------

Json model_json(const CostModel& m) {
  return {{"seconds_per_particle", m.seconds_per_particle},
          {"seconds_per_run", m.with_runs ? Json(m.seconds_per_run) : Json(nullptr)},
          {"seconds_per_face", m.seconds_per_face},
          {"seconds_constant", m.seconds_constant},
          {"samples", m.samples}};
}

Json cost_model_section(const SweepRows& sweep) {
  std::vector<CostSample> samples;
  std::vector<std::size_t> sample_point;
  for (const Row& r : sweep.rows) {
    const double t = row_seconds(r);
    if (!std::isfinite(t) || !std::isfinite(r.particles + r.faces)) continue;
    samples.push_back({r.particles, r.faces, t, r.runs});
    sample_point.push_back(r.point);
  }
  Json out = {{"formula",
               "seconds = seconds_per_particle * particles + seconds_per_run * runs + "
               "seconds_per_face * faces + seconds_constant (one probe, one realization; "
               "without the runs term when the results do not count them)"},
              {"fit", "least squares on relative residuals"}};
  try {
    out["model"] = model_json(fit_cost_model(samples));
  } catch (const std::invalid_argument& e) {
    out["model"] = nullptr;
    out["error"] = e.what();
    return out;
  }
  try {
    const CostValidation v =
        validate_cost_model(samples, sample_point, column(sweep.points, &Point::R_over_dx),
                            column(sweep.points, &Point::R_over_dl));
    if (v.held_out.size() < kMinHeldOut) {
      out["validation"] = {
          {"error", std::to_string(v.held_out.size()) +
                        " point(s) held out: too few to check the model (at least " +
                        std::to_string(kMinHeldOut) + "); sweep a finer grid to check it"}};
      return out;
    }
    out["validation"] = {{"split", v.split},
                         {"model", model_json(v.model)},
                         {"training_points", v.training_points},
                         {"held_out_points", v.held_out.size()},
                         {"max_relative_error", v.max_relative_error},
                         {"median_relative_error", v.median_relative_error},
                         {"bound", kCostBound},
                         {"within_bound", v.max_relative_error <= kCostBound},
                         {"held_out", v.held_out},
                         {"measured", v.measured},
                         {"predicted", v.predicted}};
  } catch (const std::invalid_argument& e) {
    out["validation"] = {{"error", e.what()}};
  }
  return out;
}

// --- 2. Pareto fronts and the cheapest point ---------------------------------------------------

Json pareto_section(const std::vector<PointSummary>& s) {
  Json out = Json::object();
  for (const Measure& m : kMeasures) {
    if (!any_known(s, m.member)) continue;
    for (const CostKind& c : kCosts) {
      out[m.key][c.key] = pareto_front(column(s, c.member), column(s, m.member));
    }
  }
  return out;
}

Json cheapest_section(const SweepRows& sweep, const std::vector<PointSummary>& s, double target,
                      const std::string& probe_name) {
  // The answer is given by the bound: at one probe E_dx and E_dl can cancel, and a point
  // chosen on |E_discr| there can miss the target a little away from it. Without E_dx and
  // E_dl (outputs that leave them out) the max over probes is the next most robust.
  const char* measure = any_known(s, &PointSummary::bound) ? kDefaultMeasure : "max_probe";
  Json out = {{"target", target}, {"measure", measure}, {"by_measure", Json::object()}};
  for (const Measure& m : kMeasures) {
    if (m.key == std::string(measure)) out["measure_label"] = measure_label(m, probe_name);
  }
  for (const Measure& m : kMeasures) {
    if (!any_known(s, m.member)) continue;
    const std::vector<double> error = column(s, m.member);
    Json entry = Json::object();
    for (const CostKind& c : kCosts) {
      const auto best = cheapest_meeting(column(s, c.member), error, target);
      entry[c.key] = best ? point_ref(sweep, s, *best) : Json(nullptr);
    }
    entry["met"] = !entry["seconds"].is_null();
    if (!entry["met"]) {
      const auto lowest = std::min_element(error.begin(), error.end(), [](double a, double b) {
        return std::isnan(b) || (!std::isnan(a) && a < b);
      });
      char text[160];
      std::snprintf(text, sizeof text,
                    "no point of the sweep meets %s <= %.3g (the lowest is %.3g)", m.key, target,
                    *lowest);
      entry["message"] = text;
    }
    out["by_measure"][m.key] = entry;
  }
  return out;
}

// --- 3. Table I matches and the faces wasted beyond them ----------------------------------------

/// The points that differ only in R/dl, grouped by R/dx and their other parameters, in
/// increasing R/dx.
std::map<std::pair<double, std::string>, std::vector<std::size_t>> groups_by_R_over_dl(
    const SweepRows& sweep) {
  std::map<std::pair<double, std::string>, std::vector<std::size_t>> groups;
  std::string others;
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    others.clear();
    for (const auto& [key, value] : sweep.points[p].parameters.items()) {
      if (key != "faces.R_over_dl") others += key + '=' + value.dump() + ';';
    }
    groups[{sweep.points[p].R_over_dx, others}].push_back(p);
  }
  return groups;
}

Json faces_used(const Scene& base, double R_over_dl);

Json waste_of_group(const SweepRows& sweep, const std::vector<PointSummary>& s,
                    std::vector<std::size_t> group, const Table1Match& match, const Scene& scene) {
  std::sort(group.begin(), group.end(), [&](std::size_t a, std::size_t b) {
    return sweep.points[a].R_over_dl < sweep.points[b].R_over_dl;
  });
  Json parameters = sweep.points[group.front()].parameters;
  parameters.erase("faces.R_over_dl");
  Json out = {
      {"R_over_dx", match.R_over_dx},
      {"parameters", parameters},
      {"R_over_dl_match", match.R_over_dl ? Json(*match.R_over_dl) : Json()},
      {"dl_over_dx_match", match.R_over_dl ? Json(match.R_over_dx / *match.R_over_dl) : Json()},
      {"swept_R_over_dl", Json::array()},
      {"at_match", nullptr},
      {"wasted", Json::array()},
      {"wasted_seconds", 0.0}};
  for (const std::size_t p : group) out["swept_R_over_dl"].push_back(sweep.points[p].R_over_dl);
  if (!match.R_over_dl) {
    out["note"] = "no Table I match: " + match.failure;
    return out;
  }
  if (Json used = faces_used(scene, *match.R_over_dl); !used.is_null()) out["faces_used"] = used;
  // The first swept R/dl at or beyond the match reaches it; every finer one is wasted.
  const auto reach = std::find_if(group.begin(), group.end(), [&](std::size_t p) {
    return sweep.points[p].R_over_dl >= *match.R_over_dl;
  });
  if (reach == group.end()) {
    out["note"] = "no swept R/dl reaches the match";
    return out;
  }
  const std::size_t base = *reach;
  out["at_match"] = point_ref(sweep, s, base);
  double wasted = 0;
  for (auto it = reach + 1; it != group.end(); ++it) {
    const std::size_t p = *it;
    const double extra = s[p].seconds - s[base].seconds;
    // Timer noise can make a finer point measure faster: a difference the timings cannot
    // resolve is reported as such, never as a negative cost.
    const bool resolved =
        std::isfinite(extra) && extra > kTimingResolution * std::max(s[p].seconds, s[base].seconds);
    out["wasted"].push_back({{"index", sweep.points[p].index},
                             {"R_over_dl", sweep.points[p].R_over_dl},
                             {"extra_seconds", resolved ? Json(extra) : Json(nullptr)},
                             {"below_resolution", std::isfinite(extra) && !resolved},
                             {"extra_interactions", s[p].interactions - s[base].interactions},
                             {"wall", s[p].wall}});
    if (resolved) wasted += extra;
  }
  out["wasted_seconds"] = wasted;
  return out;
}

Json matches_section(const SweepRows& sweep, const std::vector<PointSummary>& s,
                     const std::vector<Table1Match>& matches, const Scene& base) {
  std::map<double, const Table1Match*> by_rdx;
  for (const Table1Match& m : matches) by_rdx[m.R_over_dx] = &m;
  Json out = Json::array();
  for (const auto& [key, group] : groups_by_R_over_dl(sweep)) {
    out.push_back(
        waste_of_group(sweep, s, group, *by_rdx.at(sweep.points[group.front()].R_over_dx), base));
  }
  return out;
}

/// Whether the base scene is the paper's: its planar wall, kernel, field and lattice, whatever
/// the discretization, probes and disorder. Only there do the paper's Table I values apply.
bool is_paper_scene(const Scene& base) {
  auto essentials = [](const Scene& scene) {
    Json j = io::scene_to_json(scene);
    j["particles"].erase("R_over_dx");
    j["particles"].erase("disorder");
    j["faces"].erase("R_over_dl");
    j.erase("probes");
    j.erase("outputs");
    return j;
  };
  return essentials(base) == essentials(Scene{});
}

/// A polygon wall tiles each segment of length L with ceil(L / dl) equal faces: the faces used
/// at a nominal R/dl, per segment (rays, unbounded, take dl itself).
Json faces_used(const Scene& base, double R_over_dl) {
  const auto* polygon = std::get_if<PolygonSpec>(&base.wall);
  if (polygon == nullptr) return nullptr;
  Json per_segment = Json::array();
  const std::size_t n = polygon->vertices.size();
  const std::size_t segments = polygon->closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec2 a = polygon->vertices[i], b = polygon->vertices[(i + 1) % n];
    const double length_over_R = (b - a).norm() / base.kernel.R;
    const double faces = std::max(1.0, std::ceil(length_over_R * R_over_dl - 1e-9));
    per_segment.push_back({{"segment", i},
                           {"length_over_R", length_over_R},
                           {"faces", faces},
                           {"R_over_dl_used", faces / length_over_R}});
  }
  return per_segment;
}

Json table1_section(const Scene& base, bool paper_scene) {
  Json rows = Json::array();
  for (const PaperTable1Entry& paper : paper_table1()) {
    Json row = {{"R_over_dx", paper.R_over_dx},
                {"paper_R_over_dl", paper_scene ? Json(paper.R_over_dl) : Json(nullptr)},
                {"paper_dl_over_dx", paper_scene ? Json(paper.dl_over_dx) : Json(nullptr)}};
    try {
      const Table1Row ours = solve_table1(base, {paper.R_over_dx}).front();
      row["R_over_dl"] = ours.R_over_dl;
      row["dl_over_dx"] = ours.dl_over_dx;
      // On a polygon the faces used change only in steps: the solver lands on a step, and
      // what it found is the faces of that step.
      if (Json used = faces_used(base, ours.R_over_dl); !used.is_null()) row["faces_used"] = used;
    } catch (const std::exception& e) {
      row["R_over_dl"] = nullptr;
      row["dl_over_dx"] = nullptr;
      row["failure"] = e.what();
    }
    rows.push_back(row);
  }
  return rows;
}

// --- 4. Fig. 3: the observed orders ------------------------------------------------------------

/// E_dx at the wall for each distinct R/dx (the first point that has it), likewise E_dl.
Json order_series(const std::vector<double>& x, const std::vector<double>& E, double min_x,
                  const char* x_key) {
  std::map<double, double> first;
  for (std::size_t p = 0; p < x.size(); ++p) {
    if (std::isfinite(E[p]) && !first.count(x[p])) first[x[p]] = E[p];
  }
  std::vector<double> xs, es;
  for (const auto& [xv, ev] : first) xs.push_back(xv), es.push_back(ev);
  const OrderFit fit = fit_order(xs, es, min_x);
  Json out = {{x_key, xs},
              {"E", es},
              {"order", fit.ok ? Json(fit.order) : Json()},
              {"fit_range", fit.ok ? Json::array({fit.min_x, fit.max_x}) : Json()},
              {"fit_values", fit.used}};
  if (fit.ok) {
    out["fit_line"] = {{x_key, {fit.min_x, fit.max_x}},
                       {"E", {fit.predict(fit.min_x), fit.predict(fit.max_x)}}};
  }
  return out;
}

Json fig3_section(const SweepRows& sweep, const std::vector<PointSummary>& s,
                  const ReportOptions& o) {
  return {{"E_dx",
           order_series(column(sweep.points, &Point::R_over_dx),
                        column(s, &PointSummary::wall_E_dx), o.order_min_R_over_dx, "R_over_dx")},
          {"E_dl",
           order_series(column(sweep.points, &Point::R_over_dl),
                        column(s, &PointSummary::wall_E_dl), o.order_min_R_over_dl, "R_over_dl")}};
}

// --- 5. Fig. 2 and Fig. 4 ------------------------------------------------------------------------

std::optional<std::size_t> fig2_position(const SweepRows& sweep, const std::vector<PointSummary>& s,
                                         const ReportOptions& o) {
  if (o.fig2_point) {
    for (std::size_t p = 0; p < sweep.points.size(); ++p) {
      if (sweep.points[p].index == *o.fig2_point) return p;
    }
    throw io::InputError("fig2_point", "point " + std::to_string(*o.fig2_point) +
                                           " is not a done point of the sweep");
  }
  // Nearest the paper's Fig. 1 discretization, in log distance, among points with a profile.
  std::optional<std::size_t> best;
  double best_distance = 0;
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    if (s[p].row_count < 2) continue;
    const double d = std::abs(std::log(sweep.points[p].R_over_dx / 3.0)) +
                     std::abs(std::log(sweep.points[p].R_over_dl / 1.5));
    if (!best || d < best_distance) best = p, best_distance = d;
  }
  if (!best && !sweep.points.empty()) best = 0;
  return best;
}

Json fig2_section(const SweepRows& sweep, const std::vector<PointSummary>& s,
                  const ReportOptions& o) {
  const auto p = fig2_position(sweep, s, o);
  if (!p) return nullptr;
  std::vector<const Row*> rows;
  for (std::size_t i = 0; i < s[*p].row_count; ++i)
    rows.push_back(&sweep.rows[s[*p].first_row + i]);
  std::sort(rows.begin(), rows.end(),
            [](const Row* a, const Row* b) { return a->d_over_R < b->d_over_R; });
  Json out = point_ref(sweep, s, *p);
  const auto series = [&](auto value) {
    Json values = Json::array();
    for (const Row* r : rows) values.push_back(value(*r));
    return values;
  };
  out["d_over_R"] = series([](const Row& r) { return r.d_over_R; });
  out["fluid_exact"] = series([](const Row& r) { return r.fluid_exact; });
  out["fluid_discrete"] = series([](const Row& r) { return r.fluid_discrete; });
  out["boundary_exact"] = series([](const Row& r) { return r.boundary_exact; });
  out["boundary_discrete"] = series([](const Row& r) { return r.boundary_discrete; });
  out["total_exact"] = series([](const Row& r) { return r.fluid_exact + r.boundary_exact; });
  out["total_discrete"] =
      series([](const Row& r) { return r.fluid_discrete + r.boundary_discrete; });
  return out;
}

Json fig4_section(const SweepRows& sweep, const std::vector<PointSummary>& s,
                  const std::vector<Table1Match>& matches, bool paper_scene) {
  const std::vector<double> rdx = distinct_sorted(column(sweep.points, &Point::R_over_dx));
  const std::vector<double> rdl = distinct_sorted(column(sweep.points, &Point::R_over_dl));
  // z[j][i]: R/dl index j (rows, y), R/dx index i (columns, x); the first point of a cell.
  std::vector<std::vector<double>> z(rdl.size(), std::vector<double>(rdx.size(), kMissing));
  std::vector<std::vector<bool>> filled(rdl.size(), std::vector<bool>(rdx.size(), false));
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    const std::size_t i = rank_of(rdx, sweep.points[p].R_over_dx);
    const std::size_t j = rank_of(rdl, sweep.points[p].R_over_dl);
    if (filled[j][i]) continue;
    filled[j][i] = true;
    if (s[p].wall > 0) z[j][i] = std::log10(s[p].wall);
  }
  Json curve_x = Json::array(), curve_y = Json::array();
  for (const Table1Match& m : matches) {
    if (m.R_over_dl) curve_x.push_back(m.R_over_dx), curve_y.push_back(*m.R_over_dl);
  }
  Json paper_x = Json::array(), paper_y = Json::array();
  for (const PaperTable1Entry& e : paper_table1()) {
    paper_x.push_back(e.R_over_dx), paper_y.push_back(e.R_over_dl);
  }
  return {{"R_over_dx", rdx},
          {"R_over_dl", rdl},
          {"log10_abs_E_discr", z},
          {"table1_curve", {{"R_over_dx", curve_x}, {"R_over_dl", curve_y}}},
          {"paper_table1",
           paper_scene ? Json{{"R_over_dx", paper_x}, {"R_over_dl", paper_y}} : Json(nullptr)}};
}

Json point_table(const SweepRows& sweep, const std::vector<PointSummary>& s) {
  Json index = Json::array();
  for (const Point& p : sweep.points) index.push_back(p.index);
  Json out = {{"index", index},
              {"R_over_dx", column(sweep.points, &Point::R_over_dx)},
              {"R_over_dl", column(sweep.points, &Point::R_over_dl)},
              {"particles", column(s, &PointSummary::particles)},
              {"faces", column(s, &PointSummary::faces)},
              {"runs", column(s, &PointSummary::runs)}};
  for (const CostKind& c : kCosts) out[c.key] = column(s, c.member);
  for (const Measure& m : kMeasures) {
    if (any_known(s, m.member)) out[m.key] = column(s, m.member);
  }
  return out;
}

Json method_section() {
  return {{"timing",
           "each discrete sum is timed by the engine, repeated until it ran TimingOptions."
           "min_repetitions times and min_seconds in total, or until its runs took enough_seconds "
           "(10 ms, or min_seconds if longer), and the minimum over the repetitions is kept; a "
           "term shared by several points (the fluid term of an R/dx, the face term of an "
           "R/dl) is timed once. Timings are not part of the reproducible result."},
          {"seconds",
           "per point: mean over its probes of fluid_seconds / realizations + "
           "boundary_seconds (one gradient evaluation, one realization)"},
          {"interactions", "per point: mean over its probes of particles + faces in the support"},
          {"pareto",
           "positions into point_table, by increasing cost; no other point is at most as "
           "costly and more accurate"}};
}

Json measures_section(const std::vector<PointSummary>& s, const std::string& probe_name) {
  Json out = Json::array();
  for (const Measure& m : kMeasures) {
    if (any_known(s, m.member))
      out.push_back({{"key", m.key}, {"label", measure_label(m, probe_name)}});
  }
  return out;
}

/// The probe at d/R = 0, named as it is: on the paper's plane it is on the wall; elsewhere it
/// is the probe at that position (a corner, a point of a polygon's wall).
Json wall_probe(const SweepRows& sweep, const Scene& base) {
  for (const Row& r : sweep.rows) {
    if (std::abs(r.d_over_R) > kWallTolerance) continue;
    const bool plane = std::holds_alternative<PlaneWall>(base.wall);
    char name[160];
    if (plane) {
      std::snprintf(name, sizeof name, "at the wall (d/R = 0)");
    } else {
      std::snprintf(name, sizeof name, "at the probe (%.4g, %.4g), d/R = 0", r.position_x,
                    r.position_y);
    }
    return {{"name", name}, {"position", {r.position_x, r.position_y}}};
  }
  return {{"name", "at d/R = 0 (no such probe in the sweep)"}, {"position", nullptr}};
}

}  // namespace

Json build_report(const SweepRows& sweep, const ReportOptions& options) {
  if (options.target && !(*options.target > 0)) {
    throw io::InputError("target", "the target error must be a positive number");
  }
  // 1. Per point: cost and errors.
  const std::vector<PointSummary> s = summarize(sweep);
  Scene base = base_scene(sweep);
  const Json probe = wall_probe(sweep, base);
  const std::string probe_name = probe["name"];
  // Off the plane, Table I is solved at the probe the wall measures read.
  if (!std::holds_alternative<PlaneWall>(base.wall) && probe["position"].is_array()) {
    base.probes = PointProbes{
        {Vec3(probe["position"][0].get<double>(), probe["position"][1].get<double>(), 0.0)}};
  }
  // 2. Table I matches for every R/dx of the sweep, on the base scene.
  const std::vector<Table1Match> matches =
      table1_matches(base, distinct_sorted(column(sweep.points, &Point::R_over_dx)));
  const bool paper_scene = is_paper_scene(base);
  // 3. Everything else reads the summaries.
  Json report = {
      {"report_version", kReportVersion},
      {"source", sweep.source},
      {"engine_version", sweep.engine_version},
      {"axis_keys", sweep.axis_keys},
      {"points", {{"with_results", sweep.points.size()}, {"total", sweep.total_points}}},
      {"rows", sweep.rows.size()},
      {"base_scene", io::scene_to_json(base)},
      {"base_scene_known", sweep.base_scene_known},
      {"method", method_section()},
      {"paper_scene", paper_scene},
      {"wall_probe", probe},
      {"measures", measures_section(s, probe_name)},
      {"cost_model", cost_model_section(sweep)},
      {"pareto", pareto_section(s)},
      {"cheapest",
       options.target ? cheapest_section(sweep, s, *options.target, probe_name) : Json(nullptr)},
      {"table1_matches", matches_section(sweep, s, matches, base)},
      {"table1", table1_section(base, paper_scene)},
      {"point_table", point_table(sweep, s)}};
  report["figures"] = {{"fig2", fig2_section(sweep, s, options)},
                       {"fig3", fig3_section(sweep, s, options)},
                       {"fig4", fig4_section(sweep, s, matches, paper_scene)}};
  return report;
}

}  // namespace sphbim::report
