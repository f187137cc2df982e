#include "general_wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dispatch.hpp"
#include "sphbim/quadrature.hpp"
#include "sphbim/wall.hpp"

namespace sphbim::detail {
namespace {

constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
/// Targets of the references: the sector integrals in theta relative to their integral of |f|,
/// the radial ones tighter so that their error is noise below the outer estimate.
constexpr Scalar kAngularTolerance = 1e-11;
constexpr Scalar kRadialTolerance = 1e-13;
/// Initial panels per field oscillation: a 15-point rule resolves about two radians of phase.
constexpr Scalar kPhasePerPanel = 2.0;
constexpr int kMaxPanels = 4000;

/// Oscillation of the field (radians per length) that the quadrature must resolve from the
/// start: a 15-point rule aliases an oscillation it has too few points for, and would report
/// convergence. An exponential does not oscillate; its layer is found by bisection.
Scalar wavenumber(const Field& field) {
  if (const auto* s = std::get_if<SineField>(&field)) return s->k.head<2>().norm();
  return 0.0;
}

/// Breaks of [a, b] into panels of at most kPhasePerPanel radians of the field's phase.
std::vector<Scalar> uniform_breaks(Scalar a, Scalar b, Scalar phase) {
  const int panels = std::clamp(static_cast<int>(std::ceil(phase / kPhasePerPanel)), 1, kMaxPanels);
  std::vector<Scalar> breaks(panels + 1);
  for (int i = 0; i <= panels; ++i) breaks[i] = a + (b - a) * i / panels;
  breaks.back() = b;
  return breaks;
}

void require_converged(bool converged, const char* what) {
  if (!converged)
    throw NumericalError(std::string("general wall: the ") + what +
                         " reference did not reach its tolerance");
}

/// A piece crossed by the rays of one sector: its line (x - A) . n = d.
struct Crossed {
  Vec2 normal;
  Scalar d;
};

/// An angular sector of the support: the pieces its rays cross, in order, and whether a ray
/// leaves x into the fluid.
struct Sector {
  Scalar a, b;
  std::vector<Crossed> crossed;
  bool starts_inside;
};

/// A radial integral and the integral of its |integrand| (the scale of its error).
template <class T>
struct Radial {
  T value;
  Scalar l1;
};

std::vector<Sector> sectors_of(const PolygonWall& wall, const std::vector<PieceInSupport>& near,
                               const Vec2& x, Scalar R) {
  // 1. Sector ends: the directions of the chords' ends (vertices and support crossings). An end
  // at x itself has no direction; the piece's other end gives it.
  std::vector<Scalar> angles;
  for (const PieceInSupport& p : near) {
    for (const Scalar s : {p.s_lo, p.s_hi}) {
      const Vec2 r = p.piece->origin + s * p.piece->tangent - x;
      if (r.squaredNorm() > 0.0) angles.push_back(std::atan2(r.y(), r.x()));
    }
  }
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
  if (angles.empty()) angles.push_back(0.0);
  angles.push_back(angles.front() + 2.0 * kPi);
  // 2. Whether a ray leaves x into the fluid: certain off the wall, decided per sector on it.
  const bool on_wall = wall.signed_distance(x) <= 1e-12 * R;
  std::vector<Sector> sectors;
  for (std::size_t i = 0; i + 1 < angles.size(); ++i) {
    const Scalar a = angles[i], b = angles[i + 1];
    if (!(b > a)) continue;
    // 3. The pieces a ray of this sector crosses, in order, seen at its middle direction.
    const Scalar mid = 0.5 * (a + b);
    const Vec2 em(std::cos(mid), std::sin(mid));
    std::vector<std::pair<Scalar, Crossed>> hits;
    for (const PieceInSupport& p : near) {
      const WallPiece& w = *p.piece;
      const Scalar d = (x - w.origin).dot(w.normal), en = em.dot(w.normal);
      if (en == 0.0) continue;
      const Scalar r = -d / en;
      if (!(r > 0.0 && r < R)) continue;
      const Scalar s = (x + r * em - w.origin).dot(w.tangent);
      if (s >= p.s_lo && s <= p.s_hi) hits.push_back({r, {w.normal, d}});
    }
    std::sort(hits.begin(), hits.end(),
              [](const auto& u, const auto& v) { return u.first < v.first; });
    // On the wall, the side of the longest interval of the middle ray is asked (its middle is
    // the point farthest from the pieces it crosses) and the parity of the crossings before it
    // gives the side of the first: a point a round-off away from x would be no answer.
    bool starts_inside = true;
    if (on_wall) {
      std::size_t longest = 0;
      Scalar length = -1, middle = 0;
      for (std::size_t j = 0; j <= hits.size(); ++j) {
        const Scalar from = j == 0 ? 0.0 : hits[j - 1].first;
        const Scalar to = j == hits.size() ? R : hits[j].first;
        if (to - from > length) {
          length = to - from;
          longest = j;
          middle = 0.5 * (from + to);
        }
      }
      starts_inside = wall.contains(x + middle * em) != (longest % 2 == 1);
    }
    Sector sector{a, b, {}, starts_inside};
    for (const auto& h : hits) sector.crossed.push_back(h.second);
    sectors.push_back(std::move(sector));
  }
  return sectors;
}

/// The integral over the fluid in the support of f(y) r dr dtheta, y = x + r e(theta), where
/// `radial(e, a, b)` integrates over r in [a, b] along e. The target is an absolute error of
/// kAngularTolerance times the integral of |f| over the whole support (a first pass of the
/// initial panels estimates it): a relative target per sector would ask a thin sector near a
/// vertex for more digits than its angles carry, and an oscillating field for more than the
/// cancelling radial integrals have.
template <class T, class RadialFn>
QuadratureResult<T> integrate_over_fluid(const PolygonWall& wall,
                                         const std::vector<PieceInSupport>& near, const Vec2& x,
                                         Scalar R, Scalar k, const RadialFn& radial) {
  const std::vector<Sector> sectors = sectors_of(wall, near, x, R);
  auto along = [&](const Sector& sector, Scalar theta) -> Radial<T> {
    const Vec2 e(std::cos(theta), std::sin(theta));
    Radial<T> sum{detail::zero_like<T>(), 0.0};
    Scalar from = 0;
    bool inside = sector.starts_inside;
    auto add = [&](Scalar to) {
      const Radial<T> piece = radial(e, from, to);
      sum.value += piece.value;
      sum.l1 += piece.l1;
    };
    for (const Crossed& c : sector.crossed) {
      const Scalar r = std::clamp(-c.d / e.dot(c.normal), from, R);
      if (inside && r > from) add(r);
      from = r;
      inside = !inside;
    }
    if (inside && R > from) add(R);
    return sum;
  };
  // The sector's initial panels resolve the field along the arc of radius R.
  auto breaks_of = [&](const Sector& s) {
    return uniform_breaks(s.a, s.b, k * R * (s.b - s.a) + (s.b - s.a));
  };
  Scalar scale = 0;
  for (const Sector& sector : sectors) {
    auto l1 = [&](Scalar theta) { return along(sector, theta).l1; };
    scale += integrate_adaptive_panels(l1, breaks_of(sector), 1.0, 0, 0).value;
  }
  const Scalar abs_tol = kAngularTolerance * scale / static_cast<Scalar>(sectors.size());
  QuadratureResult<T> total;
  total.converged = true;
  CompensatedSum<T> value;
  for (const Sector& sector : sectors) {
    auto f = [&](Scalar theta) { return along(sector, theta).value; };
    const auto q = integrate_adaptive_panels(f, breaks_of(sector), kAngularTolerance, abs_tol, 4000);
    value.add(q.value);
    total.error_estimate += q.error_estimate;
    total.l1 += q.l1;
    total.intervals += q.intervals;
    total.converged = total.converged && q.converged;
  }
  total.value = value.value();
  total.l1 = scale;  // the integral of |f| over the support, not of the cancelling radial values
  return total;
}

/// The radial integral of g(r) over [a, b], resolving the field's oscillation or layer.
/// `worst_error` keeps the largest error estimate of a radial integral that missed its target
/// (1e-13 of its |g|; those that met it add at most 1e-13 of the reference's scale): each is one
/// value of the angular integrand, so 2 pi times it bounds what they add to a reference.
template <class G>
auto integrate_radial(const G& g, Scalar a, Scalar b, Scalar k, Scalar& worst_error) {
  const auto q = integrate_adaptive_panels(g, uniform_breaks(a, b, k * (b - a)), kRadialTolerance,
                                           0, 400);
  if (!q.converged) worst_error = std::max(worst_error, q.error_estimate);
  return Radial<std::decay_t<decltype(q.value)>>{q.value, q.l1};
}

/// A reference over the fluid is right when the angular quadrature converged and the radial
/// errors it carries stay within the same target. A radial integral may stop short of its own
/// relative target where its integrand is computed with cancellation (W near the support
/// edge at R = 1e8) and still be negligible for the reference.
template <class T>
VectorReference accept_over_fluid(const QuadratureResult<T>& q, Scalar worst_radial_error,
                                  const char* what) {
  const Scalar radial = 2.0 * kPi * worst_radial_error;
  require_converged(q.converged && radial <= std::max(kAngularTolerance * q.l1, q.error_estimate),
                    what);
  if constexpr (std::is_same_v<T, Vec2>) {
    return {q.value, q.error_estimate + radial};
  } else {
    return {Vec2(q.value, 0.0), q.error_estimate + radial};
  }
}

}  // namespace

void pieces_in_support(const PolygonWall& wall, const Vec2& x, Scalar R,
                       std::vector<PieceInSupport>& out) {
  out.clear();
  for (const WallPiece& p : wall.pieces()) {
    const Vec2 r = x - p.origin;
    const Scalar delta = std::abs(r.dot(p.normal));
    if (!(delta < R)) continue;
    const Scalar foot = r.dot(p.tangent), half = std::sqrt((R - delta) * (R + delta));
    const Scalar lo = std::max(p.lo, foot - half), hi = std::min(p.hi, foot + half);
    if (hi > lo) out.push_back({&p, lo, hi});
  }
}

void fluid_sites(const PolygonWall& wall, const std::vector<PieceInSupport>& near,
                 const LatticeGeometry& lattice, const Vec2& x, Scalar R, std::vector<Vec2>& sites,
                 std::vector<SiteIndex>* indices) {
  sites.clear();
  if (indices) indices->clear();
  const Scalar dx = lattice.dx, ox = lattice.offset.x(), oy = lattice.offset.y();
  const auto first = static_cast<std::int64_t>(std::ceil((x.x() - R) / dx - ox));
  const auto last = static_cast<std::int64_t>(std::floor((x.x() + R) / dx - ox));
  std::vector<Scalar> cuts;
  for (std::int64_t i = first; i <= last; ++i) {
    const Scalar X = (static_cast<Scalar>(i) + ox) * dx, u = X - x.x();
    const Scalar h2 = (R - u) * (R + u);
    if (!(h2 > 0.0)) continue;
    const Scalar h = std::sqrt(h2);
    // The column's crossings with the wall split it into intervals wholly in or out of the
    // fluid; a piece along the column (x = X) makes every site's side its own question.
    cuts.assign({x.y() - h, x.y() + h});
    bool along_wall = false;
    for (const PieceInSupport& p : near) {
      const WallPiece& w = *p.piece;
      if (std::abs(w.tangent.x()) < 1e-14) {
        along_wall = along_wall || std::abs(X - w.origin.x()) <= 1e-12 * R;
        continue;
      }
      const Scalar s = (X - w.origin.x()) / w.tangent.x();
      if (s >= p.s_lo && s <= p.s_hi) cuts.push_back(w.origin.y() + s * w.tangent.y());
    }
    std::sort(cuts.begin() + 2, cuts.end());
    cuts.push_back(cuts[1]);
    Scalar lower = cuts[0];
    for (std::size_t c = 2; c < cuts.size(); ++c) {
      const Scalar upper = std::clamp(cuts[c], lower, cuts[1]);
      if (upper > lower && (along_wall || wall.contains(Vec2(X, 0.5 * (lower + upper))))) {
        const auto k0 = static_cast<std::int64_t>(std::floor(lower / dx - oy)) + 1;
        const auto k1 = static_cast<std::int64_t>(std::ceil(upper / dx - oy)) - 1;
        for (std::int64_t k = k0; k <= k1; ++k) {
          const Vec2 y(X, (static_cast<Scalar>(k) + oy) * dx);
          if (!(y.y() > lower && y.y() < upper) || (y - x).squaredNorm() >= R * R) continue;
          if (along_wall && !wall.contains(y)) continue;
          sites.push_back(y);
          if (indices) indices->push_back({i, k});
        }
      }
      lower = upper;
    }
  }
}

void displace_sites(const PolygonWall& wall, bool plane, const std::vector<Vec2>& sites,
                    const std::vector<SiteIndex>& indices, const DisorderDraw& draw,
                    std::vector<Vec2>& particles) {
  particles.clear();
  constexpr int kMaxDraws = 64;
  for (std::size_t j = 0; j < sites.size(); ++j) {
    SiteRandom random(draw.seed, draw.realization, indices[j][0], indices[j][1]);
    const Vec2& site = sites[j];
    Scalar ey = random.normal();
    Vec2 p(site.x() + draw.sigma * random.normal(), site.y() + draw.sigma * ey);
    if (plane) {
      while (!(p.x() > 0.0)) p.x() = site.x() + draw.sigma * random.normal();
    } else {
      int draws = 1;
      while (!wall.contains(p) && draws < kMaxDraws) {
        ey = random.normal();
        p = Vec2(site.x() + draw.sigma * random.normal(), site.y() + draw.sigma * ey);
        ++draws;
      }
      if (!wall.contains(p)) p = site;
    }
    particles.push_back(p);
  }
}

void face_points(const std::vector<PieceInSupport>& near, const GeneralFaces& faces, const Vec2& x,
                 Scalar R, std::vector<FacePoint>& points) {
  points.clear();
  const GaussRule rule = gauss_legendre(faces.points_per_face);
  const Scalar dl = faces.dl;
  for (const PieceInSupport& p : near) {
    const WallPiece& w = *p.piece;
    const Vec2 n_out = -w.normal;
    const Scalar d = (x - w.origin).dot(w.normal), foot = (x - w.origin).dot(w.tangent);
    // Faces [lo + j h, lo + (j + 1) h] along the piece: a segment cut into equal faces that
    // meet at its vertices, a ray into faces of dl from its vertex.
    Scalar h = dl, anchor = 0;
    std::int64_t j_min = 0, j_max = std::numeric_limits<std::int64_t>::max();
    if (!w.is_ray()) {
      const Scalar length = w.hi - w.lo;
      const auto n = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(length / dl - 1e-9)));
      h = length / static_cast<Scalar>(n);
      anchor = w.lo;
      j_max = n - 1;
    } else if (w.first_vertex < 0) {  // (-inf, 0]: faces counted from 0 downwards
      anchor = 0;
      j_min = std::numeric_limits<std::int64_t>::min();
      j_max = -1;
    }
    const auto j0 = std::max(j_min, static_cast<std::int64_t>(std::floor((p.s_lo - anchor) / h)));
    const auto j1 = std::min(j_max, static_cast<std::int64_t>(std::ceil((p.s_hi - anchor) / h)) - 1);
    for (std::int64_t j = j0; j <= j1; ++j) {
      const Scalar a = anchor + static_cast<Scalar>(j) * h;
      const Scalar c = a + 0.5 * h;
      for (std::size_t g = 0; g < rule.nodes.size(); ++g) {
        const Scalar s = c + 0.5 * h * rule.nodes[g];
        if (!(std::hypot(d, s - foot) < R)) continue;
        points.push_back({w.origin + s * w.tangent, n_out, 0.5 * h * rule.weights[g]});
      }
    }
  }
}

VectorSample fluid_sum(const Kernel& kernel, const Field& field, Operator op,
                       const std::vector<Vec2>& sites, Scalar dx, const Vec2& x) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto combine) {
    using Combine = decltype(combine);
    const Scalar phi_i = f.value(x);
    const Scalar R = k.support_radius();
    CompensatedSum<Scalar> sum_x, sum_y;
    std::int64_t n = 0;
    for (const Vec2& y : sites) {
      const Scalar rx = x.x() - y.x(), ry = x.y() - y.y();
      const Scalar r = std::sqrt(rx * rx + ry * ry);
      if (!(r < R)) continue;
      ++n;
      const Scalar w = Combine::apply(f.value(y.x(), y.y()), phi_i) * k.grad_factor(r);
      sum_x.add(w * rx);
      sum_y.add(w * ry);
    }
    return VectorSample{Vec2(sum_x.value(), sum_y.value()) * (dx * dx), n};
  });
}

VectorSample boundary_sum(const Kernel& kernel, const Field& field, Operator op,
                          const std::vector<FacePoint>& points, const Vec2& x) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto combine) {
    using Combine = decltype(combine);
    const Scalar phi_i = f.value(x);
    CompensatedSum<Scalar> sum_x, sum_y;
    for (const FacePoint& p : points) {
      const Scalar w = Combine::apply(f.value(p.position.x(), p.position.y()), phi_i) *
                       k.W((p.position - x).norm()) * p.weight;
      sum_x.add(w * p.normal_out.x());
      sum_y.add(w * p.normal_out.y());
    }
    return VectorSample{Vec2(sum_x.value(), sum_y.value()),
                        static_cast<std::int64_t>(points.size())};
  });
}

VectorReference fluid_reference(const Kernel& kernel, const Field& field, Operator op,
                                const PolygonWall& wall, const std::vector<PieceInSupport>& near,
                                const Vec2& x) {
  const Scalar k = wavenumber(field);
  return dispatch(kernel, field, op, [&](const auto& kern, const auto& f, auto combine) {
    using Combine = decltype(combine);
    const Scalar phi_i = f.value(x);
    Scalar radial_error = 0;
    // grad_x W(|x - y|) = W'(r) (x - y) / r = -W'(r) e: the integrand is -c W'(r) r e.
    auto radial = [&](const Vec2& e, Scalar a, Scalar b) -> Radial<Vec2> {
      auto g = [&](Scalar r) {
        const Vec2 y = x + r * e;
        return -Combine::apply(f.value(y.x(), y.y()), phi_i) * kern.grad_factor(r) * r * r;
      };
      const Radial<Scalar> q = integrate_radial(g, a, b, k, radial_error);
      return {q.value * e, q.l1};
    };
    const auto q = integrate_over_fluid<Vec2>(wall, near, x, kern.support_radius(), k, radial);
    return accept_over_fluid(q, radial_error, "fluid");
  });
}

VectorReference boundary_reference(const Kernel& kernel, const Field& field, Operator op,
                                   const std::vector<PieceInSupport>& near, const Vec2& x) {
  const Scalar k = wavenumber(field);
  return dispatch(kernel, field, op, [&](const auto& kern, const auto& f, auto combine) {
    using Combine = decltype(combine);
    const Scalar phi_i = f.value(x);
    CompensatedSum<Vec2> sum;
    Scalar error = 0;
    Scalar l1 = 0;
    for (const PieceInSupport& p : near) {
      const WallPiece& w = *p.piece;
      // Along the piece from the foot of x, u = s - foot: the distance hypot(d, u) is then
      // exact at every node, also where the piece's vertex lies far away (|origin| >> R).
      const Scalar d = (x - w.origin).dot(w.normal), foot = (x - w.origin).dot(w.tangent);
      const Vec2 foot_point = x - d * w.normal;
      auto g = [&](Scalar u) {
        const Vec2 y = foot_point + u * w.tangent;
        return Combine::apply(f.value(y.x(), y.y()), phi_i) * kern.W(std::hypot(d, u));
      };
      const Scalar u_lo = p.s_lo - foot, u_hi = p.s_hi - foot;
      // W(|y - x|) has a kink at the foot when x lies on the piece's line.
      std::vector<Scalar> breaks = uniform_breaks(u_lo, u_hi, k * (u_hi - u_lo));
      if (u_lo < 0.0 && u_hi > 0.0)
        breaks.insert(std::upper_bound(breaks.begin(), breaks.end(), 0.0), 0.0);
      const auto q = integrate_adaptive_panels(g, breaks, kRadialTolerance, 0, 2000);
      sum.add(-w.normal * q.value);
      error += q.error_estimate;
      l1 += q.l1;
    }
    // Judged over all pieces: a piece may stop short of its own relative target where its
    // integrand carries the round-off of the support edge, and still be negligible.
    require_converged(error <= kAngularTolerance * l1, "boundary");
    return VectorReference{sum.value(), error};
  });
}

VectorReference smoothed_reference(const Kernel& kernel, const Field& field,
                                   const PolygonWall& wall,
                                   const std::vector<PieceInSupport>& near, const Vec2& x) {
  const Scalar k = wavenumber(field);
  return std::visit(
      [&](const auto& kern, const auto& f) {
        Scalar radial_error = 0;
        auto radial = [&](const Vec2& e, Scalar a, Scalar b) -> Radial<Vec2> {
          auto g = [&](Scalar r) -> Vec2 {
            return (kern.W(r) * r) * f.gradient(Vec2(x + r * e));
          };
          return integrate_radial(g, a, b, k, radial_error);
        };
        const auto q = integrate_over_fluid<Vec2>(wall, near, x, kern.support_radius(), k, radial);
        return accept_over_fluid(q, radial_error, "smoothed gradient");
      },
      kernel, field);
}

Scalar gamma_by_quadrature(const Kernel& kernel, const PolygonWall& wall,
                           const std::vector<PieceInSupport>& near, const Vec2& x) {
  return std::visit(
      [&](const auto& kern) {
        Scalar radial_error = 0;
        auto radial = [&](const Vec2&, Scalar a, Scalar b) -> Radial<Scalar> {
          return integrate_radial([&](Scalar r) { return kern.W(r) * r; }, a, b, 0.0,
                                  radial_error);
        };
        const auto q =
            integrate_over_fluid<Scalar>(wall, near, x, kern.support_radius(), 0.0, radial);
        return std::clamp(accept_over_fluid(q, radial_error, "gamma").value.x(), 0.0, 1.0);
      },
      kernel);
}

Scalar max_linear_over_fluid_support(const PolygonWall& wall,
                                     const std::vector<PieceInSupport>& near, const Vec2& x,
                                     Scalar R, const Vec2& k) {
  // The fluid part of the support is bounded by pieces and arcs: k . y is largest at a chord
  // end, or inside an arc at x + R k/|k|.
  const Scalar norm = k.norm();
  Scalar best = k.dot(x) - norm * R;
  const Vec2 top = norm > 0.0 ? Vec2(x + R * k / norm) : x;
  if (near.empty() || wall.contains(top)) best = k.dot(top);
  for (const PieceInSupport& p : near)
    for (const Scalar s : {p.s_lo, p.s_hi})
      best = std::max(best, k.dot(p.piece->origin + s * p.piece->tangent));
  return best;
}

Scalar wall_factor_at(const Scene& scene, const Kernel& kernel, const PolygonWall& wall,
                      const std::vector<PieceInSupport>& near, const Vec2& x) {
  if (scene.wall == WallType::plane)
    return plane_wall_factor(kernel, std::clamp(x.x() / scene.kernel.R, 0.0, 1.0)).gamma;
  if (const auto* c2 = std::get_if<WendlandC2>(&kernel))
    return polygon_wall_factor(wall, *c2, x).gamma;
  return gamma_by_quadrature(kernel, wall, near, x);
}

}  // namespace sphbim::detail
