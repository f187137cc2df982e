// The pieces the stability catalogue shares with these suites (sphbim::verification): the
// Gauss-Legendre rule integrates every monomial up to its degree, the plane integrals S(s) and
// the 1D smoothed gradient reproduce formulas.md's tables, the line integral of W cos(k t)
// agrees with the kernel's Fourier transform, the exact sum rounds correctly where a naive
// loop does not, the order fit recovers a power law, and the scene builders give valid scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "independent.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/exact_sum.hpp"
#include "sphbim/verification/orders.hpp"
#include "sphbim/verification/references_1d.hpp"
#include "sphbim/verification/scenes.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

namespace v = verification;

// --- the rule -----------------------------------------------------------------------------------

TEST(VerificationRule, IsExactForEveryMonomialUpToDegree2kMinus1) {
  for (const int k : {1, 2, 3, 5, 8, 12, 16, 20, 32}) {
    for (int j = 0; j <= 2 * k - 1; ++j) {
      const double exact = j % 2 == 0 ? 2.0 / (j + 1) : 0.0;
      EXPECT_WITHIN(ref_integrate([&](double x) { return std::pow(x, j); }, -1.0, 1.0, k), exact,
                    tol::kRoundOff)
          << k << " points, x^" << j;
    }
  }
}

// --- kernel integrals ---------------------------------------------------------------------------

struct TableRow {
  double delta, gamma_2d, grad_2d, gamma_3d, grad_3d;
};
// formulas.md's table for Wendland C2.
const TableRow kTable[] = {
    {0, 0.5, 1.485446135524, 0.5, 1.5},
    {0.125, 0.6788826526283, 1.327963343711, 0.6809345781803, 1.346385955811},
    {0.25, 0.8234969142985, 0.9674627959103, 0.8275833129883, 0.9788818359375},
    {0.5, 0.9714909370435, 0.2726611988296, 0.974609375, 0.2578125},
    {0.75, 0.9991297366455, 0.01813030648206, 0.999397277832, 0.0135498046875},
};

TEST(VerificationPlaneIntegral, IsRGradGammaOfTheTableIn2DAnd3D) {
  const RefKernel c2_2d{KernelType::wendland_c2, 1.0, 2}, c2_3d{KernelType::wendland_c2, 1.0, 3};
  for (const TableRow& row : kTable) {
    EXPECT_WITHIN(plane_integral(c2_2d, row.delta), row.grad_2d, tol::kTable) << row.delta;
    EXPECT_WITHIN(plane_integral(c2_3d, row.delta), row.grad_3d, tol::kTable) << row.delta;
    EXPECT_WITHIN(plane_integral(c2_2d, -row.delta), row.grad_2d, tol::kTable) << "even in s";
  }
  EXPECT_EQ(plane_integral(c2_2d, 1.0), 0.0);
  EXPECT_EQ(plane_integral(c2_3d, 1.5), 0.0);
}

TEST(VerificationPlaneIntegral, IsAccurateCloseToTheKernelsCentre) {
  // The line's integrand in t has branch points at t = +-i s: the substitution t = s sinh(xi)
  // keeps the rule geometric however small s is.
  const RefKernel c2{KernelType::wendland_c2, 1.0, 2};
  for (const double delta : {1e-300, 1e-12, 1e-6, 1e-3, 0.01, 0.1}) {
    EXPECT_WITHIN(plane_integral(c2, delta), grad_gamma_plane_2d_c2_closed_form(delta),
                  tol::kReference)
        << delta;
  }
}

TEST(VerificationPlaneIntegral, ScalesAsOneOverR) {
  for (const int dim : {2, 3}) {
    for (const KernelType type :
         {KernelType::wendland_c2, KernelType::wendland_c4, KernelType::wendland_c6}) {
      const RefKernel unit{type, 1.0, dim}, scaled{type, 1e-7, dim};
      for (const double delta : {0.0, 0.3, 0.99})
        EXPECT_WITHIN(plane_integral(scaled, delta * 1e-7) * 1e-7, plane_integral(unit, delta),
                      (Tolerance{0, 1e-14}))
            << dim << "D, delta " << delta;
    }
  }
}

TEST(VerificationLineCosine, IsThePlaneIntegralAtZeroFrequency) {
  const RefKernel c6{KernelType::wendland_c6, 1.0, 2};
  for (const double s : {0.0, 0.2, 0.9})
    EXPECT_WITHIN(v::line_cosine_integral(c6, 0.0, s), plane_integral(c6, s), tol::kRoundOff);
}

TEST(VerificationLineCosine, IntegratesOverSToTheKernelsFourierTransform) {
  // int C_k(s) ds is the 2D Fourier transform of W at (0, k): 2 pi int W(r) J_0(k r) r dr.
  const RefKernel c2{KernelType::wendland_c2, 1.0, 2};
  for (const double k : {1.0, 7.0, 40.0}) {
    const auto c_k = [&](double s) { return v::line_cosine_integral(c2, k, s); };
    const double over_s = 2 * v::ref_integrate_panels(c_k, v::uniform_breaks(0.05, 1.0), 32);
    const auto ring = [&](double r) {
      return 2 * kPi * c2.W(r) * std::cyl_bessel_j(0.0, k * r) * r;
    };
    const double transform = v::ref_integrate_panels(ring, v::uniform_breaks(0.05, 1.0), 32);
    EXPECT_WITHIN(over_s, transform, (Tolerance{1e-14, 1e-11})) << "k = " << k;
  }
}

// --- the smoothed gradient of a field of x alone ---------------------------------------------

TEST(VerificationSmoothedGradient, OfXIsGammaOfTheTable) {
  // phi = x: int_Omega W d phi/dx = gamma.
  const RefKernel c2_2d{KernelType::wendland_c2, 1.0, 2}, c2_3d{KernelType::wendland_c2, 1.0, 3};
  const auto one = [](long double) { return 1.0; };
  for (const TableRow& row : kTable) {
    EXPECT_WITHIN(v::smoothed_gradient_1d(c2_2d, one, row.delta), row.gamma_2d, tol::kTable);
    EXPECT_WITHIN(v::smoothed_gradient_1d(c2_3d, one, row.delta), row.gamma_3d, tol::kTable);
  }
}

TEST(VerificationSmoothedGradient, OfSinXPlusYIsThePolarIntegralOverTheFluid) {
  // d phi/dx = cos(x + y): the 1D reference with C_1 against the tests' own 2D quadrature.
  for (const KernelType type : {KernelType::wendland_c2, KernelType::wendland_c6}) {
    const RefKernel k{type, 1.0, 2};
    for (const double d : {0.0, 0.4}) {
      const auto cosine = [](long double x) { return std::cos(x); };
      const double one_d = v::smoothed_gradient_1d(k, cosine, d, {}, 1.0);
      const double two_d = ref_fluid_integral(
          d, 1.0, [&](double x, double y) { return k.W(std::hypot(x - d, y)) * std::cos(x + y); });
      EXPECT_WITHIN(one_d, two_d, tol::kReference) << to_string(type) << ", d " << d;
    }
  }
}

// --- the exact sum ------------------------------------------------------------------------------

TEST(VerificationExactSum, RoundsTheExactTotalCorrectly) {
  v::ExactSum tenths;
  double naive = 0;
  for (int i = 0; i < 10; ++i) {
    tenths.add(0.1);
    naive += 0.1;
  }
  EXPECT_EQ(tenths.value(), 1.0);  // bitwise: ten doubles 0.1 sum to 1 + 5.6e-17
  EXPECT_NE(naive, 1.0) << "the data must be hard for a naive sum";
  v::ExactSum cancelling;
  for (const double x : {1.0, 1e100, 1.0, -1e100}) cancelling.add(x);
  EXPECT_EQ(cancelling.value(), 2.0);
  v::ExactSum tie;  // 1e16 + 1 is a tie between 1e16 and 1e16 + 2: the 1e-16 breaks it upwards
  for (const double x : {1e-16, 1.0, 1e16}) tie.add(x);
  EXPECT_EQ(tie.value(), 1e16 + 2.0);
  EXPECT_EQ(v::ExactSum().value(), 0.0);
}

// --- the order fit ------------------------------------------------------------------------------

TEST(VerificationOrders, RecoverAPowerLaw) {
  const std::vector<double> n = {8, 16, 32, 64};
  std::vector<double> e;
  for (const double r : n) e.push_back(-3.0 * std::pow(r, -2.5));  // the sign is the error's
  const ObservedOrders o = observed_orders(n, e);
  EXPECT_WITHIN(o.fitted, 2.5, tol::kRoundOff);
  ASSERT_EQ(o.local.size(), 3u);
  for (const double local : o.local) EXPECT_WITHIN(local, 2.5, tol::kRoundOff);
  EXPECT_EQ(v::to_string(o), "fitted 2.500 (local 2.500 2.500 2.500)");
}

// --- the scenes ---------------------------------------------------------------------------------

TEST(VerificationScenes, AreValidScenesOfTheirKind) {
  EXPECT_EQ(v::default_scene(3).dimension, 3);
  EXPECT_NO_THROW(validate(v::default_scene(3)));
  EXPECT_NO_THROW(validate(v::exponential_layer(1e-3)));
  const std::vector<Vec2> probe = {Vec2(0.3, 0.2)};
  EXPECT_NO_THROW(validate(v::polygon_scene(v::quadrant(), probe)));
  EXPECT_NO_THROW(validate(v::polygon_scene(v::wedge(30), {Vec2(0.3, 0.05)})));
  EXPECT_NO_THROW(validate(v::polygon_scene(v::step(), probe)));
  EXPECT_NO_THROW(
      validate(v::polygon_scene(v::cylinder(0.5, 48), {Vec2(0.7, 0.1)}, true, FluidSide::outside)));
  const ProbeResult p = v::probe_at(v::default_scene(), 0.5);
  EXPECT_EQ(p.d_over_R, 0.5);
}

}  // namespace
}  // namespace sphbim::test
