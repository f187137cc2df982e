#include "sphbim/polygon_wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "numerics/quadrature.hpp"

namespace sphbim {
namespace {

constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();

Scalar cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
Vec2 rotate_left(const Vec2& t) {
  return Vec2(-t.y(), t.x());
}

// --- validation ------------------------------------------------------------------------------

std::string vertex_key(const std::string& key, std::size_t i) {
  return key + ".vertices[" + std::to_string(i) + "]";
}

std::string piece_name(const PolygonWall& wall, std::size_t p) {
  const WallPiece& piece = wall.pieces()[p];
  if (piece.first_vertex < 0) return "the ray ending at vertex 0";
  if (piece.last_vertex < 0)
    return "the ray starting at vertex " + std::to_string(piece.first_vertex);
  return "segment " + std::to_string(piece.first_vertex) + "-" + std::to_string(piece.last_vertex);
}

/// Orientation of c about the line a -> b, 0 when collinear up to the round-off of its terms.
Scalar orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 u = b - a, v = c - a;
  const Scalar o = cross(u, v);
  // The two products carry eps |u||v| each: below that the sign means nothing.
  return std::abs(o) <= 4.0 * kEps * u.norm() * v.norm() ? 0.0 : o;
}

bool in_box(const Vec2& a, const Vec2& b, const Vec2& c) {
  return c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) &&
         c.y() >= std::min(a.y(), b.y()) && c.y() <= std::max(a.y(), b.y());
}

/// Whether the segments ab and cd share a point (touching counts), by orientations of the end
/// points: well conditioned also for nearly collinear pieces, where crossing parameters are not.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Scalar o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
               o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  return (o1 == 0 && in_box(a, b, c)) || (o2 == 0 && in_box(a, b, d)) ||
         (o3 == 0 && in_box(c, d, a)) || (o4 == 0 && in_box(c, d, b));
}

/// A piece as a segment; a ray is cut at `reach` from its vertex, beyond every other vertex.
std::pair<Vec2, Vec2> piece_ends(const WallPiece& p, Scalar reach) {
  const Scalar lo = std::isfinite(p.lo) ? p.lo : -reach, hi = std::isfinite(p.hi) ? p.hi : reach;
  return {p.origin + lo * p.tangent, p.origin + hi * p.tangent};
}

/// Whether pieces p and q share a point. Two rays that are not parallel may meet beyond
/// `reach`: their crossing parameters decide.
bool pieces_meet(const WallPiece& p, const WallPiece& q, Scalar reach) {
  if (p.is_ray() && q.is_ray()) {
    const Scalar den = cross(p.tangent, q.tangent);
    if (std::abs(den) > 1e-9) {
      const Vec2 w = q.origin - p.origin;
      const Scalar s = cross(w, q.tangent) / den, r = cross(w, p.tangent) / den;
      return s >= p.lo && s <= p.hi && r >= q.lo && r <= q.hi;
    }
  }
  const auto [a, b] = piece_ends(p, reach);
  const auto [c, d] = piece_ends(q, reach);
  return segments_meet(a, b, c, d);
}
struct Box {
  Scalar x0, x1, y0, y1;
};
Box segment_box(const WallPiece& p) {
  const Vec2 a = p.origin + p.lo * p.tangent, b = p.origin + p.hi * p.tangent;
  return {std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()),
          std::max(a.y(), b.y())};
}

}  // namespace

PolygonWall PolygonWall::open(std::vector<Vec2> vertices, const std::string& key) {
  PolygonWall wall;
  wall.vertices_ = std::move(vertices);
  wall.closed_ = false;
  if (wall.vertices_.size() < 2)
    throw InvalidScene(key + ".vertices", "an open wall needs at least 2 vertices");
  wall.build(key);
  return wall;
}

PolygonWall PolygonWall::closed(std::vector<Vec2> vertices, FluidSide fluid,
                                const std::string& key) {
  PolygonWall wall;
  wall.vertices_ = std::move(vertices);
  wall.closed_ = true;
  if (wall.vertices_.size() < 3)
    throw InvalidScene(key + ".vertices", "a closed wall needs at least 3 vertices");
  wall.build(key);
  const bool counter_clockwise = wall.signed_area_ > 0.0;
  if (counter_clockwise != (fluid == FluidSide::inside)) {
    throw InvalidScene(
        key + ".fluid",
        std::string("the vertices run ") + (counter_clockwise ? "counter-clockwise" : "clockwise") +
            " (signed area " + std::to_string(wall.signed_area_) + "), which puts the fluid " +
            (counter_clockwise ? "inside" : "outside") + " (it lies left of each segment), but " +
            (fluid == FluidSide::inside ? "inside" : "outside") +
            " was asked: reverse the vertex order or the fluid side");
  }
  return wall;
}

void PolygonWall::build(const std::string& key) {
  const std::size_t n = vertices_.size();
  // 1. Finite coordinates.
  for (std::size_t i = 0; i < n; ++i) {
    if (!vertices_[i].allFinite()) throw InvalidScene(vertex_key(key, i), "must be finite numbers");
  }
  // 2. Segments, none of zero length.
  const std::size_t segments = closed_ ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const std::size_t j = (i + 1) % n;
    const Vec2 edge = vertices_[j] - vertices_[i];
    const Scalar length = edge.norm();
    if (!(length > 0.0)) {
      throw InvalidScene(
          key + ".vertices[" + std::to_string(j) + "]",
          "repeats vertex " + std::to_string(i) + ": zero-length segment" +
              (closed_ && j == 0 ? " (a closed wall does not repeat vertex 0)" : ""));
    }
    WallPiece p;
    p.origin = vertices_[i];
    p.tangent = edge / length;
    p.normal = rotate_left(p.tangent);
    p.lo = 0;
    p.hi = length;
    p.first_vertex = static_cast<int>(i);
    p.last_vertex = static_cast<int>(j);
    pieces_.push_back(p);
  }
  // 3. The rays of an open wall, and the tangents on both sides of each vertex.
  tangent_in_.assign(n, Vec2::Zero());
  tangent_out_.assign(n, Vec2::Zero());
  for (std::size_t s = 0; s < segments; ++s) {
    tangent_out_[pieces_[s].first_vertex] = pieces_[s].tangent;
    tangent_in_[pieces_[s].last_vertex] = pieces_[s].tangent;
  }
  if (!closed_) {
    WallPiece start = pieces_.front(), end = pieces_.back();
    start.origin = vertices_.front();
    start.lo = -kInf;
    start.hi = 0;
    start.first_vertex = -1;
    start.last_vertex = 0;
    end.origin = vertices_.back();
    end.lo = 0;
    end.hi = kInf;
    end.first_vertex = static_cast<int>(n - 1);
    end.last_vertex = -1;
    tangent_in_.front() = start.tangent;
    tangent_out_.back() = end.tangent;
    pieces_.push_back(start);
    pieces_.push_back(end);
  }
  // 4. Adjacent pieces must not fold back onto each other (an overlap, up to round-off).
  for (std::size_t v = 0; v < n; ++v) {
    const Vec2 &a = tangent_in_[v], &b = tangent_out_[v];
    if (a.dot(b) < 0.0 && std::abs(cross(a, b)) <= 64.0 * kEps) {
      throw InvalidScene(vertex_key(key, v),
                         "the wall folds back onto itself here (the adjacent segments overlap)");
    }
  }
  // 5. Non-adjacent pieces must not meet: a sweep over x-sorted boxes, rays against all.
  const std::size_t pieces = pieces_.size();
  Scalar reach = 0;  // beyond every vertex as seen from any other: 4 max |V_i - V_0|
  for (const Vec2& v : vertices_) reach = std::max(reach, 4.0 * (v - vertices_[0]).norm());
  auto adjacent = [&](std::size_t p, std::size_t q) {
    const WallPiece &a = pieces_[p], &b = pieces_[q];
    return (a.last_vertex >= 0 && a.last_vertex == b.first_vertex) ||
           (b.last_vertex >= 0 && b.last_vertex == a.first_vertex);
  };
  auto check = [&](std::size_t p, std::size_t q) {
    if (p == q || adjacent(p, q) || !pieces_meet(pieces_[p], pieces_[q], reach)) return;
    throw InvalidScene(key + ".vertices", "the wall intersects itself: " + piece_name(*this, p) +
                                              " meets " + piece_name(*this, q));
  };
  std::vector<std::size_t> order(segments);
  std::iota(order.begin(), order.end(), 0);
  std::vector<Box> boxes(segments);
  for (std::size_t s = 0; s < segments; ++s) boxes[s] = segment_box(pieces_[s]);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return boxes[a].x0 < boxes[b].x0; });
  for (std::size_t i = 0; i < segments; ++i) {
    const Box& bi = boxes[order[i]];
    for (std::size_t k = i + 1; k < segments && boxes[order[k]].x0 <= bi.x1; ++k) {
      const Box& bk = boxes[order[k]];
      if (bk.y0 <= bi.y1 && bk.y1 >= bi.y0) check(order[i], order[k]);
    }
  }
  for (std::size_t r = segments; r < pieces; ++r) {
    for (std::size_t q = 0; q < pieces; ++q) check(r, q);
  }
  // 6. Orientation of a closed wall (shoelace, relative to vertex 0 for accuracy).
  signed_area_ = 0;
  if (closed_) {
    CompensatedSum<Scalar> area;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      area.add(0.5 * cross(vertices_[i] - vertices_[0], vertices_[i + 1] - vertices_[0]));
    }
    signed_area_ = area.value();
  }
}

Scalar PolygonWall::fluid_angle(int vertex) const {
  const Vec2 &a = tangent_in_.at(vertex), &b = tangent_out_.at(vertex);
  // The wall turns by atan2(a x b, a . b); the fluid on the left keeps pi minus that turn.
  return kPi - std::atan2(cross(a, b), a.dot(b));
}

bool PolygonWall::in_wedge(int vertex, const Vec2& x) const {
  const Vec2 v = x - vertices_[vertex];
  const Vec2 &a = tangent_in_[vertex], &b = tangent_out_[vertex];
  const Scalar turn = cross(a, b);
  const bool left_of_in = cross(a, v) > 0.0, left_of_out = cross(b, v) > 0.0;
  if (turn > 0.0) return left_of_in && left_of_out;  // fluid wedge narrower than pi
  if (turn < 0.0) return left_of_in || left_of_out;  // fluid wedge wider than pi
  return left_of_in;
}

Scalar PolygonWall::distance(const Vec2& x) const {
  return std::abs(signed_distance(x));
}

Scalar PolygonWall::signed_distance(const Vec2& x) const {
  // The nearest feature decides the side: a piece's interior by the sign of d, a vertex by its
  // fluid wedge (x - V lies in the vertex's normal cone, away from both piece lines).
  Scalar best = kInf;
  bool inside = false;
  for (const WallPiece& p : pieces_) {
    const Vec2 v = x - p.origin;
    const Scalar s = v.dot(p.tangent);
    Scalar dist;
    bool in;
    if (s <= p.lo || s >= p.hi) {
      const int vertex = s <= p.lo ? p.first_vertex : p.last_vertex;
      dist = (x - vertices_[vertex]).norm();
      in = in_wedge(vertex, x);
    } else {
      // Measured from the nearer end: the rounding of the tangent costs eps |x - end|.
      const bool from_end = !p.is_ray() && s > 0.5 * p.hi;
      const Scalar d = cross(p.tangent, from_end ? Vec2(x - vertices_[p.last_vertex]) : v);
      dist = std::abs(d);
      in = d > 0.0;
    }
    if (dist < best) {
      best = dist;
      inside = in;
    }
  }
  if (best == 0.0) return 0.0;
  return inside ? best : -best;
}

// --- gamma -----------------------------------------------------------------------------------

namespace {

// Beyond this delta the closed forms of m_s and of the gradient integral lose more than ~1e-13
// of 1 - gamma to cancellation (wall.cpp's planar limit), and the gap forms take over.
constexpr Scalar kClosedFormLimit = 0.75;
// Closer to the wall than this (in R), gamma by the arc form: no decision inside/outside at x.
constexpr Scalar kNearWall = 0.25;
constexpr Scalar kTolerance = 1e-15;

/// One piece seen from x, lengths in units of R.
struct Local {
  Scalar d = 0;               ///< signed distance to the piece's line, > 0 on the fluid side
  Scalar delta = 0;           ///< |d|
  Scalar tau0 = 0, tau1 = 0;  ///< the piece's range along the tangent, 0 at the foot of x
  Scalar L = 0;               ///< half chord sqrt(1 - delta^2), 0 if delta >= 1
  Scalar ta = 0, tb = 0;      ///< [tau0, tau1] clipped to [-L, L]
  bool active = false;        ///< delta < 1 and a non-empty clipped range
};

Local local_view(const PolygonWall& wall, const WallPiece& p, const Vec2& x, Scalar inv_R) {
  Local l;
  const Vec2 v = p.origin - x;
  const Scalar base = v.dot(p.tangent) * inv_R;
  l.tau0 = p.lo == -kInf ? -kInf : base + p.lo * inv_R;
  if (p.hi == kInf) {
    l.tau1 = kInf;
  } else if (p.is_ray()) {
    l.tau1 = base;
  } else {
    l.tau1 = (wall.vertices()[p.last_vertex] - x).dot(p.tangent) * inv_R;
  }
  // d from the nearer finite end: the rounding of the tangent costs eps |x - end|.
  const bool from_end = !p.is_ray() && std::abs(l.tau1) < std::abs(l.tau0);
  const Vec2 to_x = from_end ? Vec2(x - wall.vertices()[p.last_vertex]) : Vec2(-v);
  l.d = cross(p.tangent, to_x) * inv_R;
  l.delta = std::abs(l.d);
  if (l.delta < 1.0) {
    l.L = std::sqrt((1.0 - l.delta) * (1.0 + l.delta));  // no cancellation as delta -> 1
    l.ta = std::max(l.tau0, -l.L);
    l.tb = std::min(l.tau1, l.L);
    l.active = l.ta < l.tb;
  }
  return l;
}

/// asinh(t / delta) for delta > 0, also where t / delta would overflow (asinh z = log 2z there).
Scalar asinh_ratio(Scalar t, Scalar delta) {
  if (std::abs(t) < 1e300 * delta) return std::asinh(t / delta);
  return std::copysign(std::log(2.0 * std::abs(t)) - std::log(delta), t);
}

/// delta^4 asinh(t / delta), -> 0 as delta -> 0.
Scalar delta4_asinh(Scalar t, Scalar delta) {
  if (delta == 0.0) return 0.0;
  const Scalar d2 = delta * delta;
  return d2 * d2 * asinh_ratio(t, delta);
}

/// The polynomial parts of the brackets of G and I at tau in [-L, L]. With q = 1 - rho^2 =
/// (L - tau)(L + tau) and e = 1 - rho = q / (1 + rho), the terms tau rho A + tau B become
/// tau [(A + B) - e A] with A + B = P(delta^2) + q Q: at a chord end (q = e = 0) exactly the
/// planar closed form's polynomial is left, without the ~30x cancellation of the separate terms.
struct BracketPoly {
  Scalar a_t, a_d;    ///< A = 8 t^4 + 26 d^2 t^2 + 33 d^4 + a_t t^2 + a_d d^2
  Scalar p0, p1, p2;  ///< P = p0 + p1 d^2 + p2 d^4
  Scalar q0, q1, q2;  ///< Q = q0 + q1 q + q2 d^2
};
constexpr BracketPoly kGPoly{84, 210, 22, -60, -97, 54, -34, 46};
constexpr BracketPoly kIPoly{60, 150, 4, -28, -81, 36, -28, 38};

Scalar bracket_polynomial(const BracketPoly& c, Scalar t, Scalar delta, Scalar L) {
  const Scalar t2 = t * t, d2 = delta * delta, rho = std::hypot(t, delta);
  const Scalar q = std::max((L - t) * (L + t), 0.0), e = q / (1.0 + rho);
  const Scalar A = 8 * t2 * t2 + 26 * d2 * t2 + 33 * d2 * d2 + c.a_t * t2 + c.a_d * d2;
  const Scalar P = c.p0 + d2 * (c.p1 + c.p2 * d2), Q = c.q0 + c.q1 * q + c.q2 * d2;
  return t * (P + q * Q - e * A);
}

/// G(tau) / delta of formulas.md: [polynomial part + 3 d^4 (5 d^2 + 42) asinh(tau/d)] / (12 pi).
Scalar G_over_delta(Scalar t, Scalar delta, Scalar L) {
  const Scalar d2 = delta * delta;
  return (bracket_polynomial(kGPoly, t, delta, L) + 3 * (5 * d2 + 42) * delta4_asinh(t, delta)) /
         (12.0 * kPi);
}

/// I(tau) = int W(rho) dtau (units R = 1) of formulas.md.
Scalar I_closed(Scalar t, Scalar delta, Scalar L) {
  const Scalar d2 = delta * delta;
  return 7.0 / (12.0 * kPi) *
         (bracket_polynomial(kIPoly, t, delta, L) + 15 * (d2 + 6) * delta4_asinh(t, delta));
}

/// sign(d) [G(tau_b) - G(tau_a)] = d [G/delta]: continuous through d = 0.
Scalar signed_G_difference(const Local& l) {
  return l.d * (G_over_delta(l.tb, l.delta, l.L) - G_over_delta(l.ta, l.delta, l.L));
}

/// M(1) - M(rho) as a polynomial in the gap e = 1 - rho: (1/pi) e^5 (7 - 21e/2 + 4e^2), exact
/// as e -> 0 (it is int_rho^1 (7/pi) w(u) u du).
Scalar mass_tail(Scalar e) {
  const Scalar e2 = e * e;
  return e2 * e2 * e * (7.0 - 10.5 * e + 4.0 * e2) / kPi;
}

/// m_s, the kernel mass hidden behind the clipped piece (unsigned).
Scalar hidden_mass(const Local& l) {
  if (!l.active) return 0.0;
  if (l.delta <= kClosedFormLimit) {
    // atan(tb/delta) - atan(ta/delta) as one atan2: no cancellation when both are near pi/2.
    const Scalar angle = std::atan2(l.delta * (l.tb - l.ta), l.delta * l.delta + l.ta * l.tb);
    return angle / (2.0 * kPi) -
           l.delta * (G_over_delta(l.tb, l.delta, l.L) - G_over_delta(l.ta, l.delta, l.L));
  }
  // Gap form: m = int T(1 - delta / cos phi) dphi over the seen angles, the gap written as a
  // product of sines (wall.cpp's planar tail): nothing cancels as delta -> 1.
  const Scalar phi_m = std::atan2(l.L, l.delta);
  auto integrand = [&](Scalar phi) {
    const Scalar gap =
        2.0 * std::sin(0.5 * (phi_m + phi)) * std::sin(0.5 * (phi_m - phi)) / std::cos(phi);
    return mass_tail(std::max(gap, 0.0));
  };
  const auto r = integrate_adaptive(integrand, std::atan2(l.ta, l.delta), std::atan2(l.tb, l.delta),
                                    kTolerance);
  if (!r.converged) throw NumericalError("polygon gamma: hidden-mass quadrature did not converge");
  return r.value;
}

/// int_{ta}^{tb} W(rho) dtau (units R = 1).
Scalar chord_integral(const Local& l) {
  if (!l.active) return 0.0;
  if (l.delta <= kClosedFormLimit)
    return I_closed(l.tb, l.delta, l.L) - I_closed(l.ta, l.delta, l.L);
  // Gap 1 - rho = (L - tau)(L + tau) / (1 + rho): free of cancellation near the support edge.
  auto integrand = [&](Scalar t) {
    const Scalar rho = std::hypot(t, l.delta);
    return WendlandC2::w_of_gap(std::max((l.L - t) * (l.L + t) / (1.0 + rho), 0.0));
  };
  const auto r = integrate_adaptive(integrand, l.ta, l.tb, kTolerance);
  if (!r.converged) throw NumericalError("polygon grad gamma: quadrature did not converge");
  return 7.0 / kPi * r.value;
}

struct Crossing {
  Scalar angle;
  bool exit;  ///< the wall leaves the disc here: the fluid lies counter-clockwise of it
};

/// Where the wall crosses the support circle. Inside/outside is decided once per vertex, so
/// consecutive pieces agree and no crossing is lost to round-off; a crossing is placed at the
/// clipped chord end, clamped into the piece.
std::vector<Crossing> support_crossings(const PolygonWall& wall, const std::vector<Local>& locals,
                                        const Vec2& x, Scalar inv_R) {
  std::vector<char> inside(wall.vertices().size());
  for (std::size_t v = 0; v < inside.size(); ++v) {
    // A vertex on the circle counts as inside: a wall touching the circle there then has no
    // crossing, instead of an exit and an entry whose angles round-off may swap (a polygon of
    // diameter R seen from a vertex touches the circle at the opposite vertex).
    inside[v] = ((wall.vertices()[v] - x) * inv_R).squaredNorm() <= 1.0 + 8.0 * kEps;
  }
  std::vector<Crossing> out;
  for (std::size_t p = 0; p < locals.size(); ++p) {
    const WallPiece& piece = wall.pieces()[p];
    const Local& l = locals[p];
    const bool in_a = piece.first_vertex >= 0 && inside[piece.first_vertex];
    const bool in_b = piece.last_vertex >= 0 && inside[piece.last_vertex];
    auto add = [&](Scalar tau, bool exit) {
      const Vec2 r = std::clamp(tau, l.tau0, l.tau1) * piece.tangent - l.d * piece.normal;
      out.push_back({std::atan2(r.y(), r.x()), exit});
    };
    if (in_a && in_b) continue;
    if (in_a) {
      add(l.L, true);
    } else if (in_b) {
      add(-l.L, false);
    } else if (l.delta < 1.0 && l.tau0 < l.L && l.tau1 > -l.L) {
      add(-l.L, false);
      add(l.L, true);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Crossing& a, const Crossing& b) { return a.angle < b.angle; });
  return out;
}

/// Whether the arc (a, b) of the support circle lies in the fluid, by the most distant of
/// three of its points from the wall.
bool arc_in_fluid(const PolygonWall& wall, const Vec2& x, Scalar R, Scalar a, Scalar b) {
  Scalar best = -1, side = 0;
  for (const Scalar f : {0.5, 0.25, 0.75}) {
    const Scalar phi = a + f * (b - a);
    const Scalar sd = wall.signed_distance(x + R * Vec2(std::cos(phi), std::sin(phi)));
    if (std::abs(sd) > best) {
      best = std::abs(sd);
      side = sd;
    }
  }
  return side > 0.0;
}

/// alpha / (2 pi): the fraction of the support circle in the fluid. Between consecutive
/// crossings an arc from an exit to an entry is in the fluid, from an entry to an exit not;
/// an arc between two of a kind (two crossings swapped by round-off) is tested by a point.
Scalar fluid_arc_fraction(const PolygonWall& wall, const std::vector<Local>& locals, const Vec2& x,
                          Scalar R) {
  const std::vector<Crossing> c = support_crossings(wall, locals, x, 1.0 / R);
  if (c.empty()) return arc_in_fluid(wall, x, R, 0.3, 0.3 + 2.0 * kPi) ? 1.0 : 0.0;
  CompensatedSum<Scalar> in;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Crossing& a = c[i];
    const Crossing& b = c[(i + 1) % c.size()];
    const Scalar end = i + 1 < c.size() ? b.angle : b.angle + 2.0 * kPi;
    const bool fluid = a.exit != b.exit ? a.exit : arc_in_fluid(wall, x, R, a.angle, end);
    if (fluid) in.add(end - a.angle);
  }
  return in.value() / (2.0 * kPi);
}

}  // namespace

PolygonWallFactor polygon_wall_factor(const PolygonWall& wall, const WendlandC2& kernel,
                                      const Vec2& x) {
  if (kernel.dimension() != 2)
    throw InvalidScene("dimension", "polygonal walls are two-dimensional");
  if (!x.allFinite()) throw std::invalid_argument("polygon_wall_factor: x must be finite");
  const Scalar R = kernel.support_radius(), inv_R = 1.0 / R;
  // 1. No wall inside the support: gamma is 1 or 0, exactly.
  const Scalar dist = wall.distance(x) * inv_R;
  if (dist >= 1.0) {
    const bool fluid = wall.contains(x);
    return {fluid ? 1.0 : 0.0, fluid ? 0.0 : 1.0, Vec2::Zero()};
  }
  // 2. Every piece seen from x, in units of R.
  std::vector<Local> locals;
  locals.reserve(wall.pieces().size());
  for (const WallPiece& p : wall.pieces()) locals.push_back(local_view(wall, p, x, inv_R));
  // 3. grad gamma = sum n_s int W dtau / R: no inside/outside decision needed.
  PolygonWallFactor f;
  CompensatedSum<Vec2> grad;
  for (std::size_t p = 0; p < locals.size(); ++p) {
    if (locals[p].active) grad.add(wall.pieces()[p].normal * chord_integral(locals[p]));
  }
  f.grad_gamma = grad.value() * inv_R;
  // 4. gamma by the form that is well conditioned at this distance from the wall.
  CompensatedSum<Scalar> sum;
  if (dist >= kNearWall) {
    // chi is robust this far from the wall; 1 - gamma = (1 - chi) + sum sign(d) m_s.
    const Scalar chi = wall.contains(x) ? 1.0 : 0.0;
    for (const Local& l : locals) {
      if (l.active) sum.add(std::copysign(hidden_mass(l), l.d));
    }
    f.gamma = chi - sum.value();
    f.one_minus_gamma = (1.0 - chi) + sum.value();
  } else {
    // Arc form, continuous through the wall and at vertices (the theta/(2 pi) of a vertex is
    // the part of alpha/(2 pi) not seen through other pieces).
    const Scalar arc = fluid_arc_fraction(wall, locals, x, R);
    for (const Local& l : locals) {
      if (l.active) sum.add(signed_G_difference(l));
    }
    f.gamma = arc + sum.value();
    f.one_minus_gamma = (1.0 - arc) - sum.value();
  }
  // 0 <= gamma <= 1 also after round-off.
  f.gamma = std::clamp(f.gamma, 0.0, 1.0);
  f.one_minus_gamma = std::clamp(f.one_minus_gamma, 0.0, 1.0);
  return f;
}

PolygonWallFactor polygon_wall_factor(const PolygonWall& wall, const Kernel& kernel,
                                      const Vec2& x) {
  const auto* c2 = std::get_if<WendlandC2>(&kernel);
  if (c2 == nullptr) {
    throw InvalidScene("kernel.type",
                       std::string("polygonal walls have the Wendland C2 closed "
                                   "form only, not ") +
                           to_string(std::visit([](const auto& k) { return k.type; }, kernel)));
  }
  return polygon_wall_factor(wall, *c2, x);
}

}  // namespace sphbim
