#pragma once
// The one tolerance helper of the engine tests (style.md, after MFEM): a bound with an absolute
// and a relative part, |actual - expected| <= abs + rel * |expected|, and the named bounds the
// suites use. No test compares computed doubles with ==, except where bitwise identity is the
// property under test (reproducibility, reuse), and those say so.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace sphbim::test {

struct Tolerance {
  double abs = 0;
  double rel = 0;
  double bound(double expected) const { return abs + rel * std::abs(expected); }
};

inline constexpr double kEps = std::numeric_limits<double>::epsilon();

namespace tol {
/// Round-off of a short computation on O(1) numbers.
inline constexpr Tolerance kRoundOff{16 * kEps, 16 * kEps};
/// formulas.md's tables and closed forms, to the 1e-12 (absolute) the issue asks for.
inline constexpr Tolerance kTable{1e-12, 0};
/// The continuous references: 1e-12 relative, with a round-off floor for values near zero.
inline constexpr Tolerance kReference{1e-15, 1e-12};
/// gamma itself over the whole delta in [0, 1]: 1e-14 absolute (the promise).
inline constexpr Tolerance kGamma{1e-14, 0};
/// 1 - gamma near the edge of the support: 1e-10 relative (the promise).
inline constexpr Tolerance kTail{0, 1e-10};
/// Scale and translation invariance of relative errors: 1e-10 relative.
inline constexpr Tolerance kInvariance{0, 1e-10};
/// Kernel normalisation: the integral of W is 1 to 1e-13.
inline constexpr Tolerance kNormalisation{1e-13, 0};
/// A central finite difference with step h ~ 1e-5 on smooth functions (error ~ h^2 + eps/h).
inline constexpr Tolerance kFiniteDifference{1e-8, 1e-7};
/// A discrete sum recomputed independently in the test, in another summation order.
inline constexpr Tolerance kSameSum{1e-14, 1e-12};
}  // namespace tol

/// The difference form on a constant field: |sum| <= 1e-13 (the bound).
inline constexpr double kDifferenceFormZero = 1e-13;
/// Observed convergence orders: within +-0.2 of the theoretical order.
inline constexpr double kOrderTolerance = 0.2;

/// Passes when both numbers are finite and |actual - expected| <= tol.bound(expected).
inline ::testing::AssertionResult within(double actual, double expected, Tolerance t) {
  const double diff = std::abs(actual - expected);
  const double bound = t.bound(expected);
  if (std::isfinite(actual) && std::isfinite(expected) && diff <= bound) {
    return ::testing::AssertionSuccess();
  }
  std::ostringstream out;
  out.precision(17);
  out << "actual " << actual << ", expected " << expected << ": |difference| " << diff
      << " exceeds the bound " << bound << " (abs " << t.abs << ", rel " << t.rel << ")";
  return ::testing::AssertionFailure() << out.str();
}

/// |a - b| / |b|, the relative difference of a from a reference b != 0.
inline double relative_difference(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

}  // namespace sphbim::test

#define EXPECT_WITHIN(actual, expected, tolerance) \
  EXPECT_TRUE(::sphbim::test::within((actual), (expected), (tolerance)))
#define ASSERT_WITHIN(actual, expected, tolerance) \
  ASSERT_TRUE(::sphbim::test::within((actual), (expected), (tolerance)))
