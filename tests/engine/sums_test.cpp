// Discrete sums (lattice, faces, operators): the engine's particle and face sums against brute
// force over a window of the lattice and of the wall, the difference form's exact zero on a
// constant field, and the exactness of Gauss points per face where the integrand is a
// polynomial on every face.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "evaluate_or_report.hpp"
#include "independent.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/results.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

struct SumCase {
  std::string name;
  KernelType kernel = KernelType::wendland_c2;
  double R = 1.0;
  Field field = AffineField{};
  Operator op = Operator::plain;
  double R_over_dx = 4;
  Vec2 lattice_offset = Vec2(0.5, 0.0);
  double R_over_dl = 4;
  double face_offset = 0;
  int points_per_face = 1;
  friend void PrintTo(const SumCase& c, std::ostream* os) { *os << c.name; }
};

Scene scene_of(const SumCase& c) {
  Scene scene;
  scene.kernel = {c.kernel, c.R};
  scene.quantity = Gradient{c.field};
  scene.op = c.op;
  scene.particles.R_over_dx = c.R_over_dx;
  scene.particles.offset.head<2>() = c.lattice_offset;
  scene.faces.R_over_dl = c.R_over_dl;
  scene.faces.offset = c.face_offset;
  scene.faces.points_per_face = c.points_per_face;
  scene.probes = NormalProbes{{0.0, 0.3, 0.77, 1.0}};
  return scene;
}

SumCase with(SumCase c, std::string name) {
  c.name = std::move(name);
  return c;
}

std::vector<SumCase> sum_cases() {
  std::vector<SumCase> cases;
  SumCase base;
  cases.push_back(with(base, "paper_scene"));
  SumCase c = base;
  c.op = Operator::difference;
  cases.push_back(with(c, "difference"));
  c.op = Operator::symmetric;
  cases.push_back(with(c, "symmetric"));
  c = base;
  c.R_over_dx = 5.3;
  c.lattice_offset = Vec2(0.25, 0.4);
  c.R_over_dl = 2.7;
  c.face_offset = 0.3;
  cases.push_back(with(c, "offsets"));
  c.points_per_face = 3;
  c.R = 0.7;
  cases.push_back(with(c, "three_points_per_face"));
  c = base;
  c.R_over_dx = 16;
  c.R_over_dl = 7.5;
  c.field = SineField{1.5, Vec3Param(2.0, -1.0, 0), 0.3};
  c.op = Operator::difference;
  cases.push_back(with(c, "sine_difference"));
  c.field = ExponentialField{0.7, Vec3Param(-3.0, 0.5, 0)};
  c.op = Operator::symmetric;
  c.kernel = KernelType::wendland_c4;
  cases.push_back(with(c, "exponential_symmetric_c4"));
  QuadraticField q;
  q.c = 0.3;
  q.g = Vec3Param(1.0, -2.0, 0.0);
  q.H(0, 1) = q.H(1, 0) = 0.7;
  c = base;
  c.field = q;
  c.kernel = KernelType::wendland_c6;
  c.R_over_dx = 2;
  c.R_over_dl = 1.2;
  c.points_per_face = 2;
  c.face_offset = 0.5;
  cases.push_back(with(c, "quadratic_c6_coarse"));
  return cases;
}

class DiscreteSumTest : public ::testing::TestWithParam<SumCase> {};

TEST_P(DiscreteSumTest, ParticleAndFaceSumsMatchBruteForce) {
  const SumCase& c = GetParam();
  const Scene scene = scene_of(c);
  const RefKernel k{c.kernel, c.R, 2};
  const RefLattice lattice{c.R / c.R_over_dx, c.lattice_offset};
  const RefFaces faces{c.R / c.R_over_dl, c.face_offset, c.points_per_face};
  for (const Scalar d_over_R : std::get<NormalProbes>(scene.probes).d_over_R) {
    SCOPED_TRACE("d/R = " + std::to_string(d_over_R));
    const auto probe = evaluate_probe(scene, d_over_R, c.name);
    if (!probe) continue;
    const ProbeResult& p = *probe;
    const double d = p.d_over_R * c.R;
    ASSERT_TRUE(p.fluid.discrete && p.boundary.discrete);
    const double fluid = ref_fluid_sum(k, c.field, c.op, d, lattice, p.gamma);
    const double boundary = ref_boundary_sum(k, c.field, c.op, d, faces, p.gamma);
    const double scale = 1 + std::abs(fluid) + std::abs(boundary);
    EXPECT_WITHIN(p.fluid.discrete.value(), fluid, (Tolerance{1e-13 * scale, 1e-12}));
    EXPECT_WITHIN(p.boundary.discrete.value(), boundary, (Tolerance{1e-13 * scale, 1e-12}));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, DiscreteSumTest, ::testing::ValuesIn(sum_cases()),
                         [](const ::testing::TestParamInfo<SumCase>& tp) { return tp.param.name; });

// --- the difference form on a constant field -------------------------------------------------

struct ConstantCase {
  std::string name;
  double R_over_dx, R_over_dl, sigma;
  Vec2 lattice_offset;
  double face_offset;
  int points_per_face;
  friend void PrintTo(const ConstantCase& c, std::ostream* os) { *os << c.name; }
};

class DifferenceFormTest : public ::testing::TestWithParam<ConstantCase> {};

TEST_P(DifferenceFormTest, IsExactlyZeroOnAConstantField) {
  const ConstantCase& c = GetParam();
  Scene scene;
  scene.quantity = Gradient{AffineField{3.7, Vec3Param::Zero()}};
  scene.op = Operator::difference;
  scene.particles.R_over_dx = c.R_over_dx;
  scene.particles.offset.head<2>() = c.lattice_offset;
  scene.particles.disorder.sigma = c.sigma;
  scene.particles.disorder.seed = 7;
  scene.particles.disorder.realizations = c.sigma > 0 ? 5 : 1;
  scene.faces.R_over_dl = c.R_over_dl;
  scene.faces.offset = c.face_offset;
  scene.faces.points_per_face = c.points_per_face;
  scene.probes = NormalProbes{{0.0, 0.05, 0.3, 0.77, 1.0}};
  for (const ProbeResult& p : evaluate(scene).probes) {
    SCOPED_TRACE("d/R = " + std::to_string(p.d_over_R));
    const double F = p.fluid.discrete.value(), B = p.boundary.discrete.value();
    EXPECT_LE(std::abs(F + B), kDifferenceFormZero);
    EXPECT_LE(std::abs(F), kDifferenceFormZero);
    EXPECT_LE(std::abs(B), kDifferenceFormZero);
    // And so is the continuous form: E_discr is zero too.
    ASSERT_TRUE(p.E_discr.has_value());
    const ErrorValue& e = *p.E_discr;
    ASSERT_TRUE(e.value.has_value() || e.stats.has_value());
    const double discr =
        e.value ? std::abs(*e.value) : std::max(std::abs(e.stats->min), std::abs(e.stats->max));
    EXPECT_LE(discr, kDifferenceFormZero);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SpacingsAndDisorder, DifferenceFormTest,
    ::testing::Values(ConstantCase{"paper", 4, 4, 0, Vec2(0.5, 0), 0, 1},
                      ConstantCase{"coarse", 2, 1.1, 0, Vec2(0.5, 0), 0.5, 1},
                      ConstantCase{"odd_spacings", 7.3, 5.5, 0, Vec2(0.1, 0.37), 0.3, 3},
                      ConstantCase{"disorder", 4, 2, 0.05, Vec2(0.5, 0), 0, 1},
                      ConstantCase{"strong_disorder", 3.3, 6.1, 0.2, Vec2(0.25, 0.5), 0.2, 2}),
    [](const ::testing::TestParamInfo<ConstantCase>& tp) { return tp.param.name; });

// --- Gauss points per face -------------------------------------------------------------------

TEST(FaceQuadrature, GaussPointsAreExactWhereTheIntegrandIsAPolynomialOnEveryFace) {
  // Probe on the wall, faces with a vertex at the probe's foot (offset 1/2) and integer R/dl:
  // on every face W(|y|) is a polynomial of degree 5 in y, so 3 Gauss points are exact for
  // phi = x + 1, and 4 points for phi = 1 + y/2 (degree 6).
  for (const double R_over_dl : {2.0, 3.0, 4.0}) {
    for (const auto& [field, points] :
         {std::pair<Field, int>{AffineField{}, 3},
          std::pair<Field, int>{AffineField{1.0, Vec3Param(1.0, 0.5, 0.0)}, 4}}) {
      Scene scene;
      scene.quantity = Gradient{field};
      scene.faces.R_over_dl = R_over_dl;
      scene.faces.offset = 0.5;
      scene.faces.points_per_face = points;
      const ProbeResult p = evaluate(scene).probes.at(0);
      EXPECT_WITHIN(p.boundary.discrete.value(), p.boundary.exact.value(), (Tolerance{0, 1e-14}))
          << "R/dl = " << R_over_dl << ", points = " << points;
    }
  }
}

TEST(FaceQuadrature, MorePointsPerFaceReduceTheBoundaryError) {
  double previous = 1;
  for (const int points : {1, 2, 4}) {
    Scene scene;
    scene.faces.R_over_dl = 2.3;  // not aligned with the support: no exactness by luck
    scene.faces.points_per_face = points;
    scene.probes = NormalProbes{{0.2}};
    const ProbeResult p = evaluate(scene).probes.at(0);
    EXPECT_LT(error_value(p.E_dl), previous) << "points = " << points;
    previous = error_value(p.E_dl);
  }
}

}  // namespace
}  // namespace sphbim::test
