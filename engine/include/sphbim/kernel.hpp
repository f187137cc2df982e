#pragma once
// Wendland kernels W(r) = (alpha_n / R^n) w(r/R), compact support r < R.
//
//   C2: w(u) = (1-u)^4 (1+4u)                 alpha_2 = 7/pi     alpha_3 = 21/(2 pi)
//   C4: w(u) = (1-u)^6 (1+6u+35u^2/3)         alpha_2 = 9/pi     alpha_3 = 495/(32 pi)
//   C6: w(u) = (1-u)^8 (1+8u+25u^2+32u^3)     alpha_2 = 78/(7pi) alpha_3 = 1365/(64 pi)
//
// Each kernel is a small value class; a closed set is dispatched once per sum through
// std::visit on `Kernel`, never once per particle pair.

#include <variant>

#include "sphbim/types.hpp"

namespace sphbim {

enum class KernelType { wendland_c2, wendland_c4, wendland_c6 };

namespace detail {

/// Shared state of a radial kernel: support radius, 1/R and the normalisation alpha_n/R^n.
struct RadialKernelBase {
  RadialKernelBase(Scalar R, int dimension, Scalar alpha2, Scalar alpha3)
      : R_(R),
        inv_R_(1.0 / R),
        dimension_(dimension),
        alpha_(dimension == 2 ? alpha2 : alpha3),
        norm_(alpha_ / (dimension == 2 ? R * R : R * R * R)) {}
  Scalar support_radius() const { return R_; }
  int dimension() const { return dimension_; }
  /// alpha_n: W(r) = alpha_n / R^n * w(r/R).
  Scalar alpha() const { return alpha_; }
  /// alpha_n / R^n, the factor of w in W.
  Scalar norm() const { return norm_; }
  /// e = 1 - r/R clamped at 0: the kernels are polynomials in e, exact near the edge.
  Scalar gap(Scalar r) const {
    const Scalar e = 1.0 - r * inv_R_;
    return e > 0.0 ? e : 0.0;
  }

 protected:
  Scalar R_, inv_R_;
  int dimension_;
  Scalar alpha_, norm_;
};

}  // namespace detail

/// Wendland C2, the paper's kernel: w(u) = (1-u)^4 (1+4u), w'(u) = -20 u (1-u)^3.
class WendlandC2 : public detail::RadialKernelBase {
 public:
  static constexpr KernelType type = KernelType::wendland_c2;
  WendlandC2(Scalar R, int dimension)
      : RadialKernelBase(R, dimension, 7.0 / kPi, 21.0 / (2.0 * kPi)) {}
  /// Dimensionless profile in terms of the gap e = 1 - u (exact near the support edge).
  static Scalar w_of_gap(Scalar e) { return e * e * e * e * (5.0 - 4.0 * e); }
  Scalar W(Scalar r) const { return norm_ * w_of_gap(gap(r)); }
  Scalar dW_dr(Scalar r) const { return r * grad_factor(r); }
  /// W'(r)/r, regular at r = 0: the factor of (x_i - x_j) in grad_i W_ij.
  Scalar grad_factor(Scalar r) const {
    const Scalar e = gap(r);
    return -20.0 * norm_ * inv_R_ * inv_R_ * e * e * e;
  }
};

/// Wendland C4: w(u) = (1-u)^6 (1+6u+35u^2/3), w'(u) = -(56/3) u (1+5u) (1-u)^5.
class WendlandC4 : public detail::RadialKernelBase {
 public:
  static constexpr KernelType type = KernelType::wendland_c4;
  WendlandC4(Scalar R, int dimension)
      : RadialKernelBase(R, dimension, 9.0 / kPi, 495.0 / (32.0 * kPi)) {}
  static Scalar w_of_gap(Scalar e) {
    const Scalar u = 1.0 - e, e2 = e * e;
    return e2 * e2 * e2 * (1.0 + 6.0 * u + 35.0 / 3.0 * u * u);
  }
  Scalar W(Scalar r) const { return norm_ * w_of_gap(gap(r)); }
  Scalar dW_dr(Scalar r) const { return r * grad_factor(r); }
  Scalar grad_factor(Scalar r) const {
    const Scalar e = gap(r), u = 1.0 - e, e2 = e * e;
    return -56.0 / 3.0 * norm_ * inv_R_ * inv_R_ * (1.0 + 5.0 * u) * e2 * e2 * e;
  }
};

/// Wendland C6: w(u) = (1-u)^8 (1+8u+25u^2+32u^3), w'(u) = -22 u (1+7u+16u^2) (1-u)^7.
class WendlandC6 : public detail::RadialKernelBase {
 public:
  static constexpr KernelType type = KernelType::wendland_c6;
  WendlandC6(Scalar R, int dimension)
      : RadialKernelBase(R, dimension, 78.0 / (7.0 * kPi), 1365.0 / (64.0 * kPi)) {}
  static Scalar w_of_gap(Scalar e) {
    const Scalar u = 1.0 - e, e2 = e * e, e4 = e2 * e2;
    return e4 * e4 * (1.0 + u * (8.0 + u * (25.0 + 32.0 * u)));
  }
  Scalar W(Scalar r) const { return norm_ * w_of_gap(gap(r)); }
  Scalar dW_dr(Scalar r) const { return r * grad_factor(r); }
  Scalar grad_factor(Scalar r) const {
    const Scalar e = gap(r), u = 1.0 - e, e2 = e * e, e4 = e2 * e2;
    return -22.0 * norm_ * inv_R_ * inv_R_ * (1.0 + u * (7.0 + 16.0 * u)) * e4 * e2 * e;
  }
};

using Kernel = std::variant<WendlandC2, WendlandC4, WendlandC6>;

/// The kernel of a given type, support radius R and dimension (2 or 3).
Kernel make_kernel(KernelType type, Scalar R, int dimension);

const char* to_string(KernelType type);

}  // namespace sphbim
