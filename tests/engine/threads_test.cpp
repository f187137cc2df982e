// Threads change no number: one evaluation split over a team (the realizations of a disordered
// sum, the runs of a large ordered sum) gives the same bits for 1, 2 and 3 threads, and scenes
// evaluated at once by one Evaluator (claim in order, finish concurrently) compute each shared
// term once and report what evaluating them one by one reports. Bitwise: these are identities
// of the summation order, not approximations, so the comparison is of the bits themselves.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "sphbim/sphbim.hpp"
#include "sphbim/verification/scenes.hpp"

namespace sphbim::test {
namespace {

std::uint64_t bits(Scalar v) {
  return std::bit_cast<std::uint64_t>(v);
}

/// Every number of two results, bit for bit; the times (and their repetitions) aside.
void expect_same_bits(const SceneResult& a, const SceneResult& b) {
  ASSERT_EQ(a.probes.size(), b.probes.size());
  auto same = [](const std::optional<Scalar>& x, const std::optional<Scalar>& y) {
    EXPECT_EQ(x.has_value(), y.has_value());
    if (x && y) {
      EXPECT_EQ(bits(*x), bits(*y)) << *x << " vs " << *y;
    }
  };
  auto same_error = [&](const std::optional<ErrorValue>& x, const std::optional<ErrorValue>& y) {
    ASSERT_EQ(x.has_value(), y.has_value());
    if (!x) return;
    same(x->value, y->value);
    ASSERT_EQ(x->stats.has_value(), y->stats.has_value());
    if (!x->stats) return;
    for (auto m : {&ErrorStats::mean, &ErrorStats::std, &ErrorStats::rms, &ErrorStats::min,
                   &ErrorStats::max, &ErrorStats::standard_error})
      EXPECT_EQ(bits((*x->stats).*m), bits((*y->stats).*m));
    EXPECT_EQ(x->stats->count, y->stats->count);
  };
  for (std::size_t p = 0; p < a.probes.size(); ++p) {
    SCOPED_TRACE("probe " + std::to_string(p));
    const ProbeResult &x = a.probes[p], &y = b.probes[p];
    EXPECT_EQ(bits(x.gamma), bits(y.gamma));
    same(x.fluid.discrete, y.fluid.discrete);
    same(x.fluid.exact, y.fluid.exact);
    same(x.boundary.discrete, y.boundary.discrete);
    same(x.boundary.exact, y.boundary.exact);
    same_error(x.E_dx, y.E_dx);
    same_error(x.E_dl, y.E_dl);
    same_error(x.E_discr, y.E_discr);
    same_error(x.E_smooth, y.E_smooth);
    ASSERT_EQ(x.vectors.has_value(), y.vectors.has_value());
    if (x.vectors && x.vectors->fluid.discrete) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(bits((*x.vectors->fluid.discrete)[c]), bits((*y.vectors->fluid.discrete)[c]));
      }
    }
    EXPECT_EQ(x.cost.particles, y.cost.particles);
    EXPECT_EQ(x.cost.runs, y.cost.runs);
    EXPECT_EQ(x.cost.faces, y.cost.faces);
    EXPECT_EQ(x.cost.realizations, y.cost.realizations);
    EXPECT_EQ(x.cost.fluid_reused, y.cost.fluid_reused);
    EXPECT_EQ(x.cost.boundary_reused, y.cost.boundary_reused);
  }
}

SceneResult evaluate_with(const Scene& scene, int threads) {
  EvaluatorOptions options;
  options.threads = threads;
  return Evaluator(options).evaluate(scene);
}

Scene disordered_scene() {
  Scene s = verification::default_scene(2);
  s.particles.R_over_dx = 12;
  s.particles.disorder = {0.03, SigmaRelativeTo::R, 7, 24};
  s.probes = NormalProbes{{0.0, 0.3, 0.7}};
  return s;
}

TEST(OneEvaluationOverThreads, DisorderedRealizationsGiveTheSameBits) {
  const Scene scene = disordered_scene();
  const SceneResult one = evaluate_with(scene, 1);
  ASSERT_TRUE(one.probes[0].E_dx && one.probes[0].E_dx->stats);
  EXPECT_EQ(one.probes[0].E_dx->stats->count, 24);
  for (const int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expect_same_bits(one, evaluate_with(scene, threads));
  }
}

class LargeOrderedSumIn3d : public ::testing::TestWithParam<std::vector<Scalar>> {};

// One probe: its sum split by lattice runs; two: one probe per thread.
INSTANTIATE_TEST_SUITE_P(OneEvaluationOverThreads, LargeOrderedSumIn3d,
                         ::testing::Values(std::vector<Scalar>{0.0},
                                           std::vector<Scalar>{0.0, 0.45}));

TEST_P(LargeOrderedSumIn3d, GivesTheSameBits) {
  // R/dx = 40 in 3D: 1.3e5 particles in the support, well above the smallest split sum.
  Scene scene = verification::default_scene(3);
  scene.particles.R_over_dx = 40;
  scene.probes = NormalProbes{GetParam()};
  const SceneResult one = evaluate_with(scene, 1);
  ASSERT_GT(one.probes[0].cost.particles, 100000);
  for (const int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expect_same_bits(one, evaluate_with(scene, threads));
  }
}

TEST(OneEvaluationOverThreads, ThreadsBelowOneAreRefused) {
  EvaluatorOptions options;
  options.threads = 0;
  EXPECT_THROW(Evaluator{options}, std::invalid_argument);
}

/// A sweep's scenes: 3 R/dx x 4 R/dl with disorder, every fluid term shared by 4 scenes and
/// every boundary term by 3.
std::vector<Scene> sweep_scenes() {
  std::vector<Scene> scenes;
  for (const Scalar dx : {4.0, 6.0, 8.0}) {
    for (const Scalar dl : {2.0, 3.0, 4.0, 5.0}) {
      Scene s = disordered_scene();
      s.particles.R_over_dx = dx;
      s.particles.disorder.realizations = 5;
      s.faces.R_over_dl = dl;
      scenes.push_back(s);
    }
  }
  return scenes;
}

TEST(ScenesAtOnce, ComputeEachSharedTermOnceAndReportAsOneByOne) {
  const std::vector<Scene> scenes = sweep_scenes();
  Evaluator sequential;
  std::vector<SceneResult> expected;
  for (const Scene& s : scenes) expected.push_back(sequential.evaluate(s));
  const WorkCounters want = sequential.counters();
  EXPECT_EQ(want.fluid_discrete, 3 * 3);     // R/dx x probes
  EXPECT_EQ(want.boundary_discrete, 4 * 3);  // R/dl x probes

  for (const int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    Evaluator shared;
    const std::vector<SceneResult> got = shared.evaluate_all(scenes, threads);
    ASSERT_EQ(got.size(), scenes.size());
    const WorkCounters c = shared.counters();
    EXPECT_EQ(c.fluid_discrete, want.fluid_discrete);
    EXPECT_EQ(c.boundary_discrete, want.boundary_discrete);
    EXPECT_EQ(c.fluid_exact, want.fluid_exact);
    EXPECT_EQ(c.boundary_exact, want.boundary_exact);
    EXPECT_EQ(c.cache_hits, want.cache_hits);
    EXPECT_EQ(c.particles_generated, want.particles_generated);
    EXPECT_EQ(c.faces_generated, want.faces_generated);
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      SCOPED_TRACE("scene " + std::to_string(i));
      expect_same_bits(expected[i], got[i]);
    }
  }
}

TEST(ScenesAtOnce, AClaimDroppedUnfinishedGivesItsTermsBack) {
  const Scene scene = disordered_scene();
  Evaluator evaluator;
  { const Evaluator::Claim dropped = evaluator.claim(scene); }
  const SceneResult r = evaluator.evaluate(scene);
  EXPECT_FALSE(r.probes[0].cost.fluid_reused);
  EXPECT_EQ(evaluator.counters().fluid_discrete, 3);
}

TEST(ScenesAtOnce, TheFirstFailingSceneIsRethrownAndNoSceneAfterItIsClaimed) {
  std::vector<Scene> scenes = sweep_scenes();
  scenes[5].particles.R_over_dx = -1;
  scenes[8].faces.R_over_dl = -1;  // a later failure of another key: not the one reported
  Evaluator sequential;
  for (std::size_t i = 0; i < 5; ++i) sequential.evaluate(scenes[i]);
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    Evaluator shared;
    try {
      shared.evaluate_all(scenes, threads);
      ADD_FAILURE() << "no exception";
    } catch (const InvalidScene& e) {
      EXPECT_EQ(e.key(), "particles.R_over_dx");
    }
    // Scenes 0 to 4 and nothing else: the counters of evaluating those one by one.
    EXPECT_EQ(shared.counters().fluid_discrete, sequential.counters().fluid_discrete);
    EXPECT_EQ(shared.counters().boundary_discrete, sequential.counters().boundary_discrete);
    EXPECT_EQ(shared.counters().cache_hits, sequential.counters().cache_hits);
  }
}

TEST(ScenesAtOnce, NoScenesGiveNoResultsAndThreadsBelowOneAreRefused) {
  Evaluator evaluator;
  EXPECT_TRUE(evaluator.evaluate_all({}, 2).empty());
  const std::vector<Scene> scenes = sweep_scenes();
  EXPECT_THROW(evaluator.evaluate_all(scenes, 0), std::invalid_argument);
  EXPECT_EQ(evaluator.counters().fluid_discrete, 0);
}

}  // namespace
}  // namespace sphbim::test
