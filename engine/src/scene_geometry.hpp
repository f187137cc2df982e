#pragma once
// Typed scene values turned into the geometry the sums use. One place, so validate() and the
// evaluator never disagree on what a scene means.

#include <algorithm>
#include <vector>

#include "discrete_sums.hpp"
#include "lattice.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

inline Scalar particle_spacing(const Scene& s) {
  return s.kernel.R / s.particles.R_over_dx;
}

inline LatticeGeometry lattice_of(const Scene& s) {
  return {particle_spacing(s), s.particles.offset, s.dimension};
}

inline FaceGeometry faces_of(const Scene& s) {
  return {s.kernel.R / s.faces.R_over_dl, s.faces.offset, s.faces.points_per_face, s.dimension};
}

/// Absolute standard deviation of the displacement.
inline Scalar sigma_absolute(const Scene& s) {
  const auto& dis = s.particles.disorder;
  return dis.relative_to == SigmaRelativeTo::R ? dis.sigma * s.kernel.R
                                               : dis.sigma * particle_spacing(s);
}

inline bool is_disordered(const Scene& s) {
  return s.particles.disorder.sigma > 0.0;
}

/// Realizations actually evaluated: one for an ordered lattice, however many were asked.
inline int effective_realizations(const Scene& s) {
  return is_disordered(s) ? s.particles.disorder.realizations : 1;
}

/// Scenes the planar fast path (probes on the normal line, the gradient along e_x) does not
/// cover: a polygon wall, probes given as points, a divergence, another direction. They are
/// evaluated by the general 2D path (general_wall.hpp).
inline bool uses_general_path(const Scene& s) {
  return s.wall == WallType::polygon || !s.probe_points.empty() ||
         s.quantity == Quantity::divergence || s.direction != Vec2(1.0, 0.0);
}

/// The probes of a scene as points of the scene frame: probe_points, or (d R, 0).
inline std::vector<Vec2> probe_positions(const Scene& s) {
  if (!s.probe_points.empty()) return s.probe_points;
  std::vector<Vec2> points;
  for (const Scalar d : s.probes_d_over_R) points.emplace_back(d * s.kernel.R, 0.0);
  return points;
}

/// The wall of a general-path scene as a polygon. The plane becomes the open wall through
/// (0, (o + 1/2) dl) and (0, (o - 1/2) dl), o = faces.offset: one segment a face long and two
/// rays, whose faces (general_wall.hpp) are exactly the plane's faces.
inline PolygonWall wall_of(const Scene& s) {
  if (s.wall == WallType::polygon) {
    const PolygonSpec& p = s.polygon;
    return p.closed ? PolygonWall::closed(p.vertices, p.fluid, "wall")
                    : PolygonWall::open(p.vertices, "wall");
  }
  const Scalar dl = s.kernel.R / s.faces.R_over_dl, o = s.faces.offset;
  return PolygonWall::open({Vec2(0.0, (o + 0.5) * dl), Vec2(0.0, (o - 0.5) * dl)}, "wall");
}

inline Kernel kernel_of(const Scene& s) {
  return make_kernel(s.kernel.type, s.kernel.R, s.dimension);
}

}  // namespace sphbim::detail
