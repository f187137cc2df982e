// Polygon walls, probes anywhere, a reported direction, the divergence: the polygon geometry of
// the one pipeline. Checked against the plane geometry (the plane evaluated as a polygon, and a
// polygon lying along the plane), the closed-form gamma of polygon_wall_factor, the identities
// every wall obeys (constant-field cancellation, F + B = the smoothed gradient, affine
// exactness), invariance under rotation and translation, and the observed orders of E_dx and
// E_dl at corners.
#include "geometry/polygon_geometry.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "geometry/lattice.hpp"
#include "numerics/disorder.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/orders.hpp"
#include "sphbim/verification/results.hpp"
#include "sphbim/verification/scenes.hpp"

namespace sphbim::test {
namespace {

using verification::to_string;

using verification::error_value;

using verification::cylinder;
using verification::point_probes;
using verification::polygon_scene;
using verification::quadrant;
using verification::step;
using verification::wedge;

constexpr double kPiTest = 3.141592653589793238462643383279502884;

Gradient& gradient(Scene& s) {
  return std::get<Gradient>(s.quantity);
}
const Field& field_of(const Scene& s) {
  return std::get<Gradient>(s.quantity).field;
}
std::vector<Vec3>& probe_points(Scene& s) {
  return std::get<PointProbes>(s.probes).points;
}

/// An evaluator that takes a 2D plane through the polygon geometry (the plane as one segment
/// and two rays).
Evaluator plane_as_polygon() {
  EvaluatorOptions options;
  options.plane_as_polygon = true;
  return Evaluator(options);
}

// ---- the plane as a polygon equals the plane -------------------------------------------------

struct PlaneCase {
  KernelType kernel;
  Field field;
  Operator op;
  double R_over_dx, R_over_dl, face_offset;
  int points_per_face;
};

TEST(GeneralWall, ThePlaneThroughTheGeneralPathEqualsThePlanarPath) {
  const std::vector<PlaneCase> cases = {
      {KernelType::wendland_c2, AffineField{}, Operator::plain, 4, 4, 0, 1},
      {KernelType::wendland_c2, QuadraticField{0.3, Vec3Param(1, -0.5, 0), Mat3Param::Identity()},
       Operator::difference, 7.3, 2.5, 0.25, 1},
      {KernelType::wendland_c4, SineField{1.0, Vec3Param(2.0, 1.0, 0), 0.3}, Operator::symmetric,
       10, 3, 0.5, 2},
      {KernelType::wendland_c6, ExponentialField{1.0, Vec3Param(-3.0, 0.5, 0)}, Operator::plain, 5,
       1.5, 0, 3},
  };
  Evaluator general = plane_as_polygon();
  for (const PlaneCase& c : cases) {
    for (const double d : {0.0, 0.1, 0.5, 0.93}) {
      Scene planar;
      planar.kernel.type = c.kernel;
      planar.kernel.R = 1.7;
      planar.quantity = Gradient{c.field};
      planar.op = c.op;
      planar.particles.R_over_dx = c.R_over_dx;
      planar.faces = {c.R_over_dl, c.face_offset, c.points_per_face};
      planar.probes = NormalProbes{{d}};
      // The polygon geometry of the plane, the probe given as a point.
      Scene as_points = planar;
      as_points.probes = point_probes({Vec2(d * planar.kernel.R, 0.0)});
      const ProbeResult a = evaluate(planar).probes.at(0);
      const ProbeResult b = general.evaluate(as_points).probes.at(0);
      const std::string what = std::string(to_string(c.kernel)) + " d/R " + std::to_string(d);
      EXPECT_NEAR(b.gamma, a.gamma, 1e-15) << what;
      EXPECT_NEAR(b.d_over_R, d, 1e-15) << what;
      // Every geometry hands the sums the sites and face points strictly inside the fluid and
      // the support: both count the same.
      EXPECT_EQ(b.cost.particles, a.cost.particles) << what;
      EXPECT_EQ(b.cost.faces, a.cost.faces) << what;
      ASSERT_TRUE(a.fluid.exact && a.boundary.exact && a.fluid.discrete && a.boundary.discrete);
      ASSERT_TRUE(b.fluid.exact && b.boundary.exact && b.fluid.discrete && b.boundary.discrete);
      const double scale = std::abs(*a.fluid.exact) + std::abs(*a.boundary.exact) + 1e-300;
      EXPECT_LE(std::abs(*b.fluid.discrete - *a.fluid.discrete), 1e-13 * scale) << what;
      EXPECT_LE(std::abs(*b.boundary.discrete - *a.boundary.discrete), 1e-13 * scale) << what;
      EXPECT_LE(std::abs(*b.fluid.exact - *a.fluid.exact), 1e-10 * scale) << what;
      EXPECT_LE(std::abs(*b.boundary.exact - *a.boundary.exact), 1e-10 * scale) << what;
      EXPECT_LE(std::abs(error_value(b.E_smooth) - error_value(a.E_smooth)), 1e-10 * scale) << what;
      for (const ProbeResult* p : {&a, &b}) {
        ASSERT_TRUE(p->vectors.has_value() && p->vectors->fluid.discrete.has_value());
        EXPECT_EQ(p->vectors->fluid.discrete->x(), *p->fluid.discrete) << what;
      }
    }
  }
}

TEST(GeneralWall, APolygonAlongThePlaneEqualsThePlaneWithFacesBetweenLatticeLines) {
  // Vertices on face boundaries 3 dl either side of the probe line: the segment's six faces and
  // the rays' faces are the plane's faces of offset 1/2.
  Scene planar;
  planar.particles.R_over_dx = 6;
  planar.faces = {4, 0.5, 2};
  planar.quantity = Gradient{QuadraticField{1.0, Vec3Param(0.5, 0.2, 0), Mat3Param::Identity()}};
  planar.probes = NormalProbes{{0.3}};
  const double dl = 1.0 / 4;
  Scene polygon = polygon_scene({Vec2(0, 3 * dl), Vec2(0, -3 * dl)}, {Vec2(0.3, 0)});
  polygon.particles = planar.particles;
  polygon.faces = {4, 0.0, 2};
  polygon.quantity = planar.quantity;
  const ProbeResult a = evaluate(planar).probes.at(0);
  const ProbeResult b = evaluate(polygon).probes.at(0);
  EXPECT_NEAR(b.gamma, a.gamma, 1e-14);  // the per-segment closed form against the plane's
  EXPECT_EQ(b.cost.faces, a.cost.faces);
  EXPECT_EQ(b.cost.particles, a.cost.particles);
  EXPECT_NEAR(b.boundary.discrete.value(), a.boundary.discrete.value(), 1e-13);
  EXPECT_NEAR(b.fluid.discrete.value(), a.fluid.discrete.value(), 1e-13);
  EXPECT_NEAR(b.fluid.exact.value(), a.fluid.exact.value(), 1e-10);
  EXPECT_NEAR(b.boundary.exact.value(), a.boundary.exact.value(), 1e-10);
}

// ---- gamma by quadrature against the closed form ----------------------------------------------

TEST(GeneralWall, GammaByQuadratureMatchesThePerSegmentClosedFormAtCornersAndOnTheWall) {
  const Kernel kernel = make_kernel(KernelType::wendland_c2, 1.0, 2);
  const auto& c2 = std::get<WendlandC2>(kernel);
  const std::vector<std::pair<PolygonWall, std::vector<Vec2>>> walls = {
      {PolygonWall::open(quadrant()), {Vec2(0.3, 0.2), Vec2(0, 0), Vec2(0.5, 0), Vec2(0.01, 0.7)}},
      {PolygonWall::open(wedge(10)), {Vec2(0.5, 0.03), Vec2(0.05, 0.004), Vec2(0.9, 0.0)}},
      {PolygonWall::open(step()),
       {Vec2(0.1, 0.1), Vec2(0.2, -0.3), Vec2(0, -0.3), Vec2(-0.2, 0), Vec2(0, 0), Vec2(0, -0.5)}},
      {PolygonWall::closed(cylinder(0.5, 64), FluidSide::outside),
       {Vec2(0.6, 0.1), Vec2(0.5, 0), Vec2(-0.7, -0.4)}},
  };
  for (const auto& [wall, probes] : walls) {
    for (const Vec2& x : probes) {
      const double quadrature = polygon_wall_factor_by_quadrature(wall, kernel, x).gamma;
      const double closed = polygon_wall_factor(wall, c2, x).gamma;
      EXPECT_NEAR(quadrature, closed, 1e-11) << x.transpose();
    }
  }
}

// ---- identities at corners -------------------------------------------------------------------

struct CornerCase {
  std::string name;
  Scene scene;
};

std::vector<CornerCase> corner_cases() {
  const QuadraticField quadratic{0.5, Vec3Param(1.0, -2.0, 0), Mat3Param::Identity() * 0.7};
  std::vector<CornerCase> cases = {
      {"90-degree corner", polygon_scene(quadrant(), {Vec2(0.2, 0.3), Vec2(0, 0), Vec2(0.6, 0)})},
      {"10-degree wedge", polygon_scene(wedge(10), {Vec2(0.6, 0.05), Vec2(0.2, 0.01)})},
      {"convex step",
       polygon_scene(step(), {Vec2(0.1, 0.05), Vec2(0.3, -0.4), Vec2(-0.2, 0.2), Vec2(0, 0)})},
      {"cylinder", polygon_scene(cylinder(0.5, 48), {Vec2(0.7, 0.1), Vec2(0.0, 0.55)}, true,
                                 FluidSide::outside)},
  };
  for (auto& c : cases) {
    gradient(c.scene).field = quadratic;
    c.scene.particles.R_over_dx = 8;
    c.scene.faces.R_over_dl = 8;
  }
  return cases;
}

TEST(GeneralWall, FluidPlusBoundaryEqualsTheSmoothedGradientAtCorners) {
  // Integration by parts, for any field and any wall: int phi grad W + int phi W n = int W
  // grad phi. The polar quadrature (fluid, smoothed) and the boundary integrals are computed
  // independently, so this checks both.
  for (const auto& c : corner_cases()) {
    for (const Field& field :
         {field_of(c.scene), Field(SineField{1.0, Vec3Param(3.0, -2.0, 0), 0.4})}) {
      Scene s = c.scene;
      gradient(s).field = field;
      for (const Vec3& direction : {Vec3(1, 0, 0), Vec3(0, 1, 0)}) {
        gradient(s).direction = direction;
        for (const ProbeResult& p : evaluate(s).probes) {
          const double smoothed = p.exact_gradient - error_value(p.E_smooth);
          const double F = p.fluid.exact.value(), B = p.boundary.exact.value();
          const double scale = std::abs(F) + std::abs(B);
          EXPECT_LE(std::abs(F + B - smoothed), 1e-10 * scale)
              << c.name << " at " << p.position.transpose();
        }
      }
    }
  }
}

TEST(GeneralWall, AConstantFieldCancelsAndAnAffineFieldIsSmoothedExactlyAtCorners) {
  for (auto c : corner_cases()) {
    gradient(c.scene).field = AffineField{2.0, Vec3Param::Zero()};
    for (const Vec3& direction : {Vec3(1, 0, 0), Vec3(0, 1, 0)}) {
      gradient(c.scene).direction = direction;
      for (const ProbeResult& p : evaluate(c.scene).probes) {
        ASSERT_TRUE(p.vectors && p.vectors->fluid.exact);
        const double scale = p.vectors->fluid.exact->norm();  // a component may vanish by symmetry
        EXPECT_LE(std::abs(p.fluid.exact.value() + p.boundary.exact.value()), 1e-11 * scale)
            << c.name;
      }
    }
    gradient(c.scene).field = AffineField{2.0, Vec3Param(0.7, -1.3, 0)};
    for (const Vec3& direction : {Vec3(1, 0, 0), Vec3(0.6, 0.8, 0)}) {
      gradient(c.scene).direction = direction;
      for (const ProbeResult& p : evaluate(c.scene).probes) {
        // The smoothed gradient of an affine field is grad phi gamma in closed form, so E_smooth
        // is exactly zero; the terms' sum is grad phi only if gamma is int W over the fluid.
        EXPECT_EQ(error_value(p.E_smooth), 0.0) << c.name;
        EXPECT_LE(std::abs(p.fluid.exact.value() + p.boundary.exact.value() - p.exact_gradient),
                  1e-11)
            << c.name;  // |grad phi| ~ 1.5
      }
    }
  }
}

TEST(GeneralWall, DifferenceFormOfAConstantFieldIsExactlyZero) {
  for (auto c : corner_cases()) {
    gradient(c.scene).field = AffineField{3.0, Vec3Param::Zero()};
    c.scene.op = Operator::difference;
    for (const ProbeResult& p : evaluate(c.scene).probes) {
      EXPECT_EQ(p.fluid.discrete.value(), 0.0);
      EXPECT_EQ(p.boundary.discrete.value(), 0.0);
      EXPECT_EQ(p.fluid.exact.value(), 0.0);
    }
  }
}

// ---- invariance ------------------------------------------------------------------------------

TEST(GeneralWall, RotatingTheWallFieldAndDirectionLeavesTheReferencesUnchanged) {
  const double a = 0.5236;  // 30 degrees
  Mat2 rot;
  rot << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  for (const auto& c : corner_cases()) {
    Scene s = c.scene;
    gradient(s).field = AffineField{0.5, Vec3Param(1.0, -2.0, 0)};
    Scene r = s;
    for (Vec2& v : std::get<PolygonSpec>(r.wall).vertices) v = rot * v;
    for (Vec3& x : probe_points(r)) x.head<2>() = rot * x.head<2>();
    const Vec2 g = rot * Vec2(1.0, -2.0);
    gradient(r).field = AffineField{0.5, Vec3Param(g.x(), g.y(), 0)};
    gradient(r).direction.head<2>() = rot * gradient(s).direction.head<2>();
    const auto pa = evaluate(s).probes, pb = evaluate(r).probes;
    for (std::size_t p = 0; p < pa.size(); ++p) {
      EXPECT_NEAR(pb[p].gamma, pa[p].gamma, 1e-13) << c.name;
      EXPECT_NEAR(pb[p].d_over_R, pa[p].d_over_R, 1e-13) << c.name;
      EXPECT_NEAR(pb[p].fluid.exact.value(), pa[p].fluid.exact.value(), 1e-10) << c.name;
      EXPECT_NEAR(pb[p].boundary.exact.value(), pa[p].boundary.exact.value(), 1e-10) << c.name;
    }
  }
}

TEST(GeneralWall, AProbeMovedAlongThePlaneByWholeLatticeAndFaceSpacingsGivesTheSameTerms) {
  Scene s;
  s.particles.R_over_dx = 4;
  s.faces.R_over_dl = 2;
  s.quantity = Gradient{AffineField{1.0, Vec3Param(1.0, 0.0, 0)}};
  // 0, 1, -3.5 R: 2n dx, n dl...
  s.probes = point_probes({Vec2(0.3, 0.0), Vec2(0.3, 1.0), Vec2(0.3, -3.5)});
  // The plane's own geometry and its polygon geometry.
  Evaluator plane;
  Evaluator polygon = plane_as_polygon();
  for (Evaluator* evaluator : {&plane, &polygon}) {
    const auto p = evaluator->evaluate(s).probes;
    for (std::size_t i = 1; i < p.size(); ++i) {
      EXPECT_NEAR(p[i].fluid.discrete.value(), p[0].fluid.discrete.value(), 1e-13);
      EXPECT_NEAR(p[i].boundary.discrete.value(), p[0].boundary.discrete.value(), 1e-13);
      EXPECT_NEAR(p[i].fluid.exact.value(), p[0].fluid.exact.value(), 1e-12);
      EXPECT_EQ(p[i].cost.particles, p[0].cost.particles);
      EXPECT_NEAR(p[i].position.y(), probe_points(s)[i].y(), 0.0);
    }
  }
}

TEST(GeneralWall, ASweepAtACornerComputesOneSumPerDiscretisationAndTheReferencesOnce) {
  Evaluator evaluator;
  Scene s = polygon_scene(quadrant(), {Vec2(0.25, 0.25), Vec2(0, 0)});
  for (const double r_dx : {4.0, 8.0, 16.0}) {
    for (const double r_dl : {1.0, 2.0, 4.0, 8.0}) {
      s.particles.R_over_dx = r_dx;
      s.faces.R_over_dl = r_dl;
      const ProbeResult p = evaluator.evaluate(s).probes.at(0);
      EXPECT_EQ(p.cost.fluid_reused, r_dl != 1.0);
      EXPECT_EQ(p.cost.boundary_reused, r_dx != 4.0);
    }
  }
  const WorkCounters& c = evaluator.counters();
  EXPECT_EQ(c.fluid_discrete, 3 * 2);     // 3 lattices x 2 probes
  EXPECT_EQ(c.boundary_discrete, 4 * 2);  // 4 face sets x 2 probes
  EXPECT_EQ(c.fluid_exact, 2);
  EXPECT_EQ(c.boundary_exact, 2);
  // A new wall starts afresh: nothing of the corner is reused for the wedge.
  Scene w = polygon_scene(wedge(30), {Vec2(0.25, 0.05)});
  EXPECT_FALSE(evaluator.evaluate(w).probes.at(0).cost.fluid_reused);
  EXPECT_EQ(evaluator.counters().fluid_exact, 3);
}

// ---- extreme cases ---------------------------------------------------------------------------

TEST(GeneralWall, TermsAreContinuousIntoTheTipOfAWedgeAndOntoTheWall) {
  // The references are continuous in the probe: 1e-14 R from the tip, or from the wall, must
  // give the tip's (the wall's) values, though the sectors seen from there are a round-off
  // wide.
  const double a = 10 * kPiTest / 180;
  for (const auto& [at, near] : std::vector<std::pair<Vec2, Vec2>>{
           {Vec2(0, 0), Vec2(1e-14, 0)},
           {Vec2(0, 0), Vec2(1e-14 * std::cos(a / 2), 1e-14 * std::sin(a / 2))},
           {Vec2(0.5, 0), Vec2(0.5, 1e-14)}}) {
    Scene s = polygon_scene(wedge(10), {at, near});
    gradient(s).field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
    s.particles.R_over_dx = 16;
    const auto p = evaluate(s).probes;
    const double F0 = p[0].fluid.exact.value(), B0 = p[0].boundary.exact.value();
    const double scale = std::abs(F0) + std::abs(B0);
    EXPECT_LE(std::abs(p[1].fluid.exact.value() - F0), 1e-10 * scale) << near.transpose();
    EXPECT_LE(std::abs(p[1].boundary.exact.value() - B0), 1e-10 * scale);
    EXPECT_LE(std::abs(error_value(p[1].E_smooth) - error_value(p[0].E_smooth)), 1e-10 * scale);
    EXPECT_NEAR(p[1].gamma, p[0].gamma, 1e-12);
  }
}

TEST(GeneralWall, StiffFieldsAtACornerKeepTheIntegrationByPartsIdentity) {
  // A boundary layer exp(-x / lambda), lambda = R / 1000, across the corner, and sin(100 x): the
  // references resolve what the lattice cannot. F + B = smoothed holds to 1e-10 of the terms.
  for (const Field& field : {Field(ExponentialField{1.0, Vec3Param(-1000, 0, 0)}),
                             Field(SineField{1.0, Vec3Param(100, 0, 0), 0.3})}) {
    Scene s = polygon_scene(quadrant(), {Vec2(0.25, 0.25)});
    gradient(s).field = field;
    const ProbeResult p = evaluate(s).probes.at(0);
    const double smoothed = p.exact_gradient - error_value(p.E_smooth);
    const double F = p.fluid.exact.value(), B = p.boundary.exact.value();
    const double scale = std::abs(F) + std::abs(B);
    EXPECT_LE(std::abs(F + B - smoothed), 1e-10 * scale) << field_type_name(field);
    EXPECT_TRUE(std::isfinite(p.fluid.discrete.value()));
  }
}

TEST(GeneralWall, ErrorsAreScaleInvariantFrom1eMinus8To1e8) {
  for (const auto& c : corner_cases()) {
    const ProbeResult unit = evaluate(c.scene).probes.at(0);
    for (const double L : {1e-8, 1e8}) {
      Scene s = c.scene;
      s.kernel.R = L;
      for (Vec2& v : std::get<PolygonSpec>(s.wall).vertices) v *= L;
      for (Vec3& x : probe_points(s)) x *= L;
      // phi(x) = phi_1(x / L): the same field in units of R.
      const auto& q = std::get<QuadraticField>(field_of(c.scene));
      gradient(s).field = QuadraticField{q.c, q.g / L, q.H / (L * L)};
      const ProbeResult p = evaluate(s).probes.at(0);
      EXPECT_NEAR(p.gamma, unit.gamma, 1e-13) << c.name << " L " << L;
      EXPECT_EQ(p.cost.particles, unit.cost.particles) << c.name << " L " << L;
      EXPECT_NEAR(error_value(p.E_dx), error_value(unit.E_dx), 1e-9) << c.name << " L " << L;
      EXPECT_NEAR(error_value(p.E_dl), error_value(unit.E_dl), 1e-9) << c.name << " L " << L;
      EXPECT_NEAR(error_value(p.E_discr) * L, error_value(unit.E_discr), 1e-9) << c.name;
    }
  }
}

TEST(GeneralWall, OtherKernelsGetGammaByQuadratureAndStillCancelAConstant) {
  for (const KernelType k : {KernelType::wendland_c4, KernelType::wendland_c6}) {
    for (auto c : corner_cases()) {
      c.scene.kernel.type = k;
      gradient(c.scene).field = AffineField{2.0, Vec3Param(0.5, -1, 0)};
      for (const ProbeResult& p : evaluate(c.scene).probes) {
        EXPECT_GT(p.gamma, 0.0);
        // An affine field's smoothed gradient is grad phi gamma in closed form (E_smooth = 0):
        // gamma and int W agree when the terms add up to grad phi.
        EXPECT_EQ(error_value(p.E_smooth), 0.0) << c.name;
        EXPECT_LE(std::abs(p.fluid.exact.value() + p.boundary.exact.value() - p.exact_gradient),
                  1e-11)
            << c.name;
      }
    }
  }
}

TEST(GeneralWall, RefusesPositionsSoFarThatTheirRoundOffReachesTheSupport) {
  Scene s;
  s.probes = point_probes({Vec2(0.5, 2e8)});
  EXPECT_THROW(validate(s), InvalidScene);
  Scene p = polygon_scene({Vec2(0, 1e9), Vec2(0, 0), Vec2(5, 0)}, {Vec2(0.2, 0.2)});
  try {
    validate(p);
    ADD_FAILURE() << "a vertex at 1e9 R was accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "wall.vertices[0]");
  }
}

// ---- disorder ------------------------------------------------------------------------------

TEST(GeneralWall, DisorderOnThePlaneThroughTheGeneralPathIsThePlanarPathsRealization) {
  // The plane's geometry and its polygon geometry give the same sites, the same counter-based
  // draws and the same redraw into the fluid: each realization's sum agrees up to the order of
  // summation, so the statistics do too.
  Scene planar;
  planar.particles.R_over_dx = 6;
  planar.particles.disorder = {0.05, SigmaRelativeTo::R, 42, 20};
  gradient(planar).field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
  planar.probes = NormalProbes{{0.0, 0.3}};
  Scene as_points = planar;
  as_points.probes = point_probes({Vec2(0.0, 0.0), Vec2(0.3, 0.0)});
  Evaluator general = plane_as_polygon();
  const auto a = evaluate(planar).probes, b = general.evaluate(as_points).probes;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_TRUE(a[p].E_dx && b[p].E_dx && a[p].E_discr && b[p].E_discr);
    ASSERT_TRUE(a[p].E_dx->stats && b[p].E_dx->stats);
    ASSERT_TRUE(a[p].E_discr->stats && b[p].E_discr->stats);
    EXPECT_EQ(b[p].cost.realizations, 20);
    EXPECT_NEAR(b[p].fluid.discrete.value(), a[p].fluid.discrete.value(),
                1e-13 * std::abs(a[p].fluid.exact.value()));
    EXPECT_NEAR(b[p].E_dx->stats->mean, a[p].E_dx->stats->mean, 1e-11);
    EXPECT_NEAR(b[p].E_dx->stats->std, a[p].E_dx->stats->std, 1e-11);
    EXPECT_NEAR(b[p].E_discr->stats->max, a[p].E_discr->stats->max, 1e-11);
    EXPECT_EQ(b[p].cost.particles, a[p].cost.particles);
  }
}

TEST(GeneralWall, DisorderAtACornerKeepsEveryParticleInTheFluidAndIsReproducible) {
  // R = 1: the wall and the lattice are in units of R as the geometry wants them.
  const PolygonWall wall = PolygonWall::open(quadrant());
  const detail::PolygonGeometry geometry(wall);
  const detail::Lattice lattice{0.125, Vec3(0.5, 0.5, 0), 2};
  const Vec3 x(0.05, 0.05, 0.0);
  std::vector<detail::SiteRun> runs;
  const detail::Ball reach{x, 1.4};
  geometry.site_runs(lattice, {&reach, 1}, runs);
  std::vector<Vec3> sites;
  std::vector<std::array<std::int64_t, 2>> indices;
  for (const detail::SiteRun& run : runs) {
    for (std::int64_t n = 0; n < run.count; ++n) {
      const std::int64_t k = run.first + n;
      sites.emplace_back(lattice.coordinate(0, run.i), lattice.coordinate(1, k), 0.0);
      indices.push_back({run.i, k});
    }
  }
  ASSERT_GT(sites.size(), 100u);
  const detail::DisorderDraw draw{0.1, 7, 3};  // sigma 0.8 dx: many draws cross a wall
  int moved = 0;
  for (std::size_t j = 0; j < sites.size(); ++j) {
    const auto [i, k] = indices[j];
    const Vec3 particle = detail::displaced(geometry, lattice, draw, i, k, 0, sites[j]);
    const Vec3 again = detail::displaced(geometry, lattice, draw, i, k, 0, sites[j]);
    EXPECT_TRUE(wall.contains(particle.head<2>())) << particle.transpose();
    EXPECT_EQ(particle.z(), 0.0);
    EXPECT_EQ(particle, again);  // bitwise: keyed by (seed, realization, i, k)
    moved += particle != sites[j] ? 1 : 0;
  }
  EXPECT_EQ(moved, static_cast<int>(sites.size()));
  // A realization is the same whichever probes asked for it; another seed is another one.
  Scene s = polygon_scene(quadrant(), {Vec2(0.25, 0.25)});
  s.particles.disorder = {0.05, SigmaRelativeTo::R, 9, 5};
  Scene two = s;
  two.probes = point_probes({Vec2(0.6, 0.2), Vec2(0.25, 0.25)});
  EXPECT_EQ(evaluate(s).probes[0].fluid.discrete.value(),
            evaluate(two).probes[1].fluid.discrete.value());
  Scene other = s;
  other.particles.disorder.seed = 10;
  EXPECT_NE(evaluate(s).probes[0].fluid.discrete.value(),
            evaluate(other).probes[0].fluid.discrete.value());
}

TEST(GeneralWall, VanishingDisorderAtACornerTendsToTheOrderedLattice) {
  Scene ordered = polygon_scene(quadrant(), {Vec2(0.25, 0.25), Vec2(0.0, 0.0)});
  gradient(ordered).field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
  ordered.particles.R_over_dx = 8;
  ordered.particles.offset = Vec3(0.5, 0.5, 0);
  Scene tiny = ordered;
  tiny.particles.disorder = {1e-9, SigmaRelativeTo::dx, 1, 3};
  const auto a = evaluate(ordered).probes, b = evaluate(tiny).probes;
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_NEAR(b[p].fluid.discrete.value(), a[p].fluid.discrete.value(),
                1e-7 * std::abs(a[p].fluid.exact.value()));
    EXPECT_EQ(b[p].cost.particles, a[p].cost.particles);
    ASSERT_TRUE(b[p].E_dx && b[p].E_dx->stats);
    EXPECT_LT(b[p].E_dx->stats->std, 1e-7);
  }
}

// ---- the divergence --------------------------------------------------------------------------

TEST(GeneralWall, TheDivergenceIsTheSumOfTheComponentsGradients) {
  for (const auto& c : corner_cases()) {
    const VectorField u{QuadraticField{0.1, Vec3Param(1, 2, 0), Mat3Param::Identity()},
                        SineField{1.0, Vec3Param(1.5, -1, 0), 0.2}};
    Scene div = c.scene;
    div.quantity = Divergence{u};
    Scene gx = c.scene, gy = c.scene;
    gradient(gx).field = u.x;
    gradient(gy).field = u.y;
    gradient(gy).direction = Vec3(0, 1, 0);
    const auto d = evaluate(div).probes, a = evaluate(gx).probes, b = evaluate(gy).probes;
    for (std::size_t p = 0; p < d.size(); ++p) {
      EXPECT_FALSE(d[p].vectors.has_value());
      EXPECT_NEAR(d[p].exact_gradient, a[p].exact_gradient + b[p].exact_gradient, 1e-14);
      const Term &dF = d[p].fluid, &aF = a[p].fluid, &bF = b[p].fluid;
      const Term &dB = d[p].boundary, &aB = a[p].boundary, &bB = b[p].boundary;
      EXPECT_NEAR(dF.exact.value(), aF.exact.value() + bF.exact.value(), 1e-14);
      EXPECT_NEAR(dF.discrete.value(), aF.discrete.value() + bF.discrete.value(), 1e-14);
      EXPECT_NEAR(dB.exact.value(), aB.exact.value() + bB.exact.value(), 1e-14);
      EXPECT_NEAR(dB.discrete.value(), aB.discrete.value() + bB.discrete.value(), 1e-14);
      EXPECT_NEAR(error_value(d[p].E_smooth),
                  error_value(a[p].E_smooth) + error_value(b[p].E_smooth), 1e-13);
    }
  }
}

TEST(GeneralWall, TheDivergenceOfARigidShiftOnThePlaneIsTheGradientOfItsNormalComponent) {
  // u = (phi, 0) has div u = d phi / dx: the plane's gradient along e_x, term by term, whether
  // the divergence is evaluated on the plane's geometry or on its polygon geometry.
  Scene planar;
  gradient(planar).field = QuadraticField{0.2, Vec3Param(1, 0.3, 0), Mat3Param::Identity()};
  planar.probes = NormalProbes{{0.0, 0.4, 0.8}};
  planar.particles.R_over_dx = 5;
  planar.faces.R_over_dl = 3;
  Scene div = planar;
  div.quantity = Divergence{VectorField{field_of(planar), AffineField{0.0, Vec3Param::Zero()}}};
  Evaluator plane;
  Evaluator polygon = plane_as_polygon();
  const auto a = evaluate(planar).probes;
  for (Evaluator* evaluator : {&plane, &polygon}) {
    const auto b = evaluator->evaluate(div).probes;
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t p = 0; p < a.size(); ++p) {
      EXPECT_NEAR(b[p].fluid.discrete.value(), a[p].fluid.discrete.value(), 1e-13);
      EXPECT_NEAR(b[p].boundary.discrete.value(), a[p].boundary.discrete.value(), 1e-13);
      EXPECT_NEAR(b[p].fluid.exact.value(), a[p].fluid.exact.value(), 1e-10);
      EXPECT_NEAR(error_value(b[p].E_dx), error_value(a[p].E_dx), 1e-9);
    }
  }
}

// ---- convergence at corners ------------------------------------------------------------------

ObservedOrders order_of(const Scene& base, const std::vector<double>& refinements, bool fluid) {
  std::vector<double> errors;
  for (const double r : refinements) {
    Scene s = base;
    s.particles.R_over_dx = r;
    s.faces.R_over_dl = r;
    const ProbeResult p = evaluate(s).probes.at(0);
    errors.push_back(error_value(fluid ? p.E_dx : p.E_dl));
  }
  return observed_orders(refinements, errors);
}

TEST(GeneralWall, AtCornersTheFacesConvergeAtSecondOrderNotTheFourthOfThePlane) {
  // On the plane the face sum of a smooth integrand vanishing at the support edge converges at
  // order 4 (Table I's premise). A segment ending at a vertex inside the support cuts the
  // integrand where it does not vanish: the midpoint rule's O(dl^2) comes back.
  const std::vector<double> n = {8, 16, 32, 64};
  for (const auto& wall : {quadrant(), step()}) {
    Scene s = polygon_scene(wall, {Vec2(0.25, wall == step() ? -0.25 : 0.25)});
    gradient(s).field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
    const ObservedOrders o = order_of(s, n, false);
    std::printf("[ E_dl at a corner ] %s\n", to_string(o).c_str());
    EXPECT_GT(o.fitted, 1.9) << to_string(o);
    EXPECT_LT(o.fitted, 2.1) << to_string(o);
  }
}

TEST(GeneralWall, AtCornersTheParticlesConvergeAtSecondOrderWithRowsBetweenTheWalls) {
  // Lattice rows and columns midway between the walls (offset 1/2 in both directions, walls at
  // multiples of dx): E_dx falls as dx^2, as the plane's does. A row lying on a wall is left out
  // of the fluid (its sites are not inside it), which costs an order: first order only.
  struct Case {
    const char* name;
    std::vector<Vec2> wall;
    Vec2 probe;
    Vec3 offset;
    double low, high;
  };
  const std::vector<Case> cases = {
      {"90-degree corner, rows midway", quadrant(), Vec2(0.25, 0.25), Vec3(0.5, 0.5, 0), 1.8, 2.3},
      {"270-degree corner, rows midway", step(), Vec2(0.25, -0.25), Vec3(0.5, 0.5, 0), 1.8, 2.3},
      {"90-degree corner, a row on the wall", quadrant(), Vec2(0.25, 0.25), Vec3(0.5, 0.0, 0), 0.9,
       1.2},
  };
  for (const Case& c : cases) {
    Scene s = polygon_scene(c.wall, {c.probe});
    gradient(s).field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
    s.particles.offset = c.offset;
    const ObservedOrders o = order_of(s, {8, 16, 32, 64}, true);
    std::printf("[ E_dx at a %s ] %s\n", c.name, to_string(o).c_str());
    EXPECT_GT(o.fitted, c.low) << c.name << ": " << to_string(o);
    EXPECT_LT(o.fitted, c.high) << c.name << ": " << to_string(o);
  }
}

// ---- refusals --------------------------------------------------------------------------------

TEST(GeneralWall, RefusesProbesOutsideTheFluidAndWhatThePathDoesNotHave) {
  auto key_of = [](const Scene& s) -> std::string {
    try {
      validate(s);
    } catch (const InvalidScene& e) {
      return e.key();
    }
    return "";
  };
  EXPECT_EQ(key_of(polygon_scene(quadrant(), {Vec2(0.2, 0.2), Vec2(-0.1, 0.3)})),
            "probes.points[1]");
  EXPECT_EQ(key_of(polygon_scene(quadrant(), {})), "probes.points");
  Scene s = polygon_scene(quadrant(), {Vec2(0.2, 0.2)});
  s.probes = NormalProbes{};  // a polygon has no single normal line
  EXPECT_EQ(key_of(s), "probes");
  s = polygon_scene(quadrant(), {Vec2(0.2, 0.2)});
  s.faces.offset = 0.5;
  EXPECT_EQ(key_of(s), "faces.offset");
  s = polygon_scene(quadrant(), {Vec2(0.2, 0.2)});
  s.particles.disorder.sigma = 1.5;  // above R
  EXPECT_EQ(key_of(s), "particles.disorder.sigma");
  s.particles.disorder.sigma = 0.1;
  s.particles.disorder.realizations = 0;
  EXPECT_EQ(key_of(s), "particles.disorder.realizations");
  s = polygon_scene({Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), Vec2(1, 1)}, {Vec2(0.5, 0.2)}, true);
  EXPECT_EQ(key_of(s).substr(0, 4), "wall");
  s = polygon_scene(cylinder(0.5, 16), {Vec2(0.9, 0)}, true, FluidSide::inside);
  EXPECT_EQ(key_of(s).substr(0, 4), "wall");  // clockwise vertices with the fluid inside
  Scene plane;
  gradient(plane).direction = Vec3(2, 0, 0);
  EXPECT_EQ(key_of(plane), "probes.direction");
  plane = Scene{};
  plane.dimension = 3;
  plane.probes = point_probes({Vec2(0.5, 0), Vec2(-0.5, 0)});  // points on the 3D plane too
  EXPECT_EQ(key_of(plane), "probes.points[1]");
  plane = Scene{};
  plane.probes = point_probes({Vec2(0.5, std::nan(""))});
  EXPECT_EQ(key_of(plane), "probes.points[0]");
}

}  // namespace
}  // namespace sphbim::test
