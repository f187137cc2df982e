#include "numerics/mesh_fluid_reference.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/solid_angle.hpp"
#include "numerics/polar_integrator.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::detail {
namespace {

/// Shares of a piece's budget: for the radial integrals (per unit of the two angles, times
/// their lengths), for the polar-angle integrals (per unit of azimuth, times its length) and
/// for the azimuthal rule; the rest is slack for their round-off.
constexpr Scalar kRadialShare = 0.1;
constexpr Scalar kPolarShare = 0.1;
constexpr Scalar kAzimuthShare = 0.6;
constexpr int kRadialIntervals = 400;
constexpr int kPolarIntervals = 1000;
constexpr int kAzimuthIntervals = 2000;

Scalar combine(Operator op, Scalar phi_j, Scalar phi_i) {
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
Variation variation_of(const F&) {
  return {};
}
Variation variation_of(const SineField& f) {
  return {f.k, true};
}
Variation variation_of(const ExponentialField& f) {
  return {f.k, false};
}

/// The magnitude of the terms that value(y) and gradient(y) sum within the support of x
/// (|y| <= |x| + 1): their rounding is eps times that, which no refinement removes.
Vec2 data_magnitude(const AffineField& f, const Vec3& x) {
  return Vec2(std::abs(f.c) + f.g.norm() * (x.norm() + 1.0), 0.0);
}
Vec2 data_magnitude(const QuadraticField& f, const Vec3& x) {
  const Scalar y = x.norm() + 1.0;
  return Vec2(std::abs(f.c) + f.g.norm() * y + f.H.norm() * y * y, f.g.norm() + f.H.norm() * y);
}
Vec2 data_magnitude(const SineField& f, const Vec3& x) {
  const Scalar phase = 1.0 + f.k.norm() * (x.norm() + 1.0) + std::abs(f.p);
  return Vec2(std::abs(f.A) * phase, std::abs(f.A) * f.k.norm() * phase);
}
Vec2 data_magnitude(const ExponentialField& f, const Vec3& x) {
  const Scalar k = f.k.norm();
  const Scalar v = std::abs(f.A) * std::exp(f.k.dot(x) + k) * (1.0 + k * (x.norm() + 1.0));
  return Vec2(v, v * k);
}

/// One signed piece (see the header): directions x + r (cos theta axis + sin theta e(phi)),
/// e(phi) = cos phi nu + sin phi tau, phi in [lo, hi]; theta up to the edge (fan), to the
/// support's rim on the plane (sector) or to pi (the whole ball, about any axis); r from the
/// plane (|h| / cos theta) or from 0 (the ball) to 1.
enum class Kind { fan, sector, ball };
struct Piece {
  Kind kind = Kind::fan;
  Vec3 axis, nu, tau;
  Scalar h = 0;  ///< |h|
  Scalar d = 0;  ///< |d|, the foot's distance from the edge's line
  Scalar rho_c = 0;
  Scalar sign = 1;
  Scalar lo = 0, hi = 0;

  Scalar theta_max(Scalar phi) const {
    switch (kind) {
      case Kind::fan:
        return std::atan2(d, h * std::cos(phi));
      case Kind::sector:
        return std::atan2(rho_c, h);
      case Kind::ball:
        break;
    }
    return kPi;
  }
  Scalar r_min(Scalar theta) const { return kind == Kind::ball ? 0.0 : h / std::cos(theta); }
};

/// [a, b] with the field's panels along a line varying at `rate`.
std::vector<Scalar> panels(Scalar a, Scalar b, Scalar rate, bool oscillates) {
  std::vector<Scalar> breaks;
  add_line_panels(a, b, rate, oscillates, breaks);
  return breaks;
}

/// The pieces of the triangle (a, b, c) (outward unit normal n) about x, if it reaches into
/// the support, with the sign `outer_sign` times its cone's. `plane_sign` is the sign of h for
/// a plane through x (the fluid's side).
void add_pieces(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n, const Vec3& x,
                Scalar plane_sign, Scalar outer_sign, std::vector<Piece>& out) {
  const Scalar h = (a - x).dot(n);
  if (!(std::abs(h) < 1.0)) return;
  const Scalar cone_sign = h > 0 ? 1.0 : h < 0 ? -1.0 : plane_sign;
  const Scalar rho_c = std::sqrt((1.0 - h) * (1.0 + h));
  const std::array<const Vec3*, 4> v = {&a, &b, &c, &a};
  struct Edge {
    Vec3 tau, m;
    Scalar d, s_a, s_b;
  };
  std::array<Edge, 3> edges;
  bool foot_inside = true;
  Scalar distance2 = std::numeric_limits<Scalar>::infinity();
  for (int e = 0; e < 3; ++e) {
    const Vec3 pa = *v[e] - x, pb = *v[e + 1] - x;
    const Vec3 tau = (pb - pa).normalized();
    const Vec3 m = tau.cross(n);
    edges[e] = {tau, m, pa.dot(m), pa.dot(tau), pb.dot(tau)};
    if (edges[e].d < 0) foot_inside = false;
    const Scalar edge_distance2 = (edges[e].s_a <= 0 && edges[e].s_b >= 0)
                                      ? h * h + edges[e].d * edges[e].d
                                      : std::min(pa.squaredNorm(), pb.squaredNorm());
    distance2 = std::min(distance2, edge_distance2);
  }
  // A triangle beyond the support whose foot is outside it has pieces that cancel exactly.
  if (!(foot_inside || distance2 < 1.0)) return;
  for (const Edge& e : edges) {
    if (e.d == 0.0) continue;  // the foot on the edge's line: the signed triangle is empty
    Piece base;
    base.axis = cone_sign * n;
    base.nu = (e.d > 0 ? 1.0 : -1.0) * e.m;
    base.tau = e.tau;
    base.h = std::abs(h);
    base.d = std::abs(e.d);
    base.rho_c = rho_c;
    base.sign = outer_sign * cone_sign * (e.d > 0 ? 1.0 : -1.0);
    auto piece = [&](Kind kind, Scalar s1, Scalar s2) {
      if (!(s2 > s1)) return;
      Piece p = base;
      p.kind = kind;
      p.lo = std::atan2(s1, base.d);
      p.hi = std::atan2(s2, base.d);
      if (p.hi > p.lo) out.push_back(p);
    };
    if (base.d < rho_c) {
      const Scalar s_c = std::sqrt((rho_c - base.d) * (rho_c + base.d));
      piece(Kind::sector, e.s_a, std::min(e.s_b, -s_c));
      piece(Kind::sector, std::max(e.s_a, s_c), e.s_b);
      piece(Kind::fan, std::max(e.s_a, -s_c), std::min(e.s_b, s_c));
    } else {
      piece(Kind::sector, e.s_a, e.s_b);
    }
  }
}

/// What is integrated: F's integrand c(phi(y), phi_i) grad_x W or S's W grad phi(y).
enum class Target { fluid, smoothed };

template <class K, class F>
class MeshFluid {
 public:
  MeshFluid(const K& kernel, const F& field, Operator op, Target target, const Vec3& x)
      : kernel_(kernel),
        field_(field),
        op_(op),
        target_(target),
        x_(x),
        phi_i_(field.value(x.x(), x.y(), x.z())),
        v_(variation_of(field)) {
    const Vec2 m = data_magnitude(field, x);
    magnitude_ = target == Target::fluid ? (op == Operator::plain ? 1.0 : 2.0) * m[0] : m[1];
    // The integral over [0, 1] of the radial kernel factor, |W'(r)| r^2 or W(r) r^2: a radial
    // line's data rounding is eps times the magnitude times at most that.
    radial_kernel_ =
        integrate_adaptive([&](Scalar r) { return kernel_part(r); }, 0.0, 1.0, 1e-6).value;
  }

  /// The scale pass: per piece the integrals of |integrand| and of its kernel factor.
  Vec2 scale_of(const Piece& p) const {
    auto what = [&](const Vec3& omega, Scalar r) -> Vec2 {
      const Scalar k = kernel_part(r);
      const Vec3 y = x_ + r * omega;
      const Scalar data = target_ == Target::fluid
                              ? std::abs(combine(op_, field_.value(y.x(), y.y(), y.z()), phi_i_))
                              : field_.gradient(y).cwiseAbs().maxCoeff();
      return Vec2(data * k, k);
    };
    Scalar worst = 0;
    return azimuthal<Vec2>(p, what, {1e-3, 0.0, 50}, {1e-2, 0.0, 100}, {1e-2, 0.0, 200}, worst)
        .value;
  }

  /// The value pass: the piece's signed integral to the absolute `share`.
  ReferenceValue value_of(const Piece& p, Scalar share) const {
    auto what = [&](const Vec3& omega, Scalar r) -> Vec3 {
      const Vec3 y = x_ + r * omega;
      if (target_ == Target::fluid) {
        // grad_x W(|x - y|) = W'(r) (x - y) / r = -grad_factor(r) r omega.
        const Scalar c = combine(op_, field_.value(y.x(), y.y(), y.z()), phi_i_);
        return (-c * kernel_.grad_factor(r) * r * r * r) * omega;
      }
      return (kernel_.W(r) * r * r) * field_.gradient(y);
    };
    const Scalar length = p.hi - p.lo;
    const Scalar line_noise = 8.0 * kEpsilon * magnitude_ * radial_kernel_;
    Scalar worst = 0;
    const auto q = azimuthal<Vec3>(p, what, {0.0, kRadialShare * share / length, 0, line_noise},
                                   {0.0, kPolarShare * share / length, kPolarIntervals},
                                   {0.0, kAzimuthShare * share, kAzimuthIntervals}, worst);
    const Scalar estimate = q.error_estimate + length * worst;
    const Scalar allowed = share + length * kPi * line_noise;
    if (!(estimate <= allowed))
      throw NumericalError("mesh fluid reference did not reach its tolerance (estimated error " +
                           sci(estimate) + " against a share of " + sci(allowed) + ")");
    return {p.sign * q.value, estimate};
  }

  Scalar magnitude() const { return magnitude_; }

 private:
  struct Level {
    Scalar rel, abs;
    int intervals;
    Scalar floor = 0;  ///< a radial line's data rounding, added to its target unscaled
  };

  Scalar kernel_part(Scalar r) const {
    return target_ == Target::fluid ? std::abs(kernel_.grad_factor(r)) * r * r * r
                                    : kernel_.W(r) * r * r;
  }

  /// The radial integral along omega from r0 to 1.
  template <class T, class What>
  QuadratureResult<T> radial(const Vec3& omega, Scalar r0, const What& what, Level level) const {
    const auto breaks = panels(r0, 1.0, v_.k.dot(omega), v_.oscillates);
    return integrate_adaptive_panels([&](Scalar r) -> T { return what(omega, r); }, breaks,
                                     level.rel, level.abs,
                                     level.intervals > 0 ? level.intervals : kRadialIntervals);
  }

  /// The polar-angle integral at azimuth phi, weight sin theta; `radial_abs` is the target of
  /// sin theta times a radial estimate. Its estimate includes the propagated radial ones.
  template <class T, class What>
  QuadratureResult<T> polar(const Piece& p, Scalar phi, const What& what, Level radial_level,
                            Level level) const {
    const Vec3 e = std::cos(phi) * p.nu + std::sin(phi) * p.tau;
    const Scalar theta_max = p.theta_max(phi);
    const auto breaks = panels(0.0, theta_max, v_.k.norm(), true);
    Scalar worst = 0;
    auto f = [&](Scalar theta) -> T {
      const Scalar r0 = p.r_min(theta);
      if (!(r0 < 1.0)) return zero_like<T>();
      const Scalar s = std::sin(theta);
      Level l = radial_level;
      l.abs = l.abs / (theta_max * s) + l.floor;
      const auto q = radial<T>(std::cos(theta) * p.axis + s * e, r0, what, l);
      worst = std::max(worst, s * q.error_estimate);
      return s * q.value;
    };
    auto q = integrate_adaptive_panels(f, breaks, level.rel, level.abs, level.intervals);
    q.error_estimate += theta_max * worst;
    return q;
  }

  /// The azimuthal integral over the piece; `worst` is the largest polar estimate.
  template <class T, class What>
  QuadratureResult<T> azimuthal(const Piece& p, const What& what, Level radial_level,
                                Level polar_level, Level level, Scalar& worst) const {
    const auto breaks = panels(p.lo, p.hi, v_.k.norm(), true);
    auto f = [&](Scalar phi) -> T {
      const auto q = polar<T>(p, phi, what, radial_level, polar_level);
      worst = std::max(worst, q.error_estimate);
      return q.value;
    };
    return integrate_adaptive_panels(f, breaks, level.rel, level.abs, level.intervals);
  }

  const K& kernel_;
  const F& field_;
  Operator op_;
  Target target_;
  Vec3 x_;
  Scalar phi_i_;
  Scalar magnitude_ = 0;  ///< of the integrand's data: its rounding is eps times that
  Scalar radial_kernel_ = 0;
  Variation v_;
};

template <class K, class F>
ReferenceValue integrate(const K& kernel, const F& field, Operator op, Target target,
                         const std::vector<Piece>& pieces, const Vec3& x) {
  const MeshFluid<K, F> mf(kernel, field, op, target, x);
  // 1. The scale: the integrals of |integrand| and of its kernel factor over every piece.
  std::vector<Scalar> scales(pieces.size());
  Scalar scale = 0, kernel_integral = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Vec2 s = mf.scale_of(pieces[i]);
    scales[i] = s[0];
    scale += s[0];
    kernel_integral += s[1];
  }
  // The data's rounding (phi_i's too), eps times its magnitude per term, which no refinement
  // removes: the budget has a floor on that scale and the estimate its noise.
  const Scalar data_scale = mf.magnitude() * kernel_integral;
  const Scalar budget = kReferenceTolerance * (scale + data_scale);
  // 2. Every piece to its share: half by its scale, half evenly.
  CompensatedSum<Vec3> sum;
  Scalar estimate = 0;
  const Scalar n = static_cast<Scalar>(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Scalar share = budget * (0.5 * (scale > 0 ? scales[i] / scale : 1.0 / n) + 0.5 / n);
    const ReferenceValue q = mf.value_of(pieces[i], share);
    sum.add(q.value);
    estimate += q.error_estimate;
  }
  estimate += 50.0 * kEpsilon * scale + 4.0 * kEpsilon * data_scale;
  return {sum.value(), estimate};
}

ReferenceValue mesh_integral(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                             Target target, std::span<const Vec3> vertices,
                             std::span<const std::array<int, 3>> triangles, bool fluid_inside,
                             const Vec3& x, const char* name) {
  const auto [support, dimension] = std::visit(
      [](const auto& k) {
        return std::pair{k.support_radius(), k.dimension()};
      },
      unit_kernel);
  if (support != 1.0 || dimension != 3)
    throw std::invalid_argument(std::string(name) + ": the kernel must have support 1 in 3D");
  const int n_vertices = static_cast<int>(vertices.size());
  // The fluid's side: inside = w FULL - sum of the cones' parts beyond the planes; outside is
  // FULL minus that. A plane through x counts on the fluid's side.
  const Scalar plane_sign = fluid_inside ? 1.0 : -1.0;
  const Scalar outer_sign = fluid_inside ? -1.0 : 1.0;
  std::vector<Piece> pieces;
  Scalar solid_angle = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& tri = triangles[i];
    for (const int k : tri) {
      if (k < 0 || k >= n_vertices)
        throw std::invalid_argument(std::string(name) + ": triangles[" + std::to_string(i) +
                                    "] has a vertex index out of range");
    }
    const Vec3 &a = vertices[tri[0]], &b = vertices[tri[1]], &c = vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a);
    const Scalar area2 = normal.norm();
    if (area2 == 0.0) continue;
    const Vec3 n = normal / area2;
    // A triangle whose plane holds x subtends no solid angle (atan2 of 0 on it is undefined).
    if ((a - x).dot(n) != 0.0) solid_angle += triangle_solid_angle(a, b, c, x);
    add_pieces(a, b, c, n, x, plane_sign, outer_sign, pieces);
  }
  // Off the wall the winding number is an integer; on it the fraction of the fluid's side,
  // which the limit from the fluid replaces by 1 (inside) or 0.
  const Scalar raw = solid_angle / (4.0 * kPi);
  const Scalar rounded = std::round(raw);
  const Scalar winding = std::abs(raw - rounded) < 0.25 ? rounded : (fluid_inside ? 1.0 : 0.0);
  const Scalar full_weight = fluid_inside ? winding : 1.0 - winding;
  if (full_weight != 0.0) {
    Piece ball;
    ball.kind = Kind::ball;
    ball.axis = Vec3::UnitZ();
    ball.nu = Vec3::UnitX();
    ball.tau = Vec3::UnitY();
    ball.sign = full_weight;
    ball.lo = 0.0;
    ball.hi = 2.0 * kPi;
    pieces.push_back(ball);
  }
  return std::visit(
      [&](const auto& k, const auto& f) { return integrate(k, f, op, target, pieces, x); },
      unit_kernel, unit_field);
}

}  // namespace

ReferenceValue mesh_fluid_reference(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                                    std::span<const Vec3> vertices,
                                    std::span<const std::array<int, 3>> triangles,
                                    bool fluid_inside, const Vec3& x) {
  return mesh_integral(unit_kernel, unit_field, op, Target::fluid, vertices, triangles,
                       fluid_inside, x, "mesh_fluid_reference");
}

ReferenceValue mesh_smoothed_reference(const Kernel& unit_kernel, const Field& unit_field,
                                       std::span<const Vec3> vertices,
                                       std::span<const std::array<int, 3>> triangles,
                                       bool fluid_inside, const Vec3& x) {
  return mesh_integral(unit_kernel, unit_field, Operator::plain, Target::smoothed, vertices,
                       triangles, fluid_inside, x, "mesh_smoothed_reference");
}

}  // namespace sphbim::detail
