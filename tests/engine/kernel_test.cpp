// Kernels: normalisation, the formula table, derivatives, support and scaling.
#include "sphbim/kernel.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "independent.hpp"
#include "numerics/quadrature.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

struct KernelCase {
  KernelType type;
  int dim;
};

std::string case_name(const ::testing::TestParamInfo<KernelCase>& tp) {
  const char* names[] = {"C2", "C4", "C6"};
  return names[static_cast<int>(tp.param.type)] + std::string("_") + std::to_string(tp.param.dim) +
         "D";
}

double W_of(const Kernel& k, double r) {
  return std::visit([&](const auto& kk) { return kk.W(r); }, k);
}
double dW_of(const Kernel& k, double r) {
  return std::visit([&](const auto& kk) { return kk.dW_dr(r); }, k);
}
double grad_factor_of(const Kernel& k, double r) {
  return std::visit([&](const auto& kk) { return kk.grad_factor(r); }, k);
}

class KernelTest : public ::testing::TestWithParam<KernelCase> {
 protected:
  Kernel kernel(double R) const { return make_kernel(GetParam().type, R, GetParam().dim); }
  RefKernel reference(double R) const { return RefKernel{GetParam().type, R, GetParam().dim}; }
  /// The measure of a shell of radius r: 2 pi r in 2D, 4 pi r^2 in 3D.
  double shell(double r) const { return GetParam().dim == 2 ? 2 * kPi * r : 4 * kPi * r * r; }
};

TEST_P(KernelTest, MakeKernelReturnsTheRequestedKernel) {
  const Kernel k = kernel(2.5);
  EXPECT_EQ(static_cast<int>(k.index()), static_cast<int>(GetParam().type));
  std::visit(
      [&](const auto& kk) {
        EXPECT_EQ(kk.type, GetParam().type);
        EXPECT_WITHIN(kk.support_radius(), 2.5, tol::kRoundOff);
        EXPECT_EQ(kk.dimension(), GetParam().dim);
        EXPECT_WITHIN(kk.alpha(), reference(2.5).alpha(), tol::kRoundOff);
      },
      k);
}

TEST_P(KernelTest, IntegratesToOneOverTheWholeSpace) {
  for (const double R : {1.0, 1e-6, 1e6}) {
    SCOPED_TRACE("R = " + std::to_string(R));
    const Kernel k = kernel(R);
    const auto f = [&](double r) { return shell(r) * W_of(k, r); };
    const auto adaptive = integrate_adaptive(f, 0.0, R, 1e-14);
    EXPECT_TRUE(adaptive.converged);
    EXPECT_WITHIN(adaptive.value, 1.0, tol::kNormalisation);
    // The integrand is a polynomial of degree <= 13 on [0, R]: 16 Gauss points are exact.
    EXPECT_WITHIN(ref_integrate(f, 0.0, R, 16), 1.0, tol::kNormalisation);
  }
}

TEST_P(KernelTest, MatchesTheFormulaTable) {
  for (const double R : {1.0, 0.3}) {
    const Kernel k = kernel(R);
    const RefKernel ref = reference(R);
    for (int i = 0; i <= 100; ++i) {
      const double r = R * i / 100.0;
      EXPECT_WITHIN(W_of(k, r), ref.W(r), (Tolerance{1e-15 * ref.norm(), 1e-13})) << "r = " << r;
      EXPECT_WITHIN(grad_factor_of(k, r), ref.G(r), (Tolerance{1e-15 * ref.norm(), 1e-13}))
          << "r = " << r;
    }
    // W(0) = alpha_n / R^n.
    EXPECT_WITHIN(W_of(k, 0.0), ref.alpha() / std::pow(R, GetParam().dim), tol::kRoundOff);
  }
}

TEST_P(KernelTest, DerivativeMatchesCentralDifference) {
  for (const double R : {1.0, 1e-6, 1e6}) {
    const Kernel k = kernel(R);
    const double h = 1e-5 * R;
    const double scale = W_of(k, 0.0) / R;  // the size of dW/dr
    for (int i = 1; i < 100; ++i) {
      const double r = R * i / 100.0;
      const double fd = (W_of(k, r + h) - W_of(k, r - h)) / (2 * h);
      EXPECT_WITHIN(dW_of(k, r), fd, (Tolerance{1e-8 * scale, 1e-7}))
          << "R = " << R << ", r = " << r;
    }
  }
}

TEST_P(KernelTest, GradFactorTimesRIsTheDerivative) {
  const Kernel k = kernel(1.7);
  for (int i = 0; i <= 100; ++i) {
    const double r = 1.7 * i / 100.0;
    EXPECT_WITHIN(grad_factor_of(k, r) * r, dW_of(k, r), tol::kRoundOff) << "r = " << r;
  }
  // W'(r)/r stays regular at r = 0 and matches its limit from the formula.
  EXPECT_WITHIN(grad_factor_of(k, 0.0), reference(1.7).G(0.0), tol::kRoundOff);
  EXPECT_LT(grad_factor_of(k, 0.0), 0.0);
}

TEST_P(KernelTest, VanishesOutsideTheSupportAndIsNonNegativeAndDecreasing) {
  const double R = 1.3;
  const Kernel k = kernel(R);
  // Compact support is an exact property: a neighbour at r >= R contributes exactly nothing.
  EXPECT_EQ(W_of(k, R), 0.0);
  EXPECT_EQ(W_of(k, 1.5 * R), 0.0);
  EXPECT_EQ(dW_of(k, R), 0.0);
  EXPECT_EQ(grad_factor_of(k, 2 * R), 0.0);
  double previous = W_of(k, 0.0);
  for (int i = 1; i <= 1500; ++i) {
    const double r = R * i / 1000.0;
    const double w = W_of(k, r);
    EXPECT_GE(w, 0.0) << "r = " << r;
    EXPECT_LE(w, previous) << "r = " << r;
    EXPECT_LE(dW_of(k, r), 0.0) << "r = " << r;
    previous = w;
  }
}

TEST_P(KernelTest, ScalesWithTheSupportRadius) {
  const int n = GetParam().dim;
  const Kernel unit = kernel(1.0);
  for (const double R : {1e-6, 1e6, 3.7}) {
    const Kernel k = kernel(R);
    for (int i = 0; i <= 50; ++i) {
      const double u = i / 50.0;
      EXPECT_WITHIN(W_of(k, u * R), W_of(unit, u) / std::pow(R, n),
                    (Tolerance{1e-15 * W_of(unit, 0.0) / std::pow(R, n), 1e-14}))
          << "R = " << R << ", u = " << u;
      EXPECT_WITHIN(dW_of(k, u * R), dW_of(unit, u) / std::pow(R, n + 1),
                    (Tolerance{1e-15 * W_of(unit, 0.0) / std::pow(R, n + 1), 1e-14}))
          << "R = " << R << ", u = " << u;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllKernels, KernelTest,
                         ::testing::Values(KernelCase{KernelType::wendland_c2, 2},
                                           KernelCase{KernelType::wendland_c4, 2},
                                           KernelCase{KernelType::wendland_c6, 2},
                                           KernelCase{KernelType::wendland_c2, 3},
                                           KernelCase{KernelType::wendland_c4, 3},
                                           KernelCase{KernelType::wendland_c6, 3}),
                         case_name);

TEST(KernelNames, AreDistinctAndNonEmpty) {
  std::set<std::string> names;
  for (const auto t : {KernelType::wendland_c2, KernelType::wendland_c4, KernelType::wendland_c6}) {
    const std::string name = to_string(t);
    EXPECT_FALSE(name.empty());
    names.insert(name);
  }
  EXPECT_EQ(names.size(), 3u);
}

}  // namespace
}  // namespace sphbim::test
