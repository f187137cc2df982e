#include "numerics/references.hpp"

#include <cmath>

#include "numerics/polar_integrator.hpp"
#include "numerics/reference_terms.hpp"

namespace sphbim::detail {
namespace {

// ---------------------------------------------------------------------------------------------
// How the field varies along lines: what the initial panels resolve.

template <class F>
FieldVariation variation_2d(const F&) {
  return {};
}
FieldVariation variation_2d(const SineField& f) {
  return {f.k.head<2>(), true};
}
FieldVariation variation_2d(const ExponentialField& f) {
  return {f.k.head<2>(), false};
}

/// In the meridian plane the means vary along X at k_x and along s at |k_perp| (J0 oscillates,
/// I0 grows like exp).
template <class F>
FieldVariation variation_meridian(const F& f) {
  FieldVariation v = variation_2d(f);
  if constexpr (std::is_same_v<F, SineField> || std::is_same_v<F, ExponentialField>)
    v.k = Vec2(f.k[0], std::hypot(f.k[1], f.k[2]));
  return v;
}

// ---------------------------------------------------------------------------------------------
// 3D: means about the wall normal through the probe (the x axis). A point y = (X, s cos psi,
// s sin psi); b = |k_perp|, psi_k its direction; J and I the Bessel functions.
//   mean of phi:           affine c + g_x X; quadratic c + g_x X + H_xx X^2/2 + (H_yy + H_zz)
//   s^2/4;
//                          sine A sin(k_x X + p) J0(b s); exponential A exp(k_x X) I0(b s)
//   mean of phi cos psi:   affine g_y s/2; quadratic (g_y + H_xy X) s/2;
//   (sin psi: y -> z)      sine A cos(k_x X + p) J1(b s) k_y/b; exponential A exp(k_x X) I1(b s)
//   k_y/b mean of grad phi:      quadratic (g_x + H_xx X, g_y + H_xy X, g_z + H_xz X);
//                          sine A cos(k_x X + p) J0(b s) k; exponential A exp(k_x X) I0(b s) k

Scalar bessel_j(int n, Scalar x) {
  return x == 0.0 ? (n == 0 ? 1.0 : 0.0) : std::cyl_bessel_j(static_cast<Scalar>(n), x);
}
Scalar bessel_i(int n, Scalar x) {
  return x == 0.0 ? (n == 0 ? 1.0 : 0.0) : std::cyl_bessel_i(static_cast<Scalar>(n), x);
}
template <class V>
Scalar transverse(const V& k) {
  return std::hypot(k[1], k[2]);
}

struct AxialMeans {
  Scalar mean = 0;  ///< of phi
  Scalar cos = 0;   ///< of phi cos psi
  Scalar sin = 0;   ///< of phi sin psi
};

AxialMeans axial(const AffineField& f, Scalar X, Scalar s) {
  return {f.c + f.g[0] * X, 0.5 * f.g[1] * s, 0.5 * f.g[2] * s};
}
AxialMeans axial(const QuadraticField& f, Scalar X, Scalar s) {
  return {f.c + f.g[0] * X + 0.5 * f.H(0, 0) * X * X + 0.25 * (f.H(1, 1) + f.H(2, 2)) * s * s,
          0.5 * (f.g[1] + f.H(0, 1) * X) * s, 0.5 * (f.g[2] + f.H(0, 2) * X) * s};
}
AxialMeans axial(const SineField& f, Scalar X, Scalar s) {
  const Scalar b = transverse(f.k), phase = f.k[0] * X + f.p;
  const Scalar first = b > 0.0 ? f.A * std::cos(phase) * bessel_j(1, b * s) / b : 0.0;
  return {f.A * std::sin(phase) * bessel_j(0, b * s), first * f.k[1], first * f.k[2]};
}
AxialMeans axial(const ExponentialField& f, Scalar X, Scalar s) {
  const Scalar b = transverse(f.k), grow = f.A * std::exp(f.k[0] * X);
  const Scalar first = b > 0.0 ? grow * bessel_i(1, b * s) / b : 0.0;
  return {grow * bessel_i(0, b * s), first * f.k[1], first * f.k[2]};
}

Vec3 axial_gradient(const QuadraticField& f, Scalar X, Scalar) {
  return Vec3(f.g[0] + f.H(0, 0) * X, f.g[1] + f.H(0, 1) * X, f.g[2] + f.H(0, 2) * X);
}
Vec3 axial_gradient(const SineField& f, Scalar X, Scalar s) {
  return f.A * std::cos(f.k[0] * X + f.p) * bessel_j(0, transverse(f.k) * s) * f.k;
}
Vec3 axial_gradient(const ExponentialField& f, Scalar X, Scalar s) {
  return f.A * std::exp(f.k[0] * X) * bessel_i(0, transverse(f.k) * s) * f.k;
}

Vec3 as_vec3(const Vec2& v) {
  return Vec3(v.x(), v.y(), 0.0);
}

/// int |W'(r)/r| r^(n+1) dr over [0, 1] times the sphere's measure: the integral of |grad W|
/// over the unit ball, the scale of the round-off that phi_i brings into c(phi_j, phi_i).
template <class K>
Scalar grad_moment(const K& kernel, bool three_d) {
  const auto q = integrate_adaptive(
      [&](Scalar r) {
        const Scalar m = std::abs(kernel.grad_factor(r)) * r * r;
        return three_d ? m * r : m;
      },
      0.0, 1.0, 1e-13);
  return three_d ? 4.0 * kPi * q.value : 2.0 * kPi * q.value;
}

/// c(phi_j, phi_i) carries the rounding of phi_i, eps |phi_i| per term, which no refinement
/// removes: the budget has a floor on the scale |phi_i| times the integral of the kernel part,
/// and the estimate its noise.
DataRoundOff phi_i_round_off(Operator op, Scalar phi_i, Scalar kernel_integral) {
  if (op == Operator::plain) return {};
  const Scalar scale = std::abs(phi_i) * kernel_integral;
  return {kReferenceTolerance * scale, 4.0 * kEpsilon * scale};
}

// ---------------------------------------------------------------------------------------------
// The integrands, on the section (2D) or the meridian plane (axial 3D).

template <class K, class F>
ReferenceValue fluid(const Section& sec, const K& kernel, const F& field, Operator op,
                     const Vec3& x) {
  const Scalar phi_i = sec.axial ? field.value(x) : field.value(x.x(), x.y());
  const DataRoundOff data =
      phi_i_round_off(op, phi_i, op == Operator::plain ? 0.0 : grad_moment(kernel, sec.axial));
  if (!sec.axial) {
    // grad_x W(|x - y|) = W'(r) (x - y) / r = -grad_factor(r) r e.
    auto g = [&](Scalar r, const Vec2& e) -> Vec2 {
      const Vec2 y = sec.x + r * e;
      return (-combine(op, field.value(y.x(), y.y()), phi_i) * kernel.grad_factor(r) * r * r) * e;
    };
    const auto q = integrate_over_fluid<Vec2>(sec, variation_2d(field), g, data, "fluid");
    return {as_vec3(q.value), q.error_estimate};
  }
  // The meridian plane: X = d + r cos theta, s = r sin theta, the weight pi |s| r.
  auto g = [&](Scalar r, const Vec2& e) -> Vec3 {
    const Scalar X = sec.x.x() + r * e.x(), s = std::abs(r * e.y());
    const AxialMeans m = axial(field, X, s);
    const Scalar w = kPi * s * r * kernel.grad_factor(r);
    return Vec3(-w * combine(op, m.mean, phi_i) * r * e.x(), -w * s * m.cos, -w * s * m.sin);
  };
  const auto q = integrate_over_fluid<Vec3>(sec, variation_meridian(field), g, data, "fluid");
  return {q.value, q.error_estimate};
}

template <class K, class F>
ReferenceValue boundary(const Section& sec, const K& kernel, const F& field, Operator op,
                        const Vec3& x) {
  const Scalar phi_i = sec.axial ? field.value(x) : field.value(x.x(), x.y());
  // The rounding of phi_i, on the scale of the kernel on the chords (largest at the foot).
  Scalar chords = 0;
  if (op != Operator::plain) {
    for (const PieceFromProbe& p : pieces_from_probe(sec))
      chords += kernel.W(p.delta) * p.L * (p.sigma_hi - p.sigma_lo) * (sec.axial ? kPi * p.L : 1.0);
  }
  const DataRoundOff data = phi_i_round_off(op, phi_i, chords);
  if (!sec.axial) {
    auto f = [&](const PieceFromProbe& p, Scalar sigma, Scalar, Scalar gap) -> Vec2 {
      const Vec2 y = p.foot + (p.L * sigma) * p.tangent;
      const Scalar W = kernel.norm() * K::w_of_gap(gap);
      return (-combine(op, field.value(y.x(), y.y()), phi_i) * W) * p.normal;  // n_out = -n
    };
    const auto q = integrate_along_wall<Vec2>(sec, variation_2d(field), f, data, "boundary");
    return {as_vec3(q.value), q.error_estimate};
  }
  // The wall's disc in the meridian plane: the line X = 0, s = L sigma, weight pi |s|; its
  // normal is e_x, so the transverse components vanish.
  auto f = [&](const PieceFromProbe& p, Scalar sigma, Scalar, Scalar gap) -> Scalar {
    const Scalar s = std::abs(p.L * sigma);
    const Scalar W = kernel.norm() * K::w_of_gap(gap);
    return -kPi * s * combine(op, axial(field, 0.0, s).mean, phi_i) * W;
  };
  const auto q = integrate_along_wall<Scalar>(sec, variation_meridian(field), f, data, "boundary");
  return {Vec3(q.value, 0.0, 0.0), q.error_estimate};
}

template <class K, class F>
ReferenceValue smoothed(const Section& sec, const K& kernel, const F& field) {
  if (!sec.axial) {
    auto g = [&](Scalar r, const Vec2& e) -> Vec2 {
      return (kernel.W(r) * r) * field.gradient(Vec2(sec.x + r * e));
    };
    const auto q = integrate_over_fluid<Vec2>(sec, variation_2d(field), g, {}, "smoothed gradient");
    return {as_vec3(q.value), q.error_estimate};
  }
  auto g = [&](Scalar r, const Vec2& e) -> Vec3 {
    const Scalar X = sec.x.x() + r * e.x(), s = std::abs(r * e.y());
    return (kPi * s * r * kernel.W(r)) * axial_gradient(field, X, s);
  };
  const auto q =
      integrate_over_fluid<Vec3>(sec, variation_meridian(field), g, {}, "smoothed gradient");
  return {q.value, q.error_estimate};
}

template <class F>
F scaled(F f, Scalar R) {
  if constexpr (std::is_same_v<F, AffineField>) {
    f.g *= R;
  } else if constexpr (std::is_same_v<F, QuadraticField>) {
    f.g *= R;
    f.H *= R * R;
  } else {
    f.k *= R;
  }
  return f;
}

AffineField translated(AffineField f, const Vec3& t) {
  f.c += f.g.dot(t);
  return f;
}
QuadraticField translated(QuadraticField f, const Vec3& t) {
  // phi(y + t) = phi(t) + (g + H t) . y + y^T H y / 2, H symmetric (the scene check's).
  const Vec3 Ht = f.H * t;
  f.c = f.value(t);
  f.g += Ht;
  return f;
}
SineField translated(SineField f, const Vec3& t) {
  f.p += f.k.dot(t);
  return f;
}
ExponentialField translated(ExponentialField f, const Vec3& t) {
  f.A *= std::exp(f.k.dot(t));
  return f;
}

}  // namespace

ReferenceSet references(const Section& section, const Kernel& unit_kernel, const Field& unit_field,
                        Operator op, const Vec3& x, ReferenceRequest request, Scalar gamma) {
  ReferenceSet out;
  std::visit(
      [&](const auto& k, const auto& f) {
        using F = std::decay_t<decltype(f)>;
        if (request.fluid) out.fluid = fluid(section, k, f, op, x);
        if (request.boundary) out.boundary = boundary(section, k, f, op, x);
        if (request.smoothed) {
          if constexpr (F::is_affine) {
            // grad phi is constant: int W grad phi = g gamma.
            const Vec3 g = section.axial ? f.g : Vec3(f.g[0], f.g[1], 0.0);
            out.smoothed = ReferenceValue{g * gamma, 0.0};
          } else {
            out.smoothed = smoothed(section, k, f);
          }
        }
      },
      unit_kernel, unit_field);
  return out;
}

void references_on_section(const Section& section, const Kernel& unit_kernel,
                           std::span<const Field> unit_fields, Operator op, const Vec3& x,
                           ReferenceRequest request, Scalar gamma, std::span<ReferenceSet> out) {
  for (std::size_t c = 0; c < unit_fields.size(); ++c)
    out[c] = references(section, unit_kernel, unit_fields[c], op, x, request, gamma);
}

WallFactorAt wall_factor_by_quadrature(const Kernel& unit_kernel, const Section& section) {
  return std::visit(
      [&](const auto& kernel) {
        using K = std::decay_t<decltype(kernel)>;
        const auto gamma = integrate_over_fluid<Scalar>(
            section, FieldVariation{}, [&](Scalar r, const Vec2&) { return kernel.W(r) * r; }, {},
            "gamma");
        auto w = [&](const PieceFromProbe& p, Scalar, Scalar, Scalar gap) -> Vec2 {
          return (kernel.norm() * K::w_of_gap(gap)) * p.normal;
        };
        const auto grad =
            integrate_along_wall<Vec2>(section, FieldVariation{}, w, {}, "grad gamma");
        const Scalar g = std::clamp(gamma.value, 0.0, 1.0);
        return WallFactorAt{g, 1.0 - g, as_vec3(grad.value)};
      },
      unit_kernel);
}

Field field_in_units_of(const Field& field, Scalar R) {
  return std::visit([R](const auto& f) -> Field { return scaled(f, R); }, field);
}

Field field_translated(const Field& field, const Vec3& t) {
  return std::visit([&t](const auto& f) -> Field { return translated(f, t); }, field);
}

}  // namespace sphbim::detail
