#include "references.hpp"

#include <cmath>

#include "dispatch.hpp"
#include "sphbim/quadrature.hpp"

namespace sphbim::detail {
namespace {

constexpr int kMaxIntervals = 4000;

// Polar coordinates about the probe, theta from +e_x: x' = x + r e_theta, and
// grad_x W(x - x') = W'(r)/r (x - x') = -grad_factor(r) r e_theta. The wall x' = 0 cuts the
// rays with cos(theta) < -delta at r = d / (-cos theta); between them the rays reach R.
template <class K, class F, class C>
ReferenceValue fluid(const K& kernel, const F& field, Scalar d) {
  const Scalar R = kernel.support_radius();
  const Vec2 xi(d, 0.0);
  const Scalar phi_i = field.value(xi);
  const Scalar delta = std::min(d / R, 1.0);
  const Scalar theta_c = std::acos(-delta);  // in [pi/2, pi]
  // Round-off floor: c(phi_j, phi_i) = phi_j - phi_i carries noise of eps |phi_i| that no
  // refinement removes (rays across the gradient), so the radial tolerance has an absolute
  // part on the scale |phi_i| int_0^R |W'| r dr.
  const Scalar radial_moment =
      integrate_adaptive([&](Scalar r) { return std::abs(kernel.grad_factor(r)) * r * r; }, 0.0, R,
                         kReferenceTolerance)
          .value;
  const Scalar radial_floor = kReferenceTolerance * std::abs(phi_i) * radial_moment;
  Scalar inner_error = 0;
  auto ray = [&](Scalar theta) -> Vec2 {
    const Vec2 e(std::cos(theta), std::sin(theta));
    const Scalar r_max = (std::abs(theta) <= theta_c || e.x() >= 0.0) ? R : std::min(R, d / -e.x());
    if (!(r_max > 0.0)) return Vec2::Zero();
    auto radial = [&](Scalar r) {
      return C::apply(field.value(Vec2(xi + r * e)), phi_i) * kernel.grad_factor(r) * r * r;
    };
    const auto res = integrate_adaptive(radial, 0.0, r_max, 0.1 * kReferenceTolerance, radial_floor,
                                        kMaxIntervals);
    if (!res.converged) throw NumericalError("fluid reference: radial quadrature did not converge");
    inner_error = std::max(inner_error, res.error_estimate);
    return -res.value * e;
  };
  Vec2 total = Vec2::Zero();
  Scalar outer_error = 0;
  const Scalar breaks[4] = {-kPi, -theta_c, theta_c, kPi};
  for (int s = 0; s < 3; ++s) {
    if (!(breaks[s + 1] > breaks[s])) continue;
    if (s != 1 && d == 0.0) continue;  // at the wall the cut rays have zero length
    const auto res =
        integrate_adaptive(ray, breaks[s], breaks[s + 1], kReferenceTolerance, 0.0, kMaxIntervals);
    if (!res.converged)
      throw NumericalError("fluid reference: angular quadrature did not converge");
    total += res.value;
    outer_error += res.error_estimate;
  }
  return {total.x(), outer_error + 2.0 * kPi * inner_error};
}

// int_{-L}^{L} c(phi(0, t), phi_i) W(sqrt(d^2 + t^2)) dt with t = L s; the kernel gap
// 1 - rho/R = lambda^2 (1 - s^2) / (1 + rho/R) is formed without cancellation near the edge.
template <class K, class F, class C>
ReferenceValue boundary(const K& kernel, const F& field, Scalar d) {
  const Scalar R = kernel.support_radius();
  if (d >= R) return {0.0, 0.0};
  const Scalar phi_i = field.value(d, 0.0);
  const Scalar delta = d / R;
  const Scalar lambda2 = (1.0 - delta) * (1.0 + delta), L = R * std::sqrt(lambda2);
  auto integrand = [&](Scalar s) {
    const Scalar rho = std::sqrt(delta * delta + lambda2 * s * s);
    const Scalar W = kernel.norm() * K::w_of_gap(lambda2 * (1.0 - s) * (1.0 + s) / (1.0 + rho));
    return C::apply(field.value(0.0, L * s), phi_i) * W;
  };
  // Round-off floor of phi_s - phi_i, as for the fluid term.
  const Scalar floor = kReferenceTolerance * std::abs(phi_i) * kernel.norm();
  Scalar total = 0, error = 0;
  for (const auto& [a, b] : {std::pair{-1.0, 0.0}, std::pair{0.0, 1.0}}) {  // |t|^3 kink at 0
    const auto res = integrate_adaptive(integrand, a, b, kReferenceTolerance, floor, kMaxIntervals);
    if (!res.converged) throw NumericalError("boundary reference: quadrature did not converge");
    total += res.value;
    error += res.error_estimate;
  }
  return {-L * total, L * error};  // n_out = -e_x
}

}  // namespace

ReferenceValue fluid_reference(const Kernel& kernel, const Field& field, Operator op, Scalar d) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    return fluid<std::decay_t<decltype(k)>, std::decay_t<decltype(f)>, decltype(c)>(k, f, d);
  });
}

ReferenceValue boundary_reference(const Kernel& kernel, const Field& field, Operator op, Scalar d) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    return boundary<std::decay_t<decltype(k)>, std::decay_t<decltype(f)>, decltype(c)>(k, f, d);
  });
}

}  // namespace sphbim::detail
