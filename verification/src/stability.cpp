#include "sphbim/verification/stability.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "sphbim/evaluator.hpp"
#include "sphbim/verification/exact_sum.hpp"
#include "sphbim/verification/orders.hpp"
#include "sphbim/verification/references_1d.hpp"
#include "sphbim/verification/results.hpp"
#include "sphbim/verification/scenes.hpp"
#include "sphbim/wall.hpp"

namespace sphbim::verification {
namespace {

// ---------------------------------------------------------------------------------------------
// Helpers

/// x as the C formats "%.*e", "%.*f" and "%.*g" write it (std::to_chars is specified so), for
/// the observations: the catalogue is a library and includes no I/O header. 512 characters hold
/// any double in fixed notation at the few digits asked for here.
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

/// |a - b| / |b|, or |a - b| when b = 0.
Scalar rel(Scalar a, Scalar b) {
  return b == 0.0 ? std::abs(a - b) : std::abs(a - b) / std::abs(b);
}

/// The paper's kernel, Wendland C2 of support R = 1, typed again (references_1d.hpp).
RefKernel c2(int dimension) {
  return RefKernel{KernelType::wendland_c2, 1.0, dimension};
}

/// (F + B) gamma, the reference estimates included, against an independent value `expected`.
struct SmoothCheck {
  Scalar difference = 0, bound = 0;
};
SmoothCheck smoothed_check(const ProbeResult& p, Scalar expected, Scalar rel_tol) {
  const Scalar got = (p.fluid.exact.value() + p.boundary.exact.value()) * p.gamma;
  const Scalar estimates =
      (p.fluid.exact_error_estimate.value() + p.boundary.exact_error_estimate.value()) * p.gamma;
  return {std::abs(got - expected), rel_tol * std::abs(expected) + estimates};
}

/// |F + B - smoothed| / (|F| + |B|): integration by parts, the smoothed gradient
/// exact_gradient - E_smooth being int W grad phi / gamma, integrated apart from F and B.
Scalar by_parts_gap(const ProbeResult& p) {
  const Scalar F = p.fluid.exact.value(), B = p.boundary.exact.value();
  const Scalar smoothed = p.exact_gradient - error_value(p.E_smooth);
  return std::abs(F + B - smoothed) / (std::abs(F) + std::abs(B));
}

/// The estimates of F and B over |F| + |B|.
Scalar relative_estimates(const ProbeResult& p) {
  return (p.fluid.exact_error_estimate.value() + p.boundary.exact_error_estimate.value()) /
         (std::abs(p.fluid.exact.value()) + std::abs(p.boundary.exact.value()));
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
                                                                    : probe_at(s, 0.0));
  }
  return results;
}

/// One error of every result, NaN where it has no value.
std::vector<Scalar> errors_of(const std::vector<ProbeResult>& results,
                              std::optional<ErrorValue> ProbeResult::*error) {
  std::vector<Scalar> e;
  for (const ProbeResult& p : results) e.push_back(error_value(p.*error));
  return e;
}

/// The numbers, each as sci(x, digits), separated by spaces.
std::string list(const std::vector<Scalar>& xs, int digits) {
  std::string text;
  for (const Scalar x : xs) text.append(text.empty() ? "" : " ").append(sci(x, digits));
  return text;
}

// ---------------------------------------------------------------------------------------------
// Stiff fields: the continuous references against 1D closed-form integrals

StabilityOutcome exp_layer(Scalar lambda, Scalar d, int dimension) {
  const ProbeResult p = probe_at(exponential_layer(lambda, dimension), d);
  auto dphi = [&](long double x) { return -std::exp(-x / lambda) / lambda; };
  const Scalar T = smoothed_gradient_1d(c2(dimension), dphi, d, graded_breaks(lambda, d + 1.0));
  const SmoothCheck c = smoothed_check(p, T, 1e-10);
  // The boundary term alone is a plane integral: phi = 1 on the wall, B gamma = -S(d).
  const Scalar B = -plane_integral(c2(dimension), d);
  const Scalar b_diff = rel(p.boundary.exact.value() * p.gamma, B);
  // E_smooth from its own reference, against the same 1D reference.
  const Scalar smooth = p.exact_gradient - T / p.gamma;
  const Scalar s_diff = rel(error_value(p.E_smooth), smooth);
  return {c.difference <= c.bound && b_diff <= 1e-12 && s_diff <= 1e-10,
          "(F+B)gamma rel diff " + sci(c.difference / std::abs(T), 1) + " (bound " +
              sci(c.bound / std::abs(T), 1) + "), B " + sci(b_diff, 1) + ", E_smooth " +
              general(error_value(p.E_smooth), 6) + " rel diff " + sci(s_diff, 1)};
}

StabilityOutcome sine_x(Scalar kR, Scalar d) {
  Scene s;
  s.quantity = Gradient{SineField{1.0, Vec3Param(kR, 0.0, 0.0), 0.0}};
  s.outputs = OutputSet{true, false, false, false, true};
  const ProbeResult p = probe_at(s, d);
  auto dphi = [&](long double x) { return kR * std::cos(kR * x); };
  const Scalar T = smoothed_gradient_1d(c2(2), dphi, d, uniform_breaks(1.0 / kR, d + 1.0));
  const SmoothCheck c = smoothed_check(p, T, 1e-10);
  const Scalar smooth = p.exact_gradient - T / p.gamma;
  const Scalar s_diff = rel(error_value(p.E_smooth), smooth);
  return {c.difference <= c.bound && s_diff <= 1e-12,
          "(F+B)gamma = " + sci(T, 6) + ", rel diff " + sci(c.difference / std::abs(T), 1) +
              " (bound " + sci(c.bound / std::abs(T), 1) + "); E_smooth " +
              general(error_value(p.E_smooth), 10) + " rel diff " + sci(s_diff, 1)};
}

StabilityOutcome cosine_y(Scalar kR) {
  Scene s;
  s.quantity = Gradient{SineField{1.0, Vec3Param(0.0, kR, 0.0), 0.5 * kPi}};
  s.outputs = OutputSet{true, false, false, false, true};
  const ProbeResult p = probe_at(s, 0.0);
  // B gamma = -int_{-R}^{R} cos(k t) W(|t|) dt along the wall.
  const Scalar B = -line_cosine_integral(c2(2), kR, 0.0);
  const Scalar b_diff = std::abs(p.boundary.exact.value() * p.gamma - B);
  const Scalar b_bound = 1e-10 * std::abs(B) + p.boundary.exact_error_estimate.value() * p.gamma;
  // d phi/dx = 0: the smoothed gradient is exactly 0, so F = -B.
  const Scalar f_diff = std::abs(p.fluid.exact.value() + p.boundary.exact.value());
  const Scalar f_bound = 1e-10 * std::abs(B) + p.fluid.exact_error_estimate.value() +
                         p.boundary.exact_error_estimate.value();
  const Scalar smooth = std::abs(error_value(p.E_smooth));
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
  const Scalar order = observed_orders(ratios, e).fitted;
  const bool same = smooth[0] == smooth[1] && smooth[1] == smooth[2];  // bitwise: no particles
  return {std::abs(order - 2.0) <= 0.3 && same && std::isfinite(smooth[0]),
          "E_dx " + list(e, 2) + ": order " + fixed(order, 3) + "; E_smooth " +
              general(smooth[0], 10) + " at every R/dx" + (same ? "" : " (NOT identical)")};
}

// ---------------------------------------------------------------------------------------------
// Everyday fields at the wall: every kernel and operator, the terms against the 1D reference

/// phi at the wall (d = 0) for the kernel, under each operator: it evaluates, F + B is the
/// smoothed gradient to 1e-10 of |F| + |B| with estimates below that, and (F + B) gamma is the
/// independent `T` (which no operator changes: the constant phi_i cancels) to 1e-10 + estimates.
StabilityOutcome field_at_wall(const Field& field, KernelType kernel, Scalar T) {
  Scene s = default_scene();
  s.kernel.type = kernel;
  s.quantity = Gradient{field};
  bool ok = true;
  Scalar gap = 0, estimates = 0, t_diff = 0;
  for (const Operator op : {Operator::plain, Operator::difference, Operator::symmetric}) {
    s.op = op;
    const ProbeResult p = probe_at(s, 0.0);
    const SmoothCheck c = smoothed_check(p, T, 1e-10);
    ok = ok && by_parts_gap(p) <= 1e-10 && relative_estimates(p) <= 1e-10 &&
         c.difference <= c.bound;  // false for a NaN
    gap = std::max(gap, by_parts_gap(p));
    estimates = std::max(estimates, relative_estimates(p));
    t_diff = std::max(t_diff, c.difference / std::abs(T));
  }
  return {ok, "over plain, difference, symmetric: |F + B - smoothed| " + sci(gap, 1) +
                  " of |F| + |B| (estimates " + sci(estimates, 1) +
                  "); (F+B) gamma = " + sci(T, 6) + " to " + sci(t_diff, 1) + " relative"};
}

/// phi = (x^2 - y^2) / 2: d phi/dx = x, so gamma <d phi/dx> = int_0^R x S(x) dx.
StabilityOutcome saddle_at_wall(KernelType kernel) {
  const Mat3Param H = Vec3Param(1.0, -1.0, 0.0).asDiagonal();
  const QuadraticField saddle{0.0, Vec3Param::Zero(), H};
  const auto identity = [](long double x) { return x; };
  const Scalar T = smoothed_gradient_1d(RefKernel{kernel, 1.0, 2}, identity, 0.0);
  return field_at_wall(saddle, kernel, T);
}

/// phi = sin(x + y): d phi/dx = cos x cos y - sin x sin y, whose second part the support's
/// symmetry in y cancels, so gamma <d phi/dx> = int_0^R cos(x) C_1(x) dx.
StabilityOutcome diagonal_sine_at_wall(KernelType kernel) {
  const SineField sine{1.0, Vec3Param(1.0, 1.0, 0.0), 0.0};
  const auto cosine = [](long double x) { return std::cos(x); };
  const Scalar T = smoothed_gradient_1d(RefKernel{kernel, 1.0, 2}, cosine, 0.0, {}, 1.0);
  return field_at_wall(sine, kernel, T);
}

template <class Add>
void add_everyday_cases(Add& add) {
  using K = ExpectationKind;
  const std::pair<KernelType, const char*> kernels[] = {{KernelType::wendland_c2, "C2"},
                                                        {KernelType::wendland_c4, "C4"},
                                                        {KernelType::wendland_c6, "C6"}};
  for (const auto& [kernel, name] : kernels) {
    add(std::string("saddle_wall_") + name, "stiff", K::value,
        std::string("phi = (x^2 - y^2)/2, d = 0, Wendland ") + name +
            ", every operator: evaluates; F + B = exact_gradient - E_smooth to 1e-10 of "
            "|F| + |B|, estimates below that; (F+B) gamma = int x S(x) dx (1D) to 1e-10 + "
            "estimates",
        [kernel] { return saddle_at_wall(kernel); });
  }
  for (const auto& [kernel, name] : kernels) {
    add(std::string("sine_x_plus_y_wall_") + name, "stiff", K::value,
        std::string("phi = sin(x + y), d = 0, Wendland ") + name +
            ", every operator: the same, against int cos(x) C_1(x) dx (C_1 the line integral "
            "of W cos(t))",
        [kernel] { return diagonal_sine_at_wall(kernel); });
  }
}

// ---------------------------------------------------------------------------------------------
// Extreme ratios

StabilityOutcome one_particle_per_support(int dimension) {
  Scene s = default_scene(dimension);
  s.particles.R_over_dx = 1.0;
  const ProbeResult p = probe_at(s, 0.0);
  // One site, (dx/2, 0[, 0]), in the support of the probe at the wall: phi = 1.5, volume 1,
  // grad_x W = W'(r)/r (0 - 1/2), W'(r)/r = -20 alpha (1 - r)^3, alpha pi = 7 or 21/2.
  const Scalar alpha_pi = dimension == 2 ? 7.0 : 10.5;
  const Scalar G = -20.0 * alpha_pi / kPi * std::pow(0.5, 3);
  const Scalar expected = 1.5 * G * -0.5 / p.gamma;
  const Scalar diff = rel(p.fluid.discrete.value(), expected);
  return {p.cost.particles == 1 && diff <= 1e-14,
          std::to_string(p.cost.particles) + " particle, fluid sum " +
              general(p.fluid.discrete.value(), 15) + ", rel diff " + sci(diff, 1) + ", E_dx " +
              general(error_value(p.E_dx), 4)};
}

StabilityOutcome fine_lattice_order() {
  Scene s;
  s.outputs = OutputSet{false, true, false, false, false};
  const std::vector<Scalar> ratios = {1024.0, 2048.0, 4096.0};
  const auto results = refined_at_wall(s, ratios, set_R_over_dx);
  const auto e = errors_of(results, &ProbeResult::E_dx);
  const Scalar order = observed_orders(ratios, e).fitted;
  return {std::abs(order - 2.0) <= 0.2 && e[2] < 1e-6,
          "E_dx " + list(e, 3) + " (" + std::to_string(results.back().cost.particles) +
              " particles at 4096): order " + fixed(order, 3)};
}

/// One error at the wall over refinements: the fitted order and the local order of every
/// refinement within [low, high].
StabilityOutcome order_in_band(Scene s, const std::vector<Scalar>& ratios,
                               void (*refine)(Scene&, Scalar),
                               std::optional<ErrorValue> ProbeResult::*error, Scalar low,
                               Scalar high) {
  const auto e = errors_of(refined_at_wall(std::move(s), ratios, refine), error);
  const ObservedOrders o = observed_orders(ratios, e);
  bool ok = low <= o.fitted && o.fitted <= high;  // false for a NaN
  for (const Scalar local : o.local) ok = ok && low <= local && local <= high;
  return {ok, "errors " + list(e, 3) + ": order " + to_string(o)};
}

StabilityOutcome long_faces(int dimension, Scalar offset, Scalar expected_E_dl,
                            std::int64_t expected_faces) {
  Scene s = default_scene(dimension);
  s.faces.R_over_dl = 0.1;
  s.faces.offset = offset;
  s.outputs = OutputSet{true, false, true, false, false};
  const ProbeResult p = probe_at(s, 0.0);
  const Scalar E = error_value(p.E_dl);
  return {p.cost.faces == expected_faces && rel(E, expected_E_dl) <= 1e-13,
          std::to_string(p.cost.faces) + " face point(s) in the support, E_dl " + general(E, 15)};
}

StabilityOutcome fine_faces() {
  Scene s;
  s.faces.R_over_dl = 1e5;
  s.outputs = OutputSet{false, false, true, false, false};
  const ProbeResult p = probe_at(s, 0.0);
  const Scalar E = error_value(p.E_dl);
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
  const Scene s = default_scene(dimension);
  const ProbeResult a = probe_at(s, 0.0), b = probe_at(s, 1e-14);
  const Scalar worst = std::max({rel(b.fluid.exact.value(), a.fluid.exact.value()),
                                 rel(b.fluid.discrete.value(), a.fluid.discrete.value()),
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
  const Scene s = default_scene(dimension);  // R/dl = 4, a face centre on the probe line
  const Scalar delta = 1.0 - 1e-14;
  const ProbeResult p = probe_at(s, delta), q = probe_at(s, 1.0);
  // One face point inside the chord 2L (3D: the disc of radius L): W ~ 5 alpha g^4 (1 - t^2/L^2)^4
  // there (g = 1 - delta), of integral 5 alpha g^4 L 256/315 (3D: pi L^2 / 5), so E_dl tends to
  // dl / (L 256/315) - 1 (3D: dl^2 / (pi L^2 / 5) - 1) as delta -> 1.
  const Scalar d = delta * s.kernel.R, R = s.kernel.R, dl = R / s.faces.R_over_dl;
  const Scalar L = std::sqrt((R - d) * (R + d));
  const Scalar asymptote =
      dimension == 2 ? dl / (L * 256.0 / 315.0) - 1.0 : dl * dl / (kPi * L * L / 5.0) - 1.0;
  const Scalar E = error_value(p.E_dl);
  const Scalar fluid = rel(p.fluid.exact.value(), q.fluid.exact.value());
  const Scalar gamma_gap = std::max(std::abs(1.0 - p.gamma), std::abs(1.0 - q.gamma));
  return {rel(E, asymptote) <= 1e-6 && p.boundary.exact.value() < 0.0 && fluid <= 1e-12 &&
              !q.E_dl->value && gamma_gap <= 1e-12 && all_finite(p) && all_finite(q),
          "B " + sci(p.boundary.exact.value(), 3) + ", E_dl " + general(E, 10) + " (asymptote " +
              general(asymptote, 10) + "); fluid term within " + sci(fluid, 1) +
              " of d = R; E_dl at d = R: " + (q.E_dl->value ? "a number" : "null") +
              "; |1 - gamma| " + sci(gamma_gap, 1)};
}

StabilityOutcome undefined_relative_errors(int dimension) {
  Scene s = default_scene(dimension);
  s.op = Operator::difference;  // phi = 1 + x: phi_s - phi_i = 0 on the wall at d = 0
  const ProbeResult p = probe_at(s, 0.0);
  const ProbeResult q = probe_at(default_scene(dimension), 1.0);  // B vanishes at d = R
  const bool ok = !p.E_dl->value && !q.E_dl->value && p.E_dx->value && q.E_dx->value &&
                  p.boundary.exact.value() == 0.0 && q.boundary.exact.value() == 0.0;
  return {ok, std::string("difference form at the wall: E_dl ") +
                  (p.E_dl->value ? "a number" : "null") + "; plain form at d = R: E_dl " +
                  (q.E_dl->value ? "a number" : "null")};
}

// ---------------------------------------------------------------------------------------------
// Lengths and translations

/// Every length times R: the kernel and the field phi = 1 + x/R (so grad phi scales as 1/R).
/// E_dx and E_dl are held to 1e-10 of themselves plus `abs_floor`.
StabilityOutcome scaled(int dimension, Scalar R, Scalar abs_floor = 1e-14) {
  const Scene base = default_scene(dimension);
  Scene s = base;
  s.kernel.R = R;
  s.quantity = Gradient{AffineField{1.0, Vec3Param(1.0 / R, 0.0, 0.0)}};
  // A floor of 1e-14 allows for E_dl = 6e-6 at d = 0.5 being itself only known to the
  // references' 1e-15 relative accuracy divided by 6e-6.
  Scalar relative = 0, discr = 0, smooth = 0;
  auto excess = [&](Scalar b, Scalar a) {
    return std::abs(b - a) / (1e-10 * std::abs(a) + abs_floor);
  };
  for (const Scalar d : {0.0, 0.5}) {
    const ProbeResult a = probe_at(base, d), b = probe_at(s, d);
    relative = std::max({relative, excess(error_value(b.E_dx), error_value(a.E_dx)),
                         excess(error_value(b.E_dl), error_value(a.E_dl))});
    discr = std::max(discr, rel(error_value(b.E_discr) * R, error_value(a.E_discr)));  // a gradient
    smooth = std::max(smooth, std::abs(error_value(b.E_smooth)) * R);  // relative to |grad phi|
  }
  return {relative <= 1.0 && discr <= 1e-9 && smooth <= 1e-13,
          "E_dx, E_dl differ from R = 1 by " + fixed(relative, 2) +
              " of their bound, E_discr R by " + sci(discr, 1) + " relative; |E_smooth| R " +
              sci(smooth, 1)};
}

StabilityOutcome translated(int dimension) {
  Scene base = default_scene(dimension), s = base;
  s.origin_along_wall = 1e8;
  base.probes = s.probes = NormalProbes{{0.0, 0.5, 1.0}};
  const SceneResult a = evaluate(base), b = evaluate(s);
  bool same = true;
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    const ProbeResult &p = a.probes[i], &q = b.probes[i];
    // Bitwise: no coordinate of size 1e8 is ever formed.
    same = same && p.fluid.exact.value() == q.fluid.exact.value() &&
           p.fluid.discrete.value() == q.fluid.discrete.value() &&
           p.boundary.exact.value() == q.boundary.exact.value() &&
           p.boundary.discrete.value() == q.boundary.discrete.value();
  }
  return {same, same ? "every term identical to the untranslated scene" : "terms differ"};
}

// ---------------------------------------------------------------------------------------------
// Round-off of a long sum

StabilityOutcome long_sum(Scalar R_over_dx, Scalar c, Scalar d) {
  Scene s;
  s.particles.R_over_dx = R_over_dx;
  s.quantity = Gradient{AffineField{c, Vec3Param(1.0, 0.0, 0.0)}};
  s.outputs = OutputSet{true, false, false, false, false};
  const ProbeResult p = probe_at(s, d);
  const RefKernel kernel = c2(2);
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
      const Scalar term = (c + x) * kernel.G(r) * rx * dx * dx;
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
        const Scene s = default_scene(3, OutputSet{false, true, false, false, false});
        return order_in_band(s, {8, 16, 32, 64}, set_R_over_dx, &ProbeResult::E_dx, 1.8, 2.2);
      });
  add("3d_E_dl_order", "3d", K::order,
      "3D: E_dl at the wall of order 4.5..5.5 over R/dl = 2, 4, 8, 16, 32 (fitted and local)", [] {
        const Scene s = default_scene(3, OutputSet{false, false, true, false, false});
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
        Scene ordered = default_scene(3);
        ordered.particles.R_over_dx = 8;
        Scene tiny = ordered;
        tiny.particles.disorder = {1e-9, SigmaRelativeTo::dx, 1, 4};
        const ProbeResult a = probe_at(ordered, 0.0), b = probe_at(tiny, 0.0);
        const Scalar diff = std::abs(b.fluid.discrete.value() - a.fluid.discrete.value()) /
                            std::abs(a.fluid.exact.value());
        return StabilityOutcome{diff <= 1e-7,
                                "fluid terms differ by " + sci(diff, 1) + " of the term, over " +
                                    std::to_string(b.cost.realizations) + " realizations"};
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

/// A polygon wall with its probes, the quadratic field of the corner tests.
Scene wall_scene(std::vector<Vec2> vertices, const std::vector<Vec2>& probes, bool closed = false) {
  Scene s = polygon_scene(std::move(vertices), probes, closed);
  s.quantity = Gradient{QuadraticField{1.0, Vec3Param(1, 0.5, 0), Mat3Param::Identity()}};
  s.particles.R_over_dx = 16;
  s.faces.R_over_dl = 8;
  return s;
}

StabilityOutcome wedge_tip_continuity() {
  const Scalar half = 5.0 * kPi / 180.0;
  const Scene s =
      wall_scene(wedge(10), {Vec2(0, 0), Vec2(1e-14 * std::cos(half), 1e-14 * std::sin(half))});
  const auto p = evaluate(s).probes;
  const Scalar scale = std::abs(p[0].fluid.exact.value()) + std::abs(p[0].boundary.exact.value());
  const Scalar worst =
      std::max({std::abs(p[1].fluid.exact.value() - p[0].fluid.exact.value()),
                std::abs(p[1].boundary.exact.value() - p[0].boundary.exact.value()),
                std::abs(p[1].gamma - p[0].gamma)}) /
      scale;
  return {worst <= 1e-10, "terms 1e-14 R inside the tip differ from the tip's by " + sci(worst, 1) +
                              " of |F| + |B| (gamma " + fixed(p[0].gamma, 6) + " = 10/360)"};
}

StabilityOutcome vertex_of_polygon_of_diameter_R() {
  const PolygonWall wall = PolygonWall::closed(cylinder(0.5, 64), FluidSide::outside);
  const Vec2 x(0.5, 0);
  const Scalar closed = polygon_wall_factor(wall, WendlandC2(1.0, 2), x).gamma;
  // The polar quadrature, independent of the closed form.
  const Scalar quadrature =
      polygon_wall_factor_by_quadrature(wall, make_kernel(KernelType::wendland_c2, 1.0, 2), x)
          .gamma;
  return {std::abs(closed - quadrature) <= 1e-11, "gamma " + general(closed, 15) +
                                                      " closed form, " + general(quadrature, 15) +
                                                      " polar quadrature"};
}

StabilityOutcome corner_integration_by_parts(const Field& field) {
  Scene s = wall_scene(quadrant(), {Vec2(0.25, 0.25), Vec2(0, 0)});
  s.quantity = Gradient{field};
  Scalar worst = 0;
  for (const ProbeResult& p : evaluate(s).probes) worst = std::max(worst, by_parts_gap(p));
  return {worst <= 1e-10, "|F + B - smoothed| " + sci(worst, 1) + " of |F| + |B|"};
}

StabilityOutcome corner_long_faces() {
  Scene s = wall_scene(quadrant(), {Vec2(0.25, 0.25)});
  s.faces.R_over_dl = 0.1;  // each arm (kArm R) is one face, its centre kArm R / 2 from the corner
  const ProbeResult p = evaluate(s).probes.at(0);
  const Scalar E = error_value(p.E_dl);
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
      "90-degree corner, phi = exp(-1000 x): F + B = int W grad phi / gamma to 1e-10", [] {
        return corner_integration_by_parts(ExponentialField{1.0, Vec3Param(-1000, 0, 0)});
      });
  add("corner_sine_kR_100", "walls", K::value, "90-degree corner, phi = sin(100 x): the same", [] {
    return corner_integration_by_parts(SineField{1.0, Vec3Param(100, 0, 0), 0.3});
  });
  add("corner_R_over_dl_0.1", "walls", K::value,
      "90-degree corner, R/dl = 0.1: no face point in the support, E_dl = 1",
      [] { return corner_long_faces(); });
  add("corner_E_dl_order_2", "walls", K::order,
      "90-degree corner: E_dl of order 1.9..2.1 over R/dl = 8, 16, 32, 64 (the plane's is 4)", [] {
        Scene s = wall_scene(quadrant(), {Vec2(0.25, 0.25)});
        s.outputs = OutputSet{false, false, true, false, false};
        return order_in_band(s, {8, 16, 32, 64}, set_R_over_dl, &ProbeResult::E_dl, 1.9, 2.1);
      });
  add("polygon_probe_outside_refused", "walls", K::refusal,
      "a probe behind the wall: InvalidScene \"probes.points[0]\"", [] {
        return refused([](Scene& s) { s = wall_scene(quadrant(), {Vec2(-0.1, 0.5)}); },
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
            [](Scene& s) {
              s = wall_scene({Vec2(0, 1e9), Vec2(0, 0), Vec2(4, 0)}, {Vec2(1, 1)});
            },
            "wall.vertices[0]");
      });
}

// ---------------------------------------------------------------------------------------------
// 3D mesh walls: edges, corners, a small obstacle and the mesh's refusals

/// A 3D scene whose wall is `mesh`, the quadratic field of the corner tests.
Scene mesh_wall_scene(MeshSpec mesh, std::vector<Vec3> probes) {
  Scene s = default_scene(3);
  s.wall = std::move(mesh);
  s.probes = PointProbes{std::move(probes)};
  s.quantity = Gradient{QuadraticField{1.0, Vec3Param(1, 0.5, -0.3), Mat3Param::Identity()}};
  s.particles.R_over_dx = 8;
  s.particles.offset = Vec3(0.5, 0.5, 0.5);
  s.faces.R_over_dl = 4;
  return s;
}

MeshSpec cube_mesh() {
  return box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4), FluidSide::inside);
}

/// The terms at `near` (1e-14 R from `on`) against those at `on`, over |F| + |B| there.
StabilityOutcome mesh_continuity(const Vec3& on, const Vec3& near, Scalar gamma_on) {
  const auto p = evaluate(mesh_wall_scene(cube_mesh(), {on, near})).probes;
  const Scalar scale = std::abs(p[0].fluid.exact.value()) + std::abs(p[0].boundary.exact.value());
  const Scalar worst =
      std::max({std::abs(p[1].fluid.exact.value() - p[0].fluid.exact.value()),
                std::abs(p[1].boundary.exact.value() - p[0].boundary.exact.value()),
                std::abs(p[1].gamma - p[0].gamma)}) /
      scale;
  return {worst <= 1e-10 && std::abs(p[0].gamma - gamma_on) <= 1e-14,
          "terms 1e-14 R away differ by " + sci(worst, 1) + " of |F| + |B| (gamma " +
              general(p[0].gamma, 15) + ")"};
}

StabilityOutcome mesh_integration_by_parts(Scene s) {
  Scalar worst = 0;
  for (const ProbeResult& p : evaluate(s).probes) worst = std::max(worst, by_parts_gap(p));
  return {worst <= 1e-10, "|F + B - smoothed| " + sci(worst, 1) + " of |F| + |B|"};
}

StabilityOutcome small_sphere() {
  // An obstacle of radius R/10 (1280 triangles), the fluid around it: probes on a vertex of
  // the mesh and 0.3 R from the centre.
  const MeshSpec sphere = sphere_mesh(0.1, 3, FluidSide::outside);
  Scene s = mesh_wall_scene(sphere, {sphere.vertices[0], Vec3(0.3, 0, 0)});
  const auto p = evaluate(s).probes;
  Scalar worst = 0;
  for (const ProbeResult& q : p) worst = std::max(worst, by_parts_gap(q));
  const bool gammas =
      p[0].gamma > 0.97 && p[0].gamma < 1.0 && p[1].gamma > p[0].gamma && p[1].gamma < 1.0;
  return {worst <= 1e-10 && gammas, "|F + B - smoothed| " + sci(worst, 1) +
                                        " of |F| + |B|; gamma " + general(p[0].gamma, 6) +
                                        " on the surface, " + general(p[1].gamma, 6) + " at 0.3 R"};
}

StabilityOutcome mesh_corner_long_faces() {
  Scene s = mesh_wall_scene(cube_mesh(), {Vec3(0.25, 0.25, 0.25)});
  s.faces.R_over_dl = 0.1;  // one face point a triangle, its centroid over 1.3 R from the corner
  const ProbeResult p = evaluate(s).probes.at(0);
  const Scalar E = error_value(p.E_dl);
  return {p.cost.faces == 0 && E == 1.0,
          std::to_string(p.cost.faces) + " face points in the support, E_dl " + general(E, 15)};
}

template <class Spoil>
StabilityOutcome mesh_refused(Spoil spoil, const std::string& key) {
  return refused(
      [&](Scene& s) {
        s = mesh_wall_scene(cube_mesh(), {Vec3(1, 1, 1)});
        spoil(std::get<MeshSpec>(s.wall));
      },
      key);
}

template <class Add>
void add_walls3d_cases(Add& add) {
  using K = ExpectationKind;
  add("walls3d_sphere_R_over_10", "walls3d", K::value,
      "a sphere of radius R/10 (1280 triangles), the fluid outside: F + B = int W grad phi / "
      "gamma to 1e-10 on its surface and 0.3 R from its centre; 0.97 < gamma < 1",
      [] { return small_sphere(); });
  add("walls3d_probe_1e-14_from_edge", "walls3d", K::value,
      "a cube's edge: the terms 1e-14 R from it within 1e-10 of the edge's; gamma 1/4 on it",
      [] { return mesh_continuity(Vec3(0, 0, 2), Vec3(1e-14, 1e-14, 2), 0.25); });
  add("walls3d_probe_1e-14_from_vertex", "walls3d", K::value,
      "a cube's vertex: the terms 1e-14 R from it within 1e-10 of the vertex's; gamma 1/8 on it",
      [] { return mesh_continuity(Vec3(0, 0, 0), Vec3(1e-14, 1e-14, 1e-14), 0.125); });
  add("walls3d_corner_exp_layer_0.01", "walls3d", K::value,
      "a cube's corner, phi = exp(-100 x) (behind the wall it would grow by e^100): F + B = int "
      "W grad phi / gamma to 1e-10, at the corner and 0.25 R from its three faces",
      [] {
        Scene s = mesh_wall_scene(cube_mesh(), {Vec3(0, 0, 0), Vec3(0.25, 0.25, 0.25)});
        s.quantity = Gradient{ExponentialField{1.0, Vec3Param(-100, 0, 0)}};
        return mesh_integration_by_parts(s);
      });
  add("walls3d_thinner_layer_refused", "walls3d", K::refusal,
      "phi = exp(-201 x) on a mesh: InvalidScene \"field.k\" (thinner than every 3D lattice "
      "under the particle cap resolves)",
      [] {
        return refused(
            [](Scene& s) {
              s = mesh_wall_scene(cube_mesh(), {Vec3(1, 1, 1)});
              s.quantity = Gradient{ExponentialField{1.0, Vec3Param(-201, 0, 0)}};
            },
            "field.k");
      });
  add("walls3d_corner_R_over_dl_0.1", "walls3d", K::value,
      "a cube's corner, R/dl = 0.1: no face point in the support, E_dl = 1",
      [] { return mesh_corner_long_faces(); });
  add("walls3d_edge_E_dl_order_2", "walls3d", K::order,
      "0.25 R from both faces of a cube's edge: E_dl of order 1.9..2.1 over R/dl = 4, 8, 16, 32 "
      "(the plane's is 5)",
      [] {
        Scene s = mesh_wall_scene(cube_mesh(), {Vec3(0.25, 0.25, 2)});
        s.outputs = OutputSet{false, false, true, false, false};
        return order_in_band(s, {4, 8, 16, 32}, set_R_over_dl, &ProbeResult::E_dl, 1.9, 2.1);
      });
  add("walls3d_degenerate_triangle_refused", "walls3d", K::refusal,
      "a triangle with a repeated vertex: InvalidScene \"wall.triangles[3]\"", [] {
        return mesh_refused([](MeshSpec& m) { m.triangles[3] = {4, 4, 7}; }, "wall.triangles[3]");
      });
  add("walls3d_flipped_triangle_refused", "walls3d", K::refusal,
      "a triangle listed clockwise: InvalidScene \"wall.triangles[5]\"", [] {
        return mesh_refused([](MeshSpec& m) { std::swap(m.triangles[5][1], m.triangles[5][2]); },
                            "wall.triangles[5]");
      });
  add("walls3d_open_mesh_refused", "walls3d", K::refusal,
      "a triangle missing (an open edge): InvalidScene \"wall.triangles[1]\", the first "
      "triangle on an open edge",
      [] {
        return mesh_refused([](MeshSpec& m) { m.triangles.pop_back(); }, "wall.triangles[1]");
      });
  add("walls3d_nan_vertex_refused", "walls3d", K::refusal,
      "a NaN coordinate: InvalidScene \"wall.vertices[6]\"", [] {
        return mesh_refused([](MeshSpec& m) { m.vertices[6].x() = std::nan(""); },
                            "wall.vertices[6]");
      });
  add("walls3d_far_vertex_refused", "walls3d", K::refusal,
      "a vertex at 1e9 R: InvalidScene \"wall.vertices[6]\"", [] {
        return mesh_refused([](MeshSpec& m) { m.vertices[6] = Vec3(1e9, 1e9, 1e9); },
                            "wall.vertices[6]");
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
  add_everyday_cases(add);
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
  add("R_1e-150", "lengths", K::value,
      "R = 1e-150, phi = 1 + x/R (terms of size 1e150): E_dx, E_dl within 1e-10 relative of "
      "R = 1; E_discr R within 1e-9; |E_smooth| R <= 1e-13 (as R_1e-8)",
      [] { return scaled(2, 1e-150, 0.0); });
  add("translated_1e8", "lengths", K::value,
      "origin_along_wall = 1e8: every term identical to the untranslated scene",
      [] { return translated(2); });
  add("long_sum_3e6_terms", "round-off", K::bound,
      "R/dx = 1024, d = R, phi = 100 + x (3.3e6 terms that cancel): the engine's fluid sum within "
      "1e-13 of the exact sum of its terms, where a naive loop is not",
      [] { return long_sum(1024, 100.0, 1.0); });
  add("exp_overflow_refused", "refusal", K::refusal,
      "phi = exp(1000 x): InvalidScene \"field\" (|phi| would overflow)", [] {
        return refused(
            [](Scene& s) {
              s.quantity = Gradient{ExponentialField{1.0, Vec3Param(1e3, 0, 0)}};
            },
            "field");
      });
  add("sine_kR_1e4_refused", "refusal", K::refusal,
      "phi = sin(kx), kR = 1e4: InvalidScene \"field.k\" (too many oscillations to resolve)", [] {
        return refused(
            [](Scene& s) {
              s.quantity = Gradient{SineField{1.0, Vec3Param(1e4, 0, 0), 0}};
            },
            "field.k");
      });
  add("R_over_dx_1e5_refused", "refusal", K::refusal,
      "R/dx = 1e5: InvalidScene \"particles.R_over_dx\" (above the particle limit)",
      [] { return refused([](Scene& s) { s.particles.R_over_dx = 1e5; }, "particles.R_over_dx"); });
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
    return refused(
        [](Scene& s) {
          s.quantity = Gradient{AffineField{std::nan(""), Vec3Param(1, 0, 0)}};
        },
        "field.c");
  });
  add("R_1e-301_refused", "refusal", K::refusal,
      "R = 1e-301: InvalidScene \"kernel.R\" (outside [1e-300, 1e300], where R and 1/R are "
      "representable)",
      [] { return refused([](Scene& s) { s.kernel.R = 1e-301; }, "kernel.R"); });
  add("terms_1e320_refused", "refusal", K::refusal,
      "R = 1e-200, phi = 1e120 + x/R: InvalidScene \"kernel.R\" (terms |phi|/R = 1e320 would "
      "overflow)",
      [] {
        return refused(
            [](Scene& s) {
              s.kernel.R = 1e-200;
              s.quantity = Gradient{AffineField{1e120, Vec3Param(1e200, 0, 0)}};
            },
            "kernel.R");
      });
  add_3d_cases(add);
  add_wall_cases(add);
  add_walls3d_cases(add);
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

}  // namespace sphbim::verification
