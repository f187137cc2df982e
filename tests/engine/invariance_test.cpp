// Scale and translation invariance: scaling every length by 1e-6 or 1e6 (the kernel support
// and the field, so that phi is the same function of x/R), or translating the scene by 1e6
// along the wall, changes the relative errors by less than 1e-10.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sphbim/sphbim.hpp"
#include "sphbim/verification/results.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

/// A field that is the same function of x/s as `field` is of x: every wave vector and linear
/// coefficient divided by s, the Hessian by s^2.
Field rescaled(const Field& field, double s) {
  return std::visit(
      [&](auto f) -> Field {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, AffineField>) {
          f.g /= s;
        } else if constexpr (std::is_same_v<F, QuadraticField>) {
          f.g /= s;
          f.H /= s * s;
        } else {
          f.k /= s;
        }
        return f;
      },
      field);
}

Field quadratic_field() {
  QuadraticField q;
  q.c = 2.0;
  q.g = Vec3Param(1.0, 0.3, 0.0);
  q.H.diagonal() = Vec3Param(0.5, 1.5, 0.0);
  q.H(0, 1) = q.H(1, 0) = 0.4;
  return q;
}

struct InvarianceCase {
  std::string name;
  Field field;
  Operator op = Operator::plain;
  double sigma = 0;
  friend void PrintTo(const InvarianceCase& c, std::ostream* os) { *os << c.name; }
};

Scene base_scene(const InvarianceCase& c) {
  Scene scene;
  scene.quantity = Gradient{c.field};
  scene.op = c.op;
  scene.particles.R_over_dx = 5.3;
  scene.particles.offset = Vec3(0.5, 0.2, 0.0);
  scene.faces.R_over_dl = 2.7;
  scene.faces.offset = 0.1;
  scene.probes = NormalProbes{{0.0, 0.37, 0.8}};
  if (c.sigma > 0) {
    scene.particles.disorder.sigma = c.sigma;
    scene.particles.disorder.seed = 99;
    scene.particles.disorder.realizations = 8;
  }
  return scene;
}

/// 1e-10 of the scene's gradient scale: the bound for absolute (signed) errors and terms.
Tolerance gradient_tolerance(const ProbeResult& p) {
  const double g = std::abs(p.exact_gradient) + std::abs(p.fluid.exact.value());
  return Tolerance{1e-10 * g, 1e-10};
}

/// q is p's scene with every length multiplied by `scale`: relative errors are unchanged, and
/// absolute ones (gradients) scale as 1/scale.
void expect_same_errors(const ProbeResult& p, const ProbeResult& q, double scale) {
  EXPECT_WITHIN(error_value(q.E_dx), error_value(p.E_dx), tol::kInvariance);
  EXPECT_WITHIN(error_value(q.E_dl), error_value(p.E_dl), tol::kInvariance);
  const Tolerance t = gradient_tolerance(p);
  EXPECT_WITHIN(scale * error_value(q.E_discr), error_value(p.E_discr), t);
  EXPECT_WITHIN(scale * error_value(q.E_smooth), error_value(p.E_smooth), t);
}

class InvarianceTest : public ::testing::TestWithParam<InvarianceCase> {};

TEST_P(InvarianceTest, ScalingEveryLengthLeavesRelativeErrorsUnchanged) {
  const Scene unit = base_scene(GetParam());
  const SceneResult a = evaluate(unit);
  for (const double s : {1e-6, 1e6}) {
    SCOPED_TRACE("scale " + std::to_string(s));
    Scene scaled = unit;
    scaled.kernel.R = s;
    scaled.quantity = Gradient{rescaled(std::get<Gradient>(unit.quantity).field, s)};
    const SceneResult b = evaluate(scaled);
    ASSERT_EQ(a.probes.size(), b.probes.size());
    for (std::size_t i = 0; i < a.probes.size(); ++i) {
      const ProbeResult &p = a.probes[i], &q = b.probes[i];
      SCOPED_TRACE("d/R = " + std::to_string(p.d_over_R));
      expect_same_errors(p, q, s);
      const Tolerance t = gradient_tolerance(p);
      EXPECT_WITHIN(s * q.fluid.discrete.value(), p.fluid.discrete.value(), t);
      EXPECT_WITHIN(s * q.boundary.discrete.value(), p.boundary.discrete.value(), t);
      EXPECT_WITHIN(q.gamma, p.gamma, tol::kRoundOff);
    }
  }
}

TEST_P(InvarianceTest, TranslatingAlongTheWallLeavesRelativeErrorsUnchanged) {
  // scene.hpp: origin_along_wall translates everything at once, and field.hpp evaluates the
  // field in the scene frame, so the translated scene is the same scene: only round-off in
  // coordinates of size 1e6 could change it, and it must not.
  const Scene here = base_scene(GetParam());
  Scene there = here;
  there.origin_along_wall = 1e6;
  const SceneResult a = evaluate(here), b = evaluate(there);
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    const ProbeResult &p = a.probes[i], &q = b.probes[i];
    SCOPED_TRACE("d/R = " + std::to_string(p.d_over_R));
    expect_same_errors(p, q, 1.0);
    const Tolerance t = gradient_tolerance(p);
    EXPECT_WITHIN(q.fluid.exact.value(), p.fluid.exact.value(), t);
    EXPECT_WITHIN(q.boundary.exact.value(), p.boundary.exact.value(), t);
  }
}

INSTANTIATE_TEST_SUITE_P(
    FieldsAndOperators, InvarianceTest,
    ::testing::Values(InvarianceCase{"paper", AffineField{}},
                      // Varies along the wall too, so a frame error along y would show.
                      // (In the difference form the boundary reference at d = 0 vanishes for
                      // every affine field, leaving E_dl undefined: hence the plain form here
                      // and a quadratic field for the difference form.)
                      InvarianceCase{"affine_along_wall", AffineField{1.0, Vec3Param(1.0, 0.5, 0)}},
                      InvarianceCase{"quadratic_difference", quadratic_field(),
                                     Operator::difference},
                      InvarianceCase{"sine_symmetric", SineField{1.5, Vec3Param(2.0, -1.3, 0), 0.3},
                                     Operator::symmetric},
                      InvarianceCase{"exponential", ExponentialField{0.7, Vec3Param(-3.0, 0.5, 0)}},
                      InvarianceCase{"paper_disordered", AffineField{}, Operator::plain, 0.05}),
    [](const ::testing::TestParamInfo<InvarianceCase>& tp) { return tp.param.name; });

}  // namespace
}  // namespace sphbim::test
