// Stiff fields, round-off of long sums, vanishing denominators and extreme ratios:
// the continuous references against the tests' own 1D integrals of closed forms, their error
// estimates against the true error, the compensated lattice sum against an exact sum, and a
// grid of extreme scenes that must each give finite numbers or a named refusal, never a NaN.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "geometry/plane_geometry.hpp"
#include "independent.hpp"
#include "numerics/quadrature.hpp"
#include "numerics/sums.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/exact_sum.hpp"
#include "sphbim/verification/references_1d.hpp"
#include "sphbim/verification/results.hpp"
#include "sphbim/verification/scenes.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::error_value;

using verification::ExactSum;
using verification::graded_breaks;
using verification::line_cosine_integral;
using verification::probe_at;
using verification::smoothed_gradient_1d;
using verification::uniform_breaks;

const RefKernel kC2{KernelType::wendland_c2, 1.0, 2};

// --- 1. stiff fields ----------------------------------------------------------------------------

struct StiffCase {
  double lambda_or_k;
  double d;
};

class ExponentialLayer : public ::testing::TestWithParam<StiffCase> {};

TEST_P(ExponentialLayer, ReferencesMatchA1DClosedFormWithinTheirEstimates) {
  const double lambda = GetParam().lambda_or_k, d = GetParam().d;
  const ProbeResult p = probe_at(verification::exponential_layer(lambda), d);
  const auto dphi = [&](long double x) { return -std::exp(-x / lambda) / lambda; };
  const double T = smoothed_gradient_1d(kC2, dphi, d, graded_breaks(lambda / 4, d + 1.0));
  const double got = (p.fluid.exact.value() + p.boundary.exact.value()) * p.gamma;
  const double estimate =
      (p.fluid.exact_error_estimate.value() + p.boundary.exact_error_estimate.value()) * p.gamma;
  // The promise, and the estimate covers the true error (up to the 1D rule's round-off).
  EXPECT_WITHIN(got, T, (Tolerance{0, 1e-10}));
  EXPECT_LE(std::abs(got - T), estimate + 1e-14 * std::abs(T));
  // phi = 1 on the wall: the boundary term is -S(d), the kernel's integral along the wall.
  EXPECT_WITHIN(p.boundary.exact.value() * p.gamma, -plane_integral(kC2, d), (Tolerance{0, 1e-12}));
  // E_smooth from its own reference.
  EXPECT_WITHIN(error_value(p.E_smooth), p.exact_gradient - T / p.gamma, (Tolerance{1e-13, 1e-10}));
}

INSTANTIATE_TEST_SUITE_P(LambdaDownTo1e4, ExponentialLayer,
                         ::testing::Values(StiffCase{1e-1, 0.0}, StiffCase{1e-2, 0.0},
                                           StiffCase{1e-3, 0.0}, StiffCase{1e-3, 1e-14},
                                           StiffCase{1e-3, 0.25}, StiffCase{1e-2, 0.5},
                                           StiffCase{1e-1, 0.9}, StiffCase{1.0 / 9999, 0.0},
                                           StiffCase{1.0 / 9999, 0.01}));

class Oscillation : public ::testing::TestWithParam<StiffCase> {};

TEST_P(Oscillation, SineAcrossTheWallMatchesA1DClosedForm) {
  const double k = GetParam().lambda_or_k, d = GetParam().d;
  Scene s;
  s.quantity = Gradient{SineField{1.0, Vec3Param(k, 0, 0), 0.0}};
  s.outputs = OutputSet{true, false, false, false, true};
  const ProbeResult p = probe_at(s, d);
  const auto dphi = [&](long double x) { return k * std::cos(k * x); };
  const double T = smoothed_gradient_1d(kC2, dphi, d, uniform_breaks(1.0 / k, d + 1.0));
  const double got = (p.fluid.exact.value() + p.boundary.exact.value()) * p.gamma;
  const double estimate =
      (p.fluid.exact_error_estimate.value() + p.boundary.exact_error_estimate.value()) * p.gamma;
  // The smoothed gradient of a fast sine is tiny (T ~ 1e-5 at kR = 100) while the integrands
  // are O(1): the promise is 1e-10 of T or the reported estimate, which covers the true error.
  EXPECT_LE(std::abs(got - T), std::max(1e-10 * std::abs(T), estimate)) << "T = " << T;
  EXPECT_LE(std::abs(got - T), estimate + 1e-14);
  EXPECT_WITHIN(error_value(p.E_smooth), p.exact_gradient - T / p.gamma, (Tolerance{1e-12, 1e-12}));
}

TEST_P(Oscillation, CosineAlongTheWallHasFEqualMinusBAndB1DClosedForm) {
  const double k = GetParam().lambda_or_k;
  Scene s;
  s.quantity = Gradient{SineField{1.0, Vec3Param(0, k, 0), 0.5 * kPi}};
  s.outputs = OutputSet{true, false, false, false, true};
  const ProbeResult p = probe_at(s, 0.0);
  const double B = -line_cosine_integral(kC2, k, 0.0);  // -int cos(k t) W(|t|) dt
  EXPECT_WITHIN(p.boundary.exact.value() * p.gamma, B, (Tolerance{1e-15, 1e-10}));
  EXPECT_LE(std::abs(p.fluid.exact.value() + p.boundary.exact.value()),
            p.fluid.exact_error_estimate.value() + p.boundary.exact_error_estimate.value());
  EXPECT_EQ(error_value(p.E_smooth), 0.0) << "d phi/dx = 0: the smoothed gradient is exactly zero";
}

INSTANTIATE_TEST_SUITE_P(KRUpTo100, Oscillation,
                         ::testing::Values(StiffCase{10, 0.0}, StiffCase{100, 0.0},
                                           StiffCase{100, 0.5}));

TEST(StiffFields, FieldsThatOverflowOrCannotBeResolvedAreRefusedWithTheirKey) {
  Scene s;
  s.quantity = Gradient{ExponentialField{1.0, Vec3Param(1e3, 0, 0)}};  // e^1000 at x = d + R = 1
  try {
    validate(s);
    ADD_FAILURE() << "exp(1000 x) accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "field");
  }
  s.quantity = Gradient{ExponentialField{1.0, Vec3Param(6e2, 0, 0)}};  // e^600 = 4e260 > 1e250
  EXPECT_THROW(validate(s), InvalidScene);
  s.quantity = Gradient{ExponentialField{1.0, Vec3Param(5e2, 0, 0)}};  // e^500 = 1.4e217: accepted
  EXPECT_NO_THROW(validate(s));
  s.quantity = Gradient{SineField{1.0, Vec3Param(0, 1000.5, 0), 0}};
  try {
    validate(s);
    ADD_FAILURE() << "kR = 1000.5 accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "field.k");
  }
  s.quantity = Gradient{SineField{1.0, Vec3Param(0, 999, 0), 0}};
  EXPECT_NO_THROW(validate(s));
}

// A layer thinner than R / 1e4 is refused by its key (the layer suite above evaluates one at
// the limit). |k| = 1e300 once reached the references, whose panels graded from 1 / |k| = 0 never
// ended: the plane's bound saw nothing through the overflowed norm.
TEST(Limits, LayersThinnerThanTheLimitAreRefusedByTheirKey) {
  Scene s;
  for (const Vec3Param& k :
       {Vec3Param(-10001, 0, 0), Vec3Param(-9999, 500, 0), Vec3Param(1e300, 0, 0),
        Vec3Param(-1e300, 0, 0), Vec3Param(-1e200, 1e200, 0)}) {
    s.quantity = Gradient{ExponentialField{1.0, k}};
    try {
      validate(s);
      ADD_FAILURE() << "k = " << k.transpose() << " accepted";
    } catch (const InvalidScene& e) {
      EXPECT_EQ(e.key(), "field.k");
    }
  }
  // In 2D the z component of k plays no part.
  s.quantity = Gradient{ExponentialField{1.0, Vec3Param(-9999, 0.5, 1e300)}};
  EXPECT_NO_THROW(validate(s));
}

TEST(Panels, ResolveALayerThatOneRuleCannotSee) {
  // exp(-x / 1e-6) on [0, 1]: every K15 node of the single panel sees ~0, so it "converges" to
  // a wrong value; graded panels get 1e-6 (1 - e^-1e6) to round-off.
  auto f = [](double x) { return std::exp(-x / 1e-6); };
  const auto one = integrate_adaptive(f, 0.0, 1.0, 1e-13);
  std::vector<double> breaks = {0.0};
  for (double x = 1e-6; x < 1.0; x *= 2) breaks.push_back(x);
  breaks.push_back(1.0);
  const auto graded = integrate_adaptive_panels(f, breaks, 1e-13);
  ASSERT_TRUE(graded.converged);
  EXPECT_WITHIN(graded.value, 1e-6, (Tolerance{0, 1e-13}));
  EXPECT_GT(std::abs(one.value - 1e-6), 1e-3 * 1e-6) << "the single panel should miss the layer";
}

// --- 2. round-off -------------------------------------------------------------------------------

TEST(RoundOff, CompensatedLatticeSumOfMillionsOfTermsStaysBelow1e13WhereANaiveSumDoesNot) {
  // Probe at d = R (the whole support), phi = 100 + x: the constant part cancels between the
  // two halves, so the 3.3e6 terms have a condition number ~ 300.
  const double c = 100, d = 1.0, dx = 1.0 / 1024;
  const RefLattice lattice{dx, Vec2(0.5, 0.0)};
  ExactSum exact;
  double naive = 0;
  long n = 0;
  for_each_site_in_support(lattice, d, 1.0, [&](const Vec2& x) {
    const double term = (c + x.x()) * kC2.G(std::hypot(d - x.x(), x.y())) * (d - x.x()) * dx * dx;
    exact.add(term);
    naive += term;
    ++n;
  });
  // R = 1: the pipeline's units of R are the test's lengths.
  const Kernel kernel = make_kernel(KernelType::wendland_c2, 1.0, 2);
  const detail::Lattice unit_lattice{dx, Vec3(0.5, 0.0, 0.0), 2};
  const Vec3 x(d, 0.0, 0.0);
  const detail::VectorSample engine =
      detail::fluid_sum(kernel, AffineField{c, Vec3Param(1, 0, 0)}, Operator::plain,
                        detail::PlaneGeometry(2), unit_lattice, x);
  const double ref = exact.value();
  EXPECT_GE(n, 1'000'000);
  EXPECT_EQ(engine.points, n);
  EXPECT_LE(relative_difference(engine.value.x(), ref), 1e-13);
  EXPECT_GT(relative_difference(naive, ref), 1e-13) << "the data must be hard for a naive sum";
}

TEST(RoundOff, BoundaryReferenceStaysRelativeAsItsValueVanishesAtTheEdgeOfTheSupport) {
  // B -> 0 like (1 - delta)^4.5; its error estimate must shrink with it (a round-off floor on
  // the scale of W(0) would swamp it), for the plain and the difference forms.
  for (const Operator op : {Operator::plain, Operator::difference}) {
    Scene s;
    s.op = op;
    for (int e = 2; e <= 14; e += 2) {
      const double delta = 1.0 - std::pow(10.0, -e);
      const ProbeResult p = probe_at(s, delta);
      // phi_s = 1 (plain) or phi_s - phi_i = -delta (difference) along the wall.
      const double weight = op == Operator::plain ? 1.0 : -delta;
      const double expected = -weight * plane_integral(kC2, delta);
      SCOPED_TRACE(std::string(to_string(op)) + ", 1 - d/R = 1e-" + std::to_string(e));
      EXPECT_WITHIN(p.boundary.exact.value() * p.gamma, expected, (Tolerance{0, 1e-11}));
      EXPECT_LE(p.boundary.exact_error_estimate.value(),
                1e-12 * std::abs(p.boundary.exact.value()));
      EXPECT_TRUE(std::isfinite(error_value(p.E_dl)));
    }
  }
}

// --- 3. extreme ratios --------------------------------------------------------------------------

/// Every number of a result is finite (an undefined relative error is empty, never NaN).
::testing::AssertionResult all_finite(const SceneResult& r) {
  auto bad = [](const std::optional<ErrorValue>& e) {
    if (!e) return false;
    if (e->value && !std::isfinite(*e->value)) return true;
    if (e->stats && !(std::isfinite(e->stats->mean) && std::isfinite(e->stats->rms) &&
                      std::isfinite(e->stats->std)))
      return true;
    return false;
  };
  for (const ProbeResult& p : r.probes) {
    const double numbers[] = {p.gamma,
                              p.fluid.exact.value(),
                              p.fluid.discrete.value(),
                              p.boundary.exact.value(),
                              p.boundary.discrete.value(),
                              p.exact_gradient,
                              p.fluid.exact_error_estimate.value(),
                              p.boundary.exact_error_estimate.value()};
    for (const double v : numbers)
      if (!std::isfinite(v)) return ::testing::AssertionFailure() << "d/R " << p.d_over_R;
    if (bad(p.E_dx) || bad(p.E_dl) || bad(p.E_discr) || bad(p.E_smooth))
      return ::testing::AssertionFailure() << "an error is not finite at d/R " << p.d_over_R;
  }
  return ::testing::AssertionSuccess();
}

TEST(ExtremeScenes, EachGivesFiniteNumbersOrANamedRefusal) {
  int evaluated = 0, refused = 0;
  for (const double rdx : {1.0, 3.7, 256.0}) {
    for (const double rdl : {0.1, 0.37, 1e5}) {
      for (const double sigma : {0.0, 0.5}) {
        for (const double R : {1e-8, 1.0, 1e8}) {
          for (const double origin : {0.0, 1e8}) {
            Scene s;
            s.kernel.R = R;
            s.quantity = Gradient{AffineField{1.0, Vec3Param(1.0 / R, 0.3 / R, 0)}};
            s.particles.R_over_dx = rdx;
            s.particles.disorder = {sigma, SigmaRelativeTo::dx, 7, 3};
            s.faces.R_over_dl = rdl;
            s.origin_along_wall = origin;
            s.probes = NormalProbes{{0.0, 1e-14, 0.5, 1.0 - 1e-14, 1.0}};
            SCOPED_TRACE("R/dx " + std::to_string(rdx) + ", R/dl " + std::to_string(rdl) +
                         ", sigma " + std::to_string(sigma) + " dx, R " + std::to_string(R));
            try {
              EXPECT_TRUE(all_finite(evaluate(s)));
              ++evaluated;
            } catch (const InvalidScene& e) {
              EXPECT_FALSE(e.key().empty());
              ++refused;
            } catch (const NumericalError& e) {
              EXPECT_NE(std::string(e.what()), "");
              ++refused;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(evaluated, 108) << refused << " refused: none of these scenes is out of range";
}

TEST(ExtremeScenes, StiffFieldsAtEveryExtremeProbeAreFinite) {
  const Field fields[] = {
      ExponentialField{1.0, Vec3Param(-1e3, 0, 0)}, ExponentialField{2.0, Vec3Param(-1e3, 5.0, 0)},
      SineField{1.0, Vec3Param(100, 0, 0), 0.2}, SineField{1.0, Vec3Param(0, 100, 0), 0.5 * kPi}};
  for (const Field& f : fields) {
    for (const Operator op : {Operator::plain, Operator::difference}) {
      // The sines' references cost ~0.05 s a probe: the two extreme probes only (the
      // catalogue and the tests above cover d = 0 and 0.5).
      if (std::holds_alternative<SineField>(f) && op == Operator::difference) continue;
      Scene s;
      s.quantity = Gradient{f};
      s.op = op;
      s.probes = NormalProbes{{1e-14, 1.0 - 1e-14}};
      EXPECT_TRUE(all_finite(evaluate(s))) << field_type_name(f) << ", " << to_string(op);
    }
  }
}

}  // namespace
}  // namespace sphbim::test
