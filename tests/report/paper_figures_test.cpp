// The paper's Fig. 3 and Fig. 4 reproduced by the report on a real sweep of the default scene
// (R/dx = 2..64 geometric x R/dl = 1..16 by 0.5, the probe line d/R = 0..1 for Fig. 2), and the
// cost model judged on the sweep's measured times.

#include <gtest/gtest.h>

#include <cmath>

#include "report/report.hpp"
#include "report/sweep_source.hpp"
#include "test_support.hpp"
#include "timed_sweep.hpp"

namespace sphbim::report {
namespace {

using test::near;

/// The sweep of README's report example (and of the measured cost-model numbers).
Json paper_sweep_spec() {
  return Json::parse(R"({
    "base": {"probes": {"d_over_R": [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}},
    "axes": [{"key": "particles.R_over_dx",
              "geometric": {"start": 2, "ratio": 1.2599210498948732, "count": 16}},
             {"key": "faces.R_over_dl", "linspace": {"start": 1, "stop": 16, "count": 31}}]})");
}

class PaperFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Json document = test::timed_sweep(paper_sweep_spec(), test::report_timing());
    report_ = new Json(build_report(sweep_from_results_json(document, "paper sweep")));
  }
  static void TearDownTestSuite() { delete report_; }
  static const Json& report() { return *report_; }

 private:
  static inline Json* report_ = nullptr;
};

TEST_F(PaperFigures, Fig3ObservedOrdersAtTheWall) {
  // Issue 2's ranges: E_dx of order 2 over R/dx = 8..64, E_dl of order 4 over R/dl = 2..16.
  const Json& f = report()["figures"]["fig3"];
  EXPECT_TRUE(near(f["E_dx"]["order"].get<double>(), 2.0, 0.2, 0)) << f["E_dx"].dump();
  EXPECT_TRUE(near(f["E_dl"]["order"].get<double>(), 4.0, 0.2, 0)) << f["E_dl"].dump();
  EXPECT_GE(f["E_dx"]["fit_values"].get<int>(), 9);   // 8, 10.1, ..., 64
  EXPECT_GE(f["E_dl"]["fit_values"].get<int>(), 29);  // 2, 2.5, ..., 16
  EXPECT_TRUE(near(f["E_dx"]["fit_range"][0].get<double>(), 8.0, 1e-9, 0));
  EXPECT_TRUE(near(f["E_dl"]["fit_range"][1].get<double>(), 16.0, 1e-9, 0));
}

TEST_F(PaperFigures, Fig4GridAndTableICurve) {
  const Json& f = report()["figures"]["fig4"];
  ASSERT_EQ(f["R_over_dx"].size(), 16u);
  ASSERT_EQ(f["R_over_dl"].size(), 31u);
  const auto& z = f["log10_abs_E_discr"];
  ASSERT_EQ(z.size(), 31u);
  for (const Json& row : z) {
    ASSERT_EQ(row.size(), 16u);
    for (const Json& v : row) EXPECT_TRUE(v.is_number()) << "a cell of the grid is empty";
  }
  // The paper's remarks: refining both drives E_discr to zero; with fine faces the error is
  // the particles' (it falls along R/dx), with fine particles the faces' (it falls along R/dl).
  EXPECT_LT(z[30][15].get<double>(), z[0][0].get<double>() - 3);
  EXPECT_LT(z[30][15].get<double>(), z[30][0].get<double>() - 2);
  EXPECT_LT(z[30][15].get<double>(), z[0][15].get<double>() - 2);
  // The Table I curve: one match per R/dx, increasing, through the paper's values.
  const Json& curve = f["table1_curve"];
  ASSERT_EQ(curve["R_over_dl"].size(), 16u);
  for (std::size_t i = 1; i < 16; ++i) {
    EXPECT_GT(curve["R_over_dl"][i].get<double>(), curve["R_over_dl"][i - 1].get<double>());
  }
  for (const Json& row : report()["table1"]) {
    EXPECT_TRUE(near(row["R_over_dl"].get<double>(), row["paper_R_over_dl"].get<double>(), 0.02, 0))
        << row.dump();
  }
}

TEST_F(PaperFigures, Fig2ProfileOfTheFigure1Discretization) {
  const Json& f = report()["figures"]["fig2"];
  EXPECT_TRUE(near(f["R_over_dl"].get<double>(), 1.5, 1e-12, 0));
  ASSERT_EQ(f["d_over_R"].size(), 11u);
  // Affine field: the continuous terms add up to the gradient, 1, at every probe.
  for (const Json& total : f["total_exact"]) EXPECT_TRUE(near(total.get<double>(), 1.0, 1e-10, 0));
}

TEST_F(PaperFigures, FinerFacesAreWastedBeyondTheMatch) {
  for (const Json& g : report()["table1_matches"]) {
    ASSERT_FALSE(g["at_match"].is_null()) << g.dump();
    // Every swept R/dl beyond the match is listed, and none of them costs less.
    const double match = g["R_over_dl_match"].get<double>();
    const double reached = g["at_match"]["R_over_dl"].get<double>();
    EXPECT_GE(reached, match);
    EXPECT_LT(reached, match + 0.5 + 1e-12);  // the sweep's R/dl step
    EXPECT_EQ(g["wasted"].size(), static_cast<std::size_t>(std::lround((16 - reached) / 0.5)));
    for (const Json& w : g["wasted"]) EXPECT_GT(w["extra_interactions"].get<double>(), 0);
  }
}

TEST_F(PaperFigures, CostModelPredictsHeldOutPointsWithin30Percent) {
  // Measured times: this depends on the machine being left alone enough for the minimum over
  // repetitions (2e-4 s of them per sum) to be representative.
  const Json& c = report()["cost_model"];
  ASSERT_TRUE(c["model"].is_object()) << c.dump();
  const Json& v = c["validation"];
  ASSERT_TRUE(c["model"]["seconds_per_run"].is_number()) << "the engine counts its runs";
  std::printf(
      "cost model: %.3g ns/particle, %.3g ns/run, %.3g ns/face, %.3g ns; held out %d points: max "
      "%.1f %%, median %.1f %%\n",
      1e9 * c["model"]["seconds_per_particle"].get<double>(),
      1e9 * c["model"]["seconds_per_run"].get<double>(),
      1e9 * c["model"]["seconds_per_face"].get<double>(),
      1e9 * c["model"]["seconds_constant"].get<double>(), v["held_out_points"].get<int>(),
      100 * v["max_relative_error"].get<double>(), 100 * v["median_relative_error"].get<double>());
  EXPECT_GE(v["held_out_points"].get<int>(), 40);
  EXPECT_LE(v["max_relative_error"].get<double>(), 0.30);
  EXPECT_GT(c["model"]["seconds_per_particle"].get<double>(), 0);
  EXPECT_GT(c["model"]["seconds_per_face"].get<double>(), 0);
  EXPECT_GT(c["model"]["seconds_per_run"].get<double>(), 0);
}

}  // namespace
}  // namespace sphbim::report
