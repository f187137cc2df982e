// Continuous references <grad phi>^Omega and <grad phi>^dOmega: consistency for affine fields
// (their sum is grad phi, eps_smooth = 0), agreement with the tests' own quadrature for every
// field, operator and kernel, and the smoothing error of non-affine fields.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "evaluate_or_report.hpp"
#include "independent.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/orders.hpp"
#include "sphbim/verification/results.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

const std::vector<Scalar> kProbes = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
const KernelType kKernels[] = {KernelType::wendland_c2, KernelType::wendland_c4,
                               KernelType::wendland_c6};
const Operator kOperators[] = {Operator::plain, Operator::difference, Operator::symmetric};

std::string describe(KernelType k, Operator op, double d) {
  return std::string(to_string(k)) + ", " + to_string(op) + ", d/R = " + std::to_string(d);
}

/// The scale of a cancellation: the sizes of the terms that cancel.
double term_scale(const ProbeResult& p) {
  return std::max({1.0, std::abs(p.fluid.exact.value()), std::abs(p.boundary.exact.value())});
}

// --- affine fields: exactness of the smoothed gradient ----------------------------------------

struct AffineCase {
  std::string name;
  AffineField field;
  friend void PrintTo(const AffineCase& c, std::ostream* os) { *os << c.name; }
};

class AffineConsistencyTest : public ::testing::TestWithParam<AffineCase> {};

TEST_P(AffineConsistencyTest, FluidPlusBoundaryIsTheGradientAtEveryProbe) {
  for (const KernelType kt : kKernels) {
    for (const Operator op : kOperators) {
      Scene scene;
      scene.kernel.type = kt;
      scene.kernel.R = 0.8;
      scene.quantity = Gradient{GetParam().field};
      scene.op = op;
      for (const Scalar d : kProbes) {
        SCOPED_TRACE(describe(kt, op, d));
        const auto probe = evaluate_probe(scene, d, describe(kt, op, d));
        if (!probe) continue;
        const ProbeResult& p = *probe;
        ASSERT_TRUE(p.fluid.exact && p.boundary.exact);
        EXPECT_WITHIN(p.exact_gradient, GetParam().field.g[0], tol::kRoundOff);
        const Tolerance t{1e-12 * term_scale(p), 0};
        EXPECT_WITHIN(p.fluid.exact.value() + p.boundary.exact.value(), p.exact_gradient, t);
        // An affine field's smoothed gradient is the gradient times gamma in closed form: its
        // smoothing error is exactly zero.
        EXPECT_EQ(error_value(p.E_smooth), 0.0);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    SeveralAffineFields, AffineConsistencyTest,
    ::testing::Values(AffineCase{"paper", AffineField{}},
                      AffineCase{"oblique", AffineField{-2.5, Vec3Param(0.3, -1.7, 0)}},
                      AffineCase{"steep", AffineField{10.0, Vec3Param(-4.0, 2.0, 0)}},
                      AffineCase{"along_wall", AffineField{0.0, Vec3Param(0.0, 1.0, 0)}},
                      AffineCase{"constant", AffineField{3.7, Vec3Param(0.0, 0.0, 0)}}),
    [](const ::testing::TestParamInfo<AffineCase>& tp) { return tp.param.name; });

// --- every field against the tests' own quadrature --------------------------------------------

Field quadratic_field() {
  QuadraticField q;
  q.c = 0.3;
  q.g = Vec3Param(1.0, -2.0, 0.0);
  q.H << 2.0, 0.7, 0.0,  //
      0.7, -1.0, 0.0,    //
      0.0, 0.0, 0.0;
  return q;
}

struct FieldCase {
  std::string name;
  Field field;
  friend void PrintTo(const FieldCase& c, std::ostream* os) { *os << c.name; }
};

class ReferenceTest : public ::testing::TestWithParam<FieldCase> {};

TEST_P(ReferenceTest, TermsMatchAnIndependentQuadrature) {
  const std::vector<Scalar> probes = {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0};
  for (const KernelType kt : kKernels) {
    for (const Operator op : kOperators) {
      Scene scene;
      scene.kernel.type = kt;
      scene.quantity = Gradient{GetParam().field};
      scene.op = op;
      for (const Scalar d : probes) {
        SCOPED_TRACE(describe(kt, op, d));
        const auto probe = evaluate_probe(scene, d, GetParam().name + ", " + describe(kt, op, d));
        if (!probe) continue;
        const ProbeResult& p = *probe;
        EXPECT_WITHIN(p.d_over_R, d, tol::kRoundOff);
        const RefTerms ref = ref_terms(RefKernel{kt, 1.0, 2}, GetParam().field, op, p.d_over_R);
        const double scale = std::abs(ref.fluid) + std::abs(ref.boundary) + std::abs(ref.total);
        const Tolerance t{1e-13 * scale, 1e-12};
        EXPECT_WITHIN(p.gamma, ref.gamma, tol::kGamma);
        EXPECT_WITHIN(p.exact_gradient, ref.exact_gradient, tol::kRoundOff);
        EXPECT_WITHIN(p.fluid.exact.value(), ref.fluid, t);
        EXPECT_WITHIN(p.boundary.exact.value(), ref.boundary, t);
        // The divergence theorem: the two terms add up to (1/gamma) int_Omega W grad phi.
        EXPECT_WITHIN(ref.fluid + ref.boundary, ref.total, t) << "(the test's own quadrature)";
        EXPECT_WITHIN(error_value(p.E_smooth), ref.exact_gradient - ref.total, t);
        // The reported error estimates are tiny: 1e-12 of the size of the terms involved.
        EXPECT_LE(p.fluid.exact_error_estimate.value(), 1e-12 * scale);
        EXPECT_LE(p.boundary.exact_error_estimate.value(), 1e-12 * scale);
        EXPECT_GE(p.fluid.exact_error_estimate.value(), 0.0);
        EXPECT_GE(p.boundary.exact_error_estimate.value(), 0.0);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllFieldTypes, ReferenceTest,
    ::testing::Values(FieldCase{"affine", AffineField{-0.5, Vec3Param(1.3, 0.6, 0)}},
                      FieldCase{"quadratic", quadratic_field()},
                      FieldCase{"sine", SineField{1.5, Vec3Param(2.0, -1.0, 0), 0.3}},
                      FieldCase{"exponential", ExponentialField{0.7, Vec3Param(-3.0, 0.5, 0)}}),
    [](const ::testing::TestParamInfo<FieldCase>& tp) { return tp.param.name; });

// --- smoothing error: exact for a quadratic field, its order in R ----------------------------

/// mu(delta) = (1/R^3) int_Omega (x' - x)_x W dx': the first moment of the kernel cut by the wall.
double first_moment(double delta) {
  const RefKernel k{KernelType::wendland_c2, 1.0, 2};
  return ref_fluid_integral(
      delta, 1.0, [&](double x, double y) { return (x - delta) * k.W(std::hypot(x - delta, y)); });
}

TEST(SmoothingError, IsNonZeroAndFiniteForNonAffineFields) {
  const Field fields[] = {quadratic_field(), SineField{1.5, Vec3Param(2.0, -1.0, 0), 0.3},
                          ExponentialField{0.7, Vec3Param(-3.0, 0.5, 0)}};
  for (const Field& field : fields) {
    Scene scene;
    scene.quantity = Gradient{field};
    scene.probes = NormalProbes{{0.0, 0.5}};
    for (const ProbeResult& p : evaluate(scene).probes) {
      EXPECT_TRUE(std::isfinite(error_value(p.E_smooth)));
      EXPECT_GT(std::abs(error_value(p.E_smooth)), 1e-6)
          << field_type_name(field) << ", d/R = " << p.d_over_R;
    }
  }
}

TEST(SmoothingError, QuadraticFieldHasTheFirstMomentError) {
  // grad phi(x') = grad phi(x) + H (x' - x), so eps_smooth = -H_xx R mu(delta) / gamma exactly.
  const Field field = quadratic_field();
  const double H_xx = std::get<QuadraticField>(field).H(0, 0);
  for (const double R : {1.0, 0.5, 0.25}) {
    Scene scene;
    scene.kernel.R = R;
    scene.quantity = Gradient{field};
    scene.probes = NormalProbes{{0.0, 0.1, 0.5, 0.9, 1.0}};
    for (const ProbeResult& p : evaluate(scene).probes) {
      const double expected = -H_xx * R * first_moment(p.d_over_R) / p.gamma;
      EXPECT_WITHIN(error_value(p.E_smooth), expected, (Tolerance{1e-13, 1e-11}))
          << "R = " << R << ", d/R = " << p.d_over_R;
    }
  }
}

double smoothing_error(const Field& field, double R, double d_over_R) {
  Scene scene;
  scene.kernel.R = R;
  scene.quantity = Gradient{field};
  scene.probes = NormalProbes{{d_over_R}};
  scene.outputs = OutputSet{false, false, false, false, true};
  const ProbeResult p = evaluate(scene).probes.at(0);
  return error_value(p.E_smooth);
}

/// The order p of e = O(R^p): R halves as 1/R refines.
double observed_order(const std::vector<double>& R, const std::vector<double>& e) {
  std::vector<double> refinements;
  for (const double r : R) refinements.push_back(1.0 / r);
  return observed_orders(refinements, e).fitted;
}

TEST(SmoothingError, DecreasesWithRAtFirstOrderAtTheWall) {
  const std::vector<double> radii = {0.04, 0.02, 0.01};
  const Field fields[] = {SineField{1.5, Vec3Param(2.0, -1.0, 0), 0.3},
                          ExponentialField{0.7, Vec3Param(-3.0, 0.5, 0)}};
  for (const Field& field : fields) {
    std::vector<double> errors;
    for (const double R : radii) errors.push_back(smoothing_error(field, R, 0.0));
    for (std::size_t i = 1; i < errors.size(); ++i) {
      EXPECT_LT(std::abs(errors[i]), std::abs(errors[i - 1])) << field_type_name(field);
    }
    EXPECT_NEAR(observed_order(radii, errors), 1.0, kOrderTolerance) << field_type_name(field);
  }
}

TEST(SmoothingError, IsSecondOrderAwayFromTheWall) {
  // At d = R the support is a full disc: the first moment vanishes, the error is O(R^2).
  const std::vector<double> radii = {0.04, 0.02, 0.01};
  const Field fields[] = {SineField{1.5, Vec3Param(2.0, -1.0, 0), 0.3},
                          ExponentialField{0.7, Vec3Param(-3.0, 0.5, 0)}};
  for (const Field& field : fields) {
    std::vector<double> errors;
    for (const double R : radii) errors.push_back(smoothing_error(field, R, 1.0));
    EXPECT_NEAR(observed_order(radii, errors), 2.0, kOrderTolerance) << field_type_name(field);
  }
}

}  // namespace
}  // namespace sphbim::test
