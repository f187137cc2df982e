// The one pipeline: a result has the same shape whichever wall produced it (every probe its
// position, every gradient its vectors, in 2D and 3D), the 3D plane's vectors obey the same
// identities as its normal component, a relative error is undefined where its reference is
// zero within its estimate, and every length is computed in units of R.
#include <gtest/gtest.h>

#include <cmath>

#include "sphbim/sphbim.hpp"
#include "sphbim/verification/results.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

Scene corner_scene() {
  Scene s;
  s.wall = PolygonSpec{{Vec2(0, 4), Vec2(0, 0), Vec2(4, 0)}};
  s.probes = PointProbes{{Vec3(0.2, 0.3, 0.0)}};
  s.particles.R_over_dx = 8;
  return s;
}

TEST(Pipeline, EveryProbeReportsItsPositionAndEveryGradientItsVectors) {
  Scene plane;
  plane.probes = NormalProbes{{0.0, 0.5}};
  Scene plane_3d = plane;
  plane_3d.dimension = 3;
  for (const Scene& s : {plane, plane_3d, corner_scene()}) {
    const SceneResult r = evaluate(s);
    for (std::size_t p = 0; p < r.probes.size(); ++p) {
      const ProbeResult& probe = r.probes[p];
      SCOPED_TRACE("dimension " + std::to_string(s.dimension) + ", probe " + std::to_string(p));
      ASSERT_TRUE(probe.vectors.has_value());
      const GradientVectors& v = *probe.vectors;
      ASSERT_TRUE(v.fluid.exact && v.fluid.discrete && v.boundary.exact && v.boundary.discrete);
      // The reported scalars are the vectors' components along the direction (e_x).
      EXPECT_EQ(v.fluid.exact->x(), probe.fluid.exact.value());
      EXPECT_EQ(v.fluid.discrete->x(), probe.fluid.discrete.value());
      EXPECT_EQ(v.boundary.discrete->x(), probe.boundary.discrete.value());
      EXPECT_EQ(v.exact_gradient.x(), probe.exact_gradient);
      if (s.dimension == 2) {
        EXPECT_EQ(v.fluid.discrete->z(), 0.0);
      }
    }
    if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
      for (std::size_t p = 0; p < n->d_over_R.size(); ++p)
        EXPECT_EQ(r.probes[p].position, Vec3(n->d_over_R[p] * s.kernel.R, 0.0, 0.0));
    } else {
      EXPECT_EQ(r.probes[0].position, std::get<PointProbes>(s.probes).points[0]);
    }
  }
  Scene divergence = corner_scene();
  divergence.quantity = Divergence{};
  EXPECT_FALSE(evaluate(divergence).probes[0].vectors.has_value()) << "a divergence is a scalar";
}

TEST(Pipeline, OnlyTheErrorsTheOutputsAskForAreThere) {
  Scene s;
  s.outputs = OutputSet{false, true, false, false, true};
  const ProbeResult p = evaluate(s).probes.at(0);
  EXPECT_TRUE(p.E_dx.has_value());
  EXPECT_TRUE(p.E_smooth.has_value());
  EXPECT_FALSE(p.E_dl.has_value());
  EXPECT_FALSE(p.E_discr.has_value());
  EXPECT_FALSE(p.boundary.discrete.has_value()) << "E_dx needs no face";
  EXPECT_FALSE(p.boundary.exact.has_value());
}

TEST(Pipeline, The3dPlanesVectorsAreAffineExactInEveryComponent) {
  // F + B = grad phi for an affine field, the transverse components included (their
  // references come from the first harmonics of phi about the wall normal; B has none).
  Scene s;
  s.dimension = 3;
  s.quantity = Gradient{AffineField{1.0, Vec3Param(1.0, 0.2, -0.3)}};
  s.probes = NormalProbes{{0.0, 0.4, 0.9}};
  for (const ProbeResult& p : evaluate(s).probes) {
    SCOPED_TRACE("d/R " + std::to_string(p.d_over_R));
    const Vec3 total = *p.vectors->fluid.exact + *p.vectors->boundary.exact;
    for (int a = 0; a < 3; ++a)
      EXPECT_WITHIN(total[a], p.vectors->exact_gradient[a], tol::kReference);
    EXPECT_EQ(p.vectors->boundary.exact->y(), 0.0);
    EXPECT_EQ(p.vectors->boundary.exact->z(), 0.0);
  }
}

TEST(Pipeline, The3dPlanesTransverseSumsConvergeToTheirReferences) {
  // A quadratic field varying across the normal: the discrete transverse components approach
  // the continuous ones as the lattice refines, as the normal one does.
  Scene s;
  s.dimension = 3;
  Mat3Param H;
  H << 1, 0.5, 0.2, 0.5, 2, 0.1, 0.2, 0.1, -1;
  s.quantity = Gradient{QuadraticField{0.0, Vec3Param(1, 0.2, -0.3), H}};
  s.probes = NormalProbes{{0.4}};
  s.outputs = OutputSet{true, false, false, false, false};
  double previous = INFINITY;
  for (const double ratio : {8.0, 16.0, 32.0}) {
    s.particles.R_over_dx = ratio;
    const ProbeResult p = evaluate(s).probes.at(0);
    const Vec3 error = *p.vectors->fluid.discrete - *p.vectors->fluid.exact;
    const double transverse = std::hypot(error.y(), error.z());
    EXPECT_LT(transverse, 0.5 * previous) << "R/dx " << ratio;
    previous = transverse;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(Pipeline, ARelativeErrorIsUndefinedWhereItsReferenceVanishesWithinItsEstimate) {
  // phi = sin(x + 2y) is odd along the wall through the probe: B = 0 by symmetry, computed to
  // round-off. E_dl of such a reference has no meaning; the fluid term is far from zero.
  Scene s;
  s.quantity = Gradient{SineField{1.0, Vec3Param(1.0, 2.0, 0.0), 0.0}};
  s.probes = NormalProbes{{0.3}};
  const ProbeResult p = evaluate(s).probes.at(0);
  EXPECT_LE(std::abs(p.boundary.exact.value()), p.boundary.exact_error_estimate.value());
  ASSERT_TRUE(p.E_dl.has_value());
  EXPECT_FALSE(p.E_dl->value.has_value());
  ASSERT_TRUE(p.E_dx.has_value());
  EXPECT_TRUE(p.E_dx->value.has_value());
}

TEST(Pipeline, ScalesFrom1eMinus150To1e150InUnitsOfR) {
  // Every length in units of R: the relative errors do not depend on R, and the terms scale
  // as 1/R (phi = 1 + x/R keeps the field's shape).
  Scene base;
  base.probes = NormalProbes{{0.0, 0.5}};
  const SceneResult a = evaluate(base);
  for (const double R : {1e-150, 1e150}) {
    Scene s = base;
    s.kernel.R = R;
    s.quantity = Gradient{AffineField{1.0, Vec3Param(1.0 / R, 0.0, 0.0)}};
    const SceneResult b = evaluate(s);
    for (std::size_t p = 0; p < a.probes.size(); ++p) {
      SCOPED_TRACE("R " + std::to_string(R) + ", probe " + std::to_string(p));
      EXPECT_WITHIN(error_value(b.probes[p].E_dx), error_value(a.probes[p].E_dx), tol::kInvariance);
      EXPECT_WITHIN(error_value(b.probes[p].E_dl), error_value(a.probes[p].E_dl), tol::kInvariance);
      EXPECT_WITHIN(*b.probes[p].fluid.exact * R, *a.probes[p].fluid.exact, tol::kInvariance);
    }
  }
  Scene tiny = base;
  tiny.kernel.R = 1e-301;
  try {
    evaluate(tiny);
    ADD_FAILURE() << "R = 1e-301 must be refused";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "kernel.R");
  }
}

TEST(Pipeline, ARunIsOneLatticeLineOfTheSupportsFluidAndTheCostCountsThem) {
  // The plane's lines x = (i + 1/2) dx: one run each where the line meets fluid and support,
  // whatever geometry gives them (the plane's, or the polygon's). Counted here by brute force
  // over the sites inside the support.
  EvaluatorOptions as_polygon;
  as_polygon.plane_as_polygon = true;
  for (const double u : {2.5, 4.0, 10.0}) {
    for (const double d : {0.0, 0.3, 1.0}) {
      Scene s;
      s.particles.R_over_dx = u;
      s.probes = NormalProbes{{d}};
      std::int64_t lines = 0, sites = 0;
      const double dx = 1.0 / u;
      for (int i = 0; (i + 0.5) * dx < d + 1; ++i) {
        const double x = (i + 0.5) * dx - d;
        bool any = false;
        for (int k = -static_cast<int>(u) - 2; k <= static_cast<int>(u) + 2; ++k) {
          const double y = k * dx;
          if (x * x + y * y < 1.0) any = true, ++sites;
        }
        lines += any;
      }
      SCOPED_TRACE("R/dx " + std::to_string(u) + ", d/R " + std::to_string(d));
      const Cost plane = evaluate(s).probes[0].cost;
      EXPECT_EQ(plane.particles, sites);
      EXPECT_EQ(plane.runs, lines);
      EXPECT_EQ(Evaluator(as_polygon).evaluate(s).probes[0].cost.runs, lines);
    }
  }
}

}  // namespace
}  // namespace sphbim::test
