// The divergence in 3D, du_x/dx + du_y/dy + du_z/dz, on the 3D plane and a box mesh: term by term
// the sum of the components' gradients along e_x, e_y and e_z (the operator is linear in the
// field), and for an affine vector field F + B equals the divergence on the wall, at an edge and
// at a corner, whatever the operator.

#include <gtest/gtest.h>

#include <vector>

#include "mesh_support.hpp"
#include "sphbim/sphbim.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

Scene plane_3d() {
  Scene s;
  s.dimension = 3;
  s.particles.R_over_dx = 6;
  s.faces.R_over_dl = 3;
  s.probes = NormalProbes{{0.0, 0.3, 0.8}};
  return s;
}

/// The box [0, 4]^3 with the fluid inside, probes on a face, an edge and a corner, and inside.
Scene box_3d() {
  Scene s = box_scene(4.0, {Vec3(0, 2, 2), Vec3(0, 0, 2), Vec3::Zero(), Vec3(0.3, 0.4, 0.5)});
  s.particles.R_over_dx = 6;
  s.faces.R_over_dl = 3;
  return s;
}

TEST(Divergence3d, IsTheSumOfTheComponentsGradients) {
  const VectorField u{QuadraticField{0.1, Vec3Param(1, 2, -1), Mat3Param::Identity()},
                      SineField{1.0, Vec3Param(1.5, -1, 0.5), 0.2},
                      ExponentialField{0.5, Vec3Param(-0.4, 0.3, 0.8)}};
  for (const Scene& base : {plane_3d(), box_3d()}) {
    Scene div = base;
    div.quantity = Divergence{u};
    const auto d = evaluate(div).probes;
    std::vector<std::vector<ProbeResult>> parts;
    const Field* components[] = {&u.x, &u.y, &u.z};
    for (int c = 0; c < 3; ++c) {
      Scene g = base;
      g.quantity = Gradient{*components[c], Vec3::Unit(c)};
      parts.push_back(evaluate(g).probes);
    }
    ASSERT_EQ(d.size(), parts[0].size());
    for (std::size_t p = 0; p < d.size(); ++p) {
      auto sum = [&](auto&& of) { return of(parts[0][p]) + of(parts[1][p]) + of(parts[2][p]); };
      const Tolerance tol{1e-14, 1e-13};
      EXPECT_WITHIN(d[p].exact_gradient, sum([](const ProbeResult& r) { return r.exact_gradient; }),
                    tol);
      EXPECT_WITHIN(*d[p].fluid.exact, sum([](const ProbeResult& r) { return *r.fluid.exact; }),
                    tol);
      EXPECT_WITHIN(*d[p].fluid.discrete,
                    sum([](const ProbeResult& r) { return *r.fluid.discrete; }), tol);
      EXPECT_WITHIN(*d[p].boundary.exact,
                    sum([](const ProbeResult& r) { return *r.boundary.exact; }), tol);
      EXPECT_WITHIN(*d[p].boundary.discrete,
                    sum([](const ProbeResult& r) { return *r.boundary.discrete; }), tol);
      EXPECT_EQ(d[p].cost.particles, parts[0][p].cost.particles);
    }
  }
}

TEST(Divergence3d, OfAnAffineFieldIsExactAtAFaceAnEdgeAndACorner) {
  // div u = 2 - 1 + 4 = 5.
  const VectorField u{AffineField{1.0, Vec3Param(2, 0.5, 0)}, AffineField{0.0, Vec3Param(0, -1, 3)},
                      AffineField{2.0, Vec3Param(1, 1, 4)}};
  for (const Scene& base : {plane_3d(), box_3d()}) {
    for (const Operator op : {Operator::plain, Operator::difference, Operator::symmetric}) {
      Scene s = base;
      s.quantity = Divergence{u};
      s.op = op;
      for (const ProbeResult& p : evaluate(s).probes) {
        EXPECT_WITHIN(p.exact_gradient, 5.0, tol::kRoundOff);
        EXPECT_WITHIN(*p.fluid.exact + *p.boundary.exact, 5.0, (Tolerance{1e-12, 1e-12}))
            << "at " << p.position.transpose() << ", operator " << static_cast<int>(op);
      }
    }
  }
}

}  // namespace
}  // namespace sphbim::test
