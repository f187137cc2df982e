#pragma once
// Polygonal walls in 2D and their renormalisation factor for Wendland C2.
//
// Geometry. A wall is a polyline of vertices V_0 ... V_{N-1}. The fluid lies on the LEFT of
// every segment direction: with the unit tangent t_s = (V_{i+1} - V_i)/|V_{i+1} - V_i|, the unit
// normal into the fluid is n_s = t_s rotated by +90 degrees, n_s = (-t_y, t_x).
//   - closed: the segments V_0 V_1, ..., V_{N-1} V_0 (do not repeat V_0). Fluid inside needs a
//     counter-clockwise polygon (signed area > 0), fluid outside a clockwise one.
//   - open: the wall continues beyond V_0 and V_{N-1} as rays along the first and the last
//     segment, so it splits the whole plane in two and "the fluid side" means the same thing
//     near and far from its ends. Two vertices make a straight wall: a half plane.
//
// gamma(x) = int_{fluid, |x - y| < R} W(|x - y|) dy, by the divergence theorem and the
// per-segment closed form of docs/formulas.md ("Finite segment, 2D, any polygon"). In units
// of R, for each straight piece s and a point x: d = (x - A)·n_s (signed, > 0 on the fluid
// side), delta = |d|, tau the coordinate along t_s from the foot of x, clipped to [-L, L],
// L = sqrt(1 - delta^2), and M(r) = (7/pi) int_0^r w(u) u du (M(1) = 1/(2 pi)):
//
//   m_s = int_{tau_a}^{tau_b} (delta / rho^2) [M(1) - M(rho)] dtau
//       = [atan(tau_b/delta) - atan(tau_a/delta)] / (2 pi) - [G(tau_b) - G(tau_a)]
//   (the kernel mass of the disc hidden behind the piece, seen from x; G as in formulas.md)
//
//   x in the fluid (chi = 1) or outside it (chi = 0):  gamma = chi - sum_s sign(d_s) m_s.
//   x on the wall, at a vertex with fluid wedge angle theta (theta = pi inside a segment):
//       gamma = theta / (2 pi) - sum_{s not through x} sign(d_s) m_s
//   (excise a disc of radius eps about x: the source term 1 of an interior point becomes the
//   fraction theta/(2 pi) of the vanishing arc that lies in the fluid, and the pieces through x
//   have d = 0 and carry no flux). One form covers all three cases without deciding which:
//
//       gamma = alpha / (2 pi) + sum_s sign(d_s) [G(tau_b) - G(tau_a)]             (arc form)
//
//   with alpha the angle of the support circle |y - x| = R lying in the fluid. sign(d) G is
//   d times a regular function of (d^2, tau), so every term is continuous through d = 0.
//
//   grad gamma = sum_s (n_s / R) int_{tau_a}^{tau_b} (7/pi) w(rho) dtau   (valid everywhere).
//
// Numerics (engine/src/polygon_wall.cpp): the arc form near the wall, where deciding chi
// would be ill-conditioned; chi - sum m_s farther than R/4, where chi is robust and 1 - gamma
// = sum m_s keeps its relative accuracy as the wall leaves the support; beyond delta = 0.75
// each m_s and the gradient integral are integrated in gap form (no cancellation, as in
// wall.cpp's planar tail) instead of the closed forms.

#include <string>
#include <vector>

#include "sphbim/kernel.hpp"
#include "sphbim/types.hpp"

namespace sphbim {

enum class FluidSide { inside, outside };

/// One straight piece of a wall: the points origin + s tangent, s in [lo, hi]. A segment has
/// origin = its first vertex and [0, length]; the rays of an open wall have (-inf, 0] (ending at
/// V_0) and [0, +inf) (starting at V_{N-1}).
struct WallPiece {
  Vec2 origin = Vec2::Zero();
  Vec2 tangent = Vec2::UnitX();  ///< unit
  Vec2 normal = Vec2::UnitY();   ///< unit, into the fluid: the tangent rotated by +90 degrees
  Scalar lo = 0, hi = 0;
  int first_vertex = -1;  ///< vertex at s = lo, -1 at infinity
  int last_vertex = -1;   ///< vertex at s = hi, -1 at infinity
  bool is_ray() const { return first_vertex < 0 || last_vertex < 0; }
};

/// A validated polygonal wall. Build it with `open` or `closed`, which refuse bad input.
class PolygonWall {
 public:
  /// An open polyline continued by rays at both ends. Throws InvalidScene, keys under `key`:
  /// fewer than 2 vertices, non-finite coordinates, zero-length segments, adjacent pieces
  /// folding back onto each other, or any two non-adjacent pieces (rays included) meeting.
  static PolygonWall open(std::vector<Vec2> vertices, const std::string& key = "wall");
  /// A closed polygon (V_0 not repeated). As `open`, plus: fewer than 3 vertices, and an
  /// orientation that contradicts `fluid` (inside needs counter-clockwise vertices).
  static PolygonWall closed(std::vector<Vec2> vertices, FluidSide fluid,
                            const std::string& key = "wall");

  bool is_closed() const { return closed_; }
  const std::vector<Vec2>& vertices() const { return vertices_; }
  /// Segments in order, then for an open wall the rays (the start ray first).
  const std::vector<WallPiece>& pieces() const { return pieces_; }
  /// Shoelace area, > 0 for counter-clockwise vertices; 0 for an open wall.
  Scalar signed_area() const { return signed_area_; }
  /// The angle of the fluid wedge at a vertex, in (0, 2 pi): pi at a straight vertex, pi/2 at
  /// the corner of a fluid quadrant, 3 pi/2 around the corner of a solid quadrant.
  Scalar fluid_angle(int vertex) const;

  /// Euclidean distance from x to the wall (rays included).
  Scalar distance(const Vec2& x) const;
  /// distance(x), positive in the fluid and negative outside (from the nearest wall feature).
  Scalar signed_distance(const Vec2& x) const;
  /// x lies strictly inside the fluid (a point on the wall is not contained).
  bool contains(const Vec2& x) const { return signed_distance(x) > 0; }

 private:
  PolygonWall() = default;
  void build(const std::string& key);
  /// Whether x - V_v points into the fluid wedge at vertex v.
  bool in_wedge(int vertex, const Vec2& x) const;

  std::vector<Vec2> vertices_;
  std::vector<WallPiece> pieces_;
  std::vector<Vec2> tangent_in_, tangent_out_;  ///< per vertex
  bool closed_ = false;
  Scalar signed_area_ = 0;
};

struct PolygonWallFactor {
  Scalar gamma = 1;
  Scalar one_minus_gamma = 0;      ///< relative accuracy kept as the wall leaves the support
  Vec2 grad_gamma = Vec2::Zero();  ///< in 1/length; points into the fluid near a flat wall
};

/// gamma, 1 - gamma and grad gamma at any point x of the plane (fluid, wall or outside: gamma
/// is the kernel mass in the fluid), Wendland C2 in 2D. 0 <= gamma <= 1.
PolygonWallFactor polygon_wall_factor(const PolygonWall& wall, const WendlandC2& kernel,
                                      const Vec2& x);
/// As above; refuses (InvalidScene "kernel.type") a kernel other than Wendland C2 in 2D.
PolygonWallFactor polygon_wall_factor(const PolygonWall& wall, const Kernel& kernel, const Vec2& x);

/// gamma and grad gamma by the engine's polar quadrature, for any 2D kernel (to 1e-13 of the
/// kernel's mass; the closed form above is Wendland C2's). x in the fluid or on the wall.
PolygonWallFactor polygon_wall_factor_by_quadrature(const PolygonWall& wall, const Kernel& kernel,
                                                    const Vec2& x);

}  // namespace sphbim
