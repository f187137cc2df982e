#include "sphbim/wall.hpp"

#include <array>
#include <cmath>

#include "numerics/quadrature.hpp"

namespace sphbim {
namespace {

// 7-point Gauss-Legendre on [-1, 1] (exact to degree 13): every kernel moment below is a
// polynomial of degree <= 12, so one panel is exact to round-off.
constexpr std::array<Scalar, 7> kGl7Nodes = {
    -0.949107912342758524526189684047851, -0.741531185599394439863864773280788,
    -0.405845151377397166906606412076961, 0.0,
    0.405845151377397166906606412076961,  0.741531185599394439863864773280788,
    0.949107912342758524526189684047851};
constexpr std::array<Scalar, 7> kGl7Weights = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327,
    0.381830050505118944950369775488975, 0.279705391489276667901467771423780,
    0.129484966168869693270611432679082};

template <class F>
Scalar gauss7(const F& f, Scalar a, Scalar b) {
  const Scalar c = 0.5 * (a + b), h = 0.5 * (b - a);
  Scalar s = 0;
  for (int q = 0; q < 7; ++q) s += kGl7Weights[q] * f(c + h * kGl7Nodes[q]);
  return s * h;
}

/// T(e) = int_{1-e}^{1} w(v) v dv, written in the gap s = 1 - v so it stays exact for e -> 0.
template <class K>
Scalar tail_moment(Scalar e) {
  return gauss7([](Scalar s) { return K::w_of_gap(s) * (1.0 - s); }, 0.0, e);
}

constexpr Scalar kTailTolerance = 1e-15;

/// 2D: 1 - gamma = 2 alpha int_0^theta_m T(1 - delta / cos theta) dtheta, theta_m = acos delta.
/// The gap 1 - delta/cos(theta) = (cos theta - cos theta_m)/cos theta is formed as a product
/// of sines: no cancellation as theta -> theta_m or delta -> 1.
template <class K>
Scalar one_minus_gamma_2d(const K& kernel, Scalar delta) {
  const Scalar L = std::sqrt((1.0 - delta) * (1.0 + delta));
  const Scalar theta_m = std::atan2(L, delta);
  auto integrand = [&](Scalar theta) {
    const Scalar gap = 2.0 * std::sin(0.5 * (theta_m + theta)) * std::sin(0.5 * (theta_m - theta)) /
                       std::cos(theta);
    return tail_moment<K>(gap);
  };
  const auto r = integrate_adaptive(integrand, 0.0, theta_m, kTailTolerance);
  if (!r.converged) throw NumericalError("1 - gamma: quadrature did not converge");
  return 2.0 * kernel.alpha() * r.value;
}

/// 2D: R |grad gamma| = P(delta) = 2 alpha L int_0^1 w(rho) ds, rho = sqrt(delta^2 + L^2 s^2),
/// with the gap 1 - rho = L^2 (1 - s^2) / (1 + rho) free of cancellation.
template <class K>
Scalar chord_integral_2d(const K& kernel, Scalar delta) {
  const Scalar L2 = (1.0 - delta) * (1.0 + delta), L = std::sqrt(L2);
  if (L == 0.0) return 0.0;
  auto integrand = [&](Scalar s) {
    const Scalar rho = std::sqrt(delta * delta + L2 * s * s);
    return K::w_of_gap(L2 * (1.0 - s) * (1.0 + s) / (1.0 + rho));
  };
  const auto r = integrate_adaptive(integrand, 0.0, 1.0, kTailTolerance);
  if (!r.converged) throw NumericalError("grad gamma: quadrature did not converge");
  return 2.0 * kernel.alpha() * L * r.value;
}

/// 3D: 1 - gamma = 2 pi alpha int_0^{1-delta} T(e) de and R |grad gamma| = 2 pi alpha T(1-delta),
/// both polynomials integrated exactly.
template <class K>
WallFactor plane_3d_tail(const K& kernel, Scalar delta) {
  const Scalar e = 1.0 - delta;
  const Scalar tail =
      2.0 * kPi * kernel.alpha() * gauss7([](Scalar s) { return tail_moment<K>(s); }, 0.0, e);
  const Scalar grad = 2.0 * kPi * kernel.alpha() * tail_moment<K>(e);
  return {1.0 - tail, tail, grad / kernel.support_radius()};
}

// Beyond this distance the C2 closed forms lose more than ~1e-12 of 1 - gamma to cancellation.
constexpr Scalar kClosedFormLimit = 0.75;

template <class K>
WallFactor plane_factor(const K& kernel, Scalar delta) {
  if (delta >= 1.0) return {1.0, 0.0, 0.0};
  const Scalar R = kernel.support_radius();
  if (kernel.dimension() == 3) {
    if constexpr (K::type == KernelType::wendland_c2) {
      if (delta <= kClosedFormLimit) {
        const Scalar g = gamma_plane_3d_c2_polynomial(delta);
        const Scalar d2 = delta * delta, d4 = d2 * d2;
        const Scalar grad = 1.5 - 10.5 * d2 + 52.5 * d4 - 84.0 * d4 * delta + 52.5 * d4 * d2 -
                            12.0 * d4 * d2 * delta;
        return {g, 1.0 - g, grad / R};
      }
    }
    return plane_3d_tail(kernel, delta);
  }
  if constexpr (K::type == KernelType::wendland_c2) {
    if (delta <= kClosedFormLimit) {
      const Scalar g = gamma_plane_2d_c2_closed_form(delta);
      return {g, 1.0 - g, grad_gamma_plane_2d_c2_closed_form(delta) / R};
    }
  }
  const Scalar tail = one_minus_gamma_2d(kernel, delta);
  return {1.0 - tail, tail, chord_integral_2d(kernel, delta) / R};
}

}  // namespace

Scalar gamma_plane_2d_c2_closed_form(Scalar d) {
  if (d <= 0.0) return 0.5;
  if (d >= 1.0) return 1.0;
  const Scalar s = std::sqrt(1.0 - d * d), d2 = d * d, d3 = d2 * d, d5 = d3 * d2, d7 = d5 * d2;
  return 0.5 + std::asin(d) / kPi +
         ((22.0 * d - 60.0 * d3 - 97.0 * d5) * s + (126.0 * d5 + 15.0 * d7) * std::acosh(1.0 / d)) /
             (6.0 * kPi);
}

Scalar grad_gamma_plane_2d_c2_closed_form(Scalar d) {
  if (d >= 1.0) return 0.0;
  const Scalar s = std::sqrt(1.0 - d * d), d2 = d * d, d4 = d2 * d2;
  // d^4 acosh(1/d) -> 0 as d -> 0; written out so d = 0 gives 4 sqrt(1) exactly.
  const Scalar log_term = d > 0.0 ? (90.0 * d4 + 15.0 * d4 * d2) * std::acosh(1.0 / d) : 0.0;
  return 7.0 / (6.0 * kPi) * ((4.0 - 28.0 * d2 - 81.0 * d4) * s + log_term);
}

Scalar gamma_plane_3d_c2_polynomial(Scalar d) {
  if (d >= 1.0) return 1.0;
  const Scalar d2 = d * d, d3 = d2 * d, d5 = d3 * d2, d6 = d5 * d, d7 = d6 * d, d8 = d7 * d;
  return 0.5 + 1.5 * d - 3.5 * d3 + 10.5 * d5 - 14.0 * d6 + 7.5 * d7 - 1.5 * d8;
}

WallFactor plane_wall_factor(const Kernel& kernel, Scalar delta) {
  if (!(delta >= 0.0)) throw std::invalid_argument("plane_wall_factor: delta must be >= 0");
  return std::visit([delta](const auto& k) { return plane_factor(k, delta); }, kernel);
}

}  // namespace sphbim
