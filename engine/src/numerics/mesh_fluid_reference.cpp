#include "numerics/mesh_fluid_reference.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"
#include "numerics/polar_integrator.hpp"
#include "numerics/quadrature.hpp"
#include "numerics/reference_terms.hpp"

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

/// One signed piece (see the header): directions x + r (cos theta axis + sin theta e(phi)),
/// e(phi) = cos phi nu + sin phi tau, phi in [lo, hi]; theta up to the edge (fan), to the
/// support's rim on the plane (sector) or to a fixed cap (pi for the whole ball, pi / 2 for a
/// half); r from the plane (|h| / cos theta) or, for the limit on the wall, from 0 to 1.
enum class Kind { fan, sector, cap };
struct Piece {
  Kind kind = Kind::fan;
  bool from_apex = false;  ///< r from 0: the plane holds x
  Vec3 axis, nu, tau;
  Scalar h = 0;  ///< |h| (for a limit on the wall, the virtual probe's height)
  Scalar d = 0;  ///< |d|, the foot's distance from the edge's line
  Scalar rho_c = 0;
  Scalar cap = kPi;
  Scalar sign = 1;
  Scalar lo = 0, hi = 0;

  Scalar theta_max(Scalar phi) const {
    switch (kind) {
      case Kind::fan:
        return std::atan2(d, h * std::cos(phi));
      case Kind::sector:
        return std::atan2(rho_c, h);
      case Kind::cap:
        break;
    }
    return cap;
  }
  Scalar r_min(Scalar theta) const { return from_apex ? 0.0 : h / std::cos(theta); }
};

/// [a, b] with the field's panels along a line varying at `rate`.
std::vector<Scalar> panels(Scalar a, Scalar b, Scalar rate, bool oscillates) {
  std::vector<Scalar> breaks;
  add_line_panels(a, b, rate, oscillates, breaks);
  return breaks;
}

/// The panels of a radial line x + r omega, r in [r0, 1], for the field's variation along it.
template <class F>
std::vector<Scalar> radial_panels(const F&, const Variation& v, const Vec3&, const Vec3& omega,
                                  Scalar r0) {
  return panels(r0, 1.0, v.k.dot(omega), v.oscillates);
}
/// A mirrored layer is largest at its mirror: panels graded toward it from both sides.
std::vector<Scalar> radial_panels(const MirroredLayer& f, const Variation& v, const Vec3& x,
                                  const Vec3& omega, Scalar r0) {
  const Scalar rate = v.k.dot(omega);
  const Scalar mirror = f.mirror_along(x, omega);
  if (!(mirror > r0 && mirror < 1.0)) return panels(r0, 1.0, mirror <= r0 ? -rate : rate, false);
  std::vector<Scalar> breaks;
  add_line_panels(r0, mirror, rate, false, breaks);
  breaks.pop_back();
  add_line_panels(mirror, 1.0, -rate, false, breaks);
  return breaks;
}

/// An edge A -> B of a triangle (unit normal n) about x: its direction tau, m = tau x n, the
/// foot's signed distance d from its line (> 0 on the triangle's side) and the ends' places s
/// along it from the foot of x. Computed in the order of the vertices' indices, then turned, so
/// the two triangles on an edge see the same numbers up to sign: their cones about it cancel
/// however near x the edge passes (a rounding of d alone would leave a sliver of directions).
struct EdgeFrame {
  Vec3 tau, m;
  Scalar d, s_a, s_b;
};
EdgeFrame edge_frame(const Vec3& x, const Vec3& n, const Vec3& A, const Vec3& B, bool forward) {
  const Vec3 &P = forward ? A : B, &Q = forward ? B : A;
  const Vec3 p = P - x, q = Q - x;
  const Vec3 tau = (Q - P).normalized();
  const Vec3 m = tau.cross(n);
  const Scalar d = p.dot(m), s_p = p.dot(tau), s_q = q.dot(tau);
  if (forward) return {tau, m, d, s_p, s_q};
  return {-tau, -m, -d, -s_q, -s_p};
}

/// The pieces of the triangle v (vertex indices `index`, outward unit normal n, plane at h from
/// x, h != 0) about x, if it reaches into the support, with the sign `outer_sign` times its
/// cone's.
void add_pieces(const std::array<Vec3, 3>& v, const std::array<int, 3>& index, const Vec3& n,
                const Vec3& x, Scalar h, Scalar outer_sign, std::vector<Piece>& out) {
  if (!(std::abs(h) < 1.0)) return;
  const Scalar cone_sign = h > 0 ? 1.0 : -1.0;
  const Scalar rho_c = std::sqrt((1.0 - h) * (1.0 + h));
  std::array<EdgeFrame, 3> edges;
  bool foot_inside = true;
  Scalar distance2 = std::numeric_limits<Scalar>::infinity();
  for (int e = 0; e < 3; ++e) {
    const int f = (e + 1) % 3;
    edges[e] = edge_frame(x, n, v[e], v[f], index[e] < index[f]);
    if (edges[e].d < 0) foot_inside = false;
    const Vec3 pa = v[e] - x, pb = v[f] - x;
    const Scalar edge_distance2 = (edges[e].s_a <= 0 && edges[e].s_b >= 0)
                                      ? h * h + edges[e].d * edges[e].d
                                      : std::min(pa.squaredNorm(), pb.squaredNorm());
    distance2 = std::min(distance2, edge_distance2);
  }
  // A triangle beyond the support whose foot is outside it has pieces that cancel exactly.
  if (!(foot_inside || distance2 < 1.0)) return;
  for (const EdgeFrame& e : edges) {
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

/// The tangent wedge at x of a triangle whose plane holds x: its rays along a and then, turning
/// by alpha counter-clockwise about n, along b (alpha = 2 pi, no rays, when x is inside it).
struct Wedge {
  Vec3 a, b;
  Scalar alpha = 2.0 * kPi;
  bool rays = false;
};

/// The limit on the wall of the cone of a triangle whose plane holds x, seen from x + delta v as
/// delta -> 0: the cone from the virtual probe P = x + v over the triangle's tangent wedge, r
/// from 0 (the cone shrinks to x, scale-free). By the signed decomposition about P's foot p of
/// the wedge truncated far away: the fans of its two rays (to the direction parallel to them,
/// phi = pi / 2) and the far edge's half-ball sector over the wedge's directions.
void add_wall_pieces(const Wedge& w, const Vec3& n, const Vec3& v, Scalar outer_sign,
                     std::vector<Piece>& out) {
  const Scalar vn = v.dot(n);
  if (vn == 0.0) return;                         // P in the plane: the cone is empty
  const Scalar cone_sign = vn < 0 ? 1.0 : -1.0;  // the sign of h = (x - P) . n
  const Vec3 from_foot = -(v - vn * n);          // x - p
  Piece base;
  base.axis = cone_sign * n;
  base.h = std::abs(vn);
  base.from_apex = true;
  base.sign = outer_sign * cone_sign;
  Piece far = base;
  far.kind = Kind::cap;
  far.cap = 0.5 * kPi;
  far.nu = w.a;
  far.tau = n.cross(w.a);
  far.lo = 0.0;
  far.hi = w.alpha;
  out.push_back(far);
  if (!w.rays) return;
  // The ray out along a (s from x's place on it to infinity) and the ray in along b (tau = -b,
  // s from minus infinity to x's place).
  auto fan = [&](const Vec3& tau, bool outgoing) {
    const Vec3 m = tau.cross(n);
    const Scalar d = from_foot.dot(m);
    if (d == 0.0) return;  // p on the ray's line: the signed triangle is empty
    Piece p = base;
    p.kind = Kind::fan;
    p.d = std::abs(d);
    p.nu = (d > 0 ? 1.0 : -1.0) * m;
    p.tau = tau;
    p.sign *= d > 0 ? 1.0 : -1.0;
    const Scalar phi_x = std::atan2(from_foot.dot(tau), p.d);
    p.lo = outgoing ? phi_x : -0.5 * kPi;
    p.hi = outgoing ? 0.5 * kPi : phi_x;
    if (p.hi > p.lo) out.push_back(p);
  };
  fan(w.a, true);
  fan(-w.b, false);
}

/// The polar angles in (0, theta_max) where the radial integrand's kink moves onto an end of
/// the radial line (theta from `axis` toward e): none but for a mirrored layer, whose mirror
/// meets the line at r = 1 where k . omega = D (D = top - k . x) and at the piece's plane,
/// r0 = h / cos theta, where D cos theta = h k . omega. There the radial integral of the piece
/// has a kink in theta, which the polar panels must see; where the mirror passes through x
/// (D = 0, a probe at the layer's top on the wall) it is the great circle k . omega = 0, across
/// every piece.
template <class F>
void add_mirror_angles(const F&, const Piece&, const Vec3&, const Vec3&, Scalar,
                       std::vector<Scalar>&) {}
void add_mirror_angles(const MirroredLayer& f, const Piece& p, const Vec3& e, const Vec3& x,
                       Scalar theta_max, std::vector<Scalar>& breaks) {
  const Vec3 k(f.layer.k);
  const Scalar alpha = k.dot(p.axis), beta = k.dot(e), D = f.top - k.dot(x);
  // The solutions of A cos theta + B sin theta = C.
  auto solve = [&](Scalar A, Scalar B, Scalar C) {
    const Scalar R = std::hypot(A, B);
    if (!(R > 0.0) || !(std::abs(C) <= R)) return;
    const Scalar center = std::atan2(B, A), half = std::acos(C / R);
    for (const Scalar t : {center - half, center + half}) {
      for (const Scalar turn : {-2.0 * kPi, 0.0, 2.0 * kPi}) {
        if (t + turn > 0.0 && t + turn < theta_max) breaks.push_back(t + turn);
      }
    }
  };
  solve(alpha, beta, D);
  if (!p.from_apex) solve(p.h * alpha - D, p.h * beta, 0.0);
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

  /// The value pass: the piece's signed integral to the absolute `share` (`piece_scale` its
  /// integral of |integrand| from the scale pass).
  ReferenceValue value_of(const Piece& p, Scalar share, Scalar piece_scale) const {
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
    // Each of the three levels stops at its round-off floor, 50 eps of its integral of
    // |integrand|, which a small share need not cover.
    const Scalar allowed = share + length * kPi * line_noise + 150.0 * kEpsilon * piece_scale;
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

  /// The panels of an angle in [a, b]: a sine's by its phase; none for an exponential, whose
  /// angular integrands are positive and smooth but for the mirror's kinks, which the polar
  /// integral breaks at (uniform panels at the rate |k| would cost |k|^2 for nothing).
  std::vector<Scalar> angular_panels(Scalar a, Scalar b) const {
    if (!v_.oscillates) return {a, b};
    return panels(a, b, v_.k.norm(), true);
  }

  /// The radial integral along omega from r0 to 1.
  template <class T, class What>
  QuadratureResult<T> radial(const Vec3& omega, Scalar r0, const What& what, Level level) const {
    const auto breaks = radial_panels(field_, v_, x_, omega, r0);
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
    auto breaks = angular_panels(0.0, theta_max);
    add_mirror_angles(field_, p, e, x_, theta_max, breaks);
    std::sort(breaks.begin(), breaks.end());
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
    const auto breaks = angular_panels(p.lo, p.hi);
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
    const ReferenceValue q = mf.value_of(pieces[i], share, scales[i]);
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
  // inside = w FULL - sum of the cones' parts beyond the planes; outside is FULL minus that.
  const Scalar outer_sign = fluid_inside ? -1.0 : 1.0;
  std::vector<Piece> pieces;
  struct WallTriangle {
    Vec3 n;
    Wedge wedge;
  };
  std::vector<WallTriangle> wall;
  Scalar solid_angle = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& tri = triangles[i];
    for (const int k : tri) {
      if (k < 0 || k >= n_vertices)
        throw std::invalid_argument(std::string(name) + ": triangles[" + std::to_string(i) +
                                    "] has a vertex index out of range");
    }
    const std::array<Vec3, 3> v = {vertices[tri[0]], vertices[tri[1]], vertices[tri[2]]};
    const Vec3 normal = (v[1] - v[0]).cross(v[2] - v[0]);
    const Scalar area2 = normal.norm();
    if (area2 == 0.0) continue;
    const Vec3 n = normal / area2;
    const Scalar h = (v[0] - x).dot(n);
    if (h != 0.0) {
      // The solid angle's sign is h's (its triple product is h |normal| exactly), so the
      // winding number agrees with the cones' signs however near the plane x is.
      const Vec3 p = v[0] - x, q = v[1] - x, r = v[2] - x;
      const Scalar lp = p.norm(), lq = q.norm(), lr = r.norm();
      solid_angle +=
          2.0 * std::atan2(h * area2, lp * lq * lr + p.dot(q) * lr + q.dot(r) * lp + r.dot(p) * lq);
      add_pieces(v, tri, n, x, h, outer_sign, pieces);
      continue;
    }
    // x in the plane: its place in the closed triangle, by the same exact test of the sign as
    // the plane's (a tolerance would move x for this triangle and not for its neighbours).
    std::array<bool, 3> on{};
    bool outside = false;
    for (int e = 0; e < 3; ++e) {
      const int f = (e + 1) % 3;
      const Scalar d = edge_frame(x, n, v[e], v[f], tri[e] < tri[f]).d;
      on[e] = d == 0.0;
      outside = outside || d < 0.0;
    }
    if (outside) continue;  // the cone of a triangle beside x vanishes in the limit
    Wedge w;
    w.a = (v[1] - v[0]).normalized();
    const int n_on = on[0] + on[1] + on[2];
    if (n_on == 1) {
      const int e = on[0] ? 0 : on[1] ? 1 : 2;
      w = {(v[(e + 1) % 3] - v[e]).normalized(), (v[e] - v[(e + 1) % 3]).normalized(), kPi, true};
    } else if (n_on == 2) {
      // The vertex between the two edges: k with edges k-1 -> k and k -> k+1 on.
      const int k = !on[0] ? 2 : !on[1] ? 0 : 1;
      const Vec3 a = (v[(k + 1) % 3] - v[k]).normalized(), b = (v[(k + 2) % 3] - v[k]).normalized();
      w = {a, b, std::atan2(a.cross(b).norm(), a.dot(b)), true};
    }
    wall.push_back({n, w});
  }
  Scalar winding = 0;
  if (!wall.empty()) {
    // On the wall: the limit from x - delta N, N the angle-weighted normal of the triangles
    // about x (inside the mesh for small delta), where the winding number is 1.
    Vec3 N = Vec3::Zero();
    for (const WallTriangle& t : wall) N += t.wedge.alpha * t.n;
    if (!(N.norm() > 0.0))
      throw NumericalError(std::string(name) + ": the mesh's normals about the probe cancel");
    const Vec3 v = -N.normalized();
    for (const WallTriangle& t : wall) add_wall_pieces(t.wedge, t.n, v, outer_sign, pieces);
    winding = 1.0;
  } else {
    const Scalar raw = solid_angle / (4.0 * kPi);
    winding = std::round(raw);
    // Within a rounding of an edge the solid angles lose digits (their denominators cancel):
    // only the integer is used.
    if (!(std::abs(raw - winding) < 0.25))
      throw NumericalError(std::string(name) + ": the winding number about the probe is " +
                           sci(raw) + ", not an integer: is the mesh closed?");
  }
  const Scalar full_weight = fluid_inside ? winding : 1.0 - winding;
  if (full_weight != 0.0) {
    Piece ball;
    ball.kind = Kind::cap;
    ball.from_apex = true;
    ball.cap = kPi;
    ball.axis = Vec3::UnitZ();
    ball.nu = Vec3::UnitX();
    ball.tau = Vec3::UnitY();
    ball.sign = full_weight;
    ball.lo = 0.0;
    ball.hi = 2.0 * kPi;
    pieces.push_back(ball);
  }
  auto top_of = [&](const Vec3& k) {
    return max_linear_over_fluid(vertices, triangles, fluid_inside, x, k, 1.0);
  };
  return std::visit(
      [&](const auto& k, const auto& f) {
        return integrate(k, seen_from_the_fluid(f, top_of), op, target, pieces, x);
      },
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
