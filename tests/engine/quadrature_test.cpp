// Quadrature: Gauss-Legendre and G7/K15 exactness degrees, the adaptive integrator's error
// estimate, and compensated summation against a long double reference.
#include "numerics/quadrature.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "independent.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

double monomial_integral(int m) {
  return m % 2 == 0 ? 2.0 / (m + 1) : 0.0;
}

double apply(const GaussRule& rule, int m) {
  long double sum = 0;
  for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
    sum += static_cast<long double>(rule.weights[i]) * std::pow(rule.nodes[i], m);
  }
  return static_cast<double>(sum);
}

/// The k-point Gauss error on x^{2k}: int - Q = 2^{2k+1} (k!)^4 / ((2k+1) ((2k)!)^2).
double gauss_error_on_x2k(int k) {
  long double kf = 1, k2f = 1;
  for (int i = 2; i <= k; ++i) kf *= i;
  for (int i = 2; i <= 2 * k; ++i) k2f *= i;
  return static_cast<double>(std::pow(2.0L, 2 * k + 1) * kf * kf * kf * kf /
                             ((2 * k + 1) * k2f * k2f));
}

class GaussLegendreTest : public ::testing::TestWithParam<int> {};

TEST_P(GaussLegendreTest, IsExactForEveryMonomialUpToDegree2kMinus1) {
  const int k = GetParam();
  const GaussRule rule = gauss_legendre(k);
  ASSERT_EQ(rule.nodes.size(), static_cast<std::size_t>(k));
  ASSERT_EQ(rule.weights.size(), static_cast<std::size_t>(k));
  for (int m = 0; m <= 2 * k - 1; ++m) {
    EXPECT_WITHIN(apply(rule, m), monomial_integral(m), (Tolerance{1e-14, 0})) << "m = " << m;
  }
}

TEST_P(GaussLegendreTest, FailsOnDegree2kByTheKnownErrorConstant) {
  const int k = GetParam();
  const GaussRule rule = gauss_legendre(k);
  const double error = monomial_integral(2 * k) - apply(rule, 2 * k);
  EXPECT_GT(std::abs(error), 1e-12);
  EXPECT_WITHIN(error, gauss_error_on_x2k(k), (Tolerance{1e-15, 1e-7}));
}

TEST_P(GaussLegendreTest, NodesAndWeightsMatchAnIndependentRule) {
  const int k = GetParam();
  GaussRule rule = gauss_legendre(k);
  std::vector<std::pair<double, double>> pairs;
  for (int i = 0; i < k; ++i) pairs.emplace_back(rule.nodes[i], rule.weights[i]);
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::pair<double, double>> ref;
  const RefRule& r = ref_rule(k);
  for (int i = 0; i < k; ++i) ref.emplace_back(r.x[i], r.w[i]);
  std::sort(ref.begin(), ref.end());
  for (int i = 0; i < k; ++i) {
    EXPECT_WITHIN(pairs[i].first, ref[i].first, tol::kRoundOff) << "node " << i;
    EXPECT_WITHIN(pairs[i].second, ref[i].second, tol::kRoundOff) << "weight " << i;
    EXPECT_GT(pairs[i].first, -1.0);
    EXPECT_LT(pairs[i].first, 1.0);
    EXPECT_GT(pairs[i].second, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(OneToTwelvePoints, GaussLegendreTest, ::testing::Range(1, 13));

TEST(GaussLegendre, ManyPointsStayAccurate) {
  for (const int k : {20, 40, 100}) {
    const GaussRule rule = gauss_legendre(k);
    long double weights = 0, integral = 0;
    for (int i = 0; i < k; ++i) {
      EXPECT_GT(rule.weights[i], 0.0);
      weights += rule.weights[i];
      integral += rule.weights[i] * std::exp(rule.nodes[i]);
    }
    EXPECT_WITHIN(static_cast<double>(weights), 2.0, tol::kRoundOff) << "k = " << k;
    EXPECT_WITHIN(static_cast<double>(integral), std::exp(1.0) - std::exp(-1.0), tol::kRoundOff)
        << "k = " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// G7 / K15

double kronrod_on_monomial(int m) {
  long double sum = m == 0 ? gk15::wgk[7] : 0.0L;  // the centre node x = 0
  for (int j = 0; j < 7; ++j) {
    sum += gk15::wgk[j] * (std::pow(gk15::xgk[j], m) + std::pow(-gk15::xgk[j], m));
  }
  return static_cast<double>(sum);
}

double gauss7_on_monomial(int m) {
  long double sum = m == 0 ? gk15::wg[3] : 0.0L;
  for (int j = 1; j < 7; j += 2) {
    sum += gk15::wg[j / 2] * (std::pow(gk15::xgk[j], m) + std::pow(-gk15::xgk[j], m));
  }
  return static_cast<double>(sum);
}

TEST(GaussKronrod15, KronrodIsExactUpToDegree22) {
  for (int m = 0; m <= 22; ++m) {
    EXPECT_WITHIN(kronrod_on_monomial(m), monomial_integral(m), (Tolerance{1e-15, 0}))
        << "m = " << m;
  }
  EXPECT_GT(std::abs(kronrod_on_monomial(24) - monomial_integral(24)), 1e-12);
}

TEST(GaussKronrod15, GaussSevenIsExactUpToDegree13) {
  for (int m = 0; m <= 13; ++m) {
    EXPECT_WITHIN(gauss7_on_monomial(m), monomial_integral(m), (Tolerance{1e-15, 0}))
        << "m = " << m;
  }
  EXPECT_WITHIN(monomial_integral(14) - gauss7_on_monomial(14), gauss_error_on_x2k(7),
                (Tolerance{1e-15, 1e-7}));
}

TEST(GaussKronrod15, GaussSevenNodesAreTheSevenPointRule) {
  const RefRule& r = ref_rule(7);  // descending nodes
  // xgk[1], xgk[3], xgk[5], xgk[7] are the non-negative Gauss nodes, descending.
  for (int j = 0; j < 4; ++j) {
    EXPECT_WITHIN(gk15::xgk[2 * j + 1], r.x[j], tol::kRoundOff) << "j = " << j;
    EXPECT_WITHIN(gk15::wg[j], r.w[j], tol::kRoundOff) << "j = " << j;
  }
}

// ---------------------------------------------------------------------------------------------
// Adaptive integration

struct AdaptiveCase {
  std::string name;
  std::function<double(double)> f;
  double a, b, exact, rel_tol;
  friend void PrintTo(const AdaptiveCase& c, std::ostream* os) { *os << c.name; }
};

class AdaptiveTest : public ::testing::TestWithParam<AdaptiveCase> {};

TEST_P(AdaptiveTest, ConvergesAndItsErrorEstimateBoundsTheTrueError) {
  const AdaptiveCase& c = GetParam();
  const auto result = integrate_adaptive(c.f, c.a, c.b, c.rel_tol);
  ASSERT_TRUE(result.converged) << "estimate " << result.error_estimate;
  const double true_error = std::abs(result.value - c.exact);
  // The estimate must cover the true error (up to the round-off of the final sum).
  EXPECT_LE(true_error, result.error_estimate + 4 * kEps * std::abs(c.exact))
      << "value " << result.value << ", estimate " << result.error_estimate;
  EXPECT_LE(result.error_estimate,
            std::max(c.rel_tol * result.l1, 50 * 2.22e-16 * result.l1) * (1 + 1e-12));
  EXPECT_WITHIN(result.value, c.exact, (Tolerance{0, 10 * c.rel_tol}));
}

INSTANTIATE_TEST_SUITE_P(
    KnownIntegrals, AdaptiveTest,
    ::testing::Values(
        AdaptiveCase{"sqrt", [](double x) { return std::sqrt(x); }, 0, 1, 2.0 / 3.0, 1e-12},
        AdaptiveCase{"exp", [](double x) { return std::exp(x); }, 0, 2, std::exp(2.0) - 1, 1e-14},
        AdaptiveCase{"peaked", [](double x) { return 1 / (1e-4 + x * x); }, -1, 1,
                     200 * std::atan(100.0), 1e-12},
        AdaptiveCase{"log", [](double x) { return std::log(x); }, 0, 1, -1.0, 1e-10},
        AdaptiveCase{"quartic_gap", [](double x) { return std::pow(1 - x, 4) * (1 + 4 * x); }, 0, 1,
                     1.0 / 3.0, 1e-14}),
    [](const ::testing::TestParamInfo<AdaptiveCase>& tp) { return tp.param.name; });

TEST(Adaptive, IntegratesVectorValuedFunctions) {
  const auto result = integrate_adaptive([](double x) { return Vec2(std::sin(x), std::cos(x)); },
                                         0.0, kPi / 2, 1e-13);
  ASSERT_TRUE(result.converged);
  EXPECT_WITHIN(result.value[0], 1.0, (Tolerance{1e-12, 0}));
  EXPECT_WITHIN(result.value[1], 1.0, (Tolerance{1e-12, 0}));
}

TEST(Adaptive, ReportsNonConvergence) {
  const auto result =
      integrate_adaptive([](double x) { return 1 / (1e-8 + x * x); }, -1.0, 1.0, 1e-14, 0.0, 3);
  EXPECT_FALSE(result.converged);
  EXPECT_LE(result.intervals, 3);
  EXPECT_GT(result.error_estimate, 1e-14 * result.l1);
}

// ---------------------------------------------------------------------------------------------
// Compensated summation

double uniform01(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1p-53;
}

/// Neumaier's sum in long double: the reference.
long double reference_sum(const std::vector<double>& xs) {
  long double s = 0, c = 0;
  for (const double xd : xs) {
    const long double x = xd, t = s + x;
    c += std::abs(s) >= std::abs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  return s + c;
}

TEST(CompensatedSum, BeatsNaiveSummationOnIllConditionedData) {
  // 10^6 terms: large values of random sign (~1e8) each followed by its near-negation, so the
  // partial sums stay large while the total is small: condition number ~1e8.
  std::mt19937_64 g(20240607);
  std::vector<double> xs;
  const int n = 1'000'000;
  xs.reserve(n);
  double abs_sum = 0;
  for (int i = 0; i < n / 2; ++i) {
    const double a = (2 * uniform01(g) - 1) * 0x1p26;
    const double b = uniform01(g);
    xs.push_back(a);
    xs.push_back(b - a);
    abs_sum += std::abs(a) + std::abs(b - a);
  }
  const double ref = static_cast<double>(reference_sum(xs));
  double naive = 0;
  CompensatedSum<double> compensated;
  CompensatedSum<Vec2> compensated_vec;
  for (const double x : xs) {
    naive += x;
    compensated.add(x);
    compensated_vec.add(Vec2(x, -x));
  }
  const double naive_error = std::abs(naive - ref);
  const double compensated_error = std::abs(compensated.value() - ref);
  // Neumaier's bound: 2 eps |sum| + O(n eps^2) sum |x|.
  const double bound = 2 * kEps * std::abs(ref) + 2 * n * kEps * kEps * abs_sum;
  EXPECT_GT(naive_error, 1e-7) << "the data must be ill-conditioned for the test to mean anything";
  EXPECT_LE(compensated_error, bound);
  EXPECT_LE(compensated_error, 1e-3 * naive_error);
  EXPECT_LE(std::abs(compensated_vec.value()[0] - ref), bound);
  EXPECT_LE(std::abs(compensated_vec.value()[1] + ref), bound);
}

}  // namespace
}  // namespace sphbim::test
