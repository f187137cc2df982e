// The general 2D path: polygon walls, probes anywhere, a reported direction, the divergence.
// Checked against the planar path (the plane as a polygon, a probe on its normal line), the
// closed-form gamma of polygon_wall_factor, the identities every wall obeys (constant-field
// cancellation, F + B = the smoothed gradient, affine exactness), invariance under rotation
// and translation, and the observed orders of E_dx and E_dl at corners.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "general_wall.hpp"
#include "orders.hpp"
#include "sphbim/sphbim.hpp"

namespace sphbim::test {
namespace {

constexpr double kPiTest = 3.141592653589793238462643383279502884;

double value_of(const ErrorValue& e) {
  EXPECT_TRUE(e.value.has_value());
  return e.value.value_or(std::nan(""));
}


Scene polygon_scene(std::vector<Vec2> vertices, std::vector<Vec2> probes, bool closed = false,
                    FluidSide fluid = FluidSide::inside) {
  Scene s;
  s.wall = WallType::polygon;
  s.polygon = {std::move(vertices), closed, fluid};
  s.probe_points = std::move(probes);
  return s;
}

/// The fluid quadrant x > 0, y > 0 as an open wall (corner at the origin).
std::vector<Vec2> quadrant() {
  return {Vec2(0, 5), Vec2(0, 0), Vec2(5, 0)};
}
/// A wedge of opening `degrees` between the x axis and the ray at that angle.
std::vector<Vec2> wedge(double degrees) {
  const double a = degrees * kPiTest / 180;
  return {Vec2(5 * std::cos(a), 5 * std::sin(a)), Vec2(0, 0), Vec2(5, 0)};
}
/// A convex step: the floor y = 0 for x < 0, a riser to y = -R/2, then the floor y = -R/2
/// (fluid above): the fluid turns a 270-degree corner at the origin, a 90-degree one below.
std::vector<Vec2> step() {
  return {Vec2(-5, 0), Vec2(0, 0), Vec2(0, -0.5), Vec2(5, -0.5)};
}
/// A cylinder of radius a as an N-gon, the fluid outside (clockwise vertices).
std::vector<Vec2> cylinder(double a, int n) {
  std::vector<Vec2> v;
  for (int i = 0; i < n; ++i) {
    const double t = -2 * kPiTest * i / n;
    v.emplace_back(a * std::cos(t), a * std::sin(t));
  }
  return v;
}

// ---- the plane through the general path equals the planar path ----------------------------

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
      {KernelType::wendland_c4, SineField{1.0, Vec3Param(2.0, 1.0, 0), 0.3}, Operator::symmetric, 10,
       3, 0.5, 2},
      {KernelType::wendland_c6, ExponentialField{1.0, Vec3Param(-3.0, 0.5, 0)}, Operator::plain, 5,
       1.5, 0, 3},
  };
  for (const PlaneCase& c : cases) {
    for (const double d : {0.0, 0.1, 0.5, 0.93}) {
      Scene planar;
      planar.kernel.type = c.kernel;
      planar.kernel.R = 1.7;
      planar.field = c.field;
      planar.op = c.op;
      planar.particles.R_over_dx = c.R_over_dx;
      planar.faces = {c.R_over_dl, c.face_offset, c.points_per_face};
      planar.probes_d_over_R = {d};
      Scene general = planar;
      general.probe_points = {Vec2(d * planar.kernel.R, 0.0)};
      const ProbeResult a = evaluate(planar).probes.at(0);
      const ProbeResult b = evaluate(general).probes.at(0);
      const std::string what = std::string(to_string(c.kernel)) + " d/R " + std::to_string(d);
      EXPECT_NEAR(b.gamma, a.gamma, 1e-15) << what;
      EXPECT_NEAR(b.d_over_R, d, 1e-15) << what;
      // The planar path also counts the sites and face points exactly on the support circle,
      // where W and its gradient vanish; the general path counts |y - x| < R only.
      EXPECT_LE(a.cost.particles - b.cost.particles, 2) << what;
      EXPECT_GE(a.cost.particles - b.cost.particles, 0) << what;
      EXPECT_LE(std::abs(a.cost.faces - b.cost.faces), 1) << what;
      const double scale = std::abs(a.fluid.exact) + std::abs(a.boundary.exact) + 1e-300;
      EXPECT_LE(std::abs(b.fluid.discrete - a.fluid.discrete), 1e-13 * scale) << what;
      EXPECT_LE(std::abs(b.boundary.discrete - a.boundary.discrete), 1e-13 * scale) << what;
      EXPECT_LE(std::abs(b.fluid.exact - a.fluid.exact), 1e-10 * scale) << what;
      EXPECT_LE(std::abs(b.boundary.exact - a.boundary.exact), 1e-10 * scale) << what;
      EXPECT_LE(std::abs(value_of(b.E_smooth) - value_of(a.E_smooth)), 1e-10 * scale) << what;
      ASSERT_TRUE(b.vectors.has_value());
      EXPECT_EQ(b.vectors->fluid_discrete.x(), b.fluid.discrete) << what;
    }
  }
}

TEST(GeneralWall, APolygonAlongThePlaneEqualsThePlaneWithFacesBetweenLatticeLines) {
  // Vertices on face boundaries 3 dl either side of the probe line: the segment's six faces and
  // the rays' faces are the plane's faces of offset 1/2.
  Scene planar;
  planar.particles.R_over_dx = 6;
  planar.faces = {4, 0.5, 2};
  planar.field = QuadraticField{1.0, Vec3Param(0.5, 0.2, 0), Mat3Param::Identity()};
  planar.probes_d_over_R = {0.3};
  const double dl = 1.0 / 4;
  Scene polygon = polygon_scene({Vec2(0, 3 * dl), Vec2(0, -3 * dl)}, {Vec2(0.3, 0)});
  polygon.particles = planar.particles;
  polygon.faces = {4, 0.0, 2};
  polygon.field = planar.field;
  const ProbeResult a = evaluate(planar).probes.at(0);
  const ProbeResult b = evaluate(polygon).probes.at(0);
  EXPECT_NEAR(b.gamma, a.gamma, 1e-14);  // the per-segment closed form against the plane's
  EXPECT_EQ(b.cost.faces, a.cost.faces);
  EXPECT_NEAR(b.boundary.discrete, a.boundary.discrete, 1e-13);
  EXPECT_NEAR(b.fluid.discrete, a.fluid.discrete, 1e-13);
  EXPECT_NEAR(b.fluid.exact, a.fluid.exact, 1e-10);
  EXPECT_NEAR(b.boundary.exact, a.boundary.exact, 1e-10);
}

// ---- gamma by quadrature against the closed form ----------------------------------------------

TEST(GeneralWall, GammaByQuadratureMatchesThePerSegmentClosedFormAtCornersAndOnTheWall) {
  const Kernel kernel = make_kernel(KernelType::wendland_c2, 1.0, 2);
  const auto& c2 = std::get<WendlandC2>(kernel);
  const std::vector<std::pair<PolygonWall, std::vector<Vec2>>> walls = {
      {PolygonWall::open(quadrant()), {Vec2(0.3, 0.2), Vec2(0, 0), Vec2(0.5, 0), Vec2(0.01, 0.7)}},
      {PolygonWall::open(wedge(10)), {Vec2(0.5, 0.03), Vec2(0.05, 0.004), Vec2(0.9, 0.0)}},
      {PolygonWall::open(step()), {Vec2(0.1, 0.1), Vec2(0.2, -0.3), Vec2(0, -0.3), Vec2(-0.2, 0),
                                   Vec2(0, 0), Vec2(0, -0.5)}},
      {PolygonWall::closed(cylinder(0.5, 64), FluidSide::outside),
       {Vec2(0.6, 0.1), Vec2(0.5, 0), Vec2(-0.7, -0.4)}},
  };
  std::vector<detail::PieceInSupport> near;
  for (const auto& [wall, probes] : walls) {
    for (const Vec2& x : probes) {
      detail::pieces_in_support(wall, x, 1.0, near);
      const double quadrature = detail::gamma_by_quadrature(kernel, wall, near, x);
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
      {"convex step", polygon_scene(step(), {Vec2(0.1, 0.05), Vec2(0.3, -0.4), Vec2(-0.2, 0.2),
                                             Vec2(0, 0)})},
      {"cylinder", polygon_scene(cylinder(0.5, 48), {Vec2(0.7, 0.1), Vec2(0.0, 0.55)}, true,
                                 FluidSide::outside)},
  };
  for (auto& c : cases) {
    c.scene.field = quadratic;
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
         {Field(c.scene.field), Field(SineField{1.0, Vec3Param(3.0, -2.0, 0), 0.4})}) {
      Scene s = c.scene;
      s.field = field;
      for (const Vec2& direction : {Vec2(1, 0), Vec2(0, 1)}) {
        s.direction = direction;
        for (const ProbeResult& p : evaluate(s).probes) {
          const double smoothed = p.exact_gradient - value_of(p.E_smooth);
          const double scale = std::abs(p.fluid.exact) + std::abs(p.boundary.exact);
          EXPECT_LE(std::abs(p.fluid.exact + p.boundary.exact - smoothed), 1e-10 * scale)
              << c.name << " at " << p.position.transpose();
        }
      }
    }
  }
}

TEST(GeneralWall, AConstantFieldCancelsAndAnAffineFieldIsSmoothedExactlyAtCorners) {
  for (auto c : corner_cases()) {
    c.scene.field = AffineField{2.0, Vec3Param::Zero()};
    for (const Vec2& direction : {Vec2(1, 0), Vec2(0, 1)}) {
      c.scene.direction = direction;
      for (const ProbeResult& p : evaluate(c.scene).probes) {
        const double scale = p.vectors->fluid_exact.norm();  // a component may vanish by symmetry
        EXPECT_LE(std::abs(p.fluid.exact + p.boundary.exact), 1e-11 * scale) << c.name;
      }
    }
    c.scene.field = AffineField{2.0, Vec3Param(0.7, -1.3, 0)};
    for (const Vec2& direction : {Vec2(1, 0), Vec2(0.6, 0.8)}) {
      c.scene.direction = direction;
      for (const ProbeResult& p : evaluate(c.scene).probes)
        EXPECT_LE(std::abs(value_of(p.E_smooth)), 1e-11) << c.name;  // |grad phi| ~ 1.5
    }
  }
}

TEST(GeneralWall, DifferenceFormOfAConstantFieldIsExactlyZero) {
  for (auto c : corner_cases()) {
    c.scene.field = AffineField{3.0, Vec3Param::Zero()};
    c.scene.op = Operator::difference;
    for (const ProbeResult& p : evaluate(c.scene).probes) {
      EXPECT_EQ(p.fluid.discrete, 0.0);
      EXPECT_EQ(p.boundary.discrete, 0.0);
      EXPECT_EQ(p.fluid.exact, 0.0);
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
    s.field = AffineField{0.5, Vec3Param(1.0, -2.0, 0)};
    Scene r = s;
    for (Vec2& v : r.polygon.vertices) v = rot * v;
    for (Vec2& x : r.probe_points) x = rot * x;
    const Vec2 g = rot * Vec2(1.0, -2.0);
    r.field = AffineField{0.5, Vec3Param(g.x(), g.y(), 0)};
    r.direction = rot * s.direction;
    const auto pa = evaluate(s).probes, pb = evaluate(r).probes;
    for (std::size_t p = 0; p < pa.size(); ++p) {
      EXPECT_NEAR(pb[p].gamma, pa[p].gamma, 1e-13) << c.name;
      EXPECT_NEAR(pb[p].d_over_R, pa[p].d_over_R, 1e-13) << c.name;
      EXPECT_NEAR(pb[p].fluid.exact, pa[p].fluid.exact, 1e-10) << c.name;
      EXPECT_NEAR(pb[p].boundary.exact, pa[p].boundary.exact, 1e-10) << c.name;
    }
  }
}

TEST(GeneralWall, AProbeMovedAlongThePlaneByWholeLatticeAndFaceSpacingsGivesTheSameTerms) {
  Scene s;
  s.particles.R_over_dx = 4;
  s.faces.R_over_dl = 2;
  s.field = AffineField{1.0, Vec3Param(1.0, 0.0, 0)};
  s.probe_points = {Vec2(0.3, 0.0), Vec2(0.3, 1.0), Vec2(0.3, -3.5)};  // 0, 1, -3.5 R: 2n dx, n dl... 
  const auto p = evaluate(s).probes;
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_NEAR(p[i].fluid.discrete, p[0].fluid.discrete, 1e-13);
    EXPECT_NEAR(p[i].boundary.discrete, p[0].boundary.discrete, 1e-13);
    EXPECT_NEAR(p[i].fluid.exact, p[0].fluid.exact, 1e-12);
    EXPECT_EQ(p[i].cost.particles, p[0].cost.particles);
    EXPECT_NEAR(p[i].position.y(), s.probe_points[i].y(), 0.0);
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
    s.field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
    s.particles.R_over_dx = 16;
    const auto p = evaluate(s).probes;
    const double scale = std::abs(p[0].fluid.exact) + std::abs(p[0].boundary.exact);
    EXPECT_LE(std::abs(p[1].fluid.exact - p[0].fluid.exact), 1e-10 * scale) << near.transpose();
    EXPECT_LE(std::abs(p[1].boundary.exact - p[0].boundary.exact), 1e-10 * scale);
    EXPECT_LE(std::abs(value_of(p[1].E_smooth) - value_of(p[0].E_smooth)), 1e-10 * scale);
    EXPECT_NEAR(p[1].gamma, p[0].gamma, 1e-12);
  }
}

TEST(GeneralWall, StiffFieldsAtACornerKeepTheIntegrationByPartsIdentity) {
  // A boundary layer exp(-x / lambda), lambda = R / 1000, across the corner, and sin(100 x): the
  // references resolve what the lattice cannot. F + B = smoothed holds to 1e-10 of the terms.
  for (const Field& field : {Field(ExponentialField{1.0, Vec3Param(-1000, 0, 0)}),
                             Field(SineField{1.0, Vec3Param(100, 0, 0), 0.3})}) {
    Scene s = polygon_scene(quadrant(), {Vec2(0.25, 0.25)});
    s.field = field;
    const ProbeResult p = evaluate(s).probes.at(0);
    const double smoothed = p.exact_gradient - value_of(p.E_smooth);
    const double scale = std::abs(p.fluid.exact) + std::abs(p.boundary.exact);
    EXPECT_LE(std::abs(p.fluid.exact + p.boundary.exact - smoothed), 1e-10 * scale)
        << field_type_name(field);
    EXPECT_TRUE(std::isfinite(p.fluid.discrete));
  }
}

TEST(GeneralWall, ErrorsAreScaleInvariantFrom1eMinus8To1e8) {
  for (const auto& c : corner_cases()) {
    const ProbeResult unit = evaluate(c.scene).probes.at(0);
    for (const double L : {1e-8, 1e8}) {
      Scene s = c.scene;
      s.kernel.R = L;
      for (Vec2& v : s.polygon.vertices) v *= L;
      for (Vec2& x : s.probe_points) x *= L;
      // phi(x) = phi_1(x / L): the same field in units of R.
      const auto& q = std::get<QuadraticField>(c.scene.field);
      s.field = QuadraticField{q.c, q.g / L, q.H / (L * L)};
      const ProbeResult p = evaluate(s).probes.at(0);
      EXPECT_NEAR(p.gamma, unit.gamma, 1e-13) << c.name << " L " << L;
      EXPECT_EQ(p.cost.particles, unit.cost.particles) << c.name << " L " << L;
      EXPECT_NEAR(value_of(p.E_dx), value_of(unit.E_dx), 1e-9) << c.name << " L " << L;
      EXPECT_NEAR(value_of(p.E_dl), value_of(unit.E_dl), 1e-9) << c.name << " L " << L;
      EXPECT_NEAR(value_of(p.E_discr) * L, value_of(unit.E_discr), 1e-9) << c.name;
    }
  }
}

TEST(GeneralWall, OtherKernelsGetGammaByQuadratureAndStillCancelAConstant) {
  for (const KernelType k : {KernelType::wendland_c4, KernelType::wendland_c6}) {
    for (auto c : corner_cases()) {
      c.scene.kernel.type = k;
      c.scene.field = AffineField{2.0, Vec3Param(0.5, -1, 0)};
      for (const ProbeResult& p : evaluate(c.scene).probes) {
        EXPECT_GT(p.gamma, 0.0);
        EXPECT_LE(std::abs(value_of(p.E_smooth)), 1e-11) << c.name;  // gamma and int W agree
      }
    }
  }
}

TEST(GeneralWall, RefusesPositionsSoFarThatTheirRoundOffReachesTheSupport) {
  Scene s;
  s.probe_points = {Vec2(0.5, 2e8)};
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
  // The same sites, the same counter-based draws and the same redraw into the fluid: each
  // realization's sum agrees up to the order of summation, so the statistics do too.
  Scene planar;
  planar.particles.R_over_dx = 6;
  planar.particles.disorder = {0.05, SigmaRelativeTo::R, 42, 20};
  planar.field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
  planar.probes_d_over_R = {0.0, 0.3};
  Scene general = planar;
  general.probe_points = {Vec2(0.0, 0.0), Vec2(0.3, 0.0)};
  const auto a = evaluate(planar).probes, b = evaluate(general).probes;
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_TRUE(a[p].E_dx.stats && b[p].E_dx.stats);
    EXPECT_EQ(b[p].cost.realizations, 20);
    EXPECT_NEAR(b[p].fluid.discrete, a[p].fluid.discrete, 1e-13 * std::abs(a[p].fluid.exact));
    EXPECT_NEAR(b[p].E_dx.stats->mean, a[p].E_dx.stats->mean, 1e-11);
    EXPECT_NEAR(b[p].E_dx.stats->std, a[p].E_dx.stats->std, 1e-11);
    EXPECT_NEAR(b[p].E_discr.stats->max, a[p].E_discr.stats->max, 1e-11);
    EXPECT_NEAR(static_cast<double>(b[p].cost.particles), static_cast<double>(a[p].cost.particles),
                1.0);
  }
}

TEST(GeneralWall, DisorderAtACornerKeepsEveryParticleInTheFluidAndIsReproducible) {
  const PolygonWall wall = PolygonWall::open(quadrant());
  const Vec2 x(0.05, 0.05);
  std::vector<detail::PieceInSupport> near;
  detail::pieces_in_support(wall, x, 1.4, near);
  std::vector<Vec2> sites, particles, again;
  std::vector<detail::SiteIndex> indices;
  detail::fluid_sites(wall, near, {0.125, Vec3(0.5, 0.5, 0), 2}, x, 1.4, sites, &indices);
  ASSERT_GT(sites.size(), 100u);
  const detail::DisorderDraw draw{0.1, 7, 3, 0.4};  // sigma 0.8 dx: many draws cross a wall
  detail::displace_sites(wall, false, sites, indices, draw, particles);
  detail::displace_sites(wall, false, sites, indices, draw, again);
  ASSERT_EQ(particles.size(), sites.size());
  int moved = 0;
  for (std::size_t j = 0; j < particles.size(); ++j) {
    EXPECT_TRUE(wall.contains(particles[j])) << particles[j].transpose();
    EXPECT_EQ(particles[j], again[j]);  // bitwise: keyed by (seed, realization, i, k)
    moved += particles[j] != sites[j] ? 1 : 0;
  }
  EXPECT_EQ(moved, static_cast<int>(particles.size()));
  // A realization is the same whichever probes asked for it; another seed is another one.
  Scene s = polygon_scene(quadrant(), {Vec2(0.25, 0.25)});
  s.particles.disorder = {0.05, SigmaRelativeTo::R, 9, 5};
  Scene two = s;
  two.probe_points = {Vec2(0.6, 0.2), Vec2(0.25, 0.25)};
  EXPECT_EQ(evaluate(s).probes[0].fluid.discrete, evaluate(two).probes[1].fluid.discrete);
  Scene other = s;
  other.particles.disorder.seed = 10;
  EXPECT_NE(evaluate(s).probes[0].fluid.discrete, evaluate(other).probes[0].fluid.discrete);
}

TEST(GeneralWall, VanishingDisorderAtACornerTendsToTheOrderedLattice) {
  Scene ordered = polygon_scene(quadrant(), {Vec2(0.25, 0.25), Vec2(0.0, 0.0)});
  ordered.field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
  ordered.particles.R_over_dx = 8;
  ordered.particles.offset = Vec3(0.5, 0.5, 0);
  Scene tiny = ordered;
  tiny.particles.disorder = {1e-9, SigmaRelativeTo::dx, 1, 3};
  const auto a = evaluate(ordered).probes, b = evaluate(tiny).probes;
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_NEAR(b[p].fluid.discrete, a[p].fluid.discrete, 1e-7 * std::abs(a[p].fluid.exact));
    EXPECT_EQ(b[p].cost.particles, a[p].cost.particles);
    EXPECT_LT(b[p].E_dx.stats->std, 1e-7);
  }
}

// ---- the divergence --------------------------------------------------------------------------

TEST(GeneralWall, TheDivergenceIsTheSumOfTheComponentsGradients) {
  for (const auto& c : corner_cases()) {
    Scene div = c.scene;
    div.quantity = Quantity::divergence;
    div.vector_field = {QuadraticField{0.1, Vec3Param(1, 2, 0), Mat3Param::Identity()},
                        SineField{1.0, Vec3Param(1.5, -1, 0), 0.2}};
    Scene gx = c.scene, gy = c.scene;
    gx.field = div.vector_field.x;
    gy.field = div.vector_field.y;
    gy.direction = Vec2(0, 1);
    const auto d = evaluate(div).probes, a = evaluate(gx).probes, b = evaluate(gy).probes;
    for (std::size_t p = 0; p < d.size(); ++p) {
      EXPECT_FALSE(d[p].vectors.has_value());
      EXPECT_NEAR(d[p].exact_gradient, a[p].exact_gradient + b[p].exact_gradient, 1e-14);
      EXPECT_NEAR(d[p].fluid.exact, a[p].fluid.exact + b[p].fluid.exact, 1e-14);
      EXPECT_NEAR(d[p].fluid.discrete, a[p].fluid.discrete + b[p].fluid.discrete, 1e-14);
      EXPECT_NEAR(d[p].boundary.exact, a[p].boundary.exact + b[p].boundary.exact, 1e-14);
      EXPECT_NEAR(d[p].boundary.discrete, a[p].boundary.discrete + b[p].boundary.discrete, 1e-14);
      EXPECT_NEAR(value_of(d[p].E_smooth), value_of(a[p].E_smooth) + value_of(b[p].E_smooth),
                  1e-13);
    }
  }
}

TEST(GeneralWall, TheDivergenceOfARigidShiftOnThePlaneIsTheGradientOfItsNormalComponent) {
  // u = (phi, 0) has div u = d phi / dx: the planar path's gradient along e_x, term by term.
  Scene planar;
  planar.field = QuadraticField{0.2, Vec3Param(1, 0.3, 0), Mat3Param::Identity()};
  planar.probes_d_over_R = {0.0, 0.4, 0.8};
  planar.particles.R_over_dx = 5;
  planar.faces.R_over_dl = 3;
  Scene div = planar;
  div.quantity = Quantity::divergence;
  div.vector_field = {planar.field, AffineField{0.0, Vec3Param::Zero()}};
  const auto a = evaluate(planar).probes, b = evaluate(div).probes;
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_NEAR(b[p].fluid.discrete, a[p].fluid.discrete, 1e-13);
    EXPECT_NEAR(b[p].boundary.discrete, a[p].boundary.discrete, 1e-13);
    EXPECT_NEAR(b[p].fluid.exact, a[p].fluid.exact, 1e-10);
    EXPECT_NEAR(value_of(b[p].E_dx), value_of(a[p].E_dx), 1e-9);
  }
}

// ---- convergence at corners ------------------------------------------------------------------

Orders order_of(const Scene& base, const std::vector<double>& refinements, bool fluid) {
  std::vector<double> errors;
  for (const double r : refinements) {
    Scene s = base;
    s.particles.R_over_dx = r;
    s.faces.R_over_dl = r;
    const ProbeResult p = evaluate(s).probes.at(0);
    errors.push_back(value_of(fluid ? p.E_dx : p.E_dl));
  }
  return observed_orders(refinements, errors);
}

std::string describe(const Orders& o) {
  std::string text = "fitted " + std::to_string(o.fitted) + ", local";
  for (const double l : o.local) text += " " + std::to_string(l);
  return text;
}

TEST(GeneralWall, AtCornersTheFacesConvergeAtSecondOrderNotTheFourthOfThePlane) {
  // On the plane the face sum of a smooth integrand vanishing at the support edge converges at
  // order 4 (Table I's premise). A segment ending at a vertex inside the support cuts the
  // integrand where it does not vanish: the midpoint rule's O(dl^2) comes back.
  const std::vector<double> n = {8, 16, 32, 64};
  for (const auto& wall : {quadrant(), step()}) {
    Scene s = polygon_scene(wall, {Vec2(0.25, wall == step() ? -0.25 : 0.25)});
    s.field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
    const Orders o = order_of(s, n, false);
    std::printf("[ E_dl at a corner ] %s\n", describe(o).c_str());
    EXPECT_GT(o.fitted, 1.9) << describe(o);
    EXPECT_LT(o.fitted, 2.1) << describe(o);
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
    s.field = QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()};
    s.particles.offset = c.offset;
    const Orders o = order_of(s, {8, 16, 32, 64}, true);
    std::printf("[ E_dx at a %s ] %s\n", c.name, describe(o).c_str());
    EXPECT_GT(o.fitted, c.low) << c.name << ": " << describe(o);
    EXPECT_LT(o.fitted, c.high) << c.name << ": " << describe(o);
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
  EXPECT_EQ(key_of(polygon_scene(quadrant(), {})), "probes");
  Scene s = polygon_scene(quadrant(), {Vec2(0.2, 0.2)});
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
  plane.direction = Vec2(2, 0);
  EXPECT_EQ(key_of(plane), "probes.direction");
  plane = Scene{};
  plane.dimension = 3;
  plane.probe_points = {Vec2(0.5, 0)};
  EXPECT_EQ(key_of(plane), "probes.points");
  plane = Scene{};
  plane.probe_points = {Vec2(0.5, std::nan(""))};
  EXPECT_EQ(key_of(plane), "probes.points[0]");
}

}  // namespace
}  // namespace sphbim::test
