// Particle disorder: bitwise reproducible per seed, sigma = 0 evaluates one realization, the
// statistics over many realizations, and the mean against an independent Monte Carlo estimate
// (the test's own lattice, random numbers and sums).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <vector>

#include "independent.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/results.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

Scene disordered_scene(double sigma, std::uint64_t seed, int realizations) {
  Scene scene;
  scene.particles.disorder.sigma = sigma;
  scene.particles.disorder.seed = seed;
  scene.particles.disorder.realizations = realizations;
  return scene;
}

/// Bitwise identity is the property under test here, so doubles are compared by their bits.
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

void expect_same_bits(const ErrorValue& a, const ErrorValue& b, const char* what) {
  ASSERT_EQ(a.value.has_value(), b.value.has_value()) << what;
  ASSERT_EQ(a.stats.has_value(), b.stats.has_value()) << what;
  if (a.value) {
    EXPECT_TRUE(same_bits(*a.value, *b.value)) << what;
  }
  if (a.stats) {
    const ErrorStats &s = *a.stats, &t = *b.stats;
    EXPECT_TRUE(same_bits(s.mean, t.mean)) << what;
    EXPECT_TRUE(same_bits(s.std, t.std)) << what;
    EXPECT_TRUE(same_bits(s.rms, t.rms)) << what;
    EXPECT_TRUE(same_bits(s.min, t.min)) << what;
    EXPECT_TRUE(same_bits(s.max, t.max)) << what;
    EXPECT_TRUE(same_bits(s.standard_error, t.standard_error)) << what;
    EXPECT_EQ(s.count, t.count) << what;
  }
}

void expect_same_bits(const std::optional<ErrorValue>& a, const std::optional<ErrorValue>& b,
                      const char* what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a) expect_same_bits(*a, *b, what);
}

void expect_same_bits(const SceneResult& a, const SceneResult& b) {
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    const ProbeResult &p = a.probes[i], &q = b.probes[i];
    EXPECT_TRUE(same_bits(p.fluid.discrete.value(), q.fluid.discrete.value()));
    EXPECT_TRUE(same_bits(p.boundary.discrete.value(), q.boundary.discrete.value()));
    expect_same_bits(p.E_dx, q.E_dx, "E_dx");
    expect_same_bits(p.E_dl, q.E_dl, "E_dl");
    expect_same_bits(p.E_discr, q.E_discr, "E_discr");
    expect_same_bits(p.E_smooth, q.E_smooth, "E_smooth");
    EXPECT_EQ(p.cost.particles, q.cost.particles);
  }
}

const ErrorStats& stats(const ErrorValue& e) {
  EXPECT_TRUE(e.stats.has_value()) << "expected statistics over several realizations";
  static const ErrorStats none;
  return e.stats ? *e.stats : none;
}

const ErrorStats& stats(const std::optional<ErrorValue>& e) {
  EXPECT_TRUE(e.has_value()) << "expected an error the outputs asked for";
  static const ErrorStats none;
  return e ? stats(*e) : none;
}

TEST(Disorder, IsBitwiseReproduciblePerSeed) {
  Scene scene = disordered_scene(0.05, 42, 20);
  scene.probes = NormalProbes{{0.0, 0.4}};
  const SceneResult a = evaluate(scene);
  const SceneResult b = evaluate(scene);
  expect_same_bits(a, b);
  EvaluatorOptions no_reuse;
  no_reuse.reuse_terms = false;
  Evaluator evaluator(no_reuse);
  expect_same_bits(a, evaluator.evaluate(scene));
}

TEST(Disorder, DifferentSeedsGiveDifferentRealizations) {
  const ProbeResult a = evaluate(disordered_scene(0.05, 1, 20)).probes.at(0);
  const ProbeResult b = evaluate(disordered_scene(0.05, 2, 20)).probes.at(0);
  EXPECT_FALSE(same_bits(stats(a.E_discr).mean, stats(b.E_discr).mean));
  EXPECT_FALSE(same_bits(a.fluid.discrete.value(), b.fluid.discrete.value()));
  // The faces are not disordered.
  EXPECT_WITHIN(a.boundary.discrete.value(), b.boundary.discrete.value(), tol::kRoundOff);
}

TEST(Disorder, ZeroSigmaEvaluatesOneRealization) {
  const ProbeResult many = evaluate(disordered_scene(0.0, 3, 50)).probes.at(0);
  const ProbeResult one = evaluate(disordered_scene(0.0, 3, 1)).probes.at(0);
  EXPECT_EQ(many.cost.realizations, 1);
  EXPECT_FALSE(many.E_discr->stats.has_value());
  EXPECT_WITHIN(error_value(many.E_discr), error_value(one.E_discr), tol::kRoundOff);
  EXPECT_WITHIN(many.fluid.discrete.value(), one.fluid.discrete.value(), tol::kRoundOff);
}

TEST(Disorder, OneRealizationReportsAValue) {
  const ProbeResult p = evaluate(disordered_scene(0.05, 3, 1)).probes.at(0);
  EXPECT_EQ(p.cost.realizations, 1);
  ASSERT_TRUE(p.E_dx.has_value());
  EXPECT_TRUE(p.E_dx->value.has_value());
  EXPECT_FALSE(p.E_dx->stats.has_value());
}

// --- statistics over 1000 realizations ----------------------------------------------------

constexpr int kRealizations = 1000;
/// Agreement of two Monte Carlo means: within 4 combined standard errors (a false alarm has
/// probability 6e-5, and the seeds are fixed).
constexpr double kStandardErrors = 4;

TEST(Disorder, ReportsTheMeanWithItsStandardError) {
  const ProbeResult p = evaluate(disordered_scene(0.05, 11, kRealizations)).probes.at(0);
  EXPECT_EQ(p.cost.realizations, kRealizations);
  for (const std::optional<ErrorValue>* e : {&p.E_dx, &p.E_discr}) {
    const ErrorStats& s = stats(*e);
    EXPECT_EQ(s.count, kRealizations);
    EXPECT_EQ(s.undefined, 0);
    EXPECT_GT(s.std, 0.0);
    EXPECT_WITHIN(s.standard_error, s.std / std::sqrt(double(kRealizations)), tol::kRoundOff);
    EXPECT_LE(s.min, s.mean);
    EXPECT_LE(s.mean, s.max);
    EXPECT_GE(s.rms, std::abs(s.mean));
    // rms^2 = mean^2 + std^2 (population std) or mean^2 + (n-1)/n std^2 (sample std).
    const double n = kRealizations;
    EXPECT_GE(s.rms * s.rms * (1 + 1e-12), s.mean * s.mean + (n - 1) / n * s.std * s.std);
    EXPECT_LE(s.rms * s.rms, (s.mean * s.mean + s.std * s.std) * (1 + 1e-12));
  }
  // The discrete terms are the means over the realizations, so E_discr's mean follows from them.
  const double total_exact = p.fluid.exact.value() + p.boundary.exact.value();
  const double total_discrete = p.fluid.discrete.value() + p.boundary.discrete.value();
  EXPECT_WITHIN(stats(p.E_discr).mean, total_exact - total_discrete, (Tolerance{1e-13, 1e-12}));
  // E_dx is an absolute value per realization.
  EXPECT_GE(stats(p.E_dx).min, 0.0);
}

TEST(Disorder, IndependentHalvesAgreeWithinTheirStandardErrors) {
  const ErrorStats a =
      stats(evaluate(disordered_scene(0.05, 101, kRealizations / 2)).probes.at(0).E_discr);
  const ErrorStats b =
      stats(evaluate(disordered_scene(0.05, 202, kRealizations / 2)).probes.at(0).E_discr);
  const double combined = std::hypot(a.standard_error, b.standard_error);
  EXPECT_LE(std::abs(a.mean - b.mean), kStandardErrors * combined);
}

/// The test's own Monte Carlo of E_discr for the paper's scene at the wall (R = 1, phi = x + 1,
/// plain operator): displacements N(0, sigma^2) per coordinate, a draw that leaves the fluid is
/// redrawn; sites up to 8 sigma outside the support are displaced.
struct MonteCarlo {
  double mean = 0, std = 0, standard_error = 0;
};

MonteCarlo independent_E_discr(double R_over_dx, double sigma, double R_over_dl, int n,
                               std::uint64_t seed) {
  const RefKernel k{KernelType::wendland_c2, 1.0, 2};
  const double dx = 1 / R_over_dx, gamma = 0.5;
  const Field phi = AffineField{};
  const double boundary =
      ref_boundary_sum(k, phi, Operator::plain, 0.0, RefFaces{1 / R_over_dl}, gamma);
  std::vector<Vec2> sites;
  for_each_site_in_support(RefLattice{dx, Vec2(0.5, 0.0)}, 0.0, 1 + 8 * sigma,
                           [&](const Vec2& x) { sites.push_back(x); });
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  double sum = 0, sum2 = 0;
  for (int r = 0; r < n; ++r) {
    long double fluid = 0;
    for (const Vec2& s : sites) {
      double x = s.x() + normal(rng);
      while (x <= 0) x = s.x() + normal(rng);
      const double y = s.y() + normal(rng);
      const double dist = std::hypot(x, y);
      if (dist < 1) fluid += (x + 1) * k.G(dist) * (0 - x);
    }
    // The exact smoothed gradient of an affine field is grad phi . e_x = 1.
    const double e = 1 - (static_cast<double>(fluid) * dx * dx / gamma + boundary);
    sum += e;
    sum2 += e * e;
  }
  MonteCarlo mc;
  mc.mean = sum / n;
  mc.std = std::sqrt((sum2 - n * mc.mean * mc.mean) / (n - 1));
  mc.standard_error = mc.std / std::sqrt(double(n));
  return mc;
}

class DisorderMonteCarloTest : public ::testing::TestWithParam<double> {};

TEST_P(DisorderMonteCarloTest, MeanAgreesWithAnIndependentMonteCarlo) {
  const double sigma = GetParam();
  const ProbeResult p = evaluate(disordered_scene(sigma, 12345, kRealizations)).probes.at(0);
  const ErrorStats& s = stats(p.E_discr);
  const MonteCarlo mc = independent_E_discr(4, sigma, 4, kRealizations, 777);
  EXPECT_LE(std::abs(s.mean - mc.mean),
            kStandardErrors * std::hypot(s.standard_error, mc.standard_error))
      << "engine " << s.mean << " +- " << s.standard_error << ", independent " << mc.mean << " +- "
      << mc.standard_error;
  // The spread agrees too (the std of a std estimate from 1000 draws is ~2%).
  EXPECT_WITHIN(s.std, mc.std, (Tolerance{0, 0.15}));
}

// The paper's sigma = 0.05 R, and a strong disorder where many draws leave the fluid and are
// redrawn (the redraw rule then shapes the mean).
INSTANTIATE_TEST_SUITE_P(Sigmas, DisorderMonteCarloTest, ::testing::Values(0.05, 0.15),
                         [](const ::testing::TestParamInfo<double>& tp) {
                           return "sigma_" + std::to_string(static_cast<int>(tp.param * 100)) +
                                  "_percent_of_R";
                         });

TEST(Disorder, SigmaRelativeToDxOrRGivesTheSameDisplacements) {
  for (const double R_over_dx : {4.0, 3.0}) {
    Scene by_R = disordered_scene(0.05, 5, 50);
    by_R.particles.R_over_dx = R_over_dx;
    Scene by_dx = by_R;
    by_dx.particles.disorder.relative_to = SigmaRelativeTo::dx;
    by_dx.particles.disorder.sigma = 0.05 * R_over_dx;  // sigma_dx dx = sigma_R R
    const ProbeResult a = evaluate(by_R).probes.at(0), b = evaluate(by_dx).probes.at(0);
    EXPECT_WITHIN(b.fluid.discrete.value(), a.fluid.discrete.value(), (Tolerance{0, 1e-10}))
        << "R/dx = " << R_over_dx;
    EXPECT_WITHIN(stats(b.E_discr).mean, stats(a.E_discr).mean, (Tolerance{1e-12, 1e-10}));
    EXPECT_WITHIN(stats(b.E_discr).std, stats(a.E_discr).std, (Tolerance{1e-12, 1e-10}));
  }
}

}  // namespace
}  // namespace sphbim::test
