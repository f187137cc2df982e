// The wall factor of a closed triangle mesh against exact facts, for each Wendland kernel:
// 1 far inside; the plane's closed form at the middle of a big box's face (with the error
// estimate bounding the actual error); 1/4 on an edge and 1/8 on a vertex, and a regular
// tetrahedron's dihedral and vertex solid angles; continuity 1e-14 from a face, an edge and a
// vertex; an independent nested Cartesian quadrature near an edge, a corner and in a box
// smaller than the support; grad gamma against central differences; the cube's symmetry, a
// generic rotation and translation invariance.
#include "geometry/mesh_wall_factor.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "numerics/quadrature.hpp"
#include "sphbim/wall.hpp"

namespace sphbim::test {
namespace {

using detail::mesh_wall_factor;
using detail::MeshWallFactor;

struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// The box [lo, hi] as 12 triangles, counter-clockwise seen from outside.
Mesh box(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  const Vec3 center = 0.5 * (lo + hi);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      std::array<int, 4> corner{};
      const std::array<std::array<int, 2>, 4> cycle = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
      for (int c = 0; c < 4; ++c)
        corner[c] = (side << axis) | (cycle[c][0] << i) | (cycle[c][1] << j);
      for (const auto& t : {std::array<int, 3>{corner[0], corner[1], corner[2]},
                            std::array<int, 3>{corner[0], corner[2], corner[3]}}) {
        const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        const bool outward = (b - a).cross(c - a).dot((a + b + c) / 3.0 - center) > 0;
        m.triangles.push_back(outward ? t : std::array<int, 3>{t[0], t[2], t[1]});
      }
    }
  }
  return m;
}

MeshWallFactor factor(const Kernel& k, const Mesh& m, bool inside, const Vec3& x) {
  return mesh_wall_factor(k, m.vertices, m.triangles, inside, x);
}

/// Tolerances: the plane's closed form and the exact fractions are met to a few ulps of the
/// terms summed; continuity and the independent integration are looser by construction.
constexpr Scalar kPlaneTolerance = 1e-13;
constexpr Scalar kExactFraction = 2e-15;
constexpr Scalar kContinuity = 1e-13;
constexpr Scalar kBruteForce = 1e-10;
constexpr Scalar kFiniteDifference = 1e-8;

const Mesh& big_box() {  // the support never reaches two opposite faces
  static const Mesh m = box(Vec3(-10, -10, -10), Vec3(10, 10, 10));
  return m;
}

/// Independent: gamma inside the axis-aligned box [lo, hi] as the nested Cartesian integral of
/// W (the kernel's own formula) over the box's part of the support, by adaptive quadrature with
/// breaks wherever an inner integral's limits switch (the support sphere meeting a face) or its
/// integrand peaks (the coordinate planes through x).
Scalar brute_force_box_gamma(const Kernel& kernel, const Vec3& lo, const Vec3& hi, const Vec3& x) {
  const Vec3 l = lo - x, u = hi - x;  // the box relative to x
  auto W = [&](Scalar r) { return std::visit([&](const auto& k) { return k.W(r); }, kernel); };
  // Breaks of [a, b]: 0 and +-sqrt(c) for each c > 0 given, inside (a, b).
  auto breaks = [](Scalar a, Scalar b, const std::vector<Scalar>& squares) {
    std::vector<Scalar> br{a, b};
    if (a < 0 && b > 0) br.push_back(0);
    for (Scalar c : squares) {
      if (c <= 0) continue;
      for (Scalar v : {-std::sqrt(c), std::sqrt(c)})
        if (v > a && v < b) br.push_back(v);
    }
    std::sort(br.begin(), br.end());
    return br;
  };
  auto integrate = [](const auto& f, const std::vector<Scalar>& br, Scalar tol) {
    const auto r = integrate_adaptive_panels(f, br, tol, 1e-3 * tol, 4000);
    EXPECT_TRUE(r.converged);
    return r.value;
  };
  auto inner = [&](Scalar z3, Scalar z2) {  // over z1 at fixed z2, z3
    const Scalar L2 = 1 - z2 * z2 - z3 * z3;
    if (L2 <= 0) return 0.0;
    const Scalar L = std::sqrt(L2), a = std::max(l[0], -L), b = std::min(u[0], L);
    if (a >= b) return 0.0;
    return integrate([&](Scalar z1) { return W(std::sqrt(z1 * z1 + z2 * z2 + z3 * z3)); },
                     breaks(a, b, {}), 1e-13);
  };
  auto middle = [&](Scalar z3) {  // over z2 at fixed z3
    const Scalar L2 = 1 - z3 * z3;
    if (L2 <= 0) return 0.0;
    const Scalar L = std::sqrt(L2), a = std::max(l[1], -L), b = std::min(u[1], L);
    if (a >= b) return 0.0;
    return integrate([&](Scalar z2) { return inner(z3, z2); },
                     breaks(a, b, {L2 - l[0] * l[0], L2 - u[0] * u[0]}), 1e-12);
  };
  const Scalar a = std::max(l[2], -1.0), b = std::min(u[2], 1.0);
  std::vector<Scalar> squares;
  for (Scalar c1 : {0.0, l[0] * l[0], u[0] * u[0]})
    for (Scalar c2 : {0.0, l[1] * l[1], u[1] * u[1]}) squares.push_back(1 - c1 - c2);
  return integrate(middle, breaks(a, b, squares), 1e-11);
}

class MeshWallFactorTest : public ::testing::TestWithParam<KernelType> {
 protected:
  Kernel kernel_ = make_kernel(GetParam(), 1.0, 3);
};

TEST_P(MeshWallFactorTest, IsOneFarInsideAndZeroFarOutside) {
  for (const Vec3& x : {Vec3(0.3, -0.2, 0.1), Vec3(8.5, 8.5, -8.5)}) {
    const MeshWallFactor in = factor(kernel_, big_box(), true, x);
    EXPECT_NEAR(in.gamma, 1.0, 1e-15);
    EXPECT_NEAR(in.one_minus_gamma, 0.0, 1e-15);
    EXPECT_LE(in.grad_gamma.cwiseAbs().maxCoeff(), 1e-15);
    const MeshWallFactor out = factor(kernel_, big_box(), false, x);
    EXPECT_NEAR(out.gamma, 0.0, 1e-15);
    EXPECT_NEAR(out.one_minus_gamma, 1.0, 1e-15);
  }
  // Outside the mesh with the fluid outside: the whole support is fluid.
  const MeshWallFactor far = factor(kernel_, big_box(), false, Vec3(12, 0.5, 0));
  EXPECT_NEAR(far.gamma, 1.0, 1e-15);
  EXPECT_NEAR(far.one_minus_gamma, 0.0, 1e-15);
}

TEST_P(MeshWallFactorTest, MatchesThePlanesClosedFormAtTheMiddleOfAFace) {
  const Vec3 face_middle(0, 0, -10);
  for (Scalar d : {0.0, 1e-14, 0.1, 0.5, 0.9, 0.999, 1.0}) {
    SCOPED_TRACE(d);
    // Fluid inside, x above the face (the fluid's side is +z); fluid outside, x below it.
    for (bool inside : {true, false}) {
      const Scalar side = inside ? 1.0 : -1.0;
      const Vec3 x = face_middle + side * d * Vec3::UnitZ();
      // The plane at x's own depth (exact: x.z is within a factor 2 of -10).
      const WallFactor plane = plane_wall_factor(kernel_, side * (x.z() - face_middle.z()));
      const MeshWallFactor g = factor(kernel_, big_box(), inside, x);
      EXPECT_NEAR(g.gamma, plane.gamma, kPlaneTolerance);
      // 1 - gamma keeps its relative accuracy where it is small (1e-20 at d = 0.999).
      EXPECT_NEAR(g.one_minus_gamma, plane.one_minus_gamma,
                  kPlaneTolerance * std::max(plane.one_minus_gamma, 1e-300));
      EXPECT_NEAR(g.grad_gamma.z(), side * plane.grad_gamma_normal, kPlaneTolerance);
      EXPECT_NEAR(g.grad_gamma.x(), 0.0, kPlaneTolerance);
      EXPECT_NEAR(g.grad_gamma.y(), 0.0, kPlaneTolerance);
      // The estimate bounds the actual error, and is itself small.
      EXPECT_LE(std::abs(g.gamma - plane.gamma), g.error_estimate);
      EXPECT_LE(g.error_estimate, 1e-12);
      EXPECT_LE(std::abs(g.grad_gamma.z() - side * plane.grad_gamma_normal), g.grad_error_estimate);
      EXPECT_LE(g.grad_error_estimate, 1e-12);
    }
  }
}

TEST_P(MeshWallFactorTest, IsAQuarterOnAnEdgeAndAnEighthOnAVertex) {
  const Vec3 edge(0, -10, -10), vertex(-10, -10, -10);
  EXPECT_NEAR(factor(kernel_, big_box(), true, edge).gamma, 0.25, kExactFraction);
  EXPECT_NEAR(factor(kernel_, big_box(), false, edge).gamma, 0.75, kExactFraction);
  EXPECT_NEAR(factor(kernel_, big_box(), true, vertex).gamma, 0.125, kExactFraction);
  EXPECT_NEAR(factor(kernel_, big_box(), false, vertex).gamma, 0.875, kExactFraction);
  // Within 1e-200 of an edge and a vertex at the origin (offsets a box at +-10 cannot hold).
  const Mesh at_origin = box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  EXPECT_NEAR(factor(kernel_, at_origin, true, Vec3(10, 1e-200, 1e-200)).gamma, 0.25,
              kExactFraction);
  EXPECT_NEAR(factor(kernel_, at_origin, true, Vec3(1e-200, 2e-200, 1e-200)).gamma, 0.125,
              kExactFraction);
  // By symmetry grad gamma points along the edge's and the vertex's bisectors.
  const Vec3 g_edge = factor(kernel_, big_box(), true, edge).grad_gamma;
  EXPECT_NEAR(g_edge.x(), 0.0, 1e-14);
  EXPECT_NEAR(g_edge.y(), g_edge.z(), 1e-14);
  EXPECT_GT(g_edge.y(), 0.0);
  const Vec3 g_vertex = factor(kernel_, big_box(), true, vertex).grad_gamma;
  EXPECT_NEAR(g_vertex.x(), g_vertex.y(), 1e-14);
  EXPECT_NEAR(g_vertex.x(), g_vertex.z(), 1e-14);
}

TEST_P(MeshWallFactorTest, IsContinuousOntoAFaceAnEdgeAndAVertex) {
  const Scalar step = 1e-14;
  struct Case {
    Vec3 point, direction;  // the direction points into the box
    Scalar inside_limit;
  };
  const Vec3 diagonal = Vec3(1, 1, 1).normalized();
  const std::array<Case, 4> cases = {{{Vec3(0, 0, -10), Vec3::UnitZ(), 0.5},
                                      {Vec3(3.7, -2.1, -10), Vec3::UnitZ(), 0.5},
                                      {Vec3(0, -10, -10), Vec3(0, 1, 1).normalized(), 0.25},
                                      {Vec3(-10, -10, -10), diagonal, 0.125}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.inside_limit);
    for (bool inside : {true, false}) {
      const Scalar limit = inside ? c.inside_limit : 1.0 - c.inside_limit;
      for (Scalar side : {1.0, -1.0}) {
        const MeshWallFactor g =
            factor(kernel_, big_box(), inside, c.point + side * step * c.direction);
        EXPECT_NEAR(g.gamma, limit, kContinuity);
        EXPECT_NEAR(g.gamma + g.one_minus_gamma, 1.0, 1e-15);
      }
      // Along the face, off the diagonal and on it, and the gradient's continuity.
      const MeshWallFactor on = factor(kernel_, big_box(), inside, c.point);
      const MeshWallFactor near = factor(kernel_, big_box(), inside, c.point + step * c.direction);
      EXPECT_NEAR(on.gamma, limit, kExactFraction);
      EXPECT_LE((on.grad_gamma - near.grad_gamma).cwiseAbs().maxCoeff(), kContinuity);
    }
  }
}

TEST_P(MeshWallFactorTest, AgreesWithNestedCartesianIntegrationNearAnEdgeACornerAndInASmallBox) {
  const Vec3 lo(-10, -10, -10), hi(10, 10, 10);
  for (const Vec3& offset : {Vec3(0.4, 0.65, 10), Vec3(0.3, 0.5, 0.7), Vec3(0.05, 0.9, 0.2)}) {
    const Vec3 x = lo + offset;
    EXPECT_NEAR(factor(kernel_, big_box(), true, x).gamma,
                brute_force_box_gamma(kernel_, lo, hi, x), kBruteForce);
  }
  // A box thinner than the support in two directions: the ball meets five faces.
  const Vec3 small_lo(0, 0, 0), small_hi(1.5, 0.8, 3);
  const Mesh small = box(small_lo, small_hi);
  for (const Vec3& x : {Vec3(0.75, 0.4, 1.5), Vec3(0.2, 0.1, 0.3)}) {
    const Scalar expected = brute_force_box_gamma(kernel_, small_lo, small_hi, x);
    EXPECT_NEAR(factor(kernel_, small, true, x).gamma, expected, kBruteForce);
    EXPECT_NEAR(factor(kernel_, small, false, x).gamma, 1.0 - expected, kBruteForce);
  }
}

TEST_P(MeshWallFactorTest, GradientMatchesCentralDifferences) {
  const Mesh small = box(Vec3(0, 0, 0), Vec3(1.5, 0.8, 3));
  const Scalar step = 1e-5;
  struct Case {
    const Mesh* mesh;
    Vec3 x;
  };
  for (const Case& c :
       {Case{&big_box(), Vec3(-9.6, -9.3, -9.45)}, Case{&big_box(), Vec3(-9.6, 2, -9.9)},
        Case{&small, Vec3(0.2, 0.1, 0.3)}, Case{&small, Vec3(1.7, 0.4, 2.9)}}) {
    for (bool inside : {true, false}) {
      const Vec3 g = factor(kernel_, *c.mesh, inside, c.x).grad_gamma;
      for (int i = 0; i < 3; ++i) {
        const Vec3 e = step * Vec3::Unit(i);
        const Scalar fd = (factor(kernel_, *c.mesh, inside, c.x + e).gamma -
                           factor(kernel_, *c.mesh, inside, c.x - e).gamma) /
                          (2.0 * step);
        EXPECT_NEAR(g[i], fd, kFiniteDifference) << "component " << i;
      }
    }
  }
}

TEST_P(MeshWallFactorTest, IsInvariantUnderTheCubesAxisPermutationsAndTranslation) {
  const Vec3 x(-9.7, -9.45, -9.2);
  const MeshWallFactor reference = factor(kernel_, big_box(), true, x);
  std::array<int, 3> p = {0, 1, 2};
  do {
    const Vec3 y(x[p[0]], x[p[1]], x[p[2]]);
    const MeshWallFactor g = factor(kernel_, big_box(), true, y);
    EXPECT_NEAR(g.gamma, reference.gamma, 1e-14);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(g.grad_gamma[i], reference.grad_gamma[p[i]], 1e-14);
  } while (std::next_permutation(p.begin(), p.end()));

  const Vec3 shift(1e3, -2e3, 5e2);
  Mesh moved = big_box();
  for (Vec3& v : moved.vertices) v += shift;
  const MeshWallFactor g = factor(kernel_, moved, true, x + shift);
  // The shift costs the coordinates ~1e-13 of their 2e3 (an ulp), gamma its gradient times it.
  EXPECT_NEAR(g.gamma, reference.gamma, 1e-12);
  EXPECT_LE((g.grad_gamma - reference.grad_gamma).cwiseAbs().maxCoeff(), 1e-11);
}

TEST_P(MeshWallFactorTest, KeepsOneMinusGammaRelativeNearTheSupportsEdge) {
  // At depth 1 - 1e-6 below a face, 1 - gamma ~ 1e-33 or smaller: only the tail route sees it.
  // The depth as x represents it (x.z + 10 is exact): its ulp is ~1e-9 of 1 - d.
  const Scalar d = (-10 + (1.0 - 1e-6)) + 10;
  const WallFactor plane = plane_wall_factor(kernel_, d);
  const Vec3 x(1, 2, -10 + d);
  const MeshWallFactor g = factor(kernel_, big_box(), true, x);
  ASSERT_GT(plane.one_minus_gamma, 0.0);
  EXPECT_NEAR(g.one_minus_gamma / plane.one_minus_gamma, 1.0, 1e-10);
}

TEST_P(MeshWallFactorTest, IsContinuousWhereItSwitchesToTheTailRoute) {
  // gamma is the winding number minus the tail once every near plane is R/2 away, and the sum
  // of the near triangles' kernel integrals and the far ones' solid angles before: both sides
  // of depth 1/2 below a face and near a corner agree with the plane and with each other.
  for (Scalar d : {0.5 - 1e-13, 0.5 + 1e-13}) {
    const Vec3 x(0.3, -0.2, -10 + d);
    const WallFactor plane = plane_wall_factor(kernel_, x.z() + 10);
    const MeshWallFactor g = factor(kernel_, big_box(), true, x);
    EXPECT_NEAR(g.gamma, plane.gamma, 1e-15);
    EXPECT_NEAR(g.one_minus_gamma, plane.one_minus_gamma, 1e-15);
    EXPECT_NEAR(g.grad_gamma.z(), plane.grad_gamma_normal, 1e-15);
  }
  // One ulp either side of 1/2 from the face x = -10 (the other two near planes are farther).
  const Scalar x_below = std::nextafter(-9.5, -10.0), x_above = std::nextafter(-9.5, 0.0);
  ASSERT_LT(x_below + 10, 0.5);
  ASSERT_GT(x_above + 10, 0.5);
  const MeshWallFactor below = factor(kernel_, big_box(), true, Vec3(x_below, -9.4, -9.3));
  const MeshWallFactor above = factor(kernel_, big_box(), true, Vec3(x_above, -9.4, -9.3));
  // The true change over the 2 ulps is ~1e-15; a route mismatch would show far more.
  EXPECT_NEAR(below.gamma, above.gamma, 3e-15);
  EXPECT_NEAR(below.one_minus_gamma, above.one_minus_gamma, 3e-15);
  EXPECT_LE((below.grad_gamma - above.grad_gamma).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE(below.error_estimate, 1e-13);
}

TEST_P(MeshWallFactorTest, IsInvariantUnderARotation) {
  // A generic rotation: no face, edge or diagonal stays axis-aligned.
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, Vec3::UnitX()))
          .toRotationMatrix();
  Mesh turned = big_box();
  for (Vec3& v : turned.vertices) v = rotation * v;
  for (const Vec3& x : {Vec3(-9.7, -9.45, -9.2), Vec3(0.3, -9.6, 2), Vec3(0.1, 0.2, -9.9)}) {
    for (bool inside : {true, false}) {
      const MeshWallFactor a = factor(kernel_, big_box(), inside, x);
      const MeshWallFactor b = factor(kernel_, turned, inside, rotation * x);
      EXPECT_NEAR(b.gamma, a.gamma, 1e-13);
      EXPECT_LE((b.grad_gamma - rotation * a.grad_gamma).cwiseAbs().maxCoeff(), 1e-13);
    }
  }
}

TEST_P(MeshWallFactorTest, IsTheDihedralAngleOnATetrahedronsEdgeAndTheSolidAngleOnItsVertex) {
  // A regular tetrahedron of edge 40: dihedral angle acos(1/3), vertex solid angle acos(23/27).
  const Scalar s = 40.0 / std::sqrt(8.0);
  const Mesh tetra{{Vec3(s, s, s), Vec3(s, -s, -s), Vec3(-s, s, -s), Vec3(-s, -s, s)},
                   {{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}}};
  // Outward: each face's normal points away from the centroid (the origin).
  for (const auto& t : tetra.triangles) {
    const Vec3 &a = tetra.vertices[t[0]], &b = tetra.vertices[t[1]], &c = tetra.vertices[t[2]];
    ASSERT_GT((b - a).cross(c - a).dot(a + b + c), 0.0);
  }
  const Scalar dihedral = std::acos(1.0 / 3.0) / (2.0 * kPi);
  const Scalar vertex = std::acos(23.0 / 27.0) / (4.0 * kPi);
  const Vec3 edge_middle = 0.5 * (tetra.vertices[0] + tetra.vertices[1]);
  EXPECT_NEAR(factor(kernel_, tetra, true, edge_middle).gamma, dihedral, kExactFraction);
  EXPECT_NEAR(factor(kernel_, tetra, false, edge_middle).gamma, 1.0 - dihedral, kExactFraction);
  EXPECT_NEAR(factor(kernel_, tetra, true, tetra.vertices[2]).gamma, vertex, kExactFraction);
  EXPECT_NEAR(factor(kernel_, tetra, false, tetra.vertices[2]).gamma, 1.0 - vertex, kExactFraction);
  // And the limit 1e-14 inside, towards the centroid.
  const Vec3 in = edge_middle - 1e-14 * edge_middle.normalized();
  EXPECT_NEAR(factor(kernel_, tetra, true, in).gamma, dihedral, kContinuity);
  const Vec3 in_vertex = tetra.vertices[2] - 1e-14 * tetra.vertices[2].normalized();
  EXPECT_NEAR(factor(kernel_, tetra, true, in_vertex).gamma, vertex, kContinuity);
}

TEST(MeshWallFactor, RejectsAKernelOfTheWrongSupportOrDimensionAndBadIndices) {
  const Mesh m = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_THROW(factor(make_kernel(KernelType::wendland_c2, 2.0, 3), m, true, Vec3::Zero()),
               std::invalid_argument);
  EXPECT_THROW(factor(make_kernel(KernelType::wendland_c2, 1.0, 2), m, true, Vec3::Zero()),
               std::invalid_argument);
  Mesh bad = m;
  bad.triangles[3][1] = 8;
  EXPECT_THROW(factor(make_kernel(KernelType::wendland_c2, 1.0, 3), bad, true, Vec3::Zero()),
               std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Kernels, MeshWallFactorTest,
                         ::testing::Values(KernelType::wendland_c2, KernelType::wendland_c4,
                                           KernelType::wendland_c6),
                         [](const auto& param_info) {
                           return std::string(to_string(param_info.param));
                         });

}  // namespace
}  // namespace sphbim::test
