// The symmetric triangle rules and the regular subdivision of the 3D mesh walls, against
// exact values: every monomial up to a rule's degree integrates exactly over the reference
// triangle and some monomial of degree + 1 does not (this pins each rule's degree); weights
// positive and summing to 1, points inside, invariance under the permutations of the
// barycentric coordinates. On the n^2 sub-triangles of a 3D triangle: the weights sum to its
// area, degree-d polynomials stay exact, and the error on exp(3 (x + 2y)) falls with the composite
// rule's order.
#include "numerics/triangle_rules.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "sphbim/convergence.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using detail::for_each_subdivision_point;
using detail::subdivision_point_count;
using detail::subdivisions_for;
using detail::triangle_rule;
using detail::TriangleRule;

/// A monomial's exact integral is reached to a few ulps: the sum has at most 16 positive terms.
inline constexpr double kMonomialRel = 1e-15;
/// A rule that is not exact at degree + 1 misses some monomial by far more than round-off.
inline constexpr double kInexact = 1e-12;

double factorial(int k) {
  return k <= 1 ? 1.0 : k * factorial(k - 1);
}

/// Integral of x^i y^j over the triangle (0,0), (1,0), (0,1): i! j! / (i + j + 2)!.
double exact_monomial(int i, int j) {
  return factorial(i) * factorial(j) / factorial(i + j + 2);
}

/// The rule's value for x^i y^j on that triangle, x and y the second and third barycentric
/// coordinates (area 1/2).
double rule_monomial(const TriangleRule& rule, int i, int j) {
  double sum = 0;
  for (std::size_t k = 0; k < rule.points.size(); ++k) {
    sum += rule.weights[k] * std::pow(rule.points[k][1], i) * std::pow(rule.points[k][2], j);
  }
  return 0.5 * sum;
}

TEST(TriangleRule, HasTheDegreeAndPointCountAsked) {
  const int points[] = {1, 3, 6, 6, 7, 12, 15, 16};
  for (int d = 1; d <= 8; ++d) {
    const TriangleRule& rule = triangle_rule(d);
    EXPECT_EQ(rule.degree, d);
    EXPECT_EQ(rule.points.size(), static_cast<std::size_t>(points[d - 1])) << "degree " << d;
    EXPECT_EQ(rule.weights.size(), rule.points.size()) << "degree " << d;
  }
}

TEST(TriangleRule, IntegratesEveryMonomialUpToItsDegreeExactly) {
  for (int d = 1; d <= 8; ++d) {
    for (int i = 0; i <= d; ++i) {
      for (int j = 0; i + j <= d; ++j) {
        EXPECT_WITHIN(rule_monomial(triangle_rule(d), i, j), exact_monomial(i, j),
                      (Tolerance{0, kMonomialRel}))
            << "degree " << d << ", x^" << i << " y^" << j;
      }
    }
  }
}

TEST(TriangleRule, MissesSomeMonomialOfDegreeOneHigher) {
  for (int d = 1; d <= 8; ++d) {
    double worst = 0;
    for (int i = 0; i <= d + 1; ++i) {
      worst = std::max(worst, std::abs(rule_monomial(triangle_rule(d), i, d + 1 - i) -
                                       exact_monomial(i, d + 1 - i)));
    }
    EXPECT_GT(worst, kInexact) << "degree " << d << " is exact at degree " << d + 1;
  }
}

TEST(TriangleRule, WeightsArePositiveAndSumToOne) {
  for (int d = 1; d <= 8; ++d) {
    const TriangleRule& rule = triangle_rule(d);
    double sum = 0;
    for (double w : rule.weights) {
      EXPECT_GT(w, 0.0) << "degree " << d;
      sum += w;
    }
    EXPECT_WITHIN(sum, 1.0, tol::kRoundOff) << "degree " << d;
  }
}

TEST(TriangleRule, PointsAreDistinctAndStrictlyInside) {
  for (int d = 1; d <= 8; ++d) {
    const TriangleRule& rule = triangle_rule(d);
    for (std::size_t k = 0; k < rule.points.size(); ++k) {
      const auto& p = rule.points[k];
      EXPECT_GT(std::min({p[0], p[1], p[2]}), 0.0) << "degree " << d << ", point " << k;
      EXPECT_WITHIN(p[0] + p[1] + p[2], 1.0, tol::kRoundOff) << "degree " << d;
      for (std::size_t m = 0; m < k; ++m) {
        const auto& q = rule.points[m];
        const double distance =
            std::max({std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2])});
        EXPECT_GT(distance, 1e-3) << "degree " << d << ", points " << m << " and " << k;
      }
    }
  }
}

TEST(TriangleRule, IsInvariantUnderThePermutationsOfTheBarycentricCoordinates) {
  const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int d = 1; d <= 8; ++d) {
    const TriangleRule& rule = triangle_rule(d);
    for (std::size_t k = 0; k < rule.points.size(); ++k) {
      for (const auto& s : permutations) {
        const auto& p = rule.points[k];
        const std::array<double, 3> image = {p[s[0]], p[s[1]], p[s[2]]};
        bool found = false;
        for (std::size_t m = 0; m < rule.points.size() && !found; ++m) {
          const auto& q = rule.points[m];
          found = std::abs(q[0] - image[0]) <= 2 * kEps && std::abs(q[1] - image[1]) <= 2 * kEps &&
                  std::abs(q[2] - image[2]) <= 2 * kEps && rule.weights[m] == rule.weights[k];
        }
        EXPECT_TRUE(found) << "degree " << d << ": point " << k << " permuted is not a point "
                           << "of the same weight";
      }
    }
  }
}

TEST(TriangleRule, RefusesADegreeOutsideOneToEight) {
  for (int d : {-1, 0, 9, 100}) EXPECT_THROW(triangle_rule(d), std::invalid_argument) << d;
}

// --- the subdivision --------------------------------------------------------------------------

struct Triangle3 {
  Vec3 a, b, c;
  double area() const { return 0.5 * (b - a).cross(c - a).norm(); }
};

/// A general triangle in 3D, no edge along an axis, no two edges equal.
const Triangle3 kTriangle{Vec3(0.1, 0.2, 0.3), Vec3(1.3, 0.1, -0.2), Vec3(0.4, 1.1, 0.5)};

/// The local affine coordinates (s, t) of x: x = a + s (b - a) + t (c - a) (least squares on
/// the triangle's plane) and the distance of x from that plane.
struct Local {
  double s, t, off_plane;
};
Local local_coordinates(const Triangle3& T, const Vec3& x) {
  Eigen::Matrix<double, 3, 2> E;
  E << T.b - T.a, T.c - T.a;
  const Eigen::Vector2d st = E.colPivHouseholderQr().solve(x - T.a);
  return {st[0], st[1], (T.a + E * st - x).norm()};
}

TEST(TriangleRuleSubdivision, WeightsSumToTheAreaAndPointsLieInside) {
  for (int d = 1; d <= 8; ++d) {
    for (int n = 1; n <= 5; ++n) {
      double sum = 0;
      std::size_t count = 0;
      for_each_subdivision_point(kTriangle.a, kTriangle.b, kTriangle.c, n, triangle_rule(d),
                                 [&](const Vec3& x, double w) {
                                   sum += w;
                                   ++count;
                                   const Local l = local_coordinates(kTriangle, x);
                                   EXPECT_GT(std::min({l.s, l.t, 1 - l.s - l.t}), 0.0);
                                   EXPECT_LT(l.off_plane, 1e-14);
                                 });
      EXPECT_EQ(count, subdivision_point_count(n, triangle_rule(d)));
      EXPECT_EQ(count, static_cast<std::size_t>(n * n) * triangle_rule(d).points.size());
      EXPECT_WITHIN(sum, kTriangle.area(), tol::kRoundOff) << "degree " << d << ", n = " << n;
    }
  }
}

TEST(TriangleRuleSubdivision, TheCentroidsAreThoseOfTheRegularSubdivision) {
  // The upright triangle (i, j) has its centroid at (s, t) = (i + 1/3, j + 1/3) / n, the
  // inverted one at (i + 2/3, j + 2/3) / n: 3 n (s, t) is (3i + 1, 3j + 1) or (3i + 2, 3j + 2).
  const int n = 5;
  std::set<std::pair<long, long>> upright, inverted;
  for_each_subdivision_point(
      kTriangle.a, kTriangle.b, kTriangle.c, n, triangle_rule(1), [&](const Vec3& x, double w) {
        const Local l = local_coordinates(kTriangle, x);
        const long p = std::lround(3 * n * l.s), q = std::lround(3 * n * l.t);
        EXPECT_NEAR(3 * n * l.s, static_cast<double>(p), 1e-12);
        EXPECT_NEAR(3 * n * l.t, static_cast<double>(q), 1e-12);
        EXPECT_WITHIN(w, kTriangle.area() / (n * n), tol::kRoundOff);
        (p % 3 == 1 ? upright : inverted).insert({p / 3, q / 3});
        EXPECT_EQ(p % 3, q % 3);
      });
  ASSERT_EQ(upright.size(), static_cast<std::size_t>(n * (n + 1) / 2));
  ASSERT_EQ(inverted.size(), static_cast<std::size_t>(n * (n - 1) / 2));
  for (const auto& [i, j] : upright) EXPECT_LT(i + j, n);
  for (const auto& [i, j] : inverted) EXPECT_LT(i + j, n - 1);
}

/// Integral of l(x)^k over T for an affine l with vertex values la, lb, lc:
/// 2 A k! / (k + 2)! sum over i + j + m = k of la^i lb^j lc^m (expand l = sum l_v lambda_v and
/// integrate the barycentric monomials).
double exact_affine_power(const Triangle3& T, double la, double lb, double lc, int k) {
  double h = 0;
  for (int i = 0; i <= k; ++i) {
    for (int j = 0; i + j <= k; ++j)
      h += std::pow(la, i) * std::pow(lb, j) * std::pow(lc, k - i - j);
  }
  return 2 * T.area() * factorial(k) / factorial(k + 2) * h;
}

TEST(TriangleRuleSubdivision, KeepsPolynomialsOfTheRuleDegreeExactOnA3DTriangle) {
  // Powers of three affine functions, one of them changing sign on the triangle.
  const Vec3 gradients[] = {Vec3(0.3, -0.7, 0.5), Vec3(-1.1, 0.4, 0.9), Vec3(0.8, 0.6, -1.7)};
  const double offsets[] = {2.0, 1.5, 0.1};
  for (int d = 1; d <= 8; ++d) {
    for (int n : {1, 2, 3, 5}) {
      for (int f = 0; f < 3; ++f) {
        auto l = [&](const Vec3& x) { return gradients[f].dot(x) + offsets[f]; };
        const double la = l(kTriangle.a), lb = l(kTriangle.b), lc = l(kTriangle.c);
        const double scale = std::max({std::abs(la), std::abs(lb), std::abs(lc)});
        for (int k = 0; k <= d; ++k) {
          double sum = 0;
          for_each_subdivision_point(
              kTriangle.a, kTriangle.b, kTriangle.c, n, triangle_rule(d),
              [&](const Vec3& x, double w) { sum += w * std::pow(l(x), k); });
          const double exact = exact_affine_power(kTriangle, la, lb, lc, k);
          const Tolerance t{1e-14 * kTriangle.area() * std::pow(scale, k), 1e-14};
          EXPECT_WITHIN(sum, exact, t) << "degree " << d << ", n = " << n << ", l" << f << "^" << k;
        }
      }
    }
  }
}

/// The order of the composite degree-d rule on n^2 sub-triangles: d + 1, and d + 2 for even d
/// (an upright and an inverted sub-triangle are point reflections of each other, so a
/// symmetric rule's odd degree-(d+1) error cancels between them).
int composite_order(int d) {
  return d % 2 == 1 ? d + 1 : d + 2;
}

/// Relative errors below this are left out of the order fit: round-off (~1e-15) would bend it.
inline constexpr double kAboveRoundOff = 1e-13;

TEST(TriangleRuleSubdivision, ErrorOnASmoothFunctionFallsWithTheRuleOrder) {
  // f = exp(3 (x + 2y)): its integral over T is 2 A times the divided difference
  // exp[la, lb, lc] of the vertex values of 3 (x + 2y) (Hermite-Genocchi).
  auto l = [](const Vec3& x) { return 3 * (x[0] + 2 * x[1]); };
  const double la = l(kTriangle.a), lb = l(kTriangle.b), lc = l(kTriangle.c);
  const double exact =
      2 * kTriangle.area() *
      ((std::exp(lc) - std::exp(lb)) / (lc - lb) - (std::exp(lb) - std::exp(la)) / (lb - la)) /
      (lc - la);
  for (int d = 1; d <= 8; ++d) {
    // The three finest subdivisions whose error is still well above round-off.
    std::vector<double> ns, errors;
    for (int n : {1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32}) {
      double sum = 0;
      for_each_subdivision_point(kTriangle.a, kTriangle.b, kTriangle.c, n, triangle_rule(d),
                                 [&](const Vec3& x, double w) { sum += w * std::exp(l(x)); });
      const double error = std::abs(sum - exact) / exact;
      if (error < kAboveRoundOff) break;
      ns.push_back(n);
      errors.push_back(error);
    }
    ASSERT_GE(ns.size(), 3u) << "degree " << d;
    ns.erase(ns.begin(), ns.end() - 3);
    errors.erase(errors.begin(), errors.end() - 3);
    EXPECT_NEAR(observed_orders(ns, errors).fitted, composite_order(d), kOrderTolerance)
        << "degree " << d << ", n = " << ns[0] << ".." << ns[2] << ", errors " << errors[0]
        << " .. " << errors[2];
  }
}

TEST(TriangleRuleSubdivision, RefusesANonPositiveN) {
  EXPECT_THROW(for_each_subdivision_point(kTriangle.a, kTriangle.b, kTriangle.c, 0,
                                          triangle_rule(1), [](const Vec3&, double) {}),
               std::invalid_argument);
}

// --- dl -> n ---------------------------------------------------------------------------------

/// Passes when f throws std::invalid_argument whose message contains `needle`.
template <class F>
::testing::AssertionResult throws_naming(F f, const std::string& needle) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find(needle) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "the message \"" << e.what() << "\" lacks \"" << needle << "\"";
  }
  return ::testing::AssertionFailure() << "no std::invalid_argument";
}

TEST(TriangleRuleSubdivisions, AreTheCeilingOfTheLongestEdgeOverDl) {
  EXPECT_EQ(subdivisions_for(1.0, 0.25, 100), 4);  // exact quotient: no extra subdivision
  EXPECT_EQ(subdivisions_for(1.0, 0.3, 100), 4);
  EXPECT_EQ(subdivisions_for(1.0, 0.5000001, 100), 2);
  EXPECT_EQ(subdivisions_for(1.0, 0.4999999, 100), 3);
  EXPECT_EQ(subdivisions_for(0.05, 0.1, 100), 1);  // an edge shorter than dl: one triangle
  EXPECT_EQ(subdivisions_for(0.0, 0.1, 100), 1);   // a degenerate triangle: still one
  EXPECT_EQ(subdivisions_for(4.0, 1.0, 4), 4);     // at the limit
  // Every sub-triangle's longest edge is at most dl.
  const Scalar edge = detail::longest_edge(kTriangle.a, kTriangle.b, kTriangle.c);
  for (Scalar dl : {0.7, 0.31, 0.1, 0.0123}) {
    const int n = subdivisions_for(edge, dl, 1000);
    EXPECT_LE(edge / n, dl);
    EXPECT_GT(edge / (n - 1), dl);
  }
}

TEST(TriangleRuleSubdivisions, RefuseABadDlOrEdgeOrTooManySubdivisions) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double dl : {0.0, -0.1, nan, inf, -inf}) {
    EXPECT_TRUE(
        throws_naming([&] { subdivisions_for(1.0, dl, 100); }, "dl must be finite and positive"))
        << dl;
  }
  for (double edge : {-1.0, nan, inf}) {
    EXPECT_TRUE(throws_naming([&] { subdivisions_for(edge, 0.1, 100); }, "longest edge")) << edge;
  }
  EXPECT_TRUE(throws_naming([] { subdivisions_for(4.0, 1.0, 3); }, "more than the 3 allowed"));
  // A quotient far beyond int's range is refused before any conversion.
  EXPECT_TRUE(throws_naming([] { subdivisions_for(1.0, 1e-300, 4096); }, "4096 allowed"));
  EXPECT_TRUE(throws_naming([] { subdivisions_for(1.0, 0.1, 0); }, "limit"));
}

}  // namespace
}  // namespace sphbim::test
