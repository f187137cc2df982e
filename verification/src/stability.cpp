#include "sphbim/stability.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "numerics/quadrature.hpp"
#include "sphbim/evaluator.hpp"
#include "sphbim/wall.hpp"

namespace sphbim {
namespace {

// ---------------------------------------------------------------------------------------------
// Helpers

/// x as the C formats "%.*e", "%.*f" and "%.*g" write it (std::to_chars is specified so), for
/// the observations: the engine includes no I/O header. 512 characters hold any double in
/// fixed notation at the few digits asked for here.
std::string to_text(Scalar x, std::chars_format style, int precision) {
  char buffer[512];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, x, style, precision);
  return error == std::errc{} ? std::string(buffer, end) : std::string("(unprintable)");
}
std::string sci(Scalar x, int digits) {
  return to_text(x, std::chars_format::scientific, digits);
}
std::string fixed(Scalar x, int digits) {
  return to_text(x, std::chars_format::fixed, digits);
}
std::string general(Scalar x, int digits) {
  return to_text(x, std::chars_format::general, digits);
}

/// The default scene (phi = 1 + x, R/dx = R/dl = 4, Wendland C2) in 2 or 3 dimensions.
Scene scene_in(int dimension, OutputSet outputs = {}) {
  Scene s;
  s.dimension = dimension;
  s.outputs = outputs;
  return s;
}

ProbeResult probe(Scene scene, Scalar d_over_R) {
  scene.probes = NormalProbes{{d_over_R}};
  return evaluate(scene).probes.at(0);
}

/// |a - b| / |b|, or |a - b| when b = 0.
Scalar rel(Scalar a, Scalar b) {
  return b == 0.0 ? std::abs(a - b) : std::abs(a - b) / std::abs(b);
}

/// S(s): the integral of the Wendland C2 kernel of support R over the line (2D) or the plane
/// (3D) at distance s, |grad gamma| of a planar wall at that distance (formulas.md's closed
/// forms up to 3/4, a cancellation-free quadrature beyond).
Scalar wall_integral_c2(Scalar s, Scalar R, int dimension) {
  static const Kernel kernel_2d = make_kernel(KernelType::wendland_c2, 1.0, 2);
  static const Kernel kernel_3d = make_kernel(KernelType::wendland_c2, 1.0, 3);
  const Kernel& kernel = dimension == 2 ? kernel_2d : kernel_3d;
  return plane_wall_factor(kernel, std::min(std::abs(s) / R, 1.0)).grad_gamma_normal / R;
}

/// int_Omega W grad phi . e_x for a field phi(x) of x alone, as a 1D integral: the kernel
/// integrated over each line (3D: plane) x = const is wall_integral_c2, so the reference
/// reduces to int_0^{d+R} phi'(x) S(|x - d|) dx. Panels: at x = d (|s|^4 log|s| there in 2D), at
/// x = 0 and on `scale` (a layer's thickness or an oscillation's 1/k), so each panel is smooth.
template <class Dphi>
Scalar smoothed_gradient_1d(const Dphi& dphi, Scalar d, Scalar R, Scalar scale, bool graded,
                            int dimension) {
  std::vector<Scalar> breaks = {0.0};
  const Scalar end = d + R;
  if (graded) {
    for (Scalar x = scale; x < end; x *= 2.0) breaks.push_back(x);
  } else {
    const auto n = static_cast<int>(std::ceil(end / scale));
    for (int i = 1; i < n; ++i) breaks.push_back(end * i / n);
  }
  breaks.push_back(end);
  if (d > 0.0) breaks.push_back(d);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  const auto res = integrate_adaptive_panels(
      [&](Scalar x) { return dphi(x) * wall_integral_c2(x - d, R, dimension); }, breaks, 1e-15, 0.0,
      20000);
  if (!res.converged) throw NumericalError("stability: 1D reference did not converge");
  return res.value;
}

/// (F + B) gamma, the reference estimates included, against an independent value `expected`.
struct SmoothCheck {
  Scalar difference = 0, bound = 0;
};
SmoothCheck smoothed_check(const ProbeResult& p, Scalar expected, Scalar rel_tol) {
  const Scalar got = (p.fluid.exact.value() + p.boundary.exact.value()) * p.gamma;
  const Scalar estimates = (p.fluid.exact_error_estimate.value() + p.boundary.exact_error_estimate.value()) * p.gamma;
  return {std::abs(got - expected), rel_tol * std::abs(expected) + estimates};
}

/// Least-squares order p of e ~ ratio^-p, ratio = R/dx or R/dl (the slope of log e against
/// log h, h = 1/ratio).
Scalar observed_order(const std::vector<Scalar>& ratios, const std::vector<Scalar>& e) {
  Scalar sx = 0, sy = 0, sxx = 0, sxy = 0;
  const auto n = static_cast<Scalar>(ratios.size());
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    const Scalar x = -std::log(ratios[i]), y = std::log(std::abs(e[i]));
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// The error's single value, NaN where it has none (not asked for, or undefined).
Scalar value_of(const std::optional<ErrorValue>& e) {
  return e && e->value ? *e->value : std::nan("");
}

void set_R_over_dx(Scene& s, Scalar ratio) {
  s.particles.R_over_dx = ratio;
}
void set_R_over_dl(Scene& s, Scalar ratio) {
  s.faces.R_over_dl = ratio;
}

/// The probe at the wall once per ratio, `refine` (set_R_over_dx or set_R_over_dl) applying it
/// (the scene's own first probe when it gives points: a polygon wall's probe.)
std::vector<ProbeResult> refined_at_wall(Scene s, const std::vector<Scalar>& ratios,
                                         void (*refine)(Scene&, Scalar)) {
  std::vector<ProbeResult> results;
  for (const Scalar ratio : ratios) {
    refine(s, ratio);
    results.push_back(std::holds_alternative<PointProbes>(s.probes) ? evaluate(s).probes.at(0)
                                                                    : probe(s, 0.0));
  }
  return results;
}

/// One error of every result, NaN where it has no value.
std::vector<Scalar> errors_of(const std::vector<ProbeResult>& results,
                              std::optional<ErrorValue> ProbeResult::*error) {
  std::vector<Scalar> e;
  for (const ProbeResult& p : results) e.push_back(value_of(p.*error));
  return e;
}

/// The numbers, each as sci(x, digits), separated by spaces.
std::string list(const std::vector<Scalar>& xs, int digits) {
  std::string text;
  for (const Scalar x : xs) text.append(text.empty() ? "" : " ").append(sci(x, digits));
  return text;
}

Scene exponential_layer(Scalar lambda_over_R, int dimension) {
  Scene s = scene_in(dimension);
  s.quantity = Gradient{ExponentialField{1.0, Vec3Param(-1.0 / lambda_over_R, 0.0, 0.0)}};
  return s;
}

// ---------------------------------------------------------------------------------------------
// Stiff fields: the continuous references against 1D closed-form integrals

StabilityOutcome exp_layer(Scalar lambda, Scalar d, int dimension) {
  const ProbeResult p = probe(exponential_layer(lambda, dimension), d);
  auto dphi = [&](Scalar x) { return -std::exp(-x / lambda) / lambda; };
  const Scalar T = smoothed_gradient_1d(dphi, d, 1.0, lambda, true, dimension);
  const SmoothCheck c = smoothed_check(p, T, 1e-10);
  // The boundary term alone is closed form: phi = 1 on the wall, B gamma = -S(d).
  const Scalar B = -wall_integral_c2(d, 1.0, dimension);
  const Scalar b_diff = rel(p.boundary.exact.value() * p.gamma, B);
  // E_smooth from its own reference, against the same closed form.
  const Scalar smooth = p.exact_gradient - T / p.gamma;
  const Scalar s_diff = rel(value_of(p.E_smooth), smooth);
  return {c.difference <= c.bound && b_diff <= 1e-12 && s_diff <= 1e-10,
          "(F+B)gamma rel diff " + sci(c.difference / std::abs(T), 1) + " (bound " +
              sci(c.bound / std::abs(T), 1) + "), B " + sci(b_diff, 1) + ", E_smooth " +
              general(value_of(p.E_smooth), 6) + " rel diff " + sci(s_diff, 1)};
}

StabilityOutcome sine_x(Scalar kR, Scalar d) {
  Scene s;
  s.quantity = Gradient{SineField{1.0, Vec3Param(kR, 0.0, 0.0), 0.0}};
  s.outputs = OutputSet{true, false, false, false, true};
  const ProbeResult p = probe(s, d);
  auto dphi = [&](Scalar x) { return kR * std::cos(kR * x); };
  const Scalar T = smoothed_gradient_1d(dphi, d, 1.0, 1.0 / kR, false, 2);
  const SmoothCheck c = smoothed_check(p, T, 1e-10);
  const Scalar smooth = p.exact_gradient - T / p.gamma;
  const Scalar s_diff = rel(value_of(p.E_smooth), smooth);
  return {c.difference <= c.bound && s_diff <= 1e-12,
          "(F+B)gamma = " + sci(T, 6) + ", rel diff " + sci(c.difference / std::abs(T), 1) +
              " (bound " + sci(c.bound / std::abs(T), 1) + "); E_smooth " +
              general(value_of(p.E_smooth), 10) + " rel diff " + sci(s_diff, 1)};
}

StabilityOutcome cosine_y(Scalar kR) {
  Scene s;
  s.quantity = Gradient{SineField{1.0, Vec3Param(0.0, kR, 0.0), 0.5 * kPi}};
  s.outputs = OutputSet{true, false, false, false, true};
  const ProbeResult p = probe(s, 0.0);
  // B gamma = -int_{-R}^{R} cos(k t) W(|t|) dt, one panel per radian of phase.
  const Kernel kernel = make_kernel(KernelType::wendland_c2, 1.0, 2);
  const auto& w = std::get<WendlandC2>(kernel);
  std::vector<Scalar> breaks;
  const auto n = static_cast<int>(std::ceil(kR));
  for (int i = 0; i <= n; ++i) breaks.push_back(static_cast<Scalar>(i) / n);
  const auto res = integrate_adaptive_panels(
      [&](Scalar t) { return std::cos(kR * t) * w.W(t); }, breaks, 1e-15, 0.0, 20000);
  const Scalar B = -2.0 * res.value;
  const Scalar b_diff = std::abs(p.boundary.exact.value() * p.gamma - B);
  const Scalar b_bound = 1e-10 * std::abs(B) + p.boundary.exact_error_estimate.value() * p.gamma;
  // d phi/dx = 0: the smoothed gradient is exactly 0, so F = -B.
  const Scalar f_diff = std::abs(p.fluid.exact.value() + p.boundary.exact.value());
  const Scalar f_bound = 1e-10 * std::abs(B) + p.fluid.exact_error_estimate.value() + p.boundary.exact_error_estimate.value();
  const Scalar smooth = std::abs(value_of(p.E_smooth));
  return {b_diff <= b_bound && f_diff <= f_bound && smooth <= 1e-15,
          "B gamma = " + sci(B, 6) + ", rel diff " + sci(b_diff / std::abs(B), 1) + " (bound " +
              sci(b_bound / std::abs(B), 1) + "); |F + B| / |B| " +
              sci(f_diff * p.gamma / std::abs(B), 1) + " (bound " +
              sci(f_bound * p.gamma / std::abs(B), 1) + "); |E_smooth| " + sci(smooth, 1)};
}

/// The smoothing error does not depend on the particles; the discretization error does, at
/// second order, even across a layer of 1/10 of the support.
StabilityOutcome exp_layer_orders() {
  const std::vector<Scalar> ratios = {32.0, 64.0, 128.0};
  const auto results = refined_at_wall(exponential_layer(0.1, 2), ratios, set_R_over_dx);
  const auto e = errors_of(results, &ProbeResult::E_dx);
  const auto smooth = errors_of(results, &ProbeResult::E_smooth);
  const Scalar order = observed_order(ratios, e);
  const bool same = smooth[0] == smooth[1] && smooth[1] == smooth[2];  // bitwise: no particles
  return {std::abs(order - 2.0) <= 0.3 && same && std::isfinite(smooth[0]),
          "E_dx " + list(e, 2) + ": order " + fixed(order, 3) + "; E_smooth " +
              general(smooth[0], 10) + " at every R/dx" + (same ? "" : " (NOT identical)")};
}

// ---------------------------------------------------------------------------------------------
// Extreme ratios

StabilityOutcome one_particle_per_support(int dimension) {
  Scene s = scene_in(dimension);
  s.particles.R_over_dx = 1.0;
  const ProbeResult p = probe(s, 0.0);
  // One site, (dx/2, 0[, 0]), in the support of the probe at the wall: phi = 1.5, volume 1,
  // grad_x W = W'(r)/r (0 - 1/2), W'(r)/r = -20 alpha (1 - r)^3, alpha pi = 7 or 21/2.
  const Scalar alpha_pi = dimension == 2 ? 7.0 : 10.5;
  const Scalar G = -20.0 * alpha_pi / kPi * std::pow(0.5, 3);
  const Scalar expected = 1.5 * G * -0.5 / p.gamma;
  const Scalar diff = rel(p.fluid.discrete.value(), expected);
  return {p.cost.particles == 1 && diff <= 1e-14,
          std::to_string(p.cost.particles) + " particle, fluid sum " +
              general(p.fluid.discrete.value(), 15) + ", rel diff " + sci(diff, 1) + ", E_dx " +
              general(value_of(p.E_dx), 4)};
}

StabilityOutcome fine_lattice_order() {
  Scene s;
  s.outputs = OutputSet{false, true, false, false, false};
  const std::vector<Scalar> ratios = {1024.0, 2048.0, 4096.0};
  const auto results = refined_at_wall(s, ratios, set_R_over_dx);
  const auto e = errors_of(results, &ProbeResult::E_dx);
  const Scalar order = observed_order(ratios, e);
  return {std::abs(order - 2.0) <= 0.2 && e[2] < 1e-6,
          "E_dx " + list(e, 3) + " (" + std::to_string(results.back().cost.particles) +
              " particles at 4096): order " + fixed(order, 3)};
}

/// One error at the wall over refinements: the fitted order and the local order of every
/// refinement within [low, high].
StabilityOutcome order_in_band(Scene s, const std::vector<Scalar>& ratios,
                               void (*refine)(Scene&, Scalar), std::optional<ErrorValue> ProbeResult::*error,
                               Scalar low, Scalar high) {
  const auto e = errors_of(refined_at_wall(std::move(s), ratios, refine), error);
  const Scalar order = observed_order(ratios, e);
  bool ok = low <= order && order <= high;  // false for a NaN
  std::string local;
  for (std::size_t i = 1; i < e.size(); ++i) {
    const Scalar o = observed_order({ratios[i - 1], ratios[i]}, {e[i - 1], e[i]});
    ok = ok && low <= o && o <= high;
    local.append(" ").append(fixed(o, 2));
  }
  return {ok, "errors " + list(e, 3) + ": order " + fixed(order, 3) + " (local" + local + ")"};
}

StabilityOutcome long_faces(int dimension, Scalar offset, Scalar expected_E_dl,
                            std::int64_t expected_faces) {
  Scene s = scene_in(dimension);
  s.faces.R_over_dl = 0.1;
  s.faces.offset = offset;
  s.outputs = OutputSet{true, false, true, false, false};
  const ProbeResult p = probe(s, 0.0);
  const Scalar E = value_of(p.E_dl);
  return {p.cost.faces == expected_faces && rel(E, expected_E_dl) <= 1e-13,
          std::to_string(p.cost.faces) + " face point(s) in the support, E_dl " + general(E, 15)};
}

StabilityOutcome fine_faces() {
  Scene s;
  s.faces.R_over_dl = 1e5;
  s.outputs = OutputSet{false, false, true, false, false};
  const ProbeResult p = probe(s, 0.0);
  const Scalar E = value_of(p.E_dl);
  return {std::isfinite(E) && E <= 1e-12, "E_dl " + sci(E, 2) + " with " +
                                              std::to_string(p.cost.faces) +
                                              " faces (1/2 (dl/R)^4 = 5e-21 is below round-off)"};
}

StabilityOutcome strong_disorder() {
  Scene s;
  s.particles.disorder.sigma = 0.5;
  s.particles.disorder.relative_to = SigmaRelativeTo::dx;
  s.particles.disorder.realizations = 32;
  s.probes = NormalProbes{{0.0, 0.5, 1.0}};
  bool ok = true;
  std::string observed;
  for (const ProbeResult& p : evaluate(s).probes) {
    const auto& st = p.E_dx->stats;
    ok = ok && st && st->count == 32 && st->undefined == 0 && std::isfinite(st->rms) &&
         st->rms < 1.0 && std::isfinite(st->standard_error);
    if (st)
      observed += "d/R " + fixed(p.d_over_R, 1) + ": E_dx rms " + fixed(st->rms, 3) + " +- " +
                  fixed(st->standard_error, 3) + "; ";
  }
  return {ok, observed};
}

// ---------------------------------------------------------------------------------------------
// Probes at the wall and at the edge of the support

StabilityOutcome near_wall(int dimension) {
  const Scene s = scene_in(dimension);
  const ProbeResult a = probe(s, 0.0), b = probe(s, 1e-14);
  const Scalar worst = std::max({rel(b.fluid.exact.value(), a.fluid.exact.value()), rel(b.fluid.discrete.value(), a.fluid.discrete.value()),
                                 rel(b.boundary.exact.value(), a.boundary.exact.value()),
                                 rel(b.boundary.discrete.value(), a.boundary.discrete.value())});
  return {worst <= 1e-12,
          "terms at d/R = 1e-14 differ from d/R = 0 by " + sci(worst, 1) + " relative"};
}

/// No NaN anywhere: gamma, the terms and every error that has a value are finite.
bool all_finite(const ProbeResult& p) {
  bool ok = std::isfinite(p.gamma) && std::isfinite(p.exact_gradient);
  for (const Term* t : {&p.fluid, &p.boundary})
    ok = ok && std::isfinite(t->exact.value()) && std::isfinite(t->discrete.value());
  for (const std::optional<ErrorValue>* e : {&p.E_dx, &p.E_dl, &p.E_discr, &p.E_smooth})
    ok = ok && (!*e || !(*e)->value || std::isfinite(*(*e)->value));
  return ok;
}

StabilityOutcome edge_of_support(int dimension) {
  const Scene s = scene_in(dimension);  // R/dl = 4, a face centre on the probe line
  const Scalar delta = 1.0 - 1e-14;
  const ProbeResult p = probe(s, delta), q = probe(s, 1.0);
  // One face point inside the chord 2L (3D: the disc of radius L): W ~ 5 alpha g^4 (1 - t^2/L^2)^4
  // there (g = 1 - delta), of integral 5 alpha g^4 L 256/315 (3D: pi L^2 / 5), so E_dl tends to
  // dl / (L 256/315) - 1 (3D: dl^2 / (pi L^2 / 5) - 1) as delta -> 1.
  const Scalar d = delta * s.kernel.R, R = s.kernel.R, dl = R / s.faces.R_over_dl;
  const Scalar L = std::sqrt((R - d) * (R + d));
  const Scalar asymptote =
      dimension == 2 ? dl / (L * 256.0 / 315.0) - 1.0 : dl * dl / (kPi * L * L / 5.0) - 1.0;
  const Scalar E = value_of(p.E_dl);
  const Scalar fluid = rel(p.fluid.exact.value(), q.fluid.exact.value());
  const Scalar gamma_gap = std::max(std::abs(1.0 - p.gamma), std::abs(1.0 - q.gamma));
  return {rel(E, asymptote) <= 1e-6 && p.boundary.exact.value() < 0.0 && fluid <= 1e-12 && !q.E_dl->value &&
              gamma_gap <= 1e-12 && all_finite(p) && all_finite(q),
          "B " + sci(p.boundary.exact.value(), 3) + ", E_dl " + general(E, 10) + " (asymptote " +
              general(asymptote, 10) + "); fluid term within " + sci(fluid, 1) +
              " of d = R; E_dl at d = R: " + (q.E_dl->value ? "a number" : "null") +
              "; |1 - gamma| " + sci(gamma_gap, 1)};
}

StabilityOutcome undefined_relative_errors(int dimension) {
  Scene s = scene_in(dimension);
  s.op = Operator::difference;  // phi = 1 + x: phi_s - phi_i = 0 on the wall at d = 0
  const ProbeResult p = probe(s, 0.0);
  const Scene t = scene_in(dimension);
  const ProbeResult q = probe(t, 1.0);  // the boundary term vanishes at d = R
  const bool ok = !p.E_dl->value && !q.E_dl->value && p.E_dx->value && q.E_dx->value &&
                  p.boundary.exact.value() == 0.0 && q.boundary.exact.value() == 0.0;
  return {ok, std::string("difference form at the wall: E_dl ") +
                  (p.E_dl->value ? "a number" : "null") + "; plain form at d = R: E_dl " +
                  (q.E_dl->value ? "a number" : "null")};
}

// ---------------------------------------------------------------------------------------------
// Lengths and translations

/// Every length times R: the kernel and the field phi = 1 + x/R (so grad phi scales as 1/R).
StabilityOutcome scaled(int dimension, Scalar R) {
  const Scene base = scene_in(dimension);
  Scene s = base;
  s.kernel.R = R;
  s.quantity = Gradient{AffineField{1.0, Vec3Param(1.0 / R, 0.0, 0.0)}};
  // A relative error is compared to 1e-10 of itself plus 1e-14: E_dl = 6e-6 at d = 0.5 is
  // itself only known to the references' 1e-15 relative accuracy divided by 6e-6.
  Scalar relative = 0, discr = 0, smooth = 0;
  auto excess = [](Scalar b, Scalar a) { return std::abs(b - a) / (1e-10 * std::abs(a) + 1e-14); };
  for (const Scalar d : {0.0, 0.5}) {
    const ProbeResult a = probe(base, d), b = probe(s, d);
    relative = std::max({relative, excess(value_of(b.E_dx), value_of(a.E_dx)),
                         excess(value_of(b.E_dl), value_of(a.E_dl))});
    discr = std::max(discr, rel(value_of(b.E_discr) * R, value_of(a.E_discr)));  // a gradient
    smooth = std::max(smooth, std::abs(value_of(b.E_smooth)) * R);  // relative to |grad phi|
  }
  return {relative <= 1.0 && discr <= 1e-9 && smooth <= 1e-13,
          "E_dx, E_dl differ from R = 1 by " + fixed(relative, 2) +
              " of their bound, E_discr R by " + sci(discr, 1) + " relative; |E_smooth| R " +
              sci(smooth, 1)};
}

StabilityOutcome translated(int dimension) {
  Scene base = scene_in(dimension), s = base;
  s.origin_along_wall = 1e8;
  base.probes = s.probes = NormalProbes{{0.0, 0.5, 1.0}};
  const SceneResult a = evaluate(base), b = evaluate(s);
  bool same = true;
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    const ProbeResult &p = a.probes[i], &q = b.probes[i];
    // Bitwise: no coordinate of size 1e8 is ever formed.
    same = same && p.fluid.exact.value() == q.fluid.exact.value() && p.fluid.discrete.value() == q.fluid.discrete.value() &&
           p.boundary.exact.value() == q.boundary.exact.value() && p.boundary.discrete.value() == q.boundary.discrete.value();
  }
  return {same, same ? "every term identical to the untranslated scene" : "terms differ"};
}

// ---------------------------------------------------------------------------------------------
// Round-off of a long sum

/// Shewchuk's exact summation (Python's math.fsum): the partials represent the sum exactly.
class ExactSum {
 public:
  void add(Scalar x) {
    std::size_t i = 0;
    for (Scalar y : partials_) {
      if (std::abs(x) < std::abs(y)) std::swap(x, y);
      const Scalar hi = x + y, lo = y - (hi - x);
      if (lo != 0.0) partials_[i++] = lo;
      x = hi;
    }
    partials_.resize(i);
    partials_.push_back(x);
  }
  Scalar value() const {
    Scalar total = 0;
    for (auto it = partials_.rbegin(); it != partials_.rend(); ++it) total += *it;
    return total;  // the partials are non-overlapping: this is correctly rounded but for ties
  }

 private:
  std::vector<Scalar> partials_;
};

StabilityOutcome long_sum(Scalar R_over_dx, Scalar c, Scalar d) {
  Scene s;
  s.particles.R_over_dx = R_over_dx;
  s.quantity = Gradient{AffineField{c, Vec3Param(1.0, 0.0, 0.0)}};
  s.outputs = OutputSet{true, false, false, false, false};
  const ProbeResult p = probe(s, d);
  const Kernel kernel = make_kernel(KernelType::wendland_c2, 1.0, 2);
  const auto& w = std::get<WendlandC2>(kernel);
  const Scalar R = 1.0, dx = R / R_over_dx, ox = s.particles.offset.x();
  // The engine's sum before the division by gamma (1 at d = R).
  const Scalar engine = p.fluid.discrete.value() * p.gamma;
  ExactSum exact;
  Scalar naive = 0;
  std::int64_t n = 0;
  for (std::int64_t i = 0; (static_cast<Scalar>(i) + ox) * dx < d + R; ++i) {
    const Scalar x = (static_cast<Scalar>(i) + ox) * dx, rx = d - x;
    if (x <= 0.0 || std::abs(rx) >= R) continue;
    const auto k1 = static_cast<std::int64_t>(std::floor(std::sqrt((R - rx) * (R + rx)) / dx));
    for (std::int64_t k = -k1; k <= k1; ++k) {
      const Scalar y = static_cast<Scalar>(k) * dx, r = std::sqrt(rx * rx + y * y);
      if (r >= R) continue;
      const Scalar term = (c + x) * w.grad_factor(r) * rx * dx * dx;
      exact.add(term);
      naive += term;
      ++n;
    }
  }
  const Scalar ref = exact.value();
  const Scalar e_engine = rel(engine, ref), e_naive = rel(naive, ref);
  return {n >= 1'000'000 && e_engine <= 1e-13 && e_naive > 1e-13,
          std::to_string(n) + " terms: compensated sum within " + sci(e_engine, 1) +
              " of the exact sum, a naive loop " + sci(e_naive, 1)};
}

// ---------------------------------------------------------------------------------------------
// Refusals

template <class Spoil>
StabilityOutcome refused(Spoil spoil, const std::string& key) {
  Scene s;
  spoil(s);
  try {
    evaluate(s);
  } catch (const InvalidScene& e) {
    return {e.key() == key, std::string("InvalidScene: ") + e.what()};
  }
  return {false, "accepted"};
}

// ---------------------------------------------------------------------------------------------
// The 3D planar wall: the same helpers, Scene::dimension = 3

template <class Add>
void add_3d_cases(Add& add) {
  using K = ExpectationKind;
  add("3d_exp_layer_1e-3_wall", "3d", K::value,
      "3D, phi = exp(-x/lambda), lambda/R = 1e-3, d = 0: (F+B) gamma = int phi' S dx (S the "
      "plane integral of W) to 1e-10 + estimates; B exact; E_smooth to 1e-10",
      [] { return exp_layer(1e-3, 0.0, 3); });
  add("3d_exp_layer_1e-2_edge", "3d", K::value, "3D, lambda/R = 1e-2, d/R = 0.9",
      [] { return exp_layer(1e-2, 0.9, 3); });
  add("3d_R_over_dx_1", "3d", K::value,
      "3D, R/dx = 1: one particle in the support; the fluid sum is its term to 1e-14",
      [] { return one_particle_per_support(3); });
  add("3d_E_dx_order", "3d", K::order,
      "3D: E_dx at the wall of order 1.8..2.2 over R/dx = 8, 16, 32, 64 (fitted and local)", [] {
        const Scene s = scene_in(3, OutputSet{false, true, false, false, false});
        return order_in_band(s, {8, 16, 32, 64}, set_R_over_dx, &ProbeResult::E_dx, 1.8, 2.2);
      });
  add("3d_E_dl_order", "3d", K::order,
      "3D: E_dl at the wall of order 4.5..5.5 over R/dl = 2, 4, 8, 16, 32 (fitted and local)", [] {
        const Scene s = scene_in(3, OutputSet{false, false, true, false, false});
        return order_in_band(s, {2, 4, 8, 16, 32}, set_R_over_dl, &ProbeResult::E_dl, 4.5, 5.5);
      });
  add("3d_R_over_dl_0.1_no_face", "3d", K::value,
      "3D, R/dl = 0.1, faces offset 1/2: no face point in the support, E_dl = 1",
      [] { return long_faces(3, 0.5, 1.0, 0); });
  add("3d_R_over_dl_0.1_one_face", "3d", K::value,
      "3D, R/dl = 0.1, a face centre at the probe: E_dl = dl^2 W(0) / |grad gamma| - 1 "
      "= 700/pi - 1",
      [] { return long_faces(3, 0.0, 700.0 / kPi - 1.0, 1); });
  add("3d_probe_d_1e-14", "3d", K::value, "3D, d/R = 1e-14: every term within 1e-12 of d = 0",
      [] { return near_wall(3); });
  add("3d_probe_d_1_minus_1e-14", "3d", K::value,
      "3D, d/R = 1 - 1e-14: B < 0, E_dl = dl^2 / (pi L^2 / 5) - 1 to 1e-6; fluid term within "
      "1e-12 of d = R; E_dl null at d = R; gamma within 1e-12 of 1; no NaN",
      [] { return edge_of_support(3); });
  add("3d_undefined_relative_errors", "3d", K::value,
      "3D: a zero reference gives E_dl = null (difference form at the wall, d = R), never NaN",
      [] { return undefined_relative_errors(3); });
  add("3d_R_1e-8", "3d", K::value,
      "3D, R = 1e-8, phi = 1 + x/R: E_dx, E_dl within 1e-10 |E| + 1e-14 of R = 1; E_discr R "
      "within 1e-9; |E_smooth| R <= 1e-13",
      [] { return scaled(3, 1e-8); });
  add("3d_R_1e8", "3d", K::value, "3D, R = 1e8: the same", [] { return scaled(3, 1e8); });
  add("3d_translated_1e8", "3d", K::value,
      "3D, origin_along_wall = 1e8: every term identical to the untranslated scene",
      [] { return translated(3); });
  add("3d_disorder_vanishing", "3d", K::value,
      "3D, sigma = 1e-9 dx, 4 realizations: the ordered lattice's fluid term to 1e-7", [] {
        Scene ordered = scene_in(3);
        ordered.particles.R_over_dx = 8;
        Scene tiny = ordered;
        tiny.particles.disorder = {1e-9, SigmaRelativeTo::dx, 1, 4};
        const ProbeResult a = probe(ordered, 0.0), b = probe(tiny, 0.0);
        const Scalar diff = std::abs(b.fluid.discrete.value() - a.fluid.discrete.value()) / std::abs(a.fluid.exact.value());
        return StabilityOutcome{diff <= 1e-7, "fluid terms differ by " + sci(diff, 1) +
                                                  " of the term, over " +
                                                  std::to_string(b.cost.realizations) +
                                                  " realizations"};
      });
  add("3d_R_over_dx_400_refused", "3d", K::refusal,
      "3D, R/dx = 400 (1.3e8 particles in the half ball): InvalidScene \"particles.R_over_dx\" "
      "(the engine's count is above the 1e8 cap)",
      [] {
        return refused(
            [](Scene& s) {
              s.dimension = 3;
              s.particles.R_over_dx = 400;
            },
            "particles.R_over_dx");
      });
}

// ---------------------------------------------------------------------------------------------
// Walls beyond the plane: the general 2D path at corners, tips and vertices

/// An open polygon wall with its probes, the quadratic field of the corner tests.
Scene wall_scene(std::vector<Vec2> vertices, std::vector<Vec2> probes, bool closed = false,
                 FluidSide fluid = FluidSide::inside) {
  Scene s;
  s.wall = PolygonSpec{std::move(vertices), closed, fluid};
  std::vector<Vec3> points;
  for (const Vec2& p : probes) points.emplace_back(p.x(), p.y(), 0.0);
  s.probes = PointProbes{points};
  s.quantity = Gradient{QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()}};
  s.particles.R_over_dx = 16;
  s.faces.R_over_dl = 8;
  return s;
}

const std::vector<Vec2> kQuadrant = {Vec2(0, 4), Vec2(0, 0), Vec2(4, 0)};

std::vector<Vec2> wedge_of(Scalar degrees) {
  const Scalar a = degrees * kPi / 180.0;
  return {Vec2(4 * std::cos(a), 4 * std::sin(a)), Vec2(0, 0), Vec2(4, 0)};
}

StabilityOutcome wedge_tip_continuity() {
  const Scalar half = 5.0 * kPi / 180.0;
  const Scene s =
      wall_scene(wedge_of(10), {Vec2(0, 0), Vec2(1e-14 * std::cos(half), 1e-14 * std::sin(half))});
  const auto p = evaluate(s).probes;
  const Scalar scale = std::abs(p[0].fluid.exact.value()) + std::abs(p[0].boundary.exact.value());
  const Scalar worst = std::max({std::abs(p[1].fluid.exact.value() - p[0].fluid.exact.value()),
                                 std::abs(p[1].boundary.exact.value() - p[0].boundary.exact.value()),
                                 std::abs(p[1].gamma - p[0].gamma)}) / scale;
  return {worst <= 1e-10, "terms 1e-14 R inside the tip differ from the tip's by " +
                              sci(worst, 1) + " of |F| + |B| (gamma " + fixed(p[0].gamma, 6) +
                              " = 10/360)"};
}

StabilityOutcome vertex_of_polygon_of_diameter_R() {
  std::vector<Vec2> v;
  for (int i = 0; i < 64; ++i) {
    const Scalar t = -2.0 * kPi * i / 64;
    v.emplace_back(0.5 * std::cos(t), 0.5 * std::sin(t));
  }
  const PolygonWall wall = PolygonWall::closed(v, FluidSide::outside);
  const Vec2 x(0.5, 0);
  const Scalar closed = polygon_wall_factor(wall, WendlandC2(1.0, 2), x).gamma;
  // The polar quadrature of the general path, independent of the closed form.
  const Scalar quadrature =
      polygon_wall_factor_by_quadrature(wall, make_kernel(KernelType::wendland_c2, 1.0, 2), x)
          .gamma;
  return {std::abs(closed - quadrature) <= 1e-11,
          "gamma " + general(closed, 15) + " closed form, " + general(quadrature, 15) +
              " polar quadrature"};
}

StabilityOutcome corner_integration_by_parts(const Field& field) {
  Scene s = wall_scene(kQuadrant, {Vec2(0.25, 0.25), Vec2(0, 0)});
  s.quantity = Gradient{field};
  Scalar worst = 0;
  for (const ProbeResult& p : evaluate(s).probes) {
    const Scalar smoothed = p.exact_gradient - value_of(p.E_smooth);
    worst = std::max(worst, std::abs(p.fluid.exact.value() + p.boundary.exact.value() - smoothed) /
                                (std::abs(p.fluid.exact.value()) + std::abs(p.boundary.exact.value())));
  }
  return {worst <= 1e-10, "|F + B - smoothed| " + sci(worst, 1) + " of |F| + |B|"};
}

StabilityOutcome corner_long_faces() {
  Scene s = wall_scene(kQuadrant, {Vec2(0.25, 0.25)});
  s.faces.R_over_dl = 0.1;  // each 4 R segment is one face, its centre 2 R from the corner
  const ProbeResult p = evaluate(s).probes.at(0);
  const Scalar E = value_of(p.E_dl);
  return {p.cost.faces == 0 && E == 1.0,
          std::to_string(p.cost.faces) + " face points in the support, E_dl " + general(E, 15)};
}

template <class Add>
void add_wall_cases(Add& add) {
  using K = ExpectationKind;
  add("wedge_10_tip", "walls", K::value,
      "10-degree wedge: the terms 1e-14 R from the tip within 1e-10 of the tip's",
      [] { return wedge_tip_continuity(); });
  add("vertex_of_64gon_diameter_R", "walls", K::value,
      "at a vertex of a 64-gon of diameter R (the opposite vertex on the support circle): "
      "closed-form gamma = polar quadrature to 1e-11",
      [] { return vertex_of_polygon_of_diameter_R(); });
  add("corner_exp_layer_1e-3", "walls", K::value,
      "90-degree corner, phi = exp(-1000 x): F + B = int W grad phi / gamma to 1e-10",
      [] { return corner_integration_by_parts(ExponentialField{1.0, Vec3Param(-1000, 0, 0)}); });
  add("corner_sine_kR_100", "walls", K::value, "90-degree corner, phi = sin(100 x): the same",
      [] { return corner_integration_by_parts(SineField{1.0, Vec3Param(100, 0, 0), 0.3}); });
  add("corner_R_over_dl_0.1", "walls", K::value,
      "90-degree corner, R/dl = 0.1: no face point in the support, E_dl = 1",
      [] { return corner_long_faces(); });
  add("corner_E_dl_order_2", "walls", K::order,
      "90-degree corner: E_dl of order 1.9..2.1 over R/dl = 8, 16, 32, 64 (the plane's is 4)", [] {
        Scene s = wall_scene(kQuadrant, {Vec2(0.25, 0.25)});
        s.outputs = OutputSet{false, false, true, false, false};
        return order_in_band(s, {8, 16, 32, 64}, set_R_over_dl, &ProbeResult::E_dl, 1.9, 2.1);
      });
  add("polygon_probe_outside_refused", "walls", K::refusal,
      "a probe behind the wall: InvalidScene \"probes.points[0]\"", [] {
        return refused([](Scene& s) { s = wall_scene(kQuadrant, {Vec2(-0.1, 0.5)}); },
                       "probes.points[0]");
      });
  add("polygon_self_intersecting_refused", "walls", K::refusal,
      "a bow-tie polygon: InvalidScene \"wall.vertices\"", [] {
        return refused(
            [](Scene& s) {
              s = wall_scene({Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), Vec2(1, 1)}, {Vec2(0.5, 0.2)},
                             true);
            },
            "wall.vertices");
      });
  add("polygon_far_vertex_refused", "walls", K::refusal,
      "a vertex at 1e9 R: InvalidScene \"wall.vertices[0]\" (its round-off would reach R)", [] {
        return refused(
            [](Scene& s) { s = wall_scene({Vec2(0, 1e9), Vec2(0, 0), Vec2(4, 0)}, {Vec2(1, 1)}); },
            "wall.vertices[0]");
      });
}

// ---------------------------------------------------------------------------------------------

std::vector<StabilityCase> make_catalogue() {
  using K = ExpectationKind;
  std::vector<StabilityCase> c;
  auto add = [&](std::string name, std::string group, K kind, std::string expectation,
                 std::function<StabilityOutcome()> run) {
    c.push_back({std::move(name), std::move(group), kind, std::move(expectation), std::move(run)});
  };
  add("exp_layer_1e-3_wall", "stiff", K::value,
      "phi = exp(-x/lambda), lambda/R = 1e-3, d = 0: (F+B) gamma = int phi' S dx (1D closed form) "
      "to 1e-10 + estimates; B exact; E_smooth to 1e-10",
      [] { return exp_layer(1e-3, 0.0, 2); });
  add("exp_layer_1e-3_mid", "stiff", K::value, "the same layer, d/R = 0.5",
      [] { return exp_layer(1e-3, 0.5, 2); });
  add("exp_layer_1e-2_edge", "stiff", K::value, "lambda/R = 1e-2, d/R = 0.9",
      [] { return exp_layer(1e-2, 0.9, 2); });
  add("sine_x_kR_100_wall", "stiff", K::value,
      "phi = sin(kx), kR = 100, d = 0: (F+B) gamma = int phi' S dx to 1e-10 + estimates; E_smooth "
      "to 1e-12",
      [] { return sine_x(100.0, 0.0); });
  add("sine_x_kR_100_mid", "stiff", K::value, "the same sine, d/R = 0.5",
      [] { return sine_x(100.0, 0.5); });
  add("cosine_y_kR_100_wall", "stiff", K::value,
      "phi = cos(ky), kR = 100, d = 0: B gamma = -int cos(kt) W dt to 1e-10; F = -B; E_smooth = 0",
      [] { return cosine_y(100.0); });
  add("exp_layer_orders", "stiff", K::order,
      "lambda/R = 0.1, d = 0: E_dx of order 2 +- 0.3 over R/dx = 32, 64, 128; E_smooth the same "
      "for every R/dx",
      exp_layer_orders);
  add("R_over_dx_1", "ratios", K::value,
      "R/dx = 1: one particle in the support; the fluid sum is its term to 1e-14",
      [] { return one_particle_per_support(2); });
  add("R_over_dx_4096", "ratios", K::order,
      "E_dx of order 2 +- 0.2 over R/dx = 1024, 2048, 4096 and below 1e-6", fine_lattice_order);
  add("R_over_dl_0.1_no_face", "ratios", K::value,
      "R/dl = 0.1, faces offset 1/2: no face point in the support, E_dl = 1",
      [] { return long_faces(2, 0.5, 1.0, 0); });
  add("R_over_dl_0.1_one_face", "ratios", K::value,
      "R/dl = 0.1, a face centre at the probe: E_dl = dl W(0) / |grad gamma| - 1 = 14",
      [] { return long_faces(2, 0.0, 14.0, 1); });
  add("R_over_dl_1e5", "ratios", K::bound,
      "R/dl = 1e5: E_dl <= 1e-12 (the round-off floor, not a discretization error)", fine_faces);
  add("sigma_0.5_dx", "ratios", K::bound,
      "disorder sigma = 0.5 dx, 32 realizations at d/R = 0, 0.5, 1: every E_dx defined and finite, "
      "RMS < 1",
      strong_disorder);
  add("probe_d_1e-14", "probes", K::value, "d/R = 1e-14: every term within 1e-12 of d = 0",
      [] { return near_wall(2); });
  add("probe_d_1_minus_1e-14", "probes", K::value,
      "d/R = 1 - 1e-14: B < 0, E_dl = dl / (L 256/315) - 1 to 1e-6; fluid term within 1e-12 of "
      "d = R; E_dl null at d = R; gamma within 1e-12 of 1; no NaN",
      [] { return edge_of_support(2); });
  add("undefined_relative_errors", "probes", K::value,
      "a zero reference gives E_dl = null (difference form at the wall, d = R), never NaN",
      [] { return undefined_relative_errors(2); });
  add("R_1e-8", "lengths", K::value,
      "R = 1e-8, phi = 1 + x/R: E_dx, E_dl within 1e-10 |E| + 1e-14 of R = 1; E_discr R within "
      "1e-9 (F and B, of size 3/R, cancel in it: the plain form's own conditioning); |E_smooth| R "
      "<= 1e-13 (its reference does not cancel)",
      [] { return scaled(2, 1e-8); });
  add("R_1e8", "lengths", K::value, "R = 1e8: the same", [] { return scaled(2, 1e8); });
  add("translated_1e8", "lengths", K::value,
      "origin_along_wall = 1e8: every term identical to the untranslated scene",
      [] { return translated(2); });
  add("long_sum_3e6_terms", "round-off", K::bound,
      "R/dx = 1024, d = R, phi = 100 + x (3.3e6 terms that cancel): the engine's fluid sum within "
      "1e-13 of the exact sum of its terms, where a naive loop is not",
      [] { return long_sum(1024, 100.0, 1.0); });
  add("exp_overflow_refused", "refusal", K::refusal,
      "phi = exp(1000 x): InvalidScene \"field\" (|phi| would overflow)", [] {
        return refused([](Scene& s) { s.quantity = Gradient{ExponentialField{1.0, Vec3Param(1e3, 0, 0)}}; },
                       "field");
      });
  add("sine_kR_1e4_refused", "refusal", K::refusal,
      "phi = sin(kx), kR = 1e4: InvalidScene \"field.k\" (too many oscillations to resolve)", [] {
        return refused([](Scene& s) { s.quantity = Gradient{SineField{1.0, Vec3Param(1e4, 0, 0), 0}}; },
                       "field.k");
      });
  add("R_over_dx_1e5_refused", "refusal", K::refusal,
      "R/dx = 1e5: InvalidScene \"particles.R_over_dx\" (above the particle limit)", [] {
        return refused([](Scene& s) { s.particles.R_over_dx = 1e5; }, "particles.R_over_dx");
      });
  add("probe_beyond_support_refused", "refusal", K::refusal,
      "d/R = 1 + 1e-14: InvalidScene \"probes.d_over_R\"", [] {
        return refused([](Scene& s) { s.probes = NormalProbes{{1.0 + 1e-14}}; }, "probes.d_over_R");
      });
  add("sigma_above_R_refused", "refusal", K::refusal,
      "sigma = 1.5 R: InvalidScene \"particles.disorder.sigma\"", [] {
        return refused([](Scene& s) { s.particles.disorder.sigma = 1.5; },
                       "particles.disorder.sigma");
      });
  add("nan_field_refused", "refusal", K::refusal, "field.c = NaN: InvalidScene \"field.c\"", [] {
    return refused([](Scene& s) { s.quantity = Gradient{AffineField{std::nan(""), Vec3Param(1, 0, 0)}}; },
                   "field.c");
  });
  add_3d_cases(add);
  add_wall_cases(add);
  return c;
}

}  // namespace

const char* to_string(ExpectationKind kind) {
  switch (kind) {
    case ExpectationKind::value:
      return "value";
    case ExpectationKind::bound:
      return "bound";
    case ExpectationKind::order:
      return "order";
    case ExpectationKind::refusal:
      return "refusal";
  }
  return "unknown";
}

const std::vector<StabilityCase>& stability_catalogue() {
  static const std::vector<StabilityCase> catalogue = make_catalogue();
  return catalogue;
}

StabilityResult run_stability_case(const StabilityCase& c) {
  StabilityResult r{c.name, c.group, c.expectation, c.kind, {}, 0};
  const auto start = std::chrono::steady_clock::now();
  try {
    r.outcome = c.run();
  } catch (const std::exception& e) {
    r.outcome = {false, std::string("unexpected exception: ") + e.what()};
  }
  r.seconds = std::chrono::duration<Scalar>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<StabilityResult> run_stability_catalogue() {
  std::vector<StabilityResult> results;
  for (const StabilityCase& c : stability_catalogue()) results.push_back(run_stability_case(c));
  return results;
}

}  // namespace sphbim
