#include "numerics/triangle_rules.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace sphbim::detail {
namespace {

// A rule as its orbits under the permutations of the barycentric coordinates: the centroid
// (S3), the 3 permutations of (a, a, 1 - 2a) (S21) and the 6 of (a, b, 1 - a - b) (S111), each
// orbit with one weight (a fraction of the area).
struct Orbit {
  int size;  // 1, 3 or 6
  Scalar a, b, weight;
};

// The coefficients, each the double nearest to the rule's exact value: the published values
// were refined by Gauss-Newton on the moment equations sum w x^i y^j = 2 i! j! / (i + j + 2)!,
// i + j <= degree, in 60-digit arithmetic (scripts/refine-triangle-rules.py, which prints the
// residual, ~1e-61, and the first failing moment of degree + 1), then rounded.
//
// 1: the centroid. 2: Strang and Fix (1973), the 3 points at (2/3, 1/6, 1/6).
// 3: Strang and Fix (1973), 6 points of weight 1/6 (Dunavant's 4-point degree-3 rule has a
//    negative centroid weight, -27/48).
// 4, 5, 6, 8: Dunavant, Int. J. Numer. Meth. Eng. 21 (1985) 1129, the 6-, 7-, 12- and 16-point
//    rules (degree 5 is Radon's, with a = (6 -+ sqrt 15) / 21).
// 7: Witherden and Vincent, Comput. Math. Appl. 69 (2015) 1232, the 15-point rule (Dunavant's
//    13-point rule has a negative centroid weight). Fully symmetric 15-point rules of degree 7
//    form a one-parameter family (9 unknowns, 8 symmetric moment conditions); the refinement
//    held its S111 weight at the published 40-digit value.
constexpr Orbit kDegree1[] = {{1, 0, 0, 1.0}};
constexpr Orbit kDegree2[] = {{3, 0.16666666666666666, 0, 0.3333333333333333}};
constexpr Orbit kDegree3[] = {{6, 0.6590276223740922, 0.23193336855303057, 0.16666666666666666}};
constexpr Orbit kDegree4[] = {{3, 0.4459484909159649, 0, 0.22338158967801147},
                              {3, 0.09157621350977074, 0, 0.10995174365532187}};
constexpr Orbit kDegree5[] = {{1, 0, 0, 0.225},
                              {3, 0.4701420641051151, 0, 0.1323941527885062},
                              {3, 0.10128650732345634, 0, 0.12593918054482714}};
constexpr Orbit kDegree6[] = {{3, 0.24928674517091043, 0, 0.11678627572637937},
                              {3, 0.06308901449150223, 0, 0.05084490637020682},
                              {6, 0.053145049844816945, 0.3103524510337844, 0.08285107561837357}};
constexpr Orbit kDegree7[] = {{3, 0.03373064855458785, 0, 0.01654505011079213},
                              {3, 0.24157738259540357, 0, 0.12794417123015558},
                              {3, 0.4743096925047182, 0, 0.07708664618598607},
                              {6, 0.04703664465259523, 0.1986833147973516, 0.05587873290319978}};
constexpr Orbit kDegree8[] = {{1, 0, 0, 0.14431560767778717},
                              {3, 0.4592925882927232, 0, 0.09509163426728462},
                              {3, 0.1705693077517602, 0, 0.10321737053471824},
                              {3, 0.05054722831703098, 0, 0.03245849762319808},
                              {6, 0.008394777409957605, 0.2631128296346381, 0.027230314174434993}};

template <std::size_t N>
TriangleRule expand(int degree, const Orbit (&orbits)[N]) {
  TriangleRule rule;
  rule.degree = degree;
  for (const Orbit& o : orbits) {
    std::vector<std::array<Scalar, 3>> orbit;
    if (o.size == 1) {
      orbit = {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}};
    } else if (o.size == 3) {
      const Scalar c = 1.0 - 2.0 * o.a;
      orbit = {{c, o.a, o.a}, {o.a, c, o.a}, {o.a, o.a, c}};
    } else {
      const Scalar a = o.a, b = o.b, c = 1.0 - o.a - o.b;
      orbit = {{a, b, c}, {a, c, b}, {b, a, c}, {b, c, a}, {c, a, b}, {c, b, a}};
    }
    for (const auto& p : orbit) {
      rule.points.push_back(p);
      rule.weights.push_back(o.weight);
    }
  }
  return rule;
}

// The shortest text that reads back as x ("0.1", "1e+300"), for the messages.
std::string text(Scalar x) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace

const TriangleRule& triangle_rule(int degree) {
  static const std::array<TriangleRule, kMaxTriangleRuleDegree> rules = {
      expand(1, kDegree1), expand(2, kDegree2), expand(3, kDegree3), expand(4, kDegree4),
      expand(5, kDegree5), expand(6, kDegree6), expand(7, kDegree7), expand(8, kDegree8)};
  if (degree < 1 || degree > kMaxTriangleRuleDegree) {
    throw std::invalid_argument("triangle rule: degree must be 1.." +
                                std::to_string(kMaxTriangleRuleDegree) + ", got " +
                                std::to_string(degree));
  }
  return rules[static_cast<std::size_t>(degree - 1)];
}

int subdivisions_for(Scalar longest_edge, Scalar dl, int max_subdivisions) {
  if (!std::isfinite(dl) || dl <= 0) {
    throw std::invalid_argument("triangle subdivision: dl must be finite and positive, got " +
                                text(dl));
  }
  if (!std::isfinite(longest_edge) || longest_edge < 0) {
    throw std::invalid_argument(
        "triangle subdivision: the longest edge must be finite and non-negative, got " +
        text(longest_edge));
  }
  if (max_subdivisions < 1) {
    throw std::invalid_argument("triangle subdivision: the limit must be at least 1");
  }
  // Compared as doubles before the cast: the quotient may be far beyond int's range.
  const Scalar n = std::max(1.0, std::ceil(longest_edge / dl));
  if (n > max_subdivisions) {
    throw std::invalid_argument("triangle subdivision: an edge of " + text(longest_edge) +
                                " at dl = " + text(dl) + " needs " + text(n) +
                                " subdivisions, more than the " + std::to_string(max_subdivisions) +
                                " allowed");
  }
  return static_cast<int>(n);
}

}  // namespace sphbim::detail
