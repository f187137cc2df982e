#include "geometry/mesh_wall_factor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/solid_angle.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::detail {
namespace {

constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();
constexpr Scalar kInvFourPi = 1.0 / (4.0 * kPi);
/// Relative tolerance of each edge integral (the integrator's floor is 50 eps of its scale).
constexpr Scalar kEdgeTolerance = 1e-14;
/// Each edge's contribution to gamma (or a component of grad gamma) to this absolute error at
/// least.
constexpr Scalar kEdgeAbsolute = 1e-17;
/// Below this t the monomial form of Phi'(t) is well conditioned (sum |c_k| t^k / |Phi'| < 4);
/// above it 1/(4 pi) - T(1 - t) cancels by at most a factor 3.
constexpr Scalar kMonomialLimit = 0.3;
/// The tail route (1 - gamma accurate) needs every near plane this far from x: its radial
/// integrand T(t) / t^2 has a pole at 0, so 12-point Gauss-Legendre on [1/2, 1] reaches
/// (3 + sqrt 8)^-24 ~ 1e-18.
constexpr Scalar kTailRouteMinDistance = 0.5;

constexpr int kMaxCoefficients = 16;
using Coefficients = std::array<Scalar, kMaxCoefficients>;

Scalar horner(const Coefficients& c, int n, Scalar x) {
  Scalar p = 0;
  for (int k = n - 1; k >= 0; --k) p = p * x + c[k];
  return p;
}

/// W(t) = alpha w(1 - t) for the unit support in 3D, and the radial antiderivatives' integrands
/// as functions of the gap e = 1 - t:
///   Psi'(t) = W(t) t,  Phi'(t) = M(t) / t^2 with M(t) = int_0^t s^2 W(s) ds,
///   T(t) = int_t^1 s^2 W(s) ds = 1/(4 pi) - M(t) (the tail), and T(t) / t^2.
class RadialProfile {
 public:
  /// gap: w(e) = sum_k gap[k] e^k with e = 1 - t (the Wendland profiles' exact gap form).
  RadialProfile(Scalar alpha, std::initializer_list<Scalar> gap) : alpha_(alpha) {
    gap_.fill(0);
    n_gap_ = static_cast<int>(gap.size());
    std::copy(gap.begin(), gap.end(), gap_.begin());
    // w in powers of t: e^j = (1 - t)^j = sum_k C(j, k) (-t)^k.
    Coefficients w_t{};
    for (int j = 0; j < n_gap_; ++j) {
      Scalar binomial = 1;  // C(j, k)
      for (int k = 0; k <= j; ++k) {
        w_t[k] += gap_[j] * binomial * (k % 2 == 0 ? 1.0 : -1.0);
        binomial = binomial * (j - k) / (k + 1);
      }
    }
    // Phi'(t) = alpha sum_k w_t[k] t^(k+1) / (k + 3).
    phi_t_.fill(0);
    n_phi_ = n_gap_ + 1;
    for (int k = 0; k < n_gap_; ++k) phi_t_[k + 1] = alpha_ * w_t[k] / (k + 3);
    // T = alpha int_0^e (1 - s)^2 w(s) ds in powers of e.
    tail_e_.fill(0);
    n_tail_ = n_gap_ + 3;
    for (int k = 0; k < n_gap_; ++k) {
      tail_e_[k + 1] += alpha_ * gap_[k] / (k + 1);
      tail_e_[k + 2] -= 2.0 * alpha_ * gap_[k] / (k + 2);
      tail_e_[k + 3] += alpha_ * gap_[k] / (k + 3);
    }
  }
  // Each of t = 1 - e, given the gap e: near the support's edge e carries the relative
  // accuracy that 1 - t would lose.
  Scalar psi_prime(Scalar e) const { return alpha_ * horner(gap_, n_gap_, e) * (1.0 - e); }
  Scalar phi_prime(Scalar e) const {
    const Scalar t = 1.0 - e;
    if (t <= kMonomialLimit) return horner(phi_t_, n_phi_, t);
    return (kInvFourPi - horner(tail_e_, n_tail_, e)) / (t * t);
  }
  Scalar tail_over_t2(Scalar e) const {
    const Scalar t = 1.0 - e;
    return horner(tail_e_, n_tail_, e) / (t * t);
  }

 private:
  Scalar alpha_;
  Coefficients gap_, phi_t_, tail_e_;
  int n_gap_ = 0, n_phi_ = 0, n_tail_ = 0;
};

RadialProfile profile_of(const Kernel& kernel) {
  return std::visit(
      [](const auto& k) -> RadialProfile {
        using K = std::decay_t<decltype(k)>;
        if constexpr (std::is_same_v<K, WendlandC2>) {
          return {k.alpha(), {0, 0, 0, 0, 5, -4}};
        } else if constexpr (std::is_same_v<K, WendlandC4>) {
          return {k.alpha(), {0, 0, 0, 0, 0, 0, 56.0 / 3.0, -88.0 / 3.0, 35.0 / 3.0}};
        } else {
          return {k.alpha(), {0, 0, 0, 0, 0, 0, 0, 0, 66, -154, 121, -32}};
        }
      },
      kernel);
}

/// Mean of f over [a, b] by a Gauss-Legendre rule (the order of a and b does not matter).
template <class F>
Scalar mean_over(const GaussRule& rule, const F& f, Scalar a, Scalar b) {
  const Scalar c = 0.5 * (a + b), half = 0.5 * (b - a);
  Scalar s = 0;
  for (std::size_t q = 0; q < rule.nodes.size(); ++q)
    s += rule.weights[q] * f(c + half * rule.nodes[q]);
  return 0.5 * s;
}

const GaussRule& gl7() {  // exact to degree 13: Psi' and Phi' have degree <= 12
  static const GaussRule rule = gauss_legendre(7);
  return rule;
}
const GaussRule& gl12() {
  static const GaussRule rule = gauss_legendre(12);
  return rule;
}

/// One triangle within the support: its plane's signed distance h and the radial integrals
/// from |h| to the support's edge, the scales of the edge integrands.
struct NearTriangle {
  Scalar h = 0, eta = 0, gap = 1;  ///< gap = 1 - eta
  Scalar first_to_edge = 0;        ///< int_eta^1 Phi' (direct route) or T / t^2 (tail route)
  Scalar psi_to_edge = 0;          ///< int_eta^1 Psi'
  Scalar first_scale = 1, psi_scale = 1;
};

struct EdgeResult {
  Vec2 value;  ///< d times the (first, psi) integrals along the edge
  Vec2 error;  ///< their estimated absolute errors
};

/// d times the integral over the edge s in [s_a, s_b] (d the signed in-plane distance of the
/// edge's line from the foot of x, d ds / rho^2 the angle it subtends there) of the divided
/// differences [P(r) - P(eta)] / rho^2, rho^2 = d^2 + s^2, r^2 = eta^2 + rho^2, for P' = Phi'
/// (or T / t^2) and Psi'.
///
/// Inside the support sphere, adaptive Gauss-Kronrod in u = asinh(s / q), q^2 = eta^2 + d^2,
/// r = q cosh u: the integrand's scale q (an edge passing near x) becomes 1. Beyond it P(r) -
/// P(eta) is K - 1/(4 pi r) (Phi, K = int_eta^1 Phi' + 1/(4 pi)) or a constant (T / t^2, Psi),
/// and the two angles are closed:
///   d int ds / rho^2 = atan(s / d),  d int ds / (r rho^2) = atan(eta s / (d r)) / eta,
/// their differences formed as the angle between two vectors (no cancellation of atans).
EdgeResult integrate_edge(const RadialProfile& profile, const NearTriangle& t, bool tail_route,
                          Scalar d, Scalar s_a, Scalar s_b) {
  const Scalar eta = t.eta;
  const Scalar q2 = eta * eta + d * d, q = std::sqrt(q2);
  EdgeResult out{Vec2::Zero(), Vec2::Zero()};
  // The part beyond the support: [s1, s2] with r >= 1 throughout.
  auto beyond = [&](Scalar s1, Scalar s2) {
    if (!(s2 > s1)) return;
    const Scalar r1 = std::sqrt(q2 + s1 * s1), r2 = std::sqrt(q2 + s2 * s2);
    const Scalar angle = std::atan2(d * (s2 - s1), d * d + s1 * s2);
    Scalar first = t.first_to_edge * angle;
    if (!tail_route) {
      // The Coulomb part's angle seen from x; with eta = 0 it is multiplied by h = 0.
      const Scalar coulomb = eta > 0 ? std::atan2(d * eta * (r1 * s2 - r2 * s1),
                                                  d * d * r1 * r2 + eta * eta * s1 * s2) /
                                           eta
                                     : 0.0;
      first += kInvFourPi * (angle - coulomb);
    }
    out.value += Vec2(first, t.psi_to_edge * angle);
  };
  Scalar in_a = s_a, in_b = s_b;  // the part inside the support sphere
  if (q < 1.0) {
    const Scalar s_c = std::sqrt((1.0 - q) * (1.0 + q));
    beyond(s_a, std::min(s_b, -s_c));
    beyond(std::max(s_a, s_c), s_b);
    in_a = std::max(s_a, -s_c);
    in_b = std::min(s_b, s_c);
  } else {
    beyond(s_a, s_b);
    in_b = in_a;
  }
  if (!(in_b > in_a)) return out;

  const Scalar first_scale = 1.0 / t.first_scale, psi_scale = 1.0 / t.psi_scale;
  auto integrand = [&](Scalar u) -> Vec2 {
    const Scalar ch = std::cosh(u);
    const Scalar r = std::min(q * ch, 1.0);
    // [P(r) - P(eta)] / rho^2 = mean of P' on [eta, r] / (r + eta): no cancellation. The
    // means are taken over the gaps [1 - r, 1 - eta], both at the same nodes.
    const Scalar e_r = 1.0 - r;
    const GaussRule& rule = tail_route ? gl12() : gl7();
    const Scalar c = 0.5 * (e_r + t.gap), half = 0.5 * (t.gap - e_r);
    Scalar first = 0, psi = 0;
    for (std::size_t k = 0; k < rule.nodes.size(); ++k) {
      const Scalar e = c + half * rule.nodes[k];
      first += rule.weights[k] * (tail_route ? profile.tail_over_t2(e) : profile.phi_prime(e));
      psi += rule.weights[k] * profile.psi_prime(e);
    }
    first *= 0.5;
    psi *= 0.5;
    return Vec2(first * first_scale, psi * psi_scale) * (q * ch / (r + eta));
  };
  const Scalar u_a = std::asinh(in_a / q), u_b = std::asinh(in_b / q);
  // The edge adds d times the integral: an edge whose line passes within round-off of x (d of
  // 1e-17 on a tilted mesh) needs the integral only to kEdgeAbsolute / |d|, not to 1e-14 of
  // itself over a u range of +-40, which no panel count reaches.
  const Scalar abs_tol = kEdgeAbsolute / (std::abs(d) * std::max(t.first_scale, t.psi_scale));
  const auto result =
      integrate_adaptive_panels(integrand, std::vector<Scalar>{u_a, u_b}, kEdgeTolerance, abs_tol);
  if (!result.converged)
    throw NumericalError("mesh wall factor: an edge integral did not converge");
  out.value += d * Vec2(result.value[0] * t.first_scale, result.value[1] * t.psi_scale);
  out.error = std::abs(d) * result.error_estimate * Vec2(t.first_scale, t.psi_scale);
  return out;
}

}  // namespace

MeshWallFactor mesh_wall_factor(const Kernel& unit_kernel, std::span<const Vec3> vertices,
                                std::span<const std::array<int, 3>> triangles, bool fluid_inside,
                                const Vec3& x) {
  const auto [support, dimension] = std::visit(
      [](const auto& k) {
        return std::pair{k.support_radius(), k.dimension()};
      },
      unit_kernel);
  if (support != 1.0 || dimension != 3)
    throw std::invalid_argument("mesh_wall_factor: the kernel must have support 1 in 3D");
  const RadialProfile profile = profile_of(unit_kernel);
  const int n_vertices = static_cast<int>(vertices.size());

  struct Edge {
    Scalar d, s_a, s_b;
  };
  struct Near {
    NearTriangle t;
    Vec3 n;
    std::array<Edge, 3> edges;
  };
  std::vector<Near> near;
  CompensatedSum<Scalar> far_sum, winding_sum;
  Scalar magnitude = 1;  // sum of |terms|: the round-off scale
  bool all_near_off_plane = true;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& tri = triangles[i];
    for (int k : tri) {
      if (k < 0 || k >= n_vertices)
        throw std::invalid_argument("mesh_wall_factor: triangles[" + std::to_string(i) +
                                    "] has a vertex index out of range");
    }
    const Vec3 &a = vertices[tri[0]], &b = vertices[tri[1]], &c = vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a);
    const Scalar area2 = normal.norm();
    if (area2 == 0.0) continue;
    const Vec3 n = normal / area2;
    const Scalar omega = triangle_solid_angle(a, b, c, x) * kInvFourPi;
    winding_sum.add(omega);
    const Scalar h = (a - x).dot(n);
    const Scalar eta = std::abs(h);
    bool is_near = false;
    Near entry;
    if (eta < 1.0) {
      const std::array<const Vec3*, 4> v = {&a, &b, &c, &a};
      bool foot_inside = true;
      Scalar distance2 = std::numeric_limits<Scalar>::infinity();
      for (int e = 0; e < 3; ++e) {
        const Vec3 pa = *v[e] - x, pb = *v[e + 1] - x;
        const Vec3 tau = (pb - pa).normalized();
        const Scalar d = pa.cross(tau).dot(n), s_a = pa.dot(tau), s_b = pb.dot(tau);
        entry.edges[e] = {d, s_a, s_b};
        if (d < 0) foot_inside = false;
        const Scalar edge_distance2 =
            (s_a <= 0 && s_b >= 0) ? h * h + d * d : std::min(pa.squaredNorm(), pb.squaredNorm());
        distance2 = std::min(distance2, edge_distance2);
      }
      is_near = foot_inside || distance2 < 1.0;
    }
    if (!is_near) {
      far_sum.add(omega);
      magnitude += std::abs(omega);
      continue;
    }
    entry.t.h = h;
    entry.t.eta = eta;
    entry.n = n;
    if (eta < kTailRouteMinDistance) all_near_off_plane = false;
    near.push_back(entry);
  }

  // The tail route needs the winding number to be an integer: x off a closed mesh.
  const Scalar winding_raw = winding_sum.value();
  const Scalar winding = std::round(winding_raw);
  const bool tail_route = all_near_off_plane && std::abs(winding_raw - winding) < 1e-8;

  CompensatedSum<Scalar> near_sum;
  CompensatedSum<Vec3> grad_sum;
  Scalar error = 0, grad_error = 0, grad_magnitude = 0;
  for (Near& entry : near) {
    NearTriangle& t = entry.t;
    t.gap = 1.0 - t.eta;  // exact for eta >= 1/2, where it matters
    t.psi_to_edge = t.gap * mean_over(
                                gl7(), [&](Scalar e) { return profile.psi_prime(e); }, 0.0, t.gap);
    if (tail_route) {
      t.first_to_edge =
          t.gap * mean_over(
                      gl12(), [&](Scalar e) { return profile.tail_over_t2(e); }, 0.0, t.gap);
      t.first_scale = t.first_to_edge;
    } else {
      t.first_to_edge =
          t.gap * mean_over(
                      gl7(), [&](Scalar e) { return profile.phi_prime(e); }, 0.0, t.gap);
      t.first_scale = t.first_to_edge + kInvFourPi;
    }
    t.psi_scale = t.psi_to_edge;
    if (!(t.first_scale > 0)) t.first_scale = 1;
    if (!(t.psi_scale > 0)) t.psi_scale = 1;
    Scalar first = 0, psi = 0, first_error = 0, psi_error = 0;
    for (const Edge& e : entry.edges) {
      // An edge whose line passes through the foot subtends no angle from it; its share is
      // O(d) (bounded integrand inside the support, an angle O(d) beyond), so below 1e-150
      // it is nothing, and asinh(s / q) stays finite.
      if (std::abs(e.d) < 1e-150) continue;
      const EdgeResult r = integrate_edge(profile, t, tail_route, e.d, e.s_a, e.s_b);
      first += r.value[0];
      psi += r.value[1];
      first_error += r.error[0];
      psi_error += r.error[1];
    }
    near_sum.add(t.h * first);
    magnitude += std::abs(t.h * first);
    error += t.eta * first_error;
    grad_sum.add(-entry.n * psi);
    grad_magnitude += std::abs(psi);
    grad_error += psi_error;
  }

  // gamma_in and 1 - gamma_in: the winding number minus the tail, or the solid angles of the
  // far triangles plus the near ones' kernel integrals.
  Scalar gamma_in, one_minus_gamma_in;
  if (tail_route) {
    gamma_in = winding - near_sum.value();
    one_minus_gamma_in = (1.0 - winding) + near_sum.value();
  } else {
    gamma_in = far_sum.value() + near_sum.value();
    one_minus_gamma_in = 1.0 - gamma_in;
  }
  const Vec3 grad_in = grad_sum.value();

  MeshWallFactor out;
  out.gamma = fluid_inside ? gamma_in : one_minus_gamma_in;
  out.one_minus_gamma = fluid_inside ? one_minus_gamma_in : gamma_in;
  out.grad_gamma = fluid_inside ? grad_in : Vec3(-grad_in);
  out.error_estimate = error + 8.0 * kEps * magnitude;
  out.grad_error_estimate = grad_error + 8.0 * kEps * grad_magnitude;
  return out;
}

}  // namespace sphbim::detail
