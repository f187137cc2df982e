#include "references.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dispatch.hpp"
#include "sphbim/quadrature.hpp"
#include "sphbim/wall.hpp"

namespace sphbim::detail {
namespace {

/// Refinements allowed beyond the initial panels of one integral.
constexpr int kMaxIntervals = 4000;
/// Radians of phase per initial panel of an oscillating field: K15 is exact to degree 22, so
/// a panel of 2 radians of sine is integrated to round-off from the first rule on.
constexpr Scalar kPhasePerPanel = 2.0;
constexpr Scalar kEpsilon = 2.220446049250313e-16;

// ---------------------------------------------------------------------------------------------
// Initial panels: what a 15-point rule cannot see on a panel longer than the field's scale.

/// How a field varies along a line of direction e: like exp(rate s) (a layer) or like
/// exp(i rate s) (an oscillation). Polynomial fields do neither: rate 0.
struct LineVariation {
  Scalar rate = 0;
  bool oscillates = false;
};
template <class F>
LineVariation variation(const F&, const Vec2&) {
  return {};
}
LineVariation variation(const SineField& f, const Vec2& e) {
  return {f.k.head<2>().dot(e), true};
}
LineVariation variation(const ExponentialField& f, const Vec2& e) {
  return {f.k.head<2>().dot(e), false};
}

/// The wave vector k of a field (0 for polynomial fields): the angular scale of its ray
/// integrals is 1/(|k| R).
template <class F>
Vec2 wave_vector(const F&) {
  return Vec2::Zero();
}
Vec2 wave_vector(const SineField& f) {
  return f.k.head<2>();
}
Vec2 wave_vector(const ExponentialField& f) {
  return f.k.head<2>();
}

/// Breaks of [a, b] (a < b) for a field varying as v along it, in the variable's own units:
/// one panel per kPhasePerPanel radians for an oscillation; for a layer, panels of width
/// w, w, 2w, 4w, ... (w = 1/|rate|) graded away from the end where exp(rate s) is largest.
void add_line_panels(Scalar a, Scalar b, LineVariation v, std::vector<Scalar>& breaks) {
  breaks.push_back(a);
  const Scalar span = b - a, scale = std::abs(v.rate) * span;
  if (v.oscillates && scale > kPhasePerPanel) {
    const auto n = static_cast<int>(std::ceil(scale / kPhasePerPanel));
    for (int i = 1; i < n; ++i) breaks.push_back(a + span * i / n);
  } else if (!v.oscillates && scale > 1.0) {
    const Scalar w = 1.0 / std::abs(v.rate);
    std::vector<Scalar> offsets;
    for (Scalar o = w; o < span; o *= 2.0) offsets.push_back(o);
    if (v.rate < 0) {  // largest at a
      for (const Scalar o : offsets) breaks.push_back(a + o);
    } else {  // largest at b
      for (auto it = offsets.rbegin(); it != offsets.rend(); ++it) breaks.push_back(b - *it);
    }
  }
  breaks.push_back(b);
}

/// Breaks of the angular interval [a, b] for a field of wavenumber k on a support R: uniform
/// panels of kPhasePerPanel / (kR) for an oscillation; for a layer, panels graded
/// geometrically from w = 1/(kR) about each angle where the ray integrals change character
/// (the corner rays at +-theta_c, the rays perpendicular to k).
void add_angular_panels(Scalar a, Scalar b, Scalar kR, bool oscillates,
                        const std::vector<Scalar>& features, std::vector<Scalar>& breaks) {
  breaks.push_back(a);
  if (oscillates && kR * (b - a) > kPhasePerPanel) {
    const auto n = static_cast<int>(std::ceil(kR * (b - a) / kPhasePerPanel));
    for (int i = 1; i < n; ++i) breaks.push_back(a + (b - a) * i / n);
  } else if (!oscillates && kR > 1.0) {
    for (const Scalar f : features) {
      if (f < a || f > b) continue;
      breaks.push_back(f);
      for (Scalar o = 1.0 / kR; o < b - a; o *= 2.0) {
        if (f - o > a) breaks.push_back(f - o);
        if (f + o < b) breaks.push_back(f + o);
      }
    }
  }
  breaks.push_back(b);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
}

/// theta in (-pi, pi].
Scalar wrap_angle(Scalar theta) {
  while (theta > kPi) theta -= 2.0 * kPi;
  while (theta <= -kPi) theta += 2.0 * kPi;
  return theta;
}

// ---------------------------------------------------------------------------------------------
// The integral over the fluid inside the support, in polar coordinates about the probe.

struct PolarOptions {
  Scalar radial_floor = 0;   ///< absolute round-off floor of one radial integral
  Scalar data_noise = 0;     ///< error of one ray from the rounding of phi_i (in the estimate)
  bool project_on_x = true;  ///< weigh each ray by e_x (a vector integrand's x component)
  /// A 3D integral reduced to the meridian plane: its integrand carries |sin theta|, whose
  /// kink at theta = 0 gets a panel break.
  bool axial = false;
};

/// int_Omega f dx' = int dtheta int_0^{r_max(theta)} g(r, e_theta) dr, where `radial(r, e)`
/// returns g (the Jacobian r included), each ray weighted by e_x when `project_on_x`. The
/// rays with cos(theta) < -delta end on the wall at r = d / (-cos theta), the others at R.
/// Two passes: a coarse one measures the integral of |integrand| over the region, then the
/// outer tolerance is absolute on that scale, which the inner tolerances (10x tighter,
/// relative to each ray's own l1) always meet: a ray's round-off cannot stall the outer rule,
/// and a value that cancels to far below the scale does not ask for the impossible.
template <class F, class Radial>
ReferenceValue polar_integral(const F& field, Scalar R, Scalar d, const Radial& radial,
                              const PolarOptions& options, const char* what) {
  const Scalar delta = std::min(d / R, 1.0);
  const Scalar theta_c = std::acos(-delta);  // in [pi/2, pi]
  const Vec2 k = wave_vector(field);
  const Scalar kR = k.norm() * R;
  const bool oscillates = variation(field, Vec2(1.0, 0.0)).oscillates;
  // Angles where the ray integrals change character: the corner rays and, for a layer, the
  // rays perpendicular to k (exp(k.x) is constant along them).
  std::vector<Scalar> features = {-theta_c, theta_c};
  if (kR > 0) {
    const Scalar theta_k = std::atan2(k.y(), k.x());
    features.push_back(wrap_angle(theta_k + 0.5 * kPi));
    features.push_back(wrap_angle(theta_k - 0.5 * kPi));
  }
  Scalar inner_error = 0;
  std::vector<Scalar> radial_breaks;
  // The ray integral at theta, weighted, and its l1.
  auto ray = [&](Scalar theta, Scalar rel_tol, Scalar floor) -> std::pair<Scalar, Scalar> {
    const Vec2 e(std::cos(theta), std::sin(theta));
    const Scalar r_max = (std::abs(theta) <= theta_c || e.x() >= 0.0) ? R : std::min(R, d / -e.x());
    if (!(r_max > 0.0)) return {0.0, 0.0};
    radial_breaks.clear();
    add_line_panels(0.0, r_max, variation(field, e), radial_breaks);
    const auto res = integrate_adaptive_panels([&](Scalar r) { return radial(r, e); },
                                               radial_breaks, rel_tol, floor, kMaxIntervals);
    if (!res.converged)
      throw NumericalError(std::string(what) + ": radial quadrature did not converge");
    inner_error = std::max(inner_error, res.error_estimate);
    const Scalar weight = options.project_on_x ? e.x() : 1.0;
    return {res.value * weight, res.l1 * std::abs(weight)};
  };
  const Scalar limits[4] = {-kPi, -theta_c, theta_c, kPi};
  std::vector<Scalar> breaks[3];
  Scalar scale = 0, angle = 0;
  for (int s = 0; s < 3; ++s) {
    if (!(limits[s + 1] > limits[s])) continue;
    if (s != 1 && d == 0.0) continue;  // at the wall the cut rays have zero length
    add_angular_panels(limits[s], limits[s + 1], kR, oscillates, features, breaks[s]);
    if (options.axial && s == 1) {
      breaks[s].push_back(0.0);
      std::sort(breaks[s].begin(), breaks[s].end());
      breaks[s].erase(std::unique(breaks[s].begin(), breaks[s].end()), breaks[s].end());
    }
    // 1. The scale: int |integrand| over the region, to a few digits.
    scale += integrate_adaptive_panels(
                 [&](Scalar theta) { return ray(theta, 1e-6, options.radial_floor).second; },
                 breaks[s], 1e-3, 0.0, kMaxIntervals)
                 .value;
    angle += limits[s + 1] - limits[s];
  }
  // 2. The value, to kReferenceTolerance of the whole region's scale (shared among the parts
  // by angle) or to the round-off floor of the rays.
  Scalar total = 0, outer_error = 0;
  for (int s = 0; s < 3; ++s) {
    if (breaks[s].empty()) continue;
    const Scalar length = limits[s + 1] - limits[s];
    const Scalar abs_tol = (kReferenceTolerance * scale / angle + options.radial_floor) * length;
    inner_error = 0;
    const auto res = integrate_adaptive_panels(
        [&](Scalar theta) {
          return ray(theta, 0.1 * kReferenceTolerance, options.radial_floor).first;
        },
        breaks[s], kReferenceTolerance, abs_tol, kMaxIntervals);
    if (!res.converged)
      throw NumericalError(std::string(what) + ": angular quadrature did not converge");
    total += res.value;
    outer_error += res.error_estimate + length * inner_error;
  }
  return {total, outer_error + angle * options.data_noise};
}

// Polar coordinates about the probe, theta from +e_x: x' = x + r e_theta, and
// grad_x W(x - x') = W'(r)/r (x - x') = -grad_factor(r) r e_theta.
template <class K, class F, class C>
ReferenceValue fluid(const K& kernel, const F& field, Scalar d) {
  const Scalar R = kernel.support_radius();
  const Vec2 xi(d, 0.0);
  const Scalar phi_i = field.value(xi);
  PolarOptions options;
  if constexpr (C::uses_phi_i) {
    // Round-off floor: c(phi_j, phi_i) carries noise of eps |phi_i| that no refinement
    // removes (rays across the gradient), so the radial tolerance has an absolute part on the
    // scale |phi_i| int_0^R |W'| r dr.
    const Scalar radial_moment =
        integrate_adaptive([&](Scalar r) { return std::abs(kernel.grad_factor(r)) * r * r; }, 0.0,
                           R, kReferenceTolerance)
            .value;
    options.radial_floor = kReferenceTolerance * std::abs(phi_i) * radial_moment;
    options.data_noise = 4.0 * kEpsilon * std::abs(phi_i) * radial_moment;
  }
  auto radial = [&](Scalar r, const Vec2& e) {
    return -C::apply(field.value(Vec2(xi + r * e)), phi_i) * kernel.grad_factor(r) * r * r;
  };
  return polar_integral(field, R, d, radial, options, "fluid reference");
}

/// int_Omega W(x - x') d phi/dx (x') dx': the smoothed gradient times gamma, with no
/// cancellation between a fluid and a boundary part (their sum, by the divergence theorem).
template <class K, class F>
ReferenceValue total(const K& kernel, const F& field, Scalar d) {
  const Vec2 xi(d, 0.0);
  auto radial = [&](Scalar r, const Vec2& e) {
    return kernel.W(r) * field.gradient(Vec2(xi + r * e)).x() * r;
  };
  PolarOptions options;
  options.project_on_x = false;
  return polar_integral(field, kernel.support_radius(), d, radial, options, "smoothed gradient");
}

// int_{-L}^{L} c(phi(0, t), phi_i) W(sqrt(d^2 + t^2)) dt with t = L s; the kernel gap
// 1 - rho/R = lambda^2 (1 - s^2) / (1 + rho/R) is formed without cancellation near the edge,
// and lambda^2 = (R - d)(R + d) / R^2 from R - d, exact: the same d as the face sums use.
template <class K, class F, class C>
ReferenceValue boundary(const K& kernel, const F& field, Scalar d) {
  const Scalar R = kernel.support_radius();
  if (d >= R) return {0.0, 0.0};
  const Scalar phi_i = field.value(d, 0.0);
  const Scalar delta = d / R;
  const Scalar lambda2 = ((R - d) / R) * ((R + d) / R), L = R * std::sqrt(lambda2);
  auto integrand = [&](Scalar s) {
    const Scalar rho = std::sqrt(delta * delta + lambda2 * s * s);
    const Scalar W = kernel.norm() * K::w_of_gap(lambda2 * (1.0 - s) * (1.0 + s) / (1.0 + rho));
    return C::apply(field.value(0.0, L * s), phi_i) * W;
  };
  // Round-off floor of phi_s - phi_i, as for the fluid term, on the scale of the kernel on
  // this chord (W is largest at s = 0): it shrinks with W as d -> R.
  const Scalar floor = C::uses_phi_i ? kReferenceTolerance * std::abs(phi_i) * kernel.W(d) : 0.0;
  LineVariation along = variation(field, Vec2(0.0, 1.0));
  along.rate *= L;  // in units of s
  // The rounding of phi_i itself enters every phi_s - phi_i: no quadrature removes it.
  Scalar total = 0, error = C::uses_phi_i ? 8.0 * kEpsilon * std::abs(phi_i) * kernel.W(d) : 0.0;
  std::vector<Scalar> breaks;
  for (const auto& [a, b] : {std::pair{-1.0, 0.0}, std::pair{0.0, 1.0}}) {  // |t|^3 kink at 0
    breaks.clear();
    add_line_panels(a, b, along, breaks);
    const auto res =
        integrate_adaptive_panels(integrand, breaks, kReferenceTolerance, floor, kMaxIntervals);
    if (!res.converged) throw NumericalError("boundary reference: quadrature did not converge");
    total += res.value;
    error += res.error_estimate;
  }
  return {-L * total, L * error};  // n_out = -e_x
}

// ---------------------------------------------------------------------------------------------
// 3D: the integrals are taken about the wall normal through the probe (the x axis). A point
// x' = (X, s cos psi, s sin psi); the mean over psi of phi (and of d phi/dx) is in closed form
// for every field, so each 3D integral becomes a 2D one over the meridian half plane:
//   int f dV = 2 pi int int fbar(X, s) s dX ds,   and the probe's polar coordinates
//   int_0^pi dtheta 2 pi sin theta ...  = int_{-pi}^{pi} dtheta pi |sin theta| ...
// Means over the circle (b = |k_perp| = |(k_y, k_z)|; J0, I0 the Bessel functions):
//   affine      c + g_x X                     (g_y y + g_z z averages to zero)
//   quadratic   c + g_x X + H_xx X^2/2 + (H_yy + H_zz) s^2/4
//   sine        A sin(k_x X + p) J0(b s)      exponential  A exp(k_x X) I0(b s)

/// J0 or I0 of b s, 1 at b s = 0 without calling the special function.
Scalar bessel_j0(Scalar x) {
  return x == 0.0 ? 1.0 : std::cyl_bessel_j(0.0, x);
}
Scalar bessel_i0(Scalar x) {
  return x == 0.0 ? 1.0 : std::cyl_bessel_i(0.0, x);
}
template <class V>
Scalar transverse_norm(const V& k) {
  return std::hypot(k[1], k[2]);
}

Scalar axial_mean(const AffineField& f, Scalar X, Scalar) {
  return f.c + f.g[0] * X;
}
Scalar axial_mean(const QuadraticField& f, Scalar X, Scalar s) {
  return f.c + f.g[0] * X + 0.5 * f.H(0, 0) * X * X + 0.25 * (f.H(1, 1) + f.H(2, 2)) * s * s;
}
Scalar axial_mean(const SineField& f, Scalar X, Scalar s) {
  return f.A * std::sin(f.k[0] * X + f.p) * bessel_j0(transverse_norm(f.k) * s);
}
Scalar axial_mean(const ExponentialField& f, Scalar X, Scalar s) {
  return f.A * std::exp(f.k[0] * X) * bessel_i0(transverse_norm(f.k) * s);
}

/// The same means of d phi / dx (an affine field's smoothed gradient is in closed form).
Scalar axial_mean_dx(const QuadraticField& f, Scalar X, Scalar) {
  return f.g[0] + f.H(0, 0) * X;
}
Scalar axial_mean_dx(const SineField& f, Scalar X, Scalar s) {
  return f.A * f.k[0] * std::cos(f.k[0] * X + f.p) * bessel_j0(transverse_norm(f.k) * s);
}
Scalar axial_mean_dx(const ExponentialField& f, Scalar X, Scalar s) {
  return f.A * f.k[0] * std::exp(f.k[0] * X) * bessel_i0(transverse_norm(f.k) * s);
}

/// The field the initial panels see in the meridian plane: k = (k_x, |k_perp|), which is how
/// fast the mean varies along X and s (J0 oscillates, I0 grows like exp, at rate |k_perp|).
template <class F>
F meridian(const F& f) {
  return f;
}
SineField meridian(SineField f) {
  f.k = Vec3Param(f.k[0], transverse_norm(f.k), 0.0);
  return f;
}
ExponentialField meridian(ExponentialField f) {
  f.k = Vec3Param(f.k[0], transverse_norm(f.k), 0.0);
  return f;
}

template <class K, class F, class C>
ReferenceValue fluid_3d(const K& kernel, const F& field, Scalar d) {
  const Scalar R = kernel.support_radius();
  const Scalar phi_i = field.value(Vec3(d, 0.0, 0.0));
  PolarOptions options;
  options.axial = true;
  if constexpr (C::uses_phi_i) {
    // The round-off floor of phi_j - phi_i, as in 2D, on the scale pi |phi_i| int |W'| r^3 dr.
    const Scalar radial_moment =
        kPi *
        integrate_adaptive([&](Scalar r) { return std::abs(kernel.grad_factor(r)) * r * r * r; },
                           0.0, R, kReferenceTolerance)
            .value;
    options.radial_floor = kReferenceTolerance * std::abs(phi_i) * radial_moment;
    options.data_noise = 4.0 * kEpsilon * std::abs(phi_i) * radial_moment;
  }
  auto radial = [&](Scalar r, const Vec2& e) {
    const Scalar s = r * std::abs(e.y());
    return -kPi * C::apply(axial_mean(field, d + r * e.x(), s), phi_i) * kernel.grad_factor(r) * r *
           r * s;
  };
  return polar_integral(meridian(field), R, d, radial, options, "fluid reference");
}

template <class K, class F>
ReferenceValue total_3d(const K& kernel, const F& field, Scalar d) {
  auto radial = [&](Scalar r, const Vec2& e) {
    const Scalar s = r * std::abs(e.y());
    return kPi * kernel.W(r) * axial_mean_dx(field, d + r * e.x(), s) * r * s;
  };
  PolarOptions options;
  options.project_on_x = false;
  options.axial = true;
  return polar_integral(meridian(field), kernel.support_radius(), d, radial, options,
                        "smoothed gradient");
}

// -2 pi L^2 int_0^1 c(phibar(0, L s), phi_i) W(sqrt(d^2 + L^2 s^2)) s ds over the disk of radius
// L = sqrt(R^2 - d^2) where the wall cuts the support, with the gap formed as in 2D.
template <class K, class F, class C>
ReferenceValue boundary_3d(const K& kernel, const F& field, Scalar d) {
  const Scalar R = kernel.support_radius();
  if (d >= R) return {0.0, 0.0};
  const Scalar phi_i = field.value(Vec3(d, 0.0, 0.0));
  const Scalar delta = d / R;
  const Scalar lambda2 = ((R - d) / R) * ((R + d) / R), L = R * std::sqrt(lambda2);
  auto integrand = [&](Scalar s) {
    const Scalar rho = std::sqrt(delta * delta + lambda2 * s * s);
    const Scalar W = kernel.norm() * K::w_of_gap(lambda2 * (1.0 - s) * (1.0 + s) / (1.0 + rho));
    return C::apply(axial_mean(field, 0.0, L * s), phi_i) * W * s;
  };
  const Scalar floor = C::uses_phi_i ? kReferenceTolerance * std::abs(phi_i) * kernel.W(d) : 0.0;
  LineVariation along = variation(meridian(field), Vec2(0.0, 1.0));
  along.rate *= L;  // in units of s
  std::vector<Scalar> breaks;
  add_line_panels(0.0, 1.0, along, breaks);
  const auto res =
      integrate_adaptive_panels(integrand, breaks, kReferenceTolerance, floor, kMaxIntervals);
  if (!res.converged) throw NumericalError("boundary reference: quadrature did not converge");
  // The rounding of phi_i itself enters every phi_s - phi_i: no quadrature removes it.
  const Scalar noise = C::uses_phi_i ? 8.0 * kEpsilon * std::abs(phi_i) * kernel.W(d) : 0.0;
  const Scalar area = 2.0 * kPi * L * L;
  return {-area * res.value, area * (res.error_estimate + noise)};  // n_out = -e_x
}

}  // namespace

ReferenceValue fluid_reference(const Kernel& kernel, const Field& field, Operator op, Scalar d) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    using K = std::decay_t<decltype(k)>;
    using Fd = std::decay_t<decltype(f)>;
    if (k.dimension() == 3) return fluid_3d<K, Fd, decltype(c)>(k, f, d);
    return fluid<K, Fd, decltype(c)>(k, f, d);
  });
}

ReferenceValue boundary_reference(const Kernel& kernel, const Field& field, Operator op, Scalar d) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    using K = std::decay_t<decltype(k)>;
    using Fd = std::decay_t<decltype(f)>;
    if (k.dimension() == 3) return boundary_3d<K, Fd, decltype(c)>(k, f, d);
    return boundary<K, Fd, decltype(c)>(k, f, d);
  });
}

ReferenceValue smoothed_gradient_reference(const Kernel& kernel, const Field& field, Scalar d) {
  return std::visit(
      [&](const auto& k, const auto& f) -> ReferenceValue {
        using Fd = std::decay_t<decltype(f)>;
        if constexpr (Fd::is_affine) {
          // grad phi is constant: int_Omega W grad phi = g_x gamma, in closed form.
          const Scalar R = k.support_radius();
          return {f.g[0] * plane_wall_factor(kernel, std::min(d / R, 1.0)).gamma, 0.0};
        } else {
          return k.dimension() == 3 ? total_3d(k, f, d) : total(k, f, d);
        }
      },
      kernel, field);
}

}  // namespace sphbim::detail
