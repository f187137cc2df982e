// Mesh walls through the one pipeline: a scene with "wall": mesh is evaluated by the same
// evaluator as the plane, with the mesh's geometry. Checked by the identities that hold for any
// wall (an affine field's F + B is its gradient, at faces, edges and corners), against the 3D
// plane (a box face far larger than the support is the plane, term by term), by translation
// invariance, by the same bits at every thread count, and by the refusals of what a mesh scene
// cannot be.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "sphbim/sphbim.hpp"
#include "sphbim/verification/results.hpp"
#include "sphbim/verification/scenes.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

/// A 3D scene whose wall is `mesh`, probes at `points`.
Scene mesh_scene(MeshSpec mesh, std::vector<Vec3> points, Field field = AffineField{}) {
  Scene s = verification::default_scene(3);
  s.wall = std::move(mesh);
  s.probes = PointProbes{std::move(points)};
  s.quantity = Gradient{std::move(field)};
  s.particles.R_over_dx = 6;
  s.particles.offset = Vec3(0.5, 0.5, 0.5);
  s.faces.R_over_dl = 3;
  return s;
}

const MeshSpec kCube = box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4), FluidSide::inside);

/// The key of the InvalidScene `f` throws, or "(nothing thrown)".
std::string thrown_key(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidScene& e) {
    return e.key();
  }
  return "(nothing thrown)";
}

// --- identities -------------------------------------------------------------------------------

// phi affine: F + B = int W grad phi / gamma = grad phi at every probe, whatever the wall, and
// the smoothing error is zero. At a face, an edge and a corner of the cube (and 1e-14 R from
// the edge and the corner), for each direction, the fluid inside and outside, and the three
// operators; gamma is 1/2, 1/4 and 1/8 on them (the fluid inside).
TEST(MeshWall, AnAffineFieldsReferencesGiveItsGradientAtFacesEdgesAndCorners) {
  const std::vector<Vec3> inside = {
      {2, 2, 2},         {0.4, 2, 2},          {0, 2, 2}, {0, 0, 2}, {0, 0, 0},
      {1e-14, 1e-14, 2}, {1e-14, 1e-14, 1e-14}};
  const std::vector<Vec3> outside = {{-0.5, 2, 2}, {0, 2, 2}, {0, 0, 2}, {-1e-14, -1e-14, 0}};
  const AffineField phi{1.5, Vec3Param(0.3, -2.0, 1.1)};
  for (const FluidSide fluid : {FluidSide::inside, FluidSide::outside}) {
    MeshSpec mesh = kCube;
    mesh.fluid = fluid;
    const auto& points = fluid == FluidSide::inside ? inside : outside;
    for (const Operator op : {Operator::plain, Operator::difference, Operator::symmetric}) {
      for (int axis = 0; axis < 3; ++axis) {
        Scene s = mesh_scene(mesh, points, phi);
        s.op = op;
        std::get<Gradient>(s.quantity).direction = Vec3::Unit(axis);
        const SceneResult r = evaluate(s);
        ASSERT_EQ(r.probes.size(), points.size());
        for (std::size_t p = 0; p < points.size(); ++p) {
          const ProbeResult& q = r.probes[p];
          SCOPED_TRACE("fluid " + std::to_string(fluid == FluidSide::inside) + " op " +
                       std::to_string(static_cast<int>(op)) + " axis " + std::to_string(axis) +
                       " probe " + std::to_string(p));
          EXPECT_WITHIN(*q.fluid.exact + *q.boundary.exact, phi.g[axis], (Tolerance{1e-12, 0}));
          EXPECT_WITHIN(q.exact_gradient, phi.g[axis], (Tolerance{0, 0}));
          EXPECT_WITHIN(error_value(q.E_smooth), 0.0, (Tolerance{1e-12, 0}));
        }
        if (fluid == FluidSide::inside) {
          EXPECT_WITHIN(r.probes[2].gamma, 0.5, (Tolerance{1e-15, 0}));
          EXPECT_WITHIN(r.probes[3].gamma, 0.25, (Tolerance{1e-15, 0}));
          EXPECT_WITHIN(r.probes[4].gamma, 0.125, (Tolerance{1e-15, 0}));
          EXPECT_WITHIN(r.probes[0].gamma, 1.0, (Tolerance{0, 0}));
        }
      }
    }
  }
}

// A constant field under the difference operator: every term is exactly zero.
TEST(MeshWall, AConstantFieldCancelsExactlyUnderTheDifferenceOperator) {
  Scene s =
      mesh_scene(kCube, {{0, 0, 0}, {0.3, 0, 1}, {2, 2, 2}}, AffineField{2.5, Vec3Param::Zero()});
  s.op = Operator::difference;
  for (const ProbeResult& q : evaluate(s).probes) {
    EXPECT_EQ(*q.fluid.exact, 0.0);
    EXPECT_EQ(*q.boundary.exact, 0.0);
    EXPECT_EQ(*q.fluid.discrete, 0.0);
    EXPECT_EQ(*q.boundary.discrete, 0.0);
  }
}

// --- the plane --------------------------------------------------------------------------------

// The face x = 0 of the box [-20, 0] x [-20, 20]^2, the fluid outside: within the support of a
// probe at (d, 0, 0) it is the plane, so gamma, the references and the particle sum are the
// 3D plane's (the same lattice sites; the sum's order may differ, so to round-off). The face
// sums differ by design: triangles against the plane's squares.
TEST(MeshWall, AFaceFarLargerThanTheSupportIsThePlane) {
  const MeshSpec slab = box_mesh(Vec3(-20, -20, -20), Vec3(0, 20, 20), FluidSide::outside);
  const std::vector<double> d = {0.0, 0.3, 0.7};
  const QuadraticField phi{
      0.5, Vec3Param(0.2, -0.4, 0.3),
      (Mat3Param() << 1.0, 0.2, -0.3, 0.2, -0.5, 0.1, -0.3, 0.1, 0.7).finished()};
  Scene plane = verification::default_scene(3);
  plane.probes = NormalProbes{d};
  plane.quantity = Gradient{phi};
  plane.particles.R_over_dx = 6;
  plane.faces.R_over_dl = 3;
  std::vector<Vec3> points;
  for (const double x : d) points.emplace_back(x, 0, 0);
  Scene mesh = mesh_scene(slab, points, phi);
  mesh.particles = plane.particles;
  mesh.faces = plane.faces;
  const SceneResult a = evaluate(plane), b = evaluate(mesh);
  for (std::size_t p = 0; p < d.size(); ++p) {
    SCOPED_TRACE("d = " + std::to_string(d[p]));
    const ProbeResult &P = a.probes[p], &M = b.probes[p];
    EXPECT_WITHIN(M.gamma, P.gamma, (Tolerance{1e-14, 0}));
    EXPECT_WITHIN(*M.fluid.exact, *P.fluid.exact, (Tolerance{1e-12, 1e-12}));
    EXPECT_WITHIN(*M.boundary.exact, *P.boundary.exact, (Tolerance{1e-12, 1e-12}));
    EXPECT_WITHIN(*M.fluid.discrete, *P.fluid.discrete, (Tolerance{1e-13, 1e-13}));
    EXPECT_EQ(M.cost.particles, P.cost.particles);
    EXPECT_WITHIN(error_value(M.E_smooth), error_value(P.E_smooth), (Tolerance{1e-12, 1e-10}));
  }
}

// --- invariance -------------------------------------------------------------------------------

// The cube, its probes and the field moved by a whole number of lattice steps (the lattice
// does not move): the same sites relative to the wall, so every term is the same to round-off.
TEST(MeshWall, TranslatingTheSceneByLatticeStepsChangesNoTerm) {
  const SineField phi{1.0, Vec3Param(0.7, -0.4, 0.9), 0.3};
  const std::vector<Vec3> points = {{0.1, 0.2, 0.3}, {0, 0, 0}, {2, 2, 0}};
  const Scene s = mesh_scene(kCube, points, phi);
  const Vec3 t = Vec3(3, -5, 7) / s.particles.R_over_dx;
  MeshSpec moved = kCube;
  for (Vec3& v : moved.vertices) v += t;
  std::vector<Vec3> moved_points;
  for (const Vec3& p : points) moved_points.push_back(p + t);
  SineField moved_phi = phi;
  moved_phi.p -= phi.k.dot(t);
  const Scene m = mesh_scene(moved, moved_points, moved_phi);
  const SceneResult a = evaluate(s), b = evaluate(m);
  for (std::size_t p = 0; p < points.size(); ++p) {
    SCOPED_TRACE("probe " + std::to_string(p));
    const ProbeResult &A = a.probes[p], &B = b.probes[p];
    EXPECT_WITHIN(B.gamma, A.gamma, (Tolerance{1e-14, 0}));
    EXPECT_WITHIN(*B.fluid.exact, *A.fluid.exact, (Tolerance{1e-12, 1e-12}));
    EXPECT_WITHIN(*B.boundary.exact, *A.boundary.exact, (Tolerance{1e-12, 1e-12}));
    EXPECT_WITHIN(*B.fluid.discrete, *A.fluid.discrete, (Tolerance{1e-12, 1e-12}));
    EXPECT_WITHIN(*B.boundary.discrete, *A.boundary.discrete, (Tolerance{1e-12, 1e-12}));
    EXPECT_EQ(B.cost.particles, A.cost.particles);
    EXPECT_EQ(B.cost.faces, A.cost.faces);
  }
}

// --- threads ----------------------------------------------------------------------------------

// A disordered mesh scene on 1 and 2 threads: the same bits (each member of the team draws
// through a geometry of its own, as a mesh's inside test keeps scratch).
TEST(MeshWall, DisorderGivesTheSameBitsOnOneAndTwoThreads) {
  Scene s = mesh_scene(kCube, {{0, 0, 0}, {0.5, 0.5, 2}}, AffineField{1, Vec3Param(1, 2, 3)});
  s.particles.disorder.sigma = 0.05;
  s.particles.disorder.realizations = 6;
  s.outputs = OutputSet{true, false, false, false, false};
  std::vector<SceneResult> results;
  for (const int threads : {1, 2}) {
    EvaluatorOptions options;
    options.threads = threads;
    Evaluator evaluator(options);
    results.push_back(evaluator.evaluate(s));
  }
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(*results[0].probes[p].fluid.discrete, *results[1].probes[p].fluid.discrete);
    EXPECT_GT(results[0].probes[p].cost.particles, 0);
  }
}

// --- refusals ---------------------------------------------------------------------------------

TEST(MeshWall, WhatAMeshSceneCannotBeIsRefusedByItsKey) {
  const Scene good = mesh_scene(kCube, {{1, 1, 1}});
  EXPECT_NO_THROW(validate(good));
  Scene s = good;
  s.dimension = 2;
  s.probes = PointProbes{{{1, 1, 0}}};
  EXPECT_EQ(thrown_key([&] { validate(s); }), "wall.type");
  s = good;
  s.probes = NormalProbes{{0.5}};
  EXPECT_EQ(thrown_key([&] { validate(s); }), "probes");
  s = good;
  s.faces.points_per_face = 5;
  EXPECT_EQ(thrown_key([&] { validate(s); }), "faces.points_per_face");
  s = good;
  s.faces.offset = 0.5;
  EXPECT_EQ(thrown_key([&] { validate(s); }), "faces.offset");
  s = good;
  s.probes = PointProbes{{{5, 1, 1}}};
  EXPECT_EQ(thrown_key([&] { validate(s); }), "probes.points[0]");
  s = good;
  std::get<MeshSpec>(s.wall).triangles[3] = {4, 4, 7};
  EXPECT_EQ(thrown_key([&] { validate(s); }), "wall.triangles[3]");
  s = good;
  std::get<MeshSpec>(s.wall).vertices[6].x() = std::nan("");
  EXPECT_EQ(thrown_key([&] { validate(s); }), "wall.vertices[6]");
  s = good;
  std::get<MeshSpec>(s.wall).triangles.pop_back();
  EXPECT_NE(thrown_key([&] { validate(s); }).find("wall.triangles"), std::string::npos);
  // Faces so fine that the longest triangle alone would need more than 4096^2 of them.
  s = good;
  s.faces.R_over_dl = 1e4;
  EXPECT_EQ(thrown_key([&] { validate(s); }), "faces.R_over_dl");
}

}  // namespace
}  // namespace sphbim::test
