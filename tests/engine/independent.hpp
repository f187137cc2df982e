#pragma once
// Independent references computed by the tests themselves. They share no numerical code with
// the engine: the verification target's Gauss-Legendre rule (Newton on P_k in long double) and
// kernel formulas (typed from formulas.md), which the stability catalogue uses too, and here
// their own integration regions and their own lattice and face sums. Only the field types
// (plain header structs) are shared with the engine; field_test.cpp checks them.

#include <algorithm>
#include <cmath>
#include <vector>

#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/scene.hpp"
#include "sphbim/verification/references_1d.hpp"

namespace sphbim::test {

using verification::plane_integral;
using verification::ref_integrate;
using verification::ref_rule;
using verification::RefKernel;
using verification::RefRule;

// ---------------------------------------------------------------------------------------------
// Wall factor gamma of the plane, dimensionless (delta = d / R); R |grad gamma| is the shared
// plane_integral(kernel, delta) of a kernel with R = 1

/// 1 - gamma in 2D: 2 alpha int_delta^1 w(r) r acos(delta / r) dr, with r = delta + (1-delta) q^2
/// (removes the square-root endpoint) and the gap (1-delta)(1-q^2) free of cancellation.
inline double ref_tail_2d(const RefKernel& k, double delta) {
  const double E = 1 - delta;
  const auto f = [&](double q) {
    const double r = delta + E * q * q;
    const double e = E * (1 - q) * (1 + q);
    const double angle = std::atan2(q * std::sqrt(E * (r + delta)), delta);  // acos(delta/r)
    return 2 * k.alpha() * k.w_gap(e) * r * angle * 2 * E * q;
  };
  return ref_integrate(f, 0.0, 1.0, 128);
}

/// 1 - gamma in 3D: 2 pi alpha int_0^E (E - e) w(e) (1 - e) de, E = 1 - delta (a polynomial:
/// the rule is exact).
inline double ref_tail_3d(const RefKernel& k, double delta) {
  const double E = 1 - delta, pi = 3.141592653589793238462643383279502884;
  const auto f = [&](double e) { return 2 * pi * k.alpha() * (E - e) * k.w_gap(e) * (1 - e); };
  return ref_integrate(f, 0.0, E, 16);
}

// ---------------------------------------------------------------------------------------------
// Integrals over the fluid and along the wall, 2D, probe at (d, 0), wall x = 0, fluid x > 0

/// The integral of f(x', y') over the fluid inside the support of the probe, in polar
/// coordinates around the probe: the rays that reach the support circle (|theta| <= theta_c)
/// and the cone of rays that end on the wall (r <= d / cos psi). Each piece is smooth, so
/// Gauss-Legendre converges geometrically (for d/R = 0 or d/R >= ~0.05).
template <class F>
double ref_fluid_integral(double d, double R, const F& f, int nr = 48, int nt = 128) {
  const double pi = 3.141592653589793238462643383279502884;
  const double delta = std::min(d / R, 1.0);
  const double psi_c = std::acos(delta);
  const double theta_c = pi - psi_c;
  const auto full_ray = [&](double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return ref_integrate([&](double r) { return f(d + r * c, r * s) * r; }, 0.0, R, nr);
  };
  const auto cut_ray = [&](double psi) {
    const double c = -std::cos(psi), s = -std::sin(psi);
    const double r_max = d / std::cos(psi);
    return ref_integrate([&](double r) { return f(d + r * c, r * s) * r; }, 0.0, r_max, nr);
  };
  double total = ref_integrate(full_ray, -theta_c, theta_c, nt);
  if (psi_c > 0 && delta > 0) total += ref_integrate(cut_ray, -psi_c, psi_c, nt);
  return total;
}

/// The integral of f(y, e) dy along the wall inside the support of the probe, where e is the
/// kernel gap 1 - r/R of the wall point (0, y). y = d sinh(xi) makes the integrand analytic.
template <class F>
double ref_wall_integral(double d, double R, const F& f, int n = 96) {
  const double delta = d / R;
  if (delta >= 1) return 0;
  if (delta == 0) {
    const auto g = [&](double y) { return f(y, 1 - y / R) + f(-y, 1 - y / R); };
    return ref_integrate(g, 0.0, R, n);
  }
  const double L = R * std::sqrt((1 - delta) * (1 + delta));
  const auto g = [&](double xi) {
    const double y = d * std::sinh(xi), r = d * std::cosh(xi);
    const double sh = std::sinh(0.5 * xi);
    const double e = (1 - delta) - 2 * delta * sh * sh;  // 1 - delta cosh(xi), cancellation-free
    return (f(y, e) + f(-y, e)) * r;                     // dy = d cosh(xi) dxi
  };
  return ref_integrate(g, 0.0, std::asinh(L / d), n);
}

/// How the operator combines phi_j with phi_i: phi_j + s phi_i.
inline double operator_sign(Operator op) {
  switch (op) {
    case Operator::plain:
      return 0;
    case Operator::difference:
      return -1;
    case Operator::symmetric:
      return 1;
  }
  return 0;
}

template <class V>
double field_value(const Field& field, const V& x) {
  return std::visit([&](const auto& f) { return f.value(x); }, field);
}
template <class V>
V field_gradient(const Field& field, const V& x) {
  return std::visit([&](const auto& f) -> V { return f.gradient(x); }, field);
}

/// Continuous terms of eqs. 2-3 (e_x components, divided by gamma).
struct RefTerms {
  double gamma = 0, fluid = 0, boundary = 0, total = 0, exact_gradient = 0;
};

/// The continuous fluid and boundary terms at the probe (d, 0) by the tests' own quadrature.
/// `total` is computed separately as (1/gamma) int_Omega W grad phi (divergence theorem).
inline RefTerms ref_terms(const RefKernel& k, const Field& field, Operator op, double d) {
  RefTerms t;
  const double R = k.R, s = operator_sign(op);
  const Vec2 probe(d, 0.0);
  const double phi_i = field_value(field, probe);
  t.gamma = d / R >= 1 ? 1.0 : 1.0 - ref_tail_2d(k, d / R);
  const double fluid = ref_fluid_integral(d, R, [&](double x, double y) {
    const double r = std::hypot(d - x, y);
    return (field_value(field, Vec2(x, y)) + s * phi_i) * k.G(r) * (d - x);
  });
  const double boundary = ref_wall_integral(d, R, [&](double y, double e) {
    // n_out = -e_x: the e_x component of phi W n_out is -phi W.
    return -(field_value(field, Vec2(0.0, y)) + s * phi_i) * k.norm() * k.w_gap(e);
  });
  const double total = ref_fluid_integral(d, R, [&](double x, double y) {
    const double r = std::hypot(d - x, y);
    return k.W(r) * field_gradient(field, Vec2(x, y))[0];
  });
  t.fluid = fluid / t.gamma;
  t.boundary = boundary / t.gamma;
  t.total = total / t.gamma;
  t.exact_gradient = field_gradient(field, probe)[0];
  return t;
}

// ---------------------------------------------------------------------------------------------
// Discrete sums, brute force over a window of the lattice and of the wall

struct RefLattice {
  double dx = 0.25;
  Vec2 offset = Vec2(0.5, 0.0);
};

/// Visits every lattice site ((i + ox) dx, (j + oy) dx) with x > 0 inside the support of the
/// probe (d, 0).
template <class F>
void for_each_site_in_support(const RefLattice& lat, double d, double R, const F& visit) {
  const long n = static_cast<long>(std::ceil((d + R) / lat.dx)) + 2;
  for (long i = -2; i <= n; ++i) {
    for (long j = -n - 2; j <= n + 2; ++j) {
      const Vec2 x((static_cast<double>(i) + lat.offset.x()) * lat.dx,
                   (static_cast<double>(j) + lat.offset.y()) * lat.dx);
      if (x.x() <= 0) continue;
      if (std::hypot(x.x() - d, x.y()) < R) visit(x);
    }
  }
}

/// The discrete fluid term (eq. 6 or its variant), e_x component, divided by gamma.
inline double ref_fluid_sum(const RefKernel& k, const Field& field, Operator op, double d,
                            const RefLattice& lat, double gamma) {
  const double s = operator_sign(op), phi_i = field_value(field, Vec2(d, 0.0));
  long double sum = 0;
  for_each_site_in_support(lat, d, k.R, [&](const Vec2& x) {
    const double r = std::hypot(d - x.x(), x.y());
    sum += (field_value(field, x) + s * phi_i) * k.G(r) * (d - x.x());
  });
  return static_cast<double>(sum) * lat.dx * lat.dx / gamma;
}

struct RefFaces {
  double dl = 0.25;
  double offset = 0;
  int points_per_face = 1;
};

/// Visits every face quadrature point (0, y) with weight w inside the support of the probe.
template <class F>
void for_each_face_point_in_support(const RefFaces& faces, double d, double R, const F& visit) {
  const RefRule& rule = ref_rule(faces.points_per_face);
  const long n = static_cast<long>(std::ceil(R / faces.dl)) + 2;
  for (long j = -n; j <= n; ++j) {
    const double centre = (static_cast<double>(j) + faces.offset) * faces.dl;
    for (int q = 0; q < faces.points_per_face; ++q) {
      const double y = centre + 0.5 * faces.dl * rule.x[q];
      if (std::hypot(d, y) < R) visit(y, 0.5 * faces.dl * rule.w[q]);
    }
  }
}

/// The discrete boundary term (eq. 7 or its variant), e_x component, divided by gamma.
inline double ref_boundary_sum(const RefKernel& k, const Field& field, Operator op, double d,
                               const RefFaces& faces, double gamma) {
  const double s = operator_sign(op), phi_i = field_value(field, Vec2(d, 0.0));
  long double sum = 0;
  for_each_face_point_in_support(faces, d, k.R, [&](double y, double weight) {
    const double r = std::hypot(d, y);
    sum += -(field_value(field, Vec2(0.0, y)) + s * phi_i) * k.W(r) * weight;
  });
  return static_cast<double>(sum) / gamma;
}

}  // namespace sphbim::test
