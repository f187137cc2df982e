#pragma once
// Symmetric Gauss rules on a triangle and the regular subdivision of a triangle into n^2 similar
// ones, the quadrature of 3D mesh walls: each wall triangle is cut into n^2
// triangles, n = ceil(longest edge / dl), and each small triangle gets the rule of the degree
// faces.points_per_face asks for.
//
// - `triangle_rule(d)`, d = 1..8: fully symmetric (invariant under every permutation of the
//   barycentric coordinates), positive weights, points strictly inside; exact for every
//   polynomial of degree <= d and not for every one of degree d + 1. Sources in the .cpp.
// - `for_each_subdivision_point`: every point and weight of a rule on the n^2 sub-triangles,
//   through a callback (no allocation). On n^2 triangles of size h ~ 1/n the error on a smooth
//   integrand is O(h^(d+1)); for even d it is O(h^(d+2)), because an upright and an inverted
//   sub-triangle are point reflections of each other and a symmetric rule's degree-(d+1) (odd)
//   error cancels between them (tests/engine/triangle_rules_test.cpp measures both).

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "sphbim/types.hpp"

namespace sphbim::detail {

struct TriangleRule {
  int degree = 0;                             ///< exact for polynomials of degree <= degree
  std::vector<std::array<Scalar, 3>> points;  ///< barycentric coordinates, each summing to 1
  std::vector<Scalar> weights;                ///< fractions of the area, summing to 1
};

inline constexpr int kMaxTriangleRuleDegree = 8;

/// The symmetric rule of exactness degree `degree` (1..8); std::invalid_argument outside.
const TriangleRule& triangle_rule(int degree);

/// n = ceil(longest_edge / dl), at least 1: the subdivisions that make every sub-triangle's
/// longest edge at most dl. std::invalid_argument when dl is not finite and positive, when
/// longest_edge is not finite or negative, or when n would exceed max_subdivisions (>= 1), the
/// bound that keeps n^2 sub-triangles per face from exhausting memory.
int subdivisions_for(Scalar longest_edge, Scalar dl, int max_subdivisions);

/// The longest edge of triangle (a, b, c).
inline Scalar longest_edge(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
}

/// The number of points for_each_subdivision_point hands out: n^2 times the rule's.
inline std::size_t subdivision_point_count(int n, const TriangleRule& rule) {
  return static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * rule.points.size();
}

/// Calls visit(position, weight) for every point of `rule` on each of the n^2 similar triangles
/// of (a, b, c), cut by the lines parallel to its edges at 1/n steps: n(n+1)/2 upright ones
/// (vertices P(i,j), P(i+1,j), P(i,j+1)) and n(n-1)/2 inverted ones (P(i+1,j), P(i,j+1),
/// P(i+1,j+1)), where P(i,j) = a + (i/n)(b - a) + (j/n)(c - a). The weight is the rule's
/// weight times the small triangle's area |(b - a) x (c - a)| / (2 n^2): the weights sum to the
/// area of (a, b, c). std::invalid_argument for n < 1.
template <class Visit>
void for_each_subdivision_point(const Vec3& a, const Vec3& b, const Vec3& c, int n,
                                const TriangleRule& rule, Visit&& visit) {
  if (n < 1) throw std::invalid_argument("triangle subdivision: n must be at least 1");
  const Scalar inv_n = 1.0 / n;
  const Vec3 e1 = (b - a) * inv_n, e2 = (c - a) * inv_n;
  const Scalar small_area = 0.5 * (b - a).cross(c - a).norm() * inv_n * inv_n;
  const std::size_t m = rule.points.size();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; i + j < n; ++j) {
      // Upright (i, j): local affine coordinates (l1, l2) from P(i, j).
      for (std::size_t k = 0; k < m; ++k) {
        const auto& l = rule.points[k];
        visit(Vec3(a + (i + l[1]) * e1 + (j + l[2]) * e2), rule.weights[k] * small_area);
      }
      if (i + j + 1 >= n) continue;
      // Inverted (i, j): l0 P(i+1,j) + l1 P(i,j+1) + l2 P(i+1,j+1) = P(i,j) + (1 - l1) e1 +
      // (1 - l0) e2.
      for (std::size_t k = 0; k < m; ++k) {
        const auto& l = rule.points[k];
        visit(Vec3(a + (i + 1 - l[1]) * e1 + (j + 1 - l[0]) * e2), rule.weights[k] * small_area);
      }
    }
  }
}

}  // namespace sphbim::detail
