// The wall renormalisation gamma of the planar wall: formulas.md's table, gamma <= 1, and
// 1 - gamma near the edge of the support against the tests' own quadrature (independent.hpp).
#include "sphbim/wall.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "independent.hpp"
#include "sphbim/kernel.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

// --- formulas.md's table -----------------------------------------------------------------------

struct GammaRow {
  double delta, gamma_2d, grad_2d, gamma_3d, grad_3d;
};

class GammaTableTest : public ::testing::TestWithParam<GammaRow> {};

TEST_P(GammaTableTest, TwoDimensionalC2MatchesTheTable) {
  const GammaRow& row = GetParam();
  for (const double R : {1.0, 2.5}) {
    const WallFactor f = plane_wall_factor(make_kernel(KernelType::wendland_c2, R, 2), row.delta);
    EXPECT_WITHIN(f.gamma, row.gamma_2d, tol::kTable) << "R = " << R;
    EXPECT_WITHIN(R * f.grad_gamma_normal, row.grad_2d, tol::kTable) << "R = " << R;
  }
  EXPECT_WITHIN(gamma_plane_2d_c2_closed_form(row.delta), row.gamma_2d, tol::kTable);
  EXPECT_WITHIN(grad_gamma_plane_2d_c2_closed_form(row.delta), row.grad_2d, tol::kTable);
}

TEST_P(GammaTableTest, ThreeDimensionalC2MatchesTheTable) {
  const GammaRow& row = GetParam();
  EXPECT_WITHIN(gamma_plane_3d_c2_polynomial(row.delta), row.gamma_3d, tol::kTable);
  for (const double R : {1.0, 2.5}) {
    const WallFactor f = plane_wall_factor(make_kernel(KernelType::wendland_c2, R, 3), row.delta);
    EXPECT_WITHIN(f.gamma, row.gamma_3d, tol::kTable) << "R = " << R;
    EXPECT_WITHIN(R * f.grad_gamma_normal, row.grad_3d, tol::kTable) << "R = " << R;
  }
}

INSTANTIATE_TEST_SUITE_P(
    FormulasTable, GammaTableTest,
    ::testing::Values(
        GammaRow{0, 0.5, 1.485446135524, 0.5, 1.5},
        GammaRow{0.125, 0.6788826526283, 1.327963343711, 0.6809345781803, 1.346385955811},
        GammaRow{0.25, 0.8234969142985, 0.9674627959103, 0.8275833129883, 0.9788818359375},
        GammaRow{0.5, 0.9714909370435, 0.2726611988296, 0.974609375, 0.2578125},
        GammaRow{0.75, 0.9991297366455, 0.01813030648206, 0.999397277832, 0.0135498046875}));

TEST(GammaClosedForms, GradientAtTheWallIsFourteenOverThreePi) {
  EXPECT_WITHIN(grad_gamma_plane_2d_c2_closed_form(0.0), 14.0 / (3.0 * kPi), tol::kRoundOff);
  const WallFactor f = plane_wall_factor(make_kernel(KernelType::wendland_c2, 1.0, 2), 0.0);
  EXPECT_WITHIN(f.grad_gamma_normal, 14.0 / (3.0 * kPi), tol::kRoundOff);
}

// --- every kernel, 2D and 3D -------------------------------------------------------------------

struct WallCase {
  KernelType type;
  int dim;
};

std::string wall_case_name(const ::testing::TestParamInfo<WallCase>& tp) {
  const char* names[] = {"C2", "C4", "C6"};
  return names[static_cast<int>(tp.param.type)] + std::string("_") + std::to_string(tp.param.dim) +
         "D";
}

/// delta on [0, 1]: a uniform grid and the approach to the edge of the support 1 - 10^-k.
std::vector<double> delta_grid(int n) {
  std::vector<double> deltas;
  for (int i = 0; i <= n; ++i) deltas.push_back(static_cast<double>(i) / n);
  for (int k = 1; k <= 16; ++k) deltas.push_back(1 - std::pow(10.0, -k));
  return deltas;
}

class WallFactorTest : public ::testing::TestWithParam<WallCase> {
 protected:
  Kernel kernel(double R = 1.0) const { return make_kernel(GetParam().type, R, GetParam().dim); }
  RefKernel reference() const { return RefKernel{GetParam().type, 1.0, GetParam().dim}; }
  double ref_tail(double delta) const {
    return GetParam().dim == 2 ? ref_tail_2d(reference(), delta) : ref_tail_3d(reference(), delta);
  }
  double ref_grad(double delta) const { return plane_integral(reference(), delta); }
};

TEST_P(WallFactorTest, IsOneHalfOnTheWallAndOneAtTheEdgeOfTheSupport) {
  const Kernel k = kernel();
  const WallFactor on_wall = plane_wall_factor(k, 0.0);
  EXPECT_WITHIN(on_wall.gamma, 0.5, tol::kRoundOff);
  EXPECT_WITHIN(on_wall.one_minus_gamma, 0.5, tol::kRoundOff);
  const WallFactor edge = plane_wall_factor(k, 1.0);
  EXPECT_WITHIN(edge.gamma, 1.0, tol::kRoundOff);
  EXPECT_WITHIN(edge.one_minus_gamma, 0.0, (Tolerance{0, 0}));
  EXPECT_WITHIN(edge.grad_gamma_normal, 0.0, (Tolerance{0, 0}));
}

TEST_P(WallFactorTest, NeverExceedsOneAndIsMonotone) {
  const Kernel k = kernel();
  double previous = 0;
  for (int i = 0; i <= 10000; ++i) {
    const double delta = i / 10000.0;
    const WallFactor f = plane_wall_factor(k, delta);
    EXPECT_LE(f.gamma, 1.0) << "delta = " << delta;
    EXPECT_GE(f.one_minus_gamma, 0.0) << "delta = " << delta;
    EXPECT_GE(f.gamma, previous - 2 * kEps) << "delta = " << delta;
    EXPECT_GE(f.grad_gamma_normal, 0.0) << "delta = " << delta;
    previous = f.gamma;
  }
  for (int kk = 1; kk <= 16; ++kk) {
    const double delta = 1 - std::pow(10.0, -kk);
    const WallFactor f = plane_wall_factor(k, delta);
    EXPECT_LE(f.gamma, 1.0) << "delta = 1 - 1e-" << kk;
    EXPECT_GE(f.one_minus_gamma, 0.0) << "delta = 1 - 1e-" << kk;
  }
}

TEST_P(WallFactorTest, GammaAndItsTailAgreeWithAnIndependentQuadrature) {
  const Kernel k = kernel();
  for (const double delta : delta_grid(20)) {
    const WallFactor f = plane_wall_factor(k, delta);
    const double tail = ref_tail(delta);
    EXPECT_WITHIN(f.gamma, 1 - tail, tol::kGamma) << "delta = " << delta;
    EXPECT_WITHIN(f.one_minus_gamma, tail, tol::kTail) << "delta = " << delta;
    EXPECT_WITHIN(f.gamma + f.one_minus_gamma, 1.0, tol::kRoundOff) << "delta = " << delta;
  }
}

TEST_P(WallFactorTest, OneMinusGammaNearTheEdgeOfTheSupport) {
  // The cases the issue names: the closed form cancels there.
  const Kernel k = kernel();
  for (const double delta : {0.8, 0.9, 0.99, 0.999}) {
    const double tail = ref_tail(delta);
    ASSERT_GT(tail, 0.0);
    EXPECT_WITHIN(plane_wall_factor(k, delta).one_minus_gamma, tail, tol::kTail)
        << "delta = " << delta;
  }
}

TEST_P(WallFactorTest, GradientAgreesWithAnIndependentQuadrature) {
  for (const double R : {1.0, 1e-6, 1e6}) {
    const Kernel k = kernel(R);
    for (const double delta : delta_grid(20)) {
      if (delta >= 1) continue;
      EXPECT_WITHIN(R * plane_wall_factor(k, delta).grad_gamma_normal, ref_grad(delta), tol::kTail)
          << "R = " << R << ", delta = " << delta;
    }
  }
}

TEST_P(WallFactorTest, GradientIsTheDerivativeOfGamma) {
  const Kernel k = kernel();
  const double h = 1e-5;
  for (int i = 1; i < 20; ++i) {
    const double delta = i / 20.0;
    const double fd =
        (plane_wall_factor(k, delta + h).gamma - plane_wall_factor(k, delta - h).gamma) / (2 * h);
    EXPECT_WITHIN(plane_wall_factor(k, delta).grad_gamma_normal, fd, tol::kFiniteDifference)
        << "delta = " << delta;
  }
}

TEST_P(WallFactorTest, DoesNotDependOnTheScale) {
  const Kernel unit = kernel(1.0);
  for (const double R : {1e-6, 1e6}) {
    const Kernel k = kernel(R);
    for (const double delta : {0.0, 0.3, 0.9, 0.999}) {
      const WallFactor a = plane_wall_factor(unit, delta), b = plane_wall_factor(k, delta);
      EXPECT_WITHIN(b.gamma, a.gamma, tol::kRoundOff);
      EXPECT_WITHIN(b.one_minus_gamma, a.one_minus_gamma, tol::kRoundOff);
      EXPECT_WITHIN(R * b.grad_gamma_normal, a.grad_gamma_normal, tol::kRoundOff);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllKernels, WallFactorTest,
    ::testing::Values(WallCase{KernelType::wendland_c2, 2}, WallCase{KernelType::wendland_c4, 2},
                      WallCase{KernelType::wendland_c6, 2}, WallCase{KernelType::wendland_c2, 3},
                      WallCase{KernelType::wendland_c4, 3}, WallCase{KernelType::wendland_c6, 3}),
    wall_case_name);

// --- the closed forms as written ---------------------------------------------------------------

TEST(GammaClosedForms, TwoDimensionalFormIsAccurateAwayFromTheEdge) {
  const RefKernel c2{KernelType::wendland_c2, 1.0, 2};
  for (int i = 0; i <= 30; ++i) {
    const double delta = 0.025 * i;  // up to 0.75, where the engine still uses it
    EXPECT_WITHIN(gamma_plane_2d_c2_closed_form(delta), 1 - ref_tail_2d(c2, delta), tol::kGamma)
        << "delta = " << delta;
    EXPECT_WITHIN(grad_gamma_plane_2d_c2_closed_form(delta), plane_integral(c2, delta),
                  tol::kReference)
        << "delta = " << delta;
  }
}

TEST(GammaClosedForms, ThreeDimensionalPolynomialMatchesTheQuadrature) {
  const RefKernel c2{KernelType::wendland_c2, 1.0, 3};
  for (int i = 0; i <= 40; ++i) {
    const double delta = 0.025 * i;
    EXPECT_WITHIN(gamma_plane_3d_c2_polynomial(delta), 1 - ref_tail_3d(c2, delta), tol::kGamma)
        << "delta = " << delta;
  }
}

TEST(GammaClosedForms, IndependentTailMatchesHighPrecisionValues) {
  // The test's own quadrature, checked against the closed form evaluated in 40-digit
  // arithmetic (mpmath), so the references above are references.
  const RefKernel c2{KernelType::wendland_c2, 1.0, 2};
  EXPECT_WITHIN(ref_tail_2d(c2, 0.8), 2.7009521662897182105e-4, (Tolerance{0, 1e-13}));
  EXPECT_WITHIN(ref_tail_2d(c2, 0.9), 6.6524499342174214894e-6, (Tolerance{0, 1e-13}));
  EXPECT_WITHIN(ref_tail_2d(c2, 0.99), 2.3052963635635199441e-11, (Tolerance{0, 1e-13}));
  EXPECT_WITHIN(ref_tail_2d(c2, 0.999), 7.354849873403371193e-17, (Tolerance{0, 1e-13}));
}

}  // namespace
}  // namespace sphbim::test
