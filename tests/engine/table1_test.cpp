// The paper's Table I: for each R/dx, the R/dl at which |eps_dl| = |eps_dx| at the wall.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mesh_support.hpp"
#include "sphbim/sphbim.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

/// The paper's Table I, typed from the paper (R/dx, R/dl, dl/dx).
const PaperTable1Entry kPaper[] = {
    {2, 1.25, 1.6}, {2.5, 1.35, 1.85}, {3, 1.51, 2}, {3.5, 1.63, 2.14}, {4, 1.77, 2.26}};

/// The paper reports two decimals; the issue asks for agreement within +-0.02.
constexpr double kPaperAgreement = 0.02;

TEST(Table1, PaperValuesAreTheOnesOfThePaper) {
  const auto& table = paper_table1();
  ASSERT_EQ(table.size(), std::size(kPaper));
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_WITHIN(table[i].R_over_dx, kPaper[i].R_over_dx, tol::kRoundOff);
    EXPECT_WITHIN(table[i].R_over_dl, kPaper[i].R_over_dl, tol::kRoundOff);
    EXPECT_WITHIN(table[i].dl_over_dx, kPaper[i].dl_over_dx, tol::kRoundOff);
  }
}

class Table1Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<Scalar> rdx;
    for (const auto& e : kPaper) rdx.push_back(e.R_over_dx);
    rows_ = new std::vector<Table1Row>(solve_table1(Scene{}, rdx));
  }
  static void TearDownTestSuite() {
    delete rows_;
    rows_ = nullptr;
  }
  static std::vector<Table1Row>* rows_;
};
std::vector<Table1Row>* Table1Test::rows_ = nullptr;

TEST_F(Table1Test, DefaultSceneReproducesThePaper) {
  ASSERT_EQ(rows_->size(), std::size(kPaper));
  for (std::size_t i = 0; i < rows_->size(); ++i) {
    const Table1Row& row = (*rows_)[i];
    EXPECT_WITHIN(row.R_over_dx, kPaper[i].R_over_dx, tol::kRoundOff);
    EXPECT_NEAR(row.R_over_dl, kPaper[i].R_over_dl, kPaperAgreement) << "R/dx = " << row.R_over_dx;
    EXPECT_WITHIN(row.dl_over_dx, row.R_over_dx / row.R_over_dl, tol::kRoundOff);
    EXPECT_EQ(row.disorder_realizations, 1);
  }
}

TEST_F(Table1Test, ErrorsAreEqualInMagnitudeAtTheSolution) {
  for (const Table1Row& row : *rows_) {
    Scene scene;
    scene.particles.R_over_dx = row.R_over_dx;
    scene.faces.R_over_dl = row.R_over_dl;
    const ProbeResult p = evaluate(scene).probes.at(0);
    const double eps_dx = std::abs(*p.fluid.exact - *p.fluid.discrete);
    const double eps_dl = std::abs(*p.boundary.exact - *p.boundary.discrete);
    // The root is refined to 1e-10 in R/dl; |eps_dl| varies by O(1) relative per unit R/dl.
    EXPECT_WITHIN(eps_dl, eps_dx, (Tolerance{0, 1e-6})) << "R/dx = " << row.R_over_dx;
    EXPECT_WITHIN(row.eps_dx, eps_dx, (Tolerance{0, 1e-12})) << "R/dx = " << row.R_over_dx;
  }
}

TEST_F(Table1Test, IsTheFirstCrossingAboveTheScanStart) {
  // Below the returned R/dl the faces are the worse quadrature all the way down to the scan
  // start (Table1Options::R_over_dl_min = 1): no earlier crossing was skipped.
  for (const Table1Row& row : *rows_) {
    for (double r = 1.0; r < row.R_over_dl - 0.01; r += 0.01) {
      Scene scene;
      scene.particles.R_over_dx = row.R_over_dx;
      scene.faces.R_over_dl = r;
      const ProbeResult p = evaluate(scene).probes.at(0);
      EXPECT_GT(std::abs(*p.boundary.exact - *p.boundary.discrete),
                std::abs(*p.fluid.exact - *p.fluid.discrete))
          << "R/dx = " << row.R_over_dx << ", R/dl = " << r;
    }
  }
}

TEST(Table1Solver, ThrowsWhenNoCrossingIsBracketed) {
  Table1Options options;
  options.R_over_dl_min = 1.0;
  options.R_over_dl_max = 1.05;  // far below every crossing
  EXPECT_THROW(solve_table1(Scene{}, {4.0}, options), NumericalError);
}

/// Table I at a corner of the cube [0, 6R]^3 (fluid inside, the lattice offset by half a spacing
/// in every direction), along the corner's diagonal. A mesh's faces change only when the
/// subdivision n = ceil(L R/dl) of its triangles (longest edge L = 6 sqrt 2 R) does, so |eps_dl|
/// is a step function of R/dl and the crossing is one of its steps: the faces of n sub-triangles
/// are worse than the particles, those of n + 1 are not.
TEST(Table1Solver, AtAMeshCornerIsAStepOfTheSubdivision) {
  Scene base = box_scene(6.0, {Vec3::Zero()});
  base.quantity = Gradient{AffineField{}, Vec3::Constant(1.0 / std::sqrt(3.0))};
  Table1Options options;
  options.R_over_dl_min = 0.1;
  const Scalar longest = 6.0 * std::sqrt(2.0);
  const std::vector<Table1Row> rows = solve_table1(base, {4.0}, options);
  ASSERT_EQ(rows.size(), 1u);
  const Scalar steps = rows[0].R_over_dl * longest;
  const Scalar n = std::round(steps);
  EXPECT_NEAR(steps, n, 1e-8);
  auto errors_at = [&](Scalar subdivisions) {
    Scene scene = base;
    scene.particles.R_over_dx = 4.0;
    scene.faces.R_over_dl = (subdivisions - 0.5) / longest;  // ceil(L R/dl) = subdivisions
    const ProbeResult p = evaluate(scene).probes.at(0);
    return std::pair{std::abs(*p.boundary.exact - *p.boundary.discrete),
                     std::abs(*p.fluid.exact - *p.fluid.discrete)};
  };
  const auto [dl_coarse, dx_coarse] = errors_at(n);
  EXPECT_GT(dl_coarse, dx_coarse) << n << " sub-triangles per edge";
  const auto [dl_fine, dx_fine] = errors_at(n + 1);
  EXPECT_LE(dl_fine, dx_fine) << n + 1 << " sub-triangles per edge";
  EXPECT_WITHIN(rows[0].eps_dx, dx_fine, (Tolerance{0, 1e-12}));
}

}  // namespace
}  // namespace sphbim::test
