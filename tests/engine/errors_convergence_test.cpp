// Errors (paper eqs. 11-13 and 4) and their convergence at the wall: E_dx of order 2 in R/dx,
// E_dl of order 4 in R/dl, and formulas.md's exact face-sum errors 1/2 (dl/R)^4 (probe at a
// face centre) and -(7/16) (dl/R)^4 (probe at a face vertex).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sphbim/sphbim.hpp"
#include "sphbim/verification/orders.hpp"
#include "sphbim/verification/results.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

ProbeResult wall_probe(double R_over_dx, double R_over_dl, double face_offset = 0) {
  Scene scene;
  scene.particles.R_over_dx = R_over_dx;
  scene.faces.R_over_dl = R_over_dl;
  scene.faces.offset = face_offset;
  return evaluate(scene).probes.at(0);
}

// --- the errors are what the paper defines --------------------------------------------------

struct DefinitionCase {
  std::string name;
  Field field;
  Operator op;
  friend void PrintTo(const DefinitionCase& c, std::ostream* os) { *os << c.name; }
};

class ErrorDefinitionTest : public ::testing::TestWithParam<DefinitionCase> {};

TEST_P(ErrorDefinitionTest, ErrorsFollowFromTheTerms) {
  Scene scene;
  scene.quantity = Gradient{GetParam().field};
  scene.op = GetParam().op;
  scene.particles.R_over_dx = 3.3;
  scene.faces.R_over_dl = 2.1;
  scene.probes = NormalProbes{{0.0, 0.2, 0.55, 0.9}};
  for (const ProbeResult& p : evaluate(scene).probes) {
    SCOPED_TRACE("d/R = " + std::to_string(p.d_over_R));
    ASSERT_TRUE(p.fluid.exact && p.fluid.discrete && p.boundary.exact && p.boundary.discrete);
    const double Fe = *p.fluid.exact, Fd = *p.fluid.discrete;
    const double Be = *p.boundary.exact, Bd = *p.boundary.discrete;
    const double scale = std::abs(Fe) + std::abs(Be) + std::abs(p.exact_gradient);
    const Tolerance t{8 * kEps * scale, 8 * kEps};
    EXPECT_WITHIN(error_value(p.E_dx), std::abs((Fe - Fd) / Fe), tol::kRoundOff);
    EXPECT_WITHIN(error_value(p.E_dl), std::abs((Be - Bd) / Be), tol::kRoundOff);
    EXPECT_WITHIN(error_value(p.E_discr), (Fe + Be) - (Fd + Bd), t);
    EXPECT_WITHIN(error_value(p.E_smooth), p.exact_gradient - (Fe + Be), t);
  }
}

INSTANTIATE_TEST_SUITE_P(
    FieldsAndOperators, ErrorDefinitionTest,
    ::testing::Values(DefinitionCase{"paper", AffineField{}, Operator::plain},
                      DefinitionCase{"sine_difference",
                                     SineField{1.5, Vec3Param(2.0, -1.0, 0), 0.3},
                                     Operator::difference},
                      DefinitionCase{"exponential_symmetric",
                                     ExponentialField{0.7, Vec3Param(-3.0, 0.5, 0)},
                                     Operator::symmetric}),
    [](const ::testing::TestParamInfo<DefinitionCase>& tp) { return tp.param.name; });

TEST(ErrorDefinitions, RelativeErrorWithAZeroReferenceHasNoValue) {
  // At d = R the support only touches the wall: the boundary term is exactly zero.
  Scene scene;
  scene.probes = NormalProbes{{1.0}};
  const ProbeResult p = evaluate(scene).probes.at(0);
  EXPECT_WITHIN(p.boundary.exact.value(), 0.0, (Tolerance{0, 0}));
  ASSERT_TRUE(p.E_dl.has_value());
  EXPECT_FALSE(p.E_dl->value.has_value());
  EXPECT_TRUE(p.E_dx && p.E_dx->value);
  EXPECT_TRUE(p.E_discr && p.E_discr->value);
}

// --- convergence at the wall -----------------------------------------------------------------

TEST(Convergence, ParticleErrorIsSecondOrderAtTheWall) {
  const std::vector<double> n = {8, 16, 32, 64};
  std::vector<double> e;
  for (const double r : n) {
    Scene scene;
    scene.particles.R_over_dx = r;
    scene.outputs = OutputSet{false, true, false, false, false};  // E_dx only
    e.push_back(error_value(evaluate(scene).probes.at(0).E_dx));
  }
  const ObservedOrders o = observed_orders(n, e);
  EXPECT_NEAR(o.fitted, 2.0, kOrderTolerance);
  for (const double local : o.local) EXPECT_NEAR(local, 2.0, kOrderTolerance);
}

TEST(Convergence, FaceErrorIsFourthOrderAtTheWall) {
  const std::vector<double> n = {2, 4, 8, 16};
  std::vector<double> e;
  for (const double r : n) e.push_back(error_value(wall_probe(4, r).E_dl));
  const ObservedOrders o = observed_orders(n, e);
  EXPECT_NEAR(o.fitted, 4.0, kOrderTolerance);
  for (const double local : o.local) EXPECT_NEAR(local, 4.0, kOrderTolerance);
}

/// E_dl is a relative difference of O(1) numbers: below ~1e-15 absolute it is round-off.
constexpr double kRelativeDifferenceFloor = 8 * kEps;

TEST(Convergence, FaceErrorIsHalfDlToTheFourthAtAFaceCentre) {
  for (int r = 2; r <= 10; ++r) {
    const double h = 1.0 / r;
    const double expected = 0.5 * std::pow(h, 4);
    EXPECT_WITHIN(error_value(wall_probe(4, r).E_dl), expected,
                  (Tolerance{kRelativeDifferenceFloor, 1e-12}))
        << "R/dl = " << r;
  }
}

TEST(Convergence, FaceErrorIsMinusSevenSixteenthsAtAFaceVertex) {
  for (int r = 2; r <= 10; ++r) {
    const double h = 1.0 / r;
    const ProbeResult p = wall_probe(4, r, 0.5);
    // Signed relative error of the face sum, (discrete - exact) / exact.
    const double exact = p.boundary.exact.value();
    const double signed_error = (p.boundary.discrete.value() - exact) / exact;
    EXPECT_WITHIN(signed_error, -7.0 / 16.0 * std::pow(h, 4),
                  (Tolerance{kRelativeDifferenceFloor, 1e-12}))
        << "R/dl = " << r;
    EXPECT_WITHIN(error_value(p.E_dl), 7.0 / 16.0 * std::pow(h, 4),
                  (Tolerance{kRelativeDifferenceFloor, 1e-12}))
        << "R/dl = " << r;
  }
}

TEST(Convergence, DiscretisationErrorVanishesWhenBothAreRefined) {
  // Refining both together, E_discr -> 0 at least at the particles' second order.
  const std::vector<double> n = {4, 8, 16, 32};
  std::vector<double> e;
  for (const double r : n) e.push_back(std::abs(error_value(wall_probe(r, r).E_discr)));
  for (const double local : observed_orders(n, e).local) EXPECT_GT(local, 2 - kOrderTolerance);
  EXPECT_LT(e.back(), 2.5e-3);
}

TEST(Convergence, TheCoarserDiscretisationDominates) {
  // The paper's Fig. 4: a fine lattice with coarse faces is dominated by eps_dl, and conversely.
  const auto abs_errors = [](const ProbeResult& p) {
    return std::pair{std::abs(p.fluid.exact.value() - p.fluid.discrete.value()),
                     std::abs(p.boundary.exact.value() - p.boundary.discrete.value())};
  };
  const auto [dx_fine, dl_coarse] = abs_errors(wall_probe(32, 1.5));
  EXPECT_GT(dl_coarse, 10 * dx_fine);
  const auto [dx_coarse, dl_fine] = abs_errors(wall_probe(2, 16));
  EXPECT_GT(dx_coarse, 10 * dl_fine);
}

}  // namespace
}  // namespace sphbim::test
