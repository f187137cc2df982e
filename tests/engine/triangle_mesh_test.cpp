// The closed triangle mesh of the 3D mesh walls: the generators pass check_mesh and
// enclose their exact volumes, the winding-number inside test and the point-mesh distance
// against exact values, and every refusal of check_mesh with its exact key and index.
#include "geometry/triangle_mesh.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "geometry/mesh_generators.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using detail::check_mesh;
using detail::enclosed_volume;
using detail::TriangleMesh;

constexpr Scalar kLimit = 1e6;  // max_coordinate of every check below

TriangleMesh unit_box() {
  return detail::mesh_box(Vec3::Zero(), Vec3::Ones());
}

// The L of [0, 2]^2 without its notch [1, 2]^2: area 3, counter-clockwise, one reflex vertex.
std::vector<Vec2> l_shape() {
  return {Vec2(0, 0), Vec2(2, 0), Vec2(2, 1), Vec2(1, 1), Vec2(1, 2), Vec2(0, 2)};
}

// check_mesh's refusal of `mesh`: its key and message; fails the test if it accepts.
struct Refusal {
  std::string key, what;
};

Refusal refusal(const TriangleMesh& mesh) {
  try {
    check_mesh(mesh, "wall", kLimit);
  } catch (const InvalidScene& e) {
    return {e.key(), e.what()};
  }
  ADD_FAILURE() << "check_mesh accepted the mesh";
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// --- generators ----------------------------------------------------------------------------

TEST(MeshGenerator, TheBoxIsClosedOutwardAndHasItsVolume) {
  const TriangleMesh box = detail::mesh_box(Vec3(-1, 0, 2), Vec3(1, 3, 2.5));
  ASSERT_EQ(box.triangles.size(), 12u);
  EXPECT_NO_THROW(check_mesh(box, "wall", kLimit));
  EXPECT_WITHIN(enclosed_volume(box), 2.0 * 3.0 * 0.5, tol::kRoundOff);
  // Faces -x, +x, -y, +y, -z, +z, two triangles each: the normals say which.
  const std::vector<Vec3> normals = {-Vec3::UnitX(), Vec3::UnitX(),  -Vec3::UnitY(),
                                     Vec3::UnitY(),  -Vec3::UnitZ(), Vec3::UnitZ()};
  for (int t = 0; t < 12; ++t) {
    const auto& f = box.triangles[t];
    const Vec3 n = (box.vertices[f[1]] - box.vertices[f[0]])
                       .cross(box.vertices[f[2]] - box.vertices[f[0]])
                       .normalized();
    EXPECT_WITHIN((n - normals[t / 2]).norm(), 0.0, tol::kRoundOff) << "triangle " << t;
  }
}

TEST(MeshGenerator, TheNonConvexPrismIsClosedAndHasAreaTimesHeight) {
  const TriangleMesh prism = detail::mesh_prism(l_shape(), 0.5, 1.75);
  // n - 2 triangles per cap, 2 per side.
  EXPECT_EQ(prism.triangles.size(), 2u * 4u + 2u * 6u);
  EXPECT_NO_THROW(check_mesh(prism, "wall", kLimit));
  EXPECT_WITHIN(enclosed_volume(prism), 3.0 * 1.25, tol::kRoundOff);
}

TEST(MeshGenerator, TheEarClippingCoversAComb) {
  // A comb of four teeth: many reflex vertices. Its area is 4 teeth of 1 x 2 on a 7 x 1 base.
  const std::vector<Vec2> comb = {Vec2(0, 0), Vec2(7, 0), Vec2(7, 3), Vec2(6, 3),
                                  Vec2(6, 1), Vec2(5, 1), Vec2(5, 3), Vec2(4, 3),
                                  Vec2(4, 1), Vec2(3, 1), Vec2(3, 3), Vec2(2, 3),
                                  Vec2(2, 1), Vec2(1, 1), Vec2(1, 3), Vec2(0, 3)};
  const TriangleMesh prism = detail::mesh_prism(comb, -1, 1);
  EXPECT_NO_THROW(check_mesh(prism, "wall", kLimit));
  EXPECT_WITHIN(enclosed_volume(prism), (7.0 + 4 * 2.0) * 2.0, tol::kRoundOff);
  EXPECT_FALSE(detail::inside(prism, Vec3(1.5, 2, 0)));  // between teeth
  EXPECT_TRUE(detail::inside(prism, Vec3(2.5, 2, 0)));   // in a tooth
}

TEST(MeshGenerator, TheCylinderIsThePrismOverARegularPolygon) {
  for (int segments : {3, 7, 64}) {
    const Scalar r = 2.0, h = 3.0;
    const TriangleMesh cylinder = detail::mesh_cylinder(r, h, segments);
    EXPECT_EQ(cylinder.triangles.size(), 4u * segments);
    EXPECT_NO_THROW(check_mesh(cylinder, "wall", kLimit)) << segments;
    const Scalar exact = segments / 2.0 * r * r * std::sin(2 * kPi / segments) * h;
    EXPECT_WITHIN(enclosed_volume(cylinder), exact, tol::kRoundOff) << segments;
  }
}

TEST(MeshGenerator, TheIcosphereVolumeConvergesAtSecondOrder) {
  const Scalar r = 1.5, exact = 4.0 / 3.0 * kPi * r * r * r;
  std::vector<Scalar> errors;
  for (int level = 0; level <= 5; ++level) {
    const TriangleMesh sphere = detail::mesh_sphere(r, level);
    EXPECT_EQ(sphere.triangles.size(), 20u << (2 * level));
    for (const Vec3& v : sphere.vertices) EXPECT_WITHIN(v.norm(), r, tol::kRoundOff);
    EXPECT_NO_THROW(check_mesh(sphere, "wall", kLimit)) << level;
    errors.push_back(exact - enclosed_volume(sphere));
    EXPECT_GT(errors.back(), 0) << "an inscribed polyhedron encloses less";
  }
  // Each level halves the edges: the error falls by 4.
  for (int level = 2; level <= 5; ++level)
    EXPECT_NEAR(std::log2(errors[level - 1] / errors[level]), 2.0, kOrderTolerance) << level;
}

TEST(MeshGenerator, TheGeneratorsRefuseBadArgumentsByName) {
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message([] { detail::mesh_box(Vec3::Ones(), Vec3::Ones()); }).substr(0, 4), "hi: ");
  EXPECT_EQ(message([] { detail::mesh_box(Vec3::Constant(NAN), Vec3::Ones()); }).substr(0, 4),
            "lo: ");
  EXPECT_EQ(message([] {
              detail::mesh_prism({Vec2(0, 0), Vec2(1, 0)}, 0, 1);
            }).substr(0, 9),
            "polygon: ");
  auto clockwise = l_shape();
  std::reverse(clockwise.begin(), clockwise.end());
  EXPECT_TRUE(contains(message([&] { detail::mesh_prism(clockwise, 0, 1); }),
                       "polygon: must be counter-clockwise"));
  const std::vector<Vec2> bow_tie = {Vec2(0, 0), Vec2(1, 1), Vec2(1, 0), Vec2(0, 1)};
  EXPECT_TRUE(contains(message([&] { detail::mesh_prism(bow_tie, 0, 1); }), "polygon: "));
  const std::vector<Vec2> collinear = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(1, 1)};
  EXPECT_TRUE(contains(message([&] { detail::mesh_prism(collinear, 0, 1); }), "collinear"));
  EXPECT_EQ(message([] { detail::mesh_prism(l_shape(), 1, 1); }).substr(0, 4), "z1: ");
  EXPECT_EQ(message([] { detail::mesh_cylinder(0, 1, 8); }).substr(0, 8), "radius: ");
  EXPECT_EQ(message([] { detail::mesh_cylinder(1, -1, 8); }).substr(0, 8), "height: ");
  EXPECT_EQ(message([] { detail::mesh_cylinder(1, 1, 2); }).substr(0, 10), "segments: ");
  EXPECT_EQ(message([] { detail::mesh_sphere(INFINITY, 1); }).substr(0, 8), "radius: ");
  EXPECT_EQ(message([] { detail::mesh_sphere(1, -1); }).substr(0, 14), "subdivisions: ");
  EXPECT_EQ(message([] { detail::mesh_sphere(1, 9); }).substr(0, 14), "subdivisions: ");
}

// --- queries -------------------------------------------------------------------------------

TEST(TriangleMesh, InsideIsTheWindingNumberAtSamplePoints) {
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  EXPECT_TRUE(detail::inside(box, Vec3(0.5, 1, 1.5)));
  EXPECT_TRUE(detail::inside(box, Vec3(0.999, 1.999, 0.001)));
  EXPECT_FALSE(detail::inside(box, Vec3(1.001, 1, 1.5)));
  EXPECT_FALSE(detail::inside(box, Vec3(-5, 10, 20)));
  EXPECT_WITHIN(detail::winding_number(box, Vec3(0.3, 0.3, 0.3)), 1.0, tol::kRoundOff);
  EXPECT_WITHIN(detail::winding_number(box, Vec3(3, 0.3, 0.3)), 0.0, tol::kRoundOff);

  const TriangleMesh prism = detail::mesh_prism(l_shape(), 0, 1);
  EXPECT_TRUE(detail::inside(prism, Vec3(0.5, 0.5, 0.5)));
  EXPECT_TRUE(detail::inside(prism, Vec3(1.5, 0.5, 0.5)));
  EXPECT_TRUE(detail::inside(prism, Vec3(0.5, 1.5, 0.5)));
  EXPECT_FALSE(detail::inside(prism, Vec3(1.5, 1.5, 0.5)));  // the notch
  EXPECT_FALSE(detail::inside(prism, Vec3(1.01, 1.01, 0.5)));
  EXPECT_FALSE(detail::inside(prism, Vec3(0.5, 0.5, 1.01)));

  const TriangleMesh sphere = detail::mesh_sphere(2.0, 3);
  EXPECT_TRUE(detail::inside(sphere, Vec3::Zero()));
  EXPECT_TRUE(detail::inside(sphere, Vec3(1.2, -1.0, 0.9)));   // radius 1.8
  EXPECT_FALSE(detail::inside(sphere, Vec3(1.5, -1.0, 1.2)));  // radius 2.17
}

TEST(TriangleMesh, DistanceToABoxInItsFaceEdgeAndVertexRegions) {
  const TriangleMesh box = unit_box();
  struct Case {
    Vec3 p;
    Scalar distance;
  };
  const std::vector<Case> cases = {
      {Vec3(0.5, 0.5, 1.3), 0.3},    // over the +z face
      {Vec3(0.25, -0.7, 0.6), 0.7},  // beyond the -y face
      {Vec3(0.5, 0.5, 0.9), 0.1},    // inside, nearest the +z face
      {Vec3(0.5, 0.4, 0.5), 0.4},    // inside, nearest the -y face
      {Vec3(1.3, 0.5, 1.4), 0.5},    // the edge x = z = 1: 0.3, 0.4
      {Vec3(-0.6, 0.2, -0.8), 1.0},  // the edge x = z = 0: 0.6, 0.8
      {Vec3(1.3, 1.4, -1.2), 1.3},   // the vertex (1, 1, 0): 0.3, 0.4, 1.2
      {Vec3(-2, -3, -6), 7.0},       // the vertex (0, 0, 0)
      {Vec3(0.3, 1.0, 0.6), 0.0},    // on the +y face
  };
  for (const auto& c : cases)
    EXPECT_WITHIN(detail::distance_to_mesh(box, c.p), c.distance, tol::kRoundOff)
        << c.p.transpose();
}

TEST(TriangleMesh, TheClosestPointOfATriangleInEachVoronoiRegion) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  auto closest = [&](const Vec3& p) { return detail::closest_point_on_triangle(a, b, c, p); };
  EXPECT_WITHIN((closest(Vec3(0.5, 0.5, 3)) - Vec3(0.5, 0.5, 0)).norm(), 0, tol::kRoundOff);
  EXPECT_WITHIN((closest(Vec3(-1, -1, 1)) - a).norm(), 0, tol::kRoundOff);
  EXPECT_WITHIN((closest(Vec3(3, -1, 0)) - b).norm(), 0, tol::kRoundOff);
  EXPECT_WITHIN((closest(Vec3(-1, 3, 0)) - c).norm(), 0, tol::kRoundOff);
  EXPECT_WITHIN((closest(Vec3(1, -1, 2)) - Vec3(1, 0, 0)).norm(), 0, tol::kRoundOff);
  EXPECT_WITHIN((closest(Vec3(-1, 1, 2)) - Vec3(0, 1, 0)).norm(), 0, tol::kRoundOff);
  EXPECT_WITHIN((closest(Vec3(2, 2, -1)) - Vec3(1, 1, 0)).norm(), 0, tol::kRoundOff);
}

TEST(TriangleMesh, TrianglesIntersectCrossingTouchingAndCoplanar) {
  const Scalar eps = 1e-10;
  const std::array<Vec3, 3> t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  auto shifted = [](std::array<Vec3, 3> u, const Vec3& d) {
    for (auto& v : u) v += d;
    return u;
  };
  // Piercing, and the same just missing.
  const std::array<Vec3, 3> pierce = {Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)};
  EXPECT_TRUE(detail::triangles_intersect(t, pierce, eps));
  EXPECT_FALSE(detail::triangles_intersect(t, shifted(pierce, Vec3(1, 1, 0)), eps));
  // Above it, parallel; touching it with a vertex; coplanar overlapping and apart.
  EXPECT_FALSE(detail::triangles_intersect(t, shifted(t, Vec3(0, 0, 0.1)), eps));
  const std::array<Vec3, 3> touch = {Vec3(0.25, 0.25, 0), Vec3(1, 1, 1), Vec3(0, 1, 1)};
  EXPECT_TRUE(detail::triangles_intersect(t, touch, eps));
  EXPECT_FALSE(detail::triangles_intersect(t, shifted(touch, Vec3(0, 0, 1e-6)), eps));
  EXPECT_TRUE(detail::triangles_intersect(t, shifted(t, Vec3(0.3, 0.3, 0)), eps));
  EXPECT_FALSE(detail::triangles_intersect(t, shifted(t, Vec3(0.6, 0.6, 0)), eps));
  // A small one inside a big one, coplanar: no edges cross.
  const std::array<Vec3, 3> small = {Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0), Vec3(0.1, 0.2, 0)};
  EXPECT_TRUE(detail::triangles_intersect(t, small, eps));
  EXPECT_TRUE(detail::triangles_intersect(small, t, eps));
}

TEST(TriangleMesh, AFineSphereChecksQuickly) {
  const TriangleMesh sphere = detail::mesh_sphere(1.0, 5);  // 20480 triangles
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NO_THROW(check_mesh(sphere, "wall", kLimit));
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  // Reported, not asserted: a timed assertion would fail on a loaded machine.
  std::cout << "[ measured ] check_mesh on a " << sphere.triangles.size()
            << "-triangle sphere: " << took.count() * 1e3 << " ms\n";
}

TEST(TriangleMesh, TheToleranceFollowsTheMeshsSize) {
  // A millimetre sphere a hundred units from the origin, and a kilometre box.
  TriangleMesh small = detail::mesh_sphere(1e-3, 3);
  for (Vec3& v : small.vertices) v += Vec3(100, -50, 20);
  EXPECT_NO_THROW(check_mesh(small, "wall", kLimit));
  EXPECT_WITHIN(enclosed_volume(small), enclosed_volume(detail::mesh_sphere(1e-3, 3)),
                (Tolerance{0, 1e-9}));
  EXPECT_NO_THROW(check_mesh(detail::mesh_box(Vec3::Zero(), Vec3::Constant(1e3)), "wall", kLimit));
}

// --- refusals, in check_mesh's order -------------------------------------------------------

TEST(TriangleMesh, RefusesANaNVertex) {
  TriangleMesh box = unit_box();
  box.vertices[7].y() = std::numeric_limits<Scalar>::quiet_NaN();
  const Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.vertices[7]");
  EXPECT_EQ(r.what, "wall.vertices[7]: is not finite");
}

TEST(TriangleMesh, RefusesAFarVertex) {
  TriangleMesh box = unit_box();
  box.vertices[3].z() = -2 * kLimit;
  const Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.vertices[3]");
  EXPECT_TRUE(contains(r.what, "above the limit 1e+06")) << r.what;
}

TEST(TriangleMesh, RefusesTooFewTriangles) {
  EXPECT_EQ(refusal(TriangleMesh{}).key, "wall.triangles");
  TriangleMesh two = unit_box();
  two.triangles.resize(2);
  const Refusal r = refusal(two);
  EXPECT_EQ(r.key, "wall.triangles");
  EXPECT_TRUE(contains(r.what, "has 2 triangles")) << r.what;
}

TEST(TriangleMesh, RefusesAnIndexOutOfRange) {
  TriangleMesh box = unit_box();
  box.triangles[9][2] = 8;
  Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles[9]");
  EXPECT_TRUE(contains(r.what, "vertex index 8 is out of range (the mesh has 8 vertices)"))
      << r.what;
  box = unit_box();
  box.triangles[4][0] = -1;
  EXPECT_EQ(refusal(box).key, "wall.triangles[4]");
  box = unit_box();
  box.vertices.clear();  // every index dangles
  EXPECT_EQ(refusal(box).key, "wall.triangles[0]");
}

TEST(TriangleMesh, RefusesADegenerateTriangle) {
  TriangleMesh box = unit_box();
  box.triangles[6] = {2, 5, 2};
  Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles[6]");
  EXPECT_TRUE(contains(r.what, "degenerate")) << r.what;
  // Three distinct but collinear vertices: no area.
  box = unit_box();
  box.vertices.push_back(0.5 * (box.vertices[0] + box.vertices[1]));
  box.triangles[8] = {0, 8, 1};
  r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles[8]");
  EXPECT_TRUE(contains(r.what, "degenerate")) << r.what;
}

TEST(TriangleMesh, RefusesARepeatedTriangle) {
  TriangleMesh box = unit_box();
  const auto f = box.triangles[3];
  box.triangles.push_back({f[1], f[0], f[2]});  // the same vertices, either way round
  const Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles[12]");
  EXPECT_EQ(r.what, "wall.triangles[12]: repeats wall.triangles[3]");
}

TEST(TriangleMesh, RefusesAnOpenMesh) {
  TriangleMesh box = unit_box();
  const auto gone = box.triangles[7];
  box.triangles.erase(box.triangles.begin() + 7);
  // The first triangle left that has an edge of the removed one.
  int expected = -1;
  for (int t = 0; t < 11 && expected < 0; ++t) {
    int shared = 0;
    for (int v : box.triangles[t])
      shared += static_cast<int>(std::count(gone.begin(), gone.end(), v));
    if (shared == 2) expected = t;
  }
  ASSERT_GE(expected, 0);
  const Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles[" + std::to_string(expected) + "]");
  EXPECT_TRUE(contains(r.what, "belongs to no other triangle")) << r.what;
}

TEST(TriangleMesh, RefusesANonManifoldEdge) {
  TriangleMesh box = unit_box();
  // A fin on the box's edge (0, 2), which triangle 0 (on the -x face) has.
  ASSERT_EQ(std::count(box.triangles[0].begin(), box.triangles[0].end(), 0) +
                std::count(box.triangles[0].begin(), box.triangles[0].end(), 2),
            2);
  box.vertices.emplace_back(-1, 0.5, -1);
  box.triangles.push_back({0, 2, 8});
  const Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles[0]");
  EXPECT_TRUE(contains(r.what, "edge (0, 2) is shared by 3 triangles")) << r.what;
  EXPECT_TRUE(contains(r.what, "wall.triangles[12]")) << r.what;
}

TEST(TriangleMesh, RefusesAFlippedTriangle) {
  TriangleMesh box = unit_box();
  std::swap(box.triangles[5][1], box.triangles[5][2]);
  const Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles[5]");
  EXPECT_TRUE(contains(r.what, "in the same direction as wall.triangles[")) << r.what;
  EXPECT_TRUE(contains(r.what, "wall.triangles[4]")) << "its face's other half: " << r.what;
}

TEST(TriangleMesh, RefusesTwoInterpenetratingBoxes) {
  TriangleMesh both = unit_box();
  // Through the +x face (triangles 2 and 3: z <= y and z >= y) of the unit box.
  const TriangleMesh second = detail::mesh_box(Vec3(0.5, 0.2, 0.3), Vec3(1.5, 0.7, 0.6));
  for (const Vec3& v : second.vertices) both.vertices.push_back(v);
  for (const auto& f : second.triangles) both.triangles.push_back({f[0] + 8, f[1] + 8, f[2] + 8});
  const Refusal r = refusal(both);
  // Triangle 2 is met first by the second box's +y face (triangles 18, 19): its -x and +x
  // faces lie off the plane x = 1, its -y face at y = 0.2 below z >= 0.3 on triangle 3's side.
  EXPECT_EQ(r.key, "wall.triangles[2]");
  EXPECT_EQ(r.what, "wall.triangles[2]: intersects wall.triangles[18]");
}

TEST(TriangleMesh, RefusesTrianglesMeetingAtASharedVertex) {
  // Two tetrahedra on the vertex 0, the second the first turned 60 degrees about (1, 1, 1):
  // every edge has its two triangles, but the faces through vertex 0 cut each other.
  TriangleMesh pair;
  pair.vertices = {Vec3(0, 0, 0),        Vec3(1, 0, 0),        Vec3(0, 1, 0),       Vec3(0, 0, 1),
                   Vec3(2, 2, -1) / 3.0, Vec3(-1, 2, 2) / 3.0, Vec3(2, -1, 2) / 3.0};
  pair.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  TriangleMesh first = pair;
  first.vertices.resize(4);
  EXPECT_NO_THROW(check_mesh(first, "wall", kLimit));
  for (int t = 0; t < 4; ++t) {
    auto f = pair.triangles[t];
    for (int& v : f) v = v == 0 ? 0 : v + 3;
    pair.triangles.push_back(f);
  }
  EXPECT_WITHIN(enclosed_volume(pair), 2.0 / 6.0, tol::kRoundOff);
  // The base z = 0 is crossed by the second's face (0, 5, 4) from vertex 0 to (1/3, 2/3, 0).
  const Refusal r = refusal(pair);
  EXPECT_EQ(r.key, "wall.triangles[0]");
  EXPECT_EQ(r.what, "wall.triangles[0]: intersects wall.triangles[4]");
}

TEST(TriangleMesh, RefusesAFaceFoldedOntoItsNeighbour) {
  // A square pyramid, then its apex laid in the base plane at (1.5, 0.5, 0): the side face
  // (0, 1, 4) folds onto base triangle 0 (0, 2, 1) across their shared edge (0, 1).
  TriangleMesh pyramid;
  pyramid.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0),
                      Vec3(0.5, 0.5, 1)};
  pyramid.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_NO_THROW(check_mesh(pyramid, "wall", kLimit));
  EXPECT_WITHIN(enclosed_volume(pyramid), 1.0 / 3.0, tol::kRoundOff);
  pyramid.vertices[4] = Vec3(1.5, 0.5, 0);
  const Refusal r = refusal(pyramid);
  EXPECT_EQ(r.what, "wall.triangles[0]: intersects wall.triangles[2]");
}

TEST(TriangleMesh, RefusesAnInsideOutBox) {
  TriangleMesh box = unit_box();
  for (auto& f : box.triangles) std::swap(f[1], f[2]);
  const Refusal r = refusal(box);
  EXPECT_EQ(r.key, "wall.triangles");
  EXPECT_TRUE(contains(r.what, "signed volume of -1;")) << r.what;
}

TEST(TriangleMesh, MalformedMeshesAreRefusedNeverCrash) {
  // Seeded random soups on a small lattice (coincident, collinear and coplanar vertices),
  // with stray indices and non-finite or huge coordinates: check_mesh accepts or throws
  // InvalidScene, nothing else.
  std::mt19937 random(20261218);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
  const Scalar odd[] = {std::numeric_limits<Scalar>::quiet_NaN(),
                        std::numeric_limits<Scalar>::infinity(), 1e300, -1e300};
  int accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    TriangleMesh soup;
    const int vertices = pick(0, 8);
    for (int v = 0; v < vertices; ++v) {
      soup.vertices.emplace_back(pick(0, 2), pick(0, 2), pick(0, 2));
      if (pick(0, 40) == 0) soup.vertices.back()[pick(0, 2)] = odd[pick(0, 3)];
    }
    const int triangles = pick(0, 14);
    for (int t = 0; t < triangles; ++t)
      soup.triangles.push_back({pick(-1, vertices), pick(0, vertices), pick(0, vertices)});
    try {
      check_mesh(soup, "wall", 1e308);
      ++accepted;
      EXPECT_GT(enclosed_volume(soup), 0);
    } catch (const InvalidScene& e) {
      EXPECT_EQ(e.key().rfind("wall.", 0), 0u) << e.what();
    }
  }
  // Perturbed spheres: one vertex thrown about, often through the surface.
  for (int trial = 0; trial < 300; ++trial) {
    TriangleMesh sphere = detail::mesh_sphere(1.0, 1);
    sphere.vertices[pick(0, 41)] +=
        Vec3(pick(-20, 20), pick(-20, 20), pick(-20, 20)) * (trial % 2 ? 0.1 : 1e-12);
    try {
      check_mesh(sphere, "wall", 1e6);
      ++accepted;
    } catch (const InvalidScene& e) {
      EXPECT_EQ(e.key().rfind("wall.triangles", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(accepted, 0);
}

TEST(TriangleMesh, HugeCoordinatesAreRefusedNotLoopedOn) {
  // Within a careless max_coordinate the volume overflows: a refusal, not a hang or a crash.
  const TriangleMesh box = detail::mesh_box(Vec3::Constant(-1e300), Vec3::Constant(1e300));
  EXPECT_THROW(check_mesh(box, "wall", 1e308), InvalidScene);
}

}  // namespace
}  // namespace sphbim::test
