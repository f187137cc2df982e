#pragma once
// Scalar fields phi with analytic gradients, given in the scene frame: wall at x = 0, fluid
// x > 0, the probe line at y = 0 (Scene::origin_along_wall moves the field with the scene).
// Parameters are stored in 3D so the same field serves 2D and 3D scenes; a 2D scene uses the first
// two components.
//
//   affine:      phi = c + g.x                 (the paper's phi_1 = x + 1 is the default)
//   quadratic:   phi = c + g.x + 1/2 x^T H x   (H symmetric)
//   sine:        phi = A sin(k.x + p)
//   exponential: phi = A exp(k.x)              (a boundary layer exp(-x/lambda): k = -e_x/lambda)

#include <variant>

#include "sphbim/types.hpp"

namespace sphbim {

using Vec3Param = Eigen::Matrix<Scalar, 3, 1>;
using Mat3Param = Eigen::Matrix<Scalar, 3, 3>;

struct AffineField {
  Scalar c = 1.0;
  Vec3Param g = Vec3Param(1.0, 0.0, 0.0);
  template <class V>
  Scalar value(const V& x) const {
    return c + g.template head<V::RowsAtCompileTime>().dot(x);
  }
  template <class V>
  V gradient(const V&) const {
    return g.template head<V::RowsAtCompileTime>();
  }
  /// 2D and 3D values from scalars: the forms the SIMD lattice loops inline.
  Scalar value(Scalar x, Scalar y) const { return c + g[0] * x + g[1] * y; }
  Scalar value(Scalar x, Scalar y, Scalar z) const { return c + g[0] * x + g[1] * y + g[2] * z; }
  /// Affine fields are reproduced exactly by the smoothed gradient (eps_smooth = 0).
  static constexpr bool is_affine = true;
};

struct QuadraticField {
  Scalar c = 0.0;
  Vec3Param g = Vec3Param::Zero();
  Mat3Param H = Mat3Param::Identity();
  template <class V>
  Scalar value(const V& x) const {
    constexpr int D = V::RowsAtCompileTime;
    return c + g.template head<D>().dot(x) + 0.5 * x.dot(H.template topLeftCorner<D, D>() * x);
  }
  Scalar value(Scalar x, Scalar y) const {
    return c + g[0] * x + g[1] * y +
           0.5 * (H(0, 0) * x * x + 2.0 * H(0, 1) * x * y + H(1, 1) * y * y);
  }
  Scalar value(Scalar x, Scalar y, Scalar z) const {
    return c + g[0] * x + g[1] * y + g[2] * z +
           0.5 * (H(0, 0) * x * x + H(1, 1) * y * y + H(2, 2) * z * z) +
           (H(0, 1) * x * y + H(0, 2) * x * z + H(1, 2) * y * z);
  }
  template <class V>
  V gradient(const V& x) const {
    constexpr int D = V::RowsAtCompileTime;
    return g.template head<D>() + H.template topLeftCorner<D, D>() * x;
  }
  static constexpr bool is_affine = false;
};

struct SineField {
  Scalar A = 1.0;
  Vec3Param k = Vec3Param(1.0, 0.0, 0.0);
  Scalar p = 0.0;
  template <class V>
  Scalar value(const V& x) const {
    return A * std::sin(k.template head<V::RowsAtCompileTime>().dot(x) + p);
  }
  Scalar value(Scalar x, Scalar y) const { return A * std::sin(k[0] * x + k[1] * y + p); }
  Scalar value(Scalar x, Scalar y, Scalar z) const {
    return A * std::sin(k[0] * x + k[1] * y + k[2] * z + p);
  }
  template <class V>
  V gradient(const V& x) const {
    const auto kd = k.template head<V::RowsAtCompileTime>();
    return A * std::cos(kd.dot(x) + p) * kd;
  }
  static constexpr bool is_affine = false;
};

struct ExponentialField {
  Scalar A = 1.0;
  Vec3Param k = Vec3Param(-1.0, 0.0, 0.0);
  template <class V>
  Scalar value(const V& x) const {
    return A * std::exp(k.template head<V::RowsAtCompileTime>().dot(x));
  }
  Scalar value(Scalar x, Scalar y) const { return A * std::exp(k[0] * x + k[1] * y); }
  Scalar value(Scalar x, Scalar y, Scalar z) const {
    return A * std::exp(k[0] * x + k[1] * y + k[2] * z);
  }
  template <class V>
  V gradient(const V& x) const {
    const auto kd = k.template head<V::RowsAtCompileTime>();
    return A * std::exp(kd.dot(x)) * kd;
  }
  static constexpr bool is_affine = false;
};

using Field = std::variant<AffineField, QuadraticField, SineField, ExponentialField>;

const char* field_type_name(const Field& field);

}  // namespace sphbim
