// The lattice sites and face points of a closed triangle mesh wall: the site runs against a
// brute force (every site of the balls tested with the winding number and the point-mesh
// distance) on boxes with faces, edges and vertices on lattice planes, lines and sites, a
// rotated box through a site, an octahedron with sites on its tilted faces, an L prism, a cylinder
// whose fan centres are sites, an icosphere, for the fluid inside and outside; the exact counts of
// a box on the lattice; a big sphere's count against its volume; the face points against a direct
// enumeration, their area, normals and bound; the signed distance and the linear bound.
#include "geometry/mesh_lattice.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "geometry/mesh_generators.hpp"
#include "numerics/triangle_rules.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using detail::Ball;
using detail::FacePoint;
using detail::Lattice;
using detail::MeshFaceRule;
using detail::MeshLattice;
using detail::SiteRun;
using detail::TriangleMesh;

using Site = std::array<std::int64_t, 3>;

// The sites of the runs, checking that the runs come line by line in increasing (i, k), are
// non-empty, and never repeat a site.
std::set<Site> run_sites(const MeshLattice& g, const Lattice& lattice,
                         const std::vector<Ball>& balls) {
  std::set<Site> sites;
  std::size_t total = 0;
  std::int64_t last_i = INT64_MIN, last_k = INT64_MIN, last_end = INT64_MIN;
  g.visit_site_runs(lattice, balls, [&](std::span<const SiteRun> chunk) {
    for (const SiteRun& r : chunk) {
      EXPECT_GT(r.count, 0);
      const bool same_line = r.i == last_i && r.k == last_k;
      EXPECT_TRUE(r.i > last_i || (r.i == last_i && r.k >= last_k)) << r.i << " " << r.k;
      if (same_line) {
        EXPECT_GT(r.first, last_end);
      }
      for (std::int64_t n = 0; n < r.count; ++n) sites.insert({r.i, r.k, r.first + n});
      total += static_cast<std::size_t>(r.count);
      last_i = r.i;
      last_k = r.k;
      last_end = r.first + r.count - 1;
    }
  });
  EXPECT_EQ(total, sites.size());
  return sites;
}

template <class Keep>
std::set<Site> sites_in_balls(const Lattice& lattice, const std::vector<Ball>& balls, Keep keep) {
  std::set<Site> sites;
  for (const Ball& b : balls) {
    std::int64_t i0 = 0, i1 = 0, k0 = 0, k1 = 0, m0 = 0, m1 = 0;
    lattice.index_range(0, b.centre.x(), b.radius, i0, i1);
    lattice.index_range(1, b.centre.y(), b.radius, k0, k1);
    lattice.index_range(2, b.centre.z(), b.radius, m0, m1);
    for (std::int64_t i = i0; i <= i1; ++i) {
      for (std::int64_t k = k0; k <= k1; ++k) {
        for (std::int64_t m = m0; m <= m1; ++m) {
          const Vec3 p(lattice.coordinate(0, i), lattice.coordinate(1, k),
                       lattice.coordinate(2, m));
          const Scalar u = p.x() - b.centre.x(), v = p.y() - b.centre.y(), t = p.z() - b.centre.z();
          if (!(u * u + v * v + t * t < b.radius * b.radius)) continue;
          if (sites.count({i, k, m}) == 0 && keep(p)) sites.insert({i, k, m});
        }
      }
    }
  }
  return sites;
}

// The brute force: in some ball, on the fluid side by the winding number, and off the wall
// (a site on a face, edge or vertex is not strictly inside the fluid).
std::set<Site> brute_force(const TriangleMesh& mesh, bool fluid_inside, const Lattice& lattice,
                           const std::vector<Ball>& balls) {
  return sites_in_balls(lattice, balls, [&](const Vec3& p) {
    return detail::inside(mesh, p) == fluid_inside && detail::distance_to_mesh(mesh, p) > 1e-12;
  });
}

struct Case {
  std::string name;
  TriangleMesh mesh;
  Lattice lattice;
  Vec3 near;  ///< a point on or near the wall, where one ball is centred
};

Lattice lattice_of(Scalar h, const Vec3& offset) {
  return {h, offset, 3};
}

TriangleMesh transformed(TriangleMesh mesh, const Eigen::Matrix3d& rotation, const Vec3& shift) {
  for (Vec3& v : mesh.vertices) v = Vec3(rotation * v + shift);
  return mesh;
}

// The octahedron |x| + |y| + |z| < 1: on the lattice of spacing 1/8 through the origin its tilted
// faces hold sites exactly (x + y + z = 1 in eighths), its edges lie over lattice lines, and
// its vertices are sites, with non-vertical triangles on both sides of every edge.
TriangleMesh octahedron() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                   Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  for (const int sx : {0, 1}) {
    for (const int sy : {2, 3}) {
      for (const int sz : {4, 5}) {
        // (+x, +y, +z) is counter-clockwise from outside; each sign flip mirrors the order.
        const bool mirrored = ((sx == 1) + (sy == 3) + (sz == 5)) % 2 == 1;
        mesh.triangles.push_back(mirrored ? std::array<int, 3>{sx, sz, sy}
                                          : std::array<int, 3>{sx, sy, sz});
      }
    }
  }
  detail::check_mesh(mesh, "wall", 1e6);
  return mesh;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  const Scalar h = 0.125;
  // Faces on lattice planes, edges on lattice lines, vertices on sites.
  out.push_back({"box on the lattice", detail::mesh_box(Vec3::Zero(), Vec3::Ones()),
                 lattice_of(h, Vec3::Zero()), Vec3(1.0, 1.0, 0.5)});
  out.push_back({"box off the lattice",
                 detail::mesh_box(Vec3(0.03, -0.41, 0.2), Vec3(1.27, 0.55, 0.93)),
                 lattice_of(h, Vec3(0.5, 0.25, 0.1)), Vec3(1.2, 0.5, 0.9)});
  // A vertex at the origin, a site on the lattice line (0, 0).
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  out.push_back(
      {"rotated box",
       transformed(detail::mesh_box(Vec3::Zero(), Vec3(0.9, 0.7, 1.1)), rotation, Vec3::Zero()),
       lattice_of(h, Vec3::Zero()), Vec3(0.1, 0.05, 0.0)});
  // The L with its reflex vertical edge on a lattice line, caps on lattice planes.
  const std::vector<Vec2> l_shape = {Vec2(0, 0),     Vec2(1, 0),   Vec2(1, 0.5),
                                     Vec2(0.5, 0.5), Vec2(0.5, 1), Vec2(0, 1)};
  out.push_back({"L prism", detail::mesh_prism(l_shape, -0.25, 0.75), lattice_of(h, Vec3::Zero()),
                 Vec3(0.5, 0.5, 0.75)});
  // The caps' fan centres (0, 0, -0.5) and (0, 0, 0.5) are sites, 24 triangles meeting there.
  out.push_back({"cylinder",
                 transformed(detail::mesh_cylinder(0.8, 1.0, 24), Eigen::Matrix3d::Identity(),
                             Vec3(0.0, 0.0, -0.5)),
                 lattice_of(h, Vec3::Zero()), Vec3(0.0, 0.3, 0.5)});
  out.push_back({"octahedron", octahedron(), lattice_of(h, Vec3::Zero()), Vec3(0.25, 0.375, 0.5)});
  out.push_back(
      {"icosphere", detail::mesh_sphere(0.9, 3), lattice_of(h, Vec3::Zero()), Vec3(0.3, 0.5, 0.6)});
  return out;
}

std::vector<std::vector<Ball>> ball_sets(const Vec3& near) {
  return {{{near, 1.0}},
          {{near + Vec3(0.3, -0.2, 0.1), 0.5}, {near - Vec3(0.4, 0.1, 0.3), 0.7}, {near, 0.45}}};
}

TEST(MeshLattice, RunsMatchBruteForceInsideAndOutside) {
  for (const Case& c : cases()) {
    for (const bool fluid_inside : {true, false}) {
      const MeshLattice g(c.mesh, fluid_inside);
      for (const auto& balls : ball_sets(c.near)) {
        SCOPED_TRACE(c.name + (fluid_inside ? ", inside" : ", outside") + ", " +
                     std::to_string(balls.size()) + " balls");
        const std::set<Site> expected = brute_force(c.mesh, fluid_inside, c.lattice, balls);
        const std::set<Site> actual = run_sites(g, c.lattice, balls);
        EXPECT_FALSE(expected.empty());
        EXPECT_EQ(actual.size(), expected.size());
        EXPECT_TRUE(actual == expected);
      }
    }
  }
}

// Every site of the box [0, 1]^3 on the lattice of spacing 1/8 through the origin: 7^3 strictly
// inside, 9^3 on or in it; the sites on the faces (planes x, y, z = 0 or 1) belong to neither
// side.
TEST(MeshLattice, BoxOnLatticePlanesExcludesItsFaces) {
  const Lattice lattice = lattice_of(0.125, Vec3::Zero());
  const std::vector<Ball> balls = {{Vec3(0.5, 0.5, 0.5), 2.0}};
  const TriangleMesh box = detail::mesh_box(Vec3::Zero(), Vec3::Ones());
  const std::size_t in_ball =
      sites_in_balls(lattice, balls, [](const Vec3&) { return true; }).size();
  const std::set<Site> inside = run_sites(MeshLattice(box, true), lattice, balls);
  const std::set<Site> outside = run_sites(MeshLattice(box, false), lattice, balls);
  EXPECT_EQ(inside.size(), 343u);
  EXPECT_EQ(outside.size(), in_ball - 729u);
  for (const Site& s : inside) {
    for (const std::int64_t n : s) {
      EXPECT_GT(n, 0);
      EXPECT_LT(n, 8);
    }
  }
  for (const Site& s : outside)
    EXPECT_TRUE(std::any_of(s.begin(), s.end(), [](std::int64_t n) { return n < 0 || n > 8; }));
}

// Several balls far apart, one inside a wide box and one across its face: lines that meet no
// triangle in the balls' extent are taken whole (side fluid or solid), the rest cut.
TEST(MeshLattice, BallsAcrossAndInsideAWideBox) {
  const TriangleMesh box = detail::mesh_box(Vec3(-3, -3, -3), Vec3(3, 3, 0.3));
  const Lattice lattice = lattice_of(0.1, Vec3(0.5, 0.5, 0.5));
  const std::vector<Ball> balls = {{Vec3(0, 0, -1.5), 1.0}, {Vec3(1, 0.5, 0.0), 0.8}};
  for (const bool fluid_inside : {true, false}) {
    const std::set<Site> expected = brute_force(box, fluid_inside, lattice, balls);
    EXPECT_TRUE(run_sites(MeshLattice(box, fluid_inside), lattice, balls) == expected);
  }
}

// An icosphere of radius 3 (20480 triangles) in a ball of radius 3.5 at R/dx = 16: the sites
// inside fill its volume, those outside the rest of the ball.
TEST(MeshLattice, BigSphereCountsItsVolume) {
  const TriangleMesh sphere = detail::mesh_sphere(3.0, 5);
  const Lattice lattice = lattice_of(1.0 / 16.0, Vec3(0.5, 0.5, 0.5));
  const std::vector<Ball> balls = {{Vec3::Zero(), 3.5}};
  std::size_t inside = 0, outside = 0;
  MeshLattice(sphere, true).visit_site_runs(lattice, balls, [&](std::span<const SiteRun> chunk) {
    for (const SiteRun& r : chunk) inside += static_cast<std::size_t>(r.count);
  });
  MeshLattice(sphere, false).visit_site_runs(lattice, balls, [&](std::span<const SiteRun> chunk) {
    for (const SiteRun& r : chunk) outside += static_cast<std::size_t>(r.count);
  });
  const Scalar h3 = std::pow(lattice.h, 3);
  const Scalar volume = detail::enclosed_volume(sphere);
  EXPECT_LT(relative_difference(static_cast<Scalar>(inside) * h3, volume), 2e-3);
  const Scalar ball = 4.0 / 3.0 * kPi * std::pow(3.5, 3);
  EXPECT_LT(relative_difference(static_cast<Scalar>(outside) * h3, ball - volume), 5e-3);
}

TEST(MeshLattice, ContainsAndSignedDistance) {
  const TriangleMesh box = detail::mesh_box(Vec3::Zero(), Vec3::Ones());
  const MeshLattice in(box, true), out(box, false);
  EXPECT_WITHIN(in.signed_distance(Vec3(0.5, 0.5, 0.2)), 0.2, tol::kRoundOff);
  EXPECT_WITHIN(out.signed_distance(Vec3(0.5, 0.5, 0.2)), -0.2, tol::kRoundOff);
  EXPECT_WITHIN(in.signed_distance(Vec3(1.5, 0.5, 0.5)), -0.5, tol::kRoundOff);
  EXPECT_WITHIN(out.signed_distance(Vec3(1.5, 0.5, 0.5)), 0.5, tol::kRoundOff);
  EXPECT_WITHIN(out.signed_distance(Vec3(2.0, 2.0, 1.0)), std::sqrt(2.0), tol::kRoundOff);
  EXPECT_TRUE(in.contains(Vec3(0.5, 0.5, 0.2)));
  EXPECT_FALSE(out.contains(Vec3(0.5, 0.5, 0.2)));
  // On a face, an edge, a vertex: in neither fluid.
  for (const Vec3& p : {Vec3(1.0, 0.5, 0.5), Vec3(0.5, 0.5, 0.0), Vec3(1.0, 1.0, 0.5),
                        Vec3(1.0, 0.3, 1.0), Vec3(0.0, 0.0, 0.0)}) {
    EXPECT_FALSE(in.contains(p)) << p.transpose();
    EXPECT_FALSE(out.contains(p)) << p.transpose();
    EXPECT_EQ(in.signed_distance(p), 0.0);
  }
}

// Shewchuk's near-degenerate grid: P = (0.5 + i u, 0.5 + j u), u the ulp of 0.5, against the
// line through (12, 12) and (24, 24), where the rounded determinant gets the sign wrong. The
// exact sign from 128-bit integers (every coordinate is an integer multiple of u, and the
// products stay below 2^120).
TEST(MeshLattice, ExactOrientationOnANearDegenerateGrid) {
  __extension__ using Int128 = __int128;
  const Scalar u = std::ldexp(1.0, -53);
  const Vec3 a(12.0, 12.0, 0.0), b(24.0, 24.0, 0.0);
  auto units = [&](Scalar v) { return static_cast<Int128>(std::ldexp(v, 53)); };
  int rounded_wrong = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Scalar px = 0.5 + i * u, py = 0.5 + j * u;
      const Int128 det = (units(b.x()) - units(a.x())) * (units(py) - units(a.y())) -
                         (units(b.y()) - units(a.y())) * (units(px) - units(a.x()));
      const int expected = det > 0 ? 1 : (det < 0 ? -1 : 0);
      EXPECT_EQ(detail::orient2d_exact(a, b, px, py), expected) << i << " " << j;
      EXPECT_EQ(detail::orient2d_exact(b, a, px, py), -expected) << i << " " << j;
      const Scalar rounded = (b.x() - a.x()) * (py - a.y()) - (b.y() - a.y()) * (px - a.x());
      rounded_wrong += (rounded > 0 ? 1 : (rounded < 0 ? -1 : 0)) != expected;
    }
  }
  EXPECT_GT(rounded_wrong, 0);  // the grid does defeat plain doubles
}

// The bound is never below k . y on a fluid point of the ball, and it is reached (to the
// sampling's resolution) when the ball's top point x + radius k / |k| is in the fluid.
TEST(MeshLattice, MaxLinearInBallBoundsTheFluid) {
  const TriangleMesh sphere = detail::mesh_sphere(0.9, 2);
  std::mt19937 rng(7);
  std::normal_distribution<Scalar> g(0.0, 1.0);
  std::uniform_real_distribution<Scalar> unit(0.0, 1.0);
  const Vec3 k(1.5, -2.0, 0.5);
  const Scalar radius = 0.5;
  struct Probe {
    Vec3 x;
    bool fluid_inside;
    bool top_in_fluid;
  };
  const Vec3 top_shift = radius * k.normalized();
  for (const Probe& p :
       {Probe{Vec3(0.3, 0.4, 0.6), true, false}, Probe{Vec3(0.3, 0.4, 0.6), false, true},
        Probe{Vec3(-0.1, 0.2, 0.0), true, true}, Probe{Vec3(0.0, 0.0, 0.0), false, false}}) {
    const MeshLattice mesh(sphere, p.fluid_inside);
    ASSERT_EQ(mesh.contains(p.x + top_shift), p.top_in_fluid) << p.x.transpose();
    const Scalar bound = mesh.max_linear_in_ball(p.x, k, radius);
    const Scalar ball_top = k.dot(p.x) + k.norm() * radius;
    if (p.top_in_fluid) {
      EXPECT_WITHIN(bound, ball_top, tol::kRoundOff);
    } else {
      EXPECT_LE(bound, ball_top);
    }
    Scalar best = -1e300;
    for (int n = 0; n < 20000; ++n) {
      const Vec3 d(g(rng), g(rng), g(rng));
      const Vec3 y = p.x + radius * std::cbrt(unit(rng)) * d.normalized();
      if (mesh.contains(y)) best = std::max(best, k.dot(y));
      const Vec3 rim = p.x + (1.0 - 1e-12) * radius * d.normalized();
      if (mesh.contains(rim)) best = std::max(best, k.dot(rim));
    }
    EXPECT_LE(best, bound);
    // Sampled maxima fall short of the exact one by a few percent (the last probe's ball holds
    // no fluid at all).
    if (best > -1e300) {
      EXPECT_GT(best, bound - 0.02 * k.norm() * radius);
    }
  }
}

TEST(MeshLattice, MaxLinearInBallIsExactOverAFace) {
  // The top beyond the face z = 0.3 of a big box: the disc's highest point on the face.
  const TriangleMesh box = detail::mesh_box(Vec3(-3, -3, -3), Vec3(3, 3, 0.3));
  const Vec3 x(0.1, -0.2, 0.0), k(0.4, -0.3, 5.0);
  const MeshLattice inside(box, true);
  // The foot (0.1, -0.2, 0.3), the disc's radius sqrt(0.25 - 0.09) = 0.4, |k in plane| = 0.5.
  EXPECT_WITHIN(inside.max_linear_in_ball(x, k, 0.5), 0.04 + 0.06 + 1.5 + 0.4 * 0.5,
                tol::kRoundOff);
  // Outside the box the top (z = 0.2 + 0.5 |k_z| / |k| above it) is in the fluid.
  const MeshLattice outside(box, false);
  const Vec3 above(0.1, -0.2, 0.4);
  EXPECT_WITHIN(outside.max_linear_in_ball(above, k, 0.5), k.dot(above) + 0.5 * k.norm(),
                tol::kRoundOff);
  // With k into the box from above the top is inside it: the face holds the maximum, k . y at
  // z = 0.3 over the disc of radius sqrt(0.25 - 0.01).
  const Vec3 down(0.4, -0.3, -5.0);
  EXPECT_WITHIN(outside.max_linear_in_ball(above, down, 0.5),
                Vec3(0.1, -0.2, 0.3).dot(down) + std::sqrt(0.24) * 0.5, tol::kRoundOff);
}

// The face points of `g` about x, collected from the chunks (none above 512).
std::vector<FacePoint> collect(const MeshLattice& g, const MeshFaceRule& rule, const Vec3& x) {
  std::vector<FacePoint> points;
  g.face_points(rule, x, [&](std::span<const FacePoint> chunk) {
    EXPECT_LE(chunk.size(), 512u);
    points.insert(points.end(), chunk.begin(), chunk.end());
  });
  return points;
}

bool by_position(const FacePoint& a, const FacePoint& b) {
  return std::lexicographical_compare(a.position.data(), a.position.data() + 3, b.position.data(),
                                      b.position.data() + 3);
}

TEST(MeshFaces, WeightsSumToTheAreaInsideTheSupport) {
  // Meshes well inside the unit ball about the probe: every point is in the support.
  const TriangleMesh box = detail::mesh_box(Vec3(-0.25, -0.2, -0.3), Vec3(0.25, 0.2, 0.3));
  const TriangleMesh sphere = detail::mesh_sphere(0.6, 2);
  for (const TriangleMesh* mesh : {&box, &sphere}) {
    Scalar area = 0;
    for (const auto& f : mesh->triangles)
      area += 0.5 * (mesh->vertices[f[1]] - mesh->vertices[f[0]])
                        .cross(mesh->vertices[f[2]] - mesh->vertices[f[0]])
                        .norm();
    for (const int degree : {1, 4, 7}) {
      const MeshFaceRule rule{0.07, degree, 4096};
      Scalar sum = 0;
      for (const FacePoint& p : collect(MeshLattice(*mesh, true), rule, Vec3(0.01, 0.02, 0.0)))
        sum += p.weight;
      EXPECT_WITHIN(sum, area, tol::kSameSum);
    }
  }
}

TEST(MeshFaces, EqualADirectEnumerationNearABoxFace) {
  const TriangleMesh box = detail::mesh_box(Vec3::Zero(), Vec3(2.0, 2.0, 2.0));
  const MeshFaceRule rule{0.25, 3, 4096};  // the diagonal 2 sqrt 2: 12 subdivisions
  for (const Vec3& x : {Vec3(1.0, 0.9, 2.3), Vec3(1.9, 1.8, 1.7), Vec3(0.1, 0.2, -0.6)}) {
    for (const bool fluid_inside : {true, false}) {
      std::vector<FacePoint> expected;
      const auto& rule_points = detail::triangle_rule(rule.degree);
      for (const auto& f : box.triangles) {
        const Vec3 &a = box.vertices[f[0]], &b = box.vertices[f[1]], &c = box.vertices[f[2]];
        Vec3 normal = (b - a).cross(c - a).normalized();
        if (!fluid_inside) normal = -normal;
        const int n = detail::subdivisions_for(detail::longest_edge(a, b, c), rule.w, 4096);
        ASSERT_EQ(n, 12);
        detail::for_each_subdivision_point(a, b, c, n, rule_points, [&](const Vec3& y, Scalar w) {
          if ((y - x).squaredNorm() < 1.0) expected.push_back({y, normal, w});
        });
      }
      std::vector<FacePoint> actual = collect(MeshLattice(box, fluid_inside), rule, x);
      ASSERT_EQ(actual.size(), expected.size());
      ASSERT_FALSE(actual.empty());
      std::sort(actual.begin(), actual.end(), by_position);
      std::sort(expected.begin(), expected.end(), by_position);
      for (std::size_t n = 0; n < actual.size(); ++n) {
        EXPECT_EQ(actual[n].position, expected[n].position);  // the same expressions: bitwise
        EXPECT_EQ(actual[n].weight, expected[n].weight);
        EXPECT_WITHIN((actual[n].normal_out - expected[n].normal_out).norm(), 0.0, tol::kRoundOff);
      }
      const std::size_t bound = MeshLattice(box, fluid_inside).face_points_bound(rule, x);
      EXPECT_GE(bound, actual.size());
    }
  }
}

TEST(MeshFaces, NormalsPointOutOfTheFluid) {
  const TriangleMesh sphere = detail::mesh_sphere(0.8, 2);
  const TriangleMesh l_prism = detail::mesh_prism(
      {Vec2(0, 0), Vec2(1, 0), Vec2(1, 0.5), Vec2(0.5, 0.5), Vec2(0.5, 1), Vec2(0, 1)}, 0.0, 0.6);
  for (const TriangleMesh* mesh : {&sphere, &l_prism}) {
    for (const bool fluid_inside : {true, false}) {
      const MeshLattice g(*mesh, fluid_inside);
      const std::vector<FacePoint> points = collect(g, {0.1, 2, 4096}, Vec3(0.4, 0.3, 0.4));
      ASSERT_FALSE(points.empty());
      for (const FacePoint& p : points) {
        EXPECT_WITHIN(p.normal_out.norm(), 1.0, tol::kRoundOff);
        EXPECT_TRUE(g.contains(p.position - 1e-6 * p.normal_out));
        EXPECT_FALSE(g.contains(p.position + 1e-6 * p.normal_out));
      }
    }
  }
}

TEST(MeshFaces, BoundHoldsForProbesEverywhere) {
  const TriangleMesh cylinder = detail::mesh_cylinder(1.5, 2.0, 16);
  const MeshLattice g(cylinder, false);
  std::mt19937 rng(3);
  std::uniform_real_distribution<Scalar> u(-2.5, 2.5);
  for (const Scalar w : {0.5, 0.125}) {
    const MeshFaceRule rule{w, 5, 4096};
    const std::size_t global = g.face_points_bound(rule);
    for (int n = 0; n < 30; ++n) {
      const Vec3 x(u(rng), u(rng), u(rng) * 0.6 + 1.0);
      const std::size_t count = collect(g, rule, x).size();
      const std::size_t bound = g.face_points_bound(rule, x);
      EXPECT_GE(bound, count) << x.transpose();
      EXPECT_GE(global, bound);
    }
  }
}

// The cost of one probe's sites at R/dx = 32 and of its face points at R/dl = 8, near a box
// corner (12 triangles) and near an icosphere of radius 3 (20480 triangles); printed, the notes
// quote it.
TEST(MeshLattice, CostPerProbe) {
  struct Probe {
    std::string name;
    TriangleMesh mesh;
    Vec3 x;
  };
  const std::vector<Probe> probes = {
      {"box corner", detail::mesh_box(Vec3(-2, -2, -2), Vec3(2, 2, 2)), Vec3(2.2, 2.1, 2.15)},
      {"sphere", detail::mesh_sphere(3.0, 5), Vec3(1.8, 1.7, 1.6)}};
  const Lattice lattice = lattice_of(1.0 / 32.0, Vec3(0.5, 0.5, 0.5));
  const MeshFaceRule rule{1.0 / 8.0, 3, 4096};
  const int repeats = 20;
  for (const Probe& p : probes) {
    const MeshLattice g(p.mesh, false);
    const std::vector<Ball> balls = {{p.x, 1.0}};
    std::size_t sites = 0, runs = 0, points = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; ++r) {
      g.visit_site_runs(lattice, balls, [&](std::span<const SiteRun> chunk) {
        runs += chunk.size();
        for (const SiteRun& s : chunk) sites += static_cast<std::size_t>(s.count);
      });
    }
    const auto t1 = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; ++r)
      g.face_points(rule, p.x, [&](std::span<const FacePoint> c) { points += c.size(); });
    const auto t2 = std::chrono::steady_clock::now();
    const auto us = [&](auto a, auto b) {
      return std::chrono::duration<double, std::micro>(b - a).count() / repeats;
    };
    EXPECT_GT(sites, 0u);
    EXPECT_GT(points, 0u);
    EXPECT_LE(points / repeats, g.face_points_bound(rule, p.x));
    std::cout << "[ mesh cost ] " << p.name << ": sites " << sites / repeats << " in "
              << runs / repeats << " runs, " << us(t0, t1) << " us/probe; face points "
              << points / repeats << " (bound " << g.face_points_bound(rule, p.x) << "), "
              << us(t1, t2) << " us/probe\n";
  }
}

}  // namespace
}  // namespace sphbim::test
