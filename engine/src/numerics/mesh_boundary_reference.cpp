#include "numerics/mesh_boundary_reference.hpp"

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

/// Share of a piece's budget for its inner integrals (per unit of the outer variable, times
/// the outer length) and for its outer rule; the rest is slack for their round-off.
constexpr Scalar kInnerShare = 0.05;
constexpr Scalar kOuterShare = 0.8;
constexpr int kInnerIntervals = 400;
constexpr int kOuterIntervals = 4000;

/// One signed piece of a triangle's part in the support (see the header): a fan over s in
/// [lo, hi] or a sector over phi in [lo, hi]. Positions are relative to x: the foot is h n,
/// the edge's line d m + s tau from it (m = tau x n), nu = sign(d) m points at the line.
struct Piece {
  bool fan = true;
  Vec3 n, m, tau, nu, normal_out;
  Scalar h = 0, d = 0, sign = 1, rho_c = 0;
  Scalar s_c = 0;  ///< the edge's half chord in the disc (a fan's |s| <= s_c)
  Scalar lo = 0, hi = 0;
};

/// [a, b] with the field's panels along a line varying at `rate`, and the interior `extra`.
std::vector<Scalar> panels(Scalar a, Scalar b, Scalar rate, bool oscillates,
                           std::initializer_list<Scalar> extra) {
  std::vector<Scalar> breaks;
  add_line_panels(a, b, rate, oscillates, breaks);
  for (const Scalar e : extra) {
    if (e > a && e < b) breaks.push_back(e);
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  return breaks;
}

/// The pieces of the triangle (a, b, c) (outward unit normal n) about x, if it reaches into
/// the support.
void add_pieces(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n, const Vec3& normal_out,
                const Vec3& x, std::vector<Piece>& out) {
  const Scalar h = (a - x).dot(n);
  if (!(std::abs(h) < 1.0)) return;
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
    if (e.d == 0.0) continue;  // p on the edge's line: the signed triangle p A B is empty
    Piece base;
    base.n = n;
    base.m = e.m;
    base.tau = e.tau;
    base.sign = e.d > 0 ? 1.0 : -1.0;
    base.nu = base.sign * e.m;
    base.normal_out = normal_out;
    base.h = h;
    base.d = e.d;
    base.rho_c = rho_c;
    const Scalar ad = std::abs(e.d);
    auto sector = [&](Scalar s1, Scalar s2) {
      if (!(s2 > s1)) return;
      Piece p = base;
      p.fan = false;
      p.lo = std::atan2(s1, ad);
      p.hi = std::atan2(s2, ad);
      if (p.hi > p.lo) out.push_back(p);
    };
    if (ad < rho_c) {
      const Scalar s_c = std::sqrt((rho_c - ad) * (rho_c + ad));
      sector(e.s_a, std::min(e.s_b, -s_c));
      sector(std::max(e.s_a, s_c), e.s_b);
      Piece p = base;
      p.s_c = s_c;
      p.lo = std::max(e.s_a, -s_c);
      p.hi = std::min(e.s_b, s_c);
      if (p.hi > p.lo) out.push_back(p);
    } else {
      sector(e.s_a, e.s_b);
    }
  }
}

template <class K, class F>
class MeshBoundary {
 public:
  MeshBoundary(const K& kernel, const F& field, Operator op, const Vec3& x)
      : kernel_(kernel),
        field_(field),
        op_(op),
        x_(x),
        phi_i_(field.value(x.x(), x.y(), x.z())),
        magnitude_((op == Operator::plain ? 1.0 : 2.0) * data_magnitude(field, x).x()),
        v_(variation_of(field)) {}

  /// The scale pass: per piece the integrals of |c W| and of W (with |Jacobian|).
  Vec2 scale_of(const Piece& p) const {
    auto what = [&](const Vec3& delta, Scalar gap, Scalar jacobian) -> Vec2 {
      const Scalar W = W_of_gap(gap) * std::abs(jacobian);
      return Vec2(std::abs(c_of(delta)) * W, W);
    };
    Scalar worst = 0;
    const auto q = outer<Vec2>(p, what, 1e-3, 0.0, 50, 1e-2, 0.0, 200, worst);
    return q.value;
  }

  /// The value pass: the signed integral of c W over the piece to the absolute `share`.
  PolarResult<Scalar> value_of(const Piece& p, Scalar share) const {
    auto what = [&](const Vec3& delta, Scalar gap, Scalar jacobian) -> Scalar {
      return c_of(delta) * W_of_gap(gap) * jacobian;
    };
    const Scalar length = p.hi - p.lo;
    // The rounding of c's data along one inner line (eps times its magnitude times at most
    // int W |dS| along it, W <= W(|h|)): the inner targets and the share allow it.
    const Scalar line_noise = 8.0 * kEpsilon * magnitude_ * W_of_gap(1.0 - std::abs(p.h)) * 0.5 *
                              (p.fan ? std::abs(p.d) : p.rho_c * p.rho_c);
    Scalar worst = 0;
    const auto q = outer<Scalar>(p, what, 0.0, kInnerShare * share / length + line_noise,
                                 kInnerIntervals, 0.0, kOuterShare * share, kOuterIntervals, worst);
    const Scalar estimate = q.error_estimate + length * worst;
    if (!(estimate <= share + length * line_noise))
      throw NumericalError("mesh boundary reference did not reach its tolerance (estimated error " +
                           sci(estimate) + " against a share of " + sci(share) + ")");
    return {q.value, estimate, 0.0};
  }

  Scalar magnitude() const { return magnitude_; }

 private:
  Scalar W_of_gap(Scalar gap) const { return kernel_.norm() * K::w_of_gap(gap); }

  Scalar c_of(const Vec3& delta) const {
    const Vec3 y = x_ + delta;
    return combine(op_, field_.value(y.x(), y.y(), y.z()), phi_i_);
  }

  /// The inner integral at the outer variable u: over t in [0, 1] (fan) or rho in [0, rho_c]
  /// (sector). `what(delta, gap, jacobian)` gives the integrand at y = x + delta.
  template <class T, class What>
  QuadratureResult<T> inner(const Piece& p, Scalar u, const What& what, Scalar rel, Scalar abs,
                            int intervals) const {
    const Scalar h2 = p.h * p.h, ah = std::abs(p.h);
    if (p.fan) {
      const Vec3 e = p.d * p.m + u * p.tau;  // from the foot to the edge
      const Scalar rho_e2 = p.d * p.d + u * u, rho_e = std::sqrt(rho_e2);
      // r = sqrt(h^2 + t^2 rho_e^2) turns from h to t rho_e about t = |h| / rho_e.
      const auto breaks = panels(0.0, 1.0, v_.k.dot(e), v_.oscillates, {ah / rho_e});
      // 1 - r = (rho_c^2 - t^2 rho_e^2) / (1 + r), its numerator as the sum of two terms >= 0
      // (rho_c^2 - rho_e^2 = s_c^2 - s^2): no cancellation where W vanishes at the rim.
      const Scalar rim = (p.s_c - u) * (p.s_c + u);
      auto g = [&](Scalar t) -> T {
        const Scalar r = std::sqrt(h2 + t * t * rho_e2);
        const Scalar gap = (rim + (1.0 - t) * (1.0 + t) * rho_e2) / (1.0 + r);
        return what(Vec3(p.h * p.n + t * e), gap, p.d * t);
      };
      return integrate_adaptive_panels(g, breaks, rel, abs, intervals);
    }
    const Vec3 e = std::cos(u) * p.nu + std::sin(u) * p.tau;
    const auto breaks = panels(0.0, p.rho_c, v_.k.dot(e), v_.oscillates, {ah});
    auto g = [&](Scalar rho) -> T {
      const Scalar r = std::sqrt(h2 + rho * rho);
      const Scalar gap = (p.rho_c - rho) * (p.rho_c + rho) / (1.0 + r);  // 1 - r, no cancellation
      return what(Vec3(p.h * p.n + rho * e), gap, p.sign * rho);
    };
    return integrate_adaptive_panels(g, breaks, rel, abs, intervals);
  }

  /// The outer integral of the inner ones; `worst` is the largest inner estimate.
  template <class T, class What>
  QuadratureResult<T> outer(const Piece& p, const What& what, Scalar inner_rel, Scalar inner_abs,
                            int inner_intervals, Scalar outer_rel, Scalar outer_abs,
                            int outer_intervals, Scalar& worst) const {
    std::vector<Scalar> breaks;
    if (p.fan) {
      // The distance from x to the edge's point is least at s = 0.
      breaks = panels(p.lo, p.hi, v_.k.dot(p.tau), v_.oscillates, {0.0});
    } else {
      const Vec3 k_in_plane = v_.k - v_.k.dot(p.n) * p.n;
      breaks = panels(p.lo, p.hi, k_in_plane.norm() * p.rho_c, true, {});
    }
    auto f = [&](Scalar u) -> T {
      const auto q = inner<T>(p, u, what, inner_rel, inner_abs, inner_intervals);
      worst = std::max(worst, q.error_estimate);
      return q.value;
    };
    return integrate_adaptive_panels(f, breaks, outer_rel, outer_abs, outer_intervals);
  }

  const K& kernel_;
  const F& field_;
  Operator op_;
  Vec3 x_;
  Scalar phi_i_;
  Scalar magnitude_;  ///< of c's data: its rounding is eps times that
  Variation v_;
};

template <class K, class F>
ReferenceValue integrate(const K& kernel, const F& field, Operator op,
                         const std::vector<Piece>& pieces, const Vec3& x) {
  const MeshBoundary<K, F> mb(kernel, field, op, x);
  // 1. The scale: the integrals of |c W| and of W over every piece.
  std::vector<Scalar> scales(pieces.size());
  Scalar scale = 0, kernel_integral = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Vec2 s = mb.scale_of(pieces[i]);
    scales[i] = s[0];
    scale += s[0];
    kernel_integral += s[1];
  }
  // c(phi_j, phi_i) carries the rounding of its data (phi_i's too), eps times their magnitude
  // per term, which no refinement removes: the budget has a floor on that scale and the
  // estimate its noise.
  const Scalar data_scale = mb.magnitude() * kernel_integral;
  const Scalar budget = kReferenceTolerance * (scale + data_scale);
  // 2. Every piece to its share: half by its scale, half evenly (a piece whose integrand
  // vanishes still gets a target it can meet).
  CompensatedSum<Vec3> sum;
  Scalar estimate = 0;
  const Scalar n = static_cast<Scalar>(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Scalar share = budget * (0.5 * (scale > 0 ? scales[i] / scale : 1.0 / n) + 0.5 / n);
    const PolarResult<Scalar> q = mb.value_of(pieces[i], share);
    sum.add(q.value * pieces[i].normal_out);
    estimate += q.error_estimate;
  }
  // The rounding of the integrand's data and of the sums: a few eps of the scales.
  estimate += 50.0 * kEpsilon * scale + 4.0 * kEpsilon * data_scale;
  return {sum.value(), estimate};
}

}  // namespace

ReferenceValue mesh_boundary_reference(const Kernel& unit_kernel, const Field& unit_field,
                                       Operator op, std::span<const Vec3> vertices,
                                       std::span<const std::array<int, 3>> triangles,
                                       bool fluid_inside, const Vec3& x) {
  const auto [support, dimension] = std::visit(
      [](const auto& k) {
        return std::pair{k.support_radius(), k.dimension()};
      },
      unit_kernel);
  if (support != 1.0 || dimension != 3)
    throw std::invalid_argument("mesh_boundary_reference: the kernel must have support 1 in 3D");
  const int n_vertices = static_cast<int>(vertices.size());
  std::vector<Piece> pieces;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& tri = triangles[i];
    for (const int k : tri) {
      if (k < 0 || k >= n_vertices)
        throw std::invalid_argument("mesh_boundary_reference: triangles[" + std::to_string(i) +
                                    "] has a vertex index out of range");
    }
    const Vec3 &a = vertices[tri[0]], &b = vertices[tri[1]], &c = vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a);
    const Scalar area2 = normal.norm();
    if (area2 == 0.0) continue;
    const Vec3 n = normal / area2;
    add_pieces(a, b, c, n, fluid_inside ? n : Vec3(-n), x, pieces);
  }
  auto top_of = [&](const Vec3& k) {
    return max_linear_over_fluid(vertices, triangles, fluid_inside, x, k, 1.0);
  };
  return std::visit(
      [&](const auto& k, const auto& f) {
        return integrate(k, seen_from_the_fluid(f, top_of), op, pieces, x);
      },
      unit_kernel, unit_field);
}

}  // namespace sphbim::detail
