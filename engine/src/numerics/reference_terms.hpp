#pragma once
// What every reference integrand shares, whatever the wall: the operator's combination
// c(phi_j, phi_i), how a field varies along a line (its tolerance's panels), and the size of the
// terms a field sums near a probe (the rounding floor no refinement removes).

#include <cmath>

#include "sphbim/field.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

/// The operator's combination c(phi_j, phi_i), chosen at run time: the integrands are not the
/// hot loops of the engine, and one instantiation per kernel and field keeps them small.
inline Scalar combine(Operator op, Scalar phi_j, Scalar phi_i) {
  switch (op) {
    case Operator::difference:
      return phi_j - phi_i;
    case Operator::symmetric:
      return phi_j + phi_i;
    case Operator::plain:
      break;
  }
  return phi_j;
}

/// How the field varies along a line of direction e: like exp(k . e s) or exp(i k . e s).
struct Variation {
  Vec3 k = Vec3::Zero();
  bool oscillates = false;
};
template <class F>
inline Variation variation_of(const F&) {
  return {};
}
inline Variation variation_of(const SineField& f) {
  return {f.k, true};
}
inline Variation variation_of(const ExponentialField& f) {
  return {f.k, false};
}

/// The magnitude of the terms that value(y) (x) and gradient(y) (y) sum within the support of x
/// (|y| <= |x| + 1): their rounding is eps times that, which no refinement removes (far from
/// the origin it exceeds eps |phi|: a sine's phase, an affine field's offset, an exponential's
/// exponent).
inline Vec2 data_magnitude(const AffineField& f, const Vec3& x) {
  return Vec2(std::abs(f.c) + f.g.norm() * (x.norm() + 1.0), 0.0);
}
inline Vec2 data_magnitude(const QuadraticField& f, const Vec3& x) {
  const Scalar y = x.norm() + 1.0;
  return Vec2(std::abs(f.c) + f.g.norm() * y + f.H.norm() * y * y, f.g.norm() + f.H.norm() * y);
}
inline Vec2 data_magnitude(const SineField& f, const Vec3& x) {
  const Scalar phase = 1.0 + f.k.norm() * (x.norm() + 1.0) + std::abs(f.p);
  return Vec2(std::abs(f.A) * phase, std::abs(f.A) * f.k.norm() * phase);
}
inline Vec2 data_magnitude(const ExponentialField& f, const Vec3& x) {
  const Scalar k = f.k.norm();
  const Scalar v = std::abs(f.A) * std::exp(f.k.dot(x) + k) * (1.0 + k * (x.norm() + 1.0));
  return Vec2(v, v * k);
}

}  // namespace sphbim::detail
