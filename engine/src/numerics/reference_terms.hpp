#pragma once
// What every reference integrand shares, whatever the wall: the operator's combination
// c(phi_j, phi_i), how a field varies along a line (its tolerance's panels), and the size of the
// terms a field sums near a probe (the rounding floor no refinement removes).

#include <cmath>
#include <limits>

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
/// An exponential's magnitude with its exponent at most `top` within the support.
inline Vec2 layer_magnitude(const ExponentialField& f, Scalar top, const Vec3& x) {
  const Scalar k = f.k.norm();
  const Scalar v = std::abs(f.A) * std::exp(top) * (1.0 + k * (x.norm() + 1.0));
  return Vec2(v, v * k);
}
inline Vec2 data_magnitude(const ExponentialField& f, const Vec3& x) {
  return layer_magnitude(f, f.k.dot(x) + f.k.norm(), x);
}

/// An exponential layer as a reference that integrates behind the wall too sees it (the mesh's
/// signed cones cover the whole ball and cancel outside the fluid): unchanged below the plane
/// k . y = top, the highest the exponent reaches over the fluid in the support, and mirrored in
/// that plane above it, A exp(top - |k . y - top|). The fluid's integrals are the same; behind
/// the wall the pieces no longer grow by up to e^(|k| R) to cancel to nothing, so the tolerance
/// and the rounding are on the fluid's own scale. The gradient is the layer's k phi, mirrored
/// likewise (continuous across the plane, which the mirror's own gradient is not): only its
/// values in the fluid count, and there both are the layer's.
struct MirroredLayer {
  ExponentialField layer;
  Scalar top = 0;

  Scalar value(Scalar x, Scalar y, Scalar z) const {
    // The exponent as ExponentialField::value writes it, so that the fluid's values are its own.
    const Scalar e = layer.k[0] * x + layer.k[1] * y + layer.k[2] * z;
    return layer.A * std::exp(e <= top ? e : 2.0 * top - e);
  }
  Vec3 gradient(const Vec3& y) const { return value(y.x(), y.y(), y.z()) * Vec3(layer.k); }
  /// Where the line x + r e meets the mirror's plane, r > 0; infinity if it does not.
  Scalar mirror_along(const Vec3& x, const Vec3& e) const {
    const Scalar rate = Vec3(layer.k).dot(e);
    if (!(rate > 0.0)) return std::numeric_limits<Scalar>::infinity();
    return (top - Vec3(layer.k).dot(x)) / rate;
  }
};

inline Variation variation_of(const MirroredLayer& f) {
  return variation_of(f.layer);
}
/// The layer's magnitude with its exponent capped at top.
inline Vec2 data_magnitude(const MirroredLayer& f, const Vec3& x) {
  return layer_magnitude(f.layer, f.top, x);
}

/// The field as the mesh references integrate it: an exponential as its MirroredLayer about the
/// top of its exponent over the fluid in the support (`top_of(k)`), any other field as it is.
template <class F, class TopOf>
F seen_from_the_fluid(const F& field, const TopOf&) {
  return field;
}
template <class TopOf>
MirroredLayer seen_from_the_fluid(const ExponentialField& field, const TopOf& top_of) {
  return {field, top_of(Vec3(field.k))};
}

}  // namespace sphbim::detail
