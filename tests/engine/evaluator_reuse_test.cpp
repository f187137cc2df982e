// Only what the scene needs: the outputs decide the work, the evaluator reuses the fluid term
// across face resolutions and the boundary term across lattices (N_dx + N_dl terms for an
// N_dx x N_dl sweep), and the cost report counts what lies inside the support.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "independent.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/results.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

OutputSet only(bool E_dx, bool E_dl, bool E_discr, bool E_smooth) {
  return OutputSet{false, E_dx, E_dl, E_discr, E_smooth};
}

TEST(OnlyWhatTheSceneNeeds, FaceErrorAloneGeneratesNoParticles) {
  Evaluator evaluator;
  Scene scene;
  scene.outputs = only(false, true, false, false);
  const ProbeResult p = evaluator.evaluate(scene).probes.at(0);
  const WorkCounters& c = evaluator.counters();
  EXPECT_EQ(c.particles_generated, 0);
  EXPECT_EQ(c.fluid_discrete, 0);
  EXPECT_EQ(c.fluid_exact, 0);
  EXPECT_EQ(c.boundary_discrete, 1);
  EXPECT_GT(c.faces_generated, 0);
  EXPECT_TRUE(p.E_dl && p.E_dl->value);
  // An error the outputs did not ask for is absent.
  EXPECT_FALSE(p.E_dx.has_value());
  EXPECT_FALSE(p.E_discr.has_value());
  EXPECT_FALSE(p.fluid.discrete.has_value());
  EXPECT_TRUE(p.boundary.discrete.has_value());
}

TEST(OnlyWhatTheSceneNeeds, ParticleErrorAloneGeneratesNoFaces) {
  Evaluator evaluator;
  Scene scene;
  scene.outputs = only(true, false, false, false);
  const ProbeResult p = evaluator.evaluate(scene).probes.at(0);
  const WorkCounters& c = evaluator.counters();
  EXPECT_EQ(c.faces_generated, 0);
  EXPECT_EQ(c.boundary_discrete, 0);
  EXPECT_EQ(c.boundary_exact, 0);
  EXPECT_EQ(c.fluid_discrete, 1);
  EXPECT_GT(c.particles_generated, 0);
  EXPECT_TRUE(p.E_dx && p.E_dx->value);
  EXPECT_FALSE(p.E_dl.has_value());
}

TEST(OnlyWhatTheSceneNeeds, SmoothingErrorAloneNeedsNoDiscretisation) {
  Evaluator evaluator;
  Scene scene;
  scene.outputs = only(false, false, false, true);
  const ProbeResult p = evaluator.evaluate(scene).probes.at(0);
  const WorkCounters& c = evaluator.counters();
  EXPECT_EQ(c.particles_generated, 0);
  EXPECT_EQ(c.faces_generated, 0);
  EXPECT_EQ(c.fluid_discrete, 0);
  EXPECT_EQ(c.boundary_discrete, 0);
  // E_smooth integrates its own reference, the smoothed gradient: neither term's.
  EXPECT_EQ(c.fluid_exact, 0);
  EXPECT_EQ(c.boundary_exact, 0);
  EXPECT_TRUE(p.E_smooth && p.E_smooth->value);
}

TEST(OnlyWhatTheSceneNeeds, ZeroSigmaComputesOneRealization) {
  Evaluator evaluator;
  Scene scene;
  scene.particles.disorder.realizations = 50;  // sigma = 0
  const ProbeResult p = evaluator.evaluate(scene).probes.at(0);
  EXPECT_EQ(p.cost.realizations, 1);
  EXPECT_EQ(evaluator.counters().fluid_discrete, 1);
  EXPECT_GE(evaluator.counters().particles_generated, p.cost.particles);
  EXPECT_LE(evaluator.counters().particles_generated, 2 * p.cost.particles + 64);
}

// --- a sweep through one evaluator -------------------------------------------------------------

const std::vector<double> kRdx = {2, 3, 4};
const std::vector<double> kRdl = {1, 2, 3, 4};
const std::vector<Scalar> kSweepProbes = {0.0, 0.5};

Scene sweep_scene(double rdx, double rdl) {
  Scene scene;
  scene.particles.R_over_dx = rdx;
  scene.faces.R_over_dl = rdl;
  scene.probes = NormalProbes{kSweepProbes};
  return scene;
}

TEST(EvaluatorReuse, SweepComputesNdxPlusNdlTermsPerProbe) {
  Evaluator evaluator;
  for (const double rdx : kRdx) {
    for (const double rdl : kRdl) {
      const SceneResult reused = evaluator.evaluate(sweep_scene(rdx, rdl));
      const SceneResult fresh = evaluate(sweep_scene(rdx, rdl));
      ASSERT_EQ(reused.probes.size(), fresh.probes.size());
      for (std::size_t i = 0; i < fresh.probes.size(); ++i) {
        const ProbeResult &a = reused.probes[i], &b = fresh.probes[i];
        SCOPED_TRACE("R/dx = " + std::to_string(rdx) + ", R/dl = " + std::to_string(rdl) +
                     ", d/R = " + std::to_string(b.d_over_R));
        EXPECT_WITHIN(a.fluid.discrete.value(), b.fluid.discrete.value(), tol::kRoundOff);
        EXPECT_WITHIN(a.boundary.discrete.value(), b.boundary.discrete.value(), tol::kRoundOff);
        EXPECT_WITHIN(a.fluid.exact.value(), b.fluid.exact.value(), tol::kRoundOff);
        EXPECT_WITHIN(a.boundary.exact.value(), b.boundary.exact.value(), tol::kRoundOff);
        EXPECT_WITHIN(error_value(a.E_discr), error_value(b.E_discr), tol::kRoundOff);
        ASSERT_TRUE(a.E_dx && b.E_dx && a.E_dl && b.E_dl);
        ASSERT_TRUE(a.E_dx->value && b.E_dx->value && a.E_dl->value && b.E_dl->value);
        EXPECT_WITHIN(error_value(a.E_dx), error_value(b.E_dx), tol::kRoundOff);
        EXPECT_WITHIN(error_value(a.E_dl), error_value(b.E_dl), tol::kRoundOff);
        EXPECT_EQ(a.cost.particles, b.cost.particles);
        EXPECT_EQ(a.cost.faces, b.cost.faces);
        // The first scene of a lattice computes its fluid term, later ones reuse it.
        EXPECT_EQ(a.cost.fluid_reused, rdl != kRdl.front());
        EXPECT_EQ(a.cost.boundary_reused, rdx != kRdx.front());
        EXPECT_FALSE(b.cost.fluid_reused);
      }
    }
  }
  const WorkCounters& c = evaluator.counters();
  const auto probes = static_cast<std::int64_t>(kSweepProbes.size());
  EXPECT_EQ(c.fluid_discrete, static_cast<std::int64_t>(kRdx.size()) * probes);
  EXPECT_EQ(c.boundary_discrete, static_cast<std::int64_t>(kRdl.size()) * probes);
  EXPECT_EQ(c.fluid_exact, probes);
  EXPECT_EQ(c.boundary_exact, probes);
  EXPECT_GT(c.cache_hits, 0);
}

TEST(EvaluatorReuse, WithoutReuseEveryTermIsComputed) {
  EvaluatorOptions no_reuse;
  no_reuse.reuse_terms = false;
  Evaluator evaluator(no_reuse);
  for (const double rdx : kRdx) {
    for (const double rdl : kRdl) evaluator.evaluate(sweep_scene(rdx, rdl));
  }
  const auto n = static_cast<std::int64_t>(kRdx.size() * kRdl.size() * kSweepProbes.size());
  EXPECT_EQ(evaluator.counters().fluid_discrete, n);
  EXPECT_EQ(evaluator.counters().boundary_discrete, n);
}

TEST(EvaluatorReuse, TermsAreKeyedByWhatTheyDependOn) {
  Evaluator evaluator;
  Scene scene;
  evaluator.evaluate(scene);
  const auto counts = [&] {
    const WorkCounters& c = evaluator.counters();
    return std::pair{c.fluid_discrete, c.boundary_discrete};
  };
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{1, 1}));

  Scene faces_changed = scene;
  faces_changed.faces.offset = 0.5;
  evaluator.evaluate(faces_changed);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{1, 2})) << "faces only";

  Scene lattice_changed = scene;
  lattice_changed.particles.offset = Vec3(0.25, 0.0, 0.0);
  evaluator.evaluate(lattice_changed);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{2, 2})) << "lattice only";

  Scene disorder_changed = scene;
  disorder_changed.particles.disorder.sigma = 0.05;
  disorder_changed.particles.disorder.realizations = 3;
  evaluator.evaluate(disorder_changed);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{3, 2})) << "disorder only";

  Scene field_changed = scene;
  field_changed.quantity = Gradient{AffineField{2.0, Vec3Param(1.0, 0.0, 0.0)}};
  evaluator.evaluate(field_changed);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{4, 3})) << "field";

  Scene operator_changed = scene;
  operator_changed.op = Operator::difference;
  evaluator.evaluate(operator_changed);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{5, 4})) << "operator";

  Scene kernel_changed = scene;
  kernel_changed.kernel.type = KernelType::wendland_c4;
  evaluator.evaluate(kernel_changed);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{6, 5})) << "kernel";

  evaluator.evaluate(scene);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{6, 5})) << "the first scene again";

  evaluator.clear_cache();
  evaluator.evaluate(scene);
  EXPECT_EQ(counts(), (std::pair<std::int64_t, std::int64_t>{7, 6})) << "after clear_cache";
}

// --- cost ------------------------------------------------------------------------------------

struct CostCase {
  std::string name;
  double R_over_dx;
  Vec2 offset;
  double R_over_dl;
  double face_offset;
  int points_per_face;
  friend void PrintTo(const CostCase& c, std::ostream* os) { *os << c.name; }
};

class CostTest : public ::testing::TestWithParam<CostCase> {};

TEST_P(CostTest, CountsWhatLiesInsideTheSupport) {
  const CostCase& c = GetParam();
  Scene scene;
  scene.kernel.R = 1.3;
  scene.particles.R_over_dx = c.R_over_dx;
  scene.particles.offset.head<2>() = c.offset;
  scene.faces.R_over_dl = c.R_over_dl;
  scene.faces.offset = c.face_offset;
  scene.faces.points_per_face = c.points_per_face;
  // Not d/R = 1: a face centre would lie exactly on the support circle, where the engine's
  // r < R (in units of R) and this test's r < R (in absolute lengths) may round differently (it
  // contributes W(R) = 0 either way).
  scene.probes = NormalProbes{{0.0, 0.3, 0.77, 0.95}};
  const RefLattice lattice{scene.kernel.R / c.R_over_dx, c.offset};
  const RefFaces faces{scene.kernel.R / c.R_over_dl, c.face_offset, c.points_per_face};
  Evaluator evaluator;
  const SceneResult result = evaluator.evaluate(scene);
  std::int64_t total_particles = 0;
  for (const ProbeResult& p : result.probes) {
    SCOPED_TRACE("d/R = " + std::to_string(p.d_over_R));
    const double d = p.d_over_R * scene.kernel.R;
    std::int64_t particles = 0, points = 0;
    bool on_circle = false;
    for_each_site_in_support(lattice, d, scene.kernel.R * (1 + 1e-9), [&](const Vec2& x) {
      const double r = std::hypot(x.x() - d, x.y());
      if (r < scene.kernel.R) ++particles;
      if (std::abs(r - scene.kernel.R) < 1e-9) on_circle = true;
    });
    ASSERT_FALSE(on_circle) << "choose parameters with no site on the support circle";
    for_each_face_point_in_support(faces, d, scene.kernel.R, [&](double, double) { ++points; });
    EXPECT_EQ(p.cost.particles, particles);
    EXPECT_EQ(particles_in_support(scene, p.d_over_R), particles);
    EXPECT_EQ(p.cost.faces, points);
    EXPECT_EQ(p.cost.realizations, 1);
    EXPECT_GE(p.cost.fluid_seconds, 0.0);
    EXPECT_GE(p.cost.boundary_seconds, 0.0);
    total_particles += particles;
  }
  // Only the support is generated, never a global array: at most the bounding boxes.
  EXPECT_LE(evaluator.counters().particles_generated, 2 * total_particles + 64);
  EXPECT_GE(evaluator.counters().particles_generated, total_particles);
}

INSTANTIATE_TEST_SUITE_P(Lattices, CostTest,
                         ::testing::Values(CostCase{"paper", 4, Vec2(0.5, 0), 4, 0, 1},
                                           CostCase{"odd", 5.3, Vec2(0.25, 0.4), 2.7, 0.3, 3},
                                           CostCase{"fine", 32, Vec2(0.5, 0), 16, 0.5, 2},
                                           CostCase{"vertex_faces", 7, Vec2(0.7, 0.5), 3, 0.5, 1}),
                         [](const ::testing::TestParamInfo<CostCase>& tp) {
                           return tp.param.name;
                         });

TEST(OnlyWhatTheSceneNeeds, ASumThatRanLongEnoughIsNotTimedAgain) {
  // Three repetitions asked: a sum whose runs took enough_seconds stops there (here at once),
  // one that did not runs all three; the values are the same either way.
  Scene scene;
  scene.particles.R_over_dx = 64;
  scene.particles.disorder = {0.02, SigmaRelativeTo::R, 1, 4};
  scene.outputs = only(true, false, false, false);
  EvaluatorOptions once;
  once.timing = {3, 0.0, 100000, 0.0};
  EvaluatorOptions thrice;
  thrice.timing = {3, 0.0, 100000, std::numeric_limits<Scalar>::infinity()};
  const ProbeResult a = Evaluator(once).evaluate(scene).probes.at(0);
  const ProbeResult b = Evaluator(thrice).evaluate(scene).probes.at(0);
  EXPECT_EQ(a.cost.timing_repetitions, 1);
  EXPECT_EQ(b.cost.timing_repetitions, 3);
  EXPECT_EQ(a.E_dx->stats->mean, b.E_dx->stats->mean);
  scene.particles.disorder = {};
  EXPECT_EQ(Evaluator(once).evaluate(scene).probes.at(0).cost.timing_repetitions, 1);
  EXPECT_EQ(Evaluator(thrice).evaluate(scene).probes.at(0).cost.timing_repetitions, 3);
}

}  // namespace
}  // namespace sphbim::test
