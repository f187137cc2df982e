#pragma once
// The discretized scene about one probe, what the paper's Fig. 1 draws: the particles inside the
// probe's kernel support (one realization of the disorder), the faces reaching into it with
// their quadrature points, the wall and the probes. The evaluator's own generators make it —
// the wall geometry's lattice runs, the counter-based disorder draw and the faces' tiling — so
// the particles and face points in the support are exactly those the probe's sums visit (their
// counts are the result's Cost::particles and Cost::faces). Positions are absolute, in the scene
// frame (the plane's wall at x = 0, its probe line y = 0), with z = 0 in 2D.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sphbim/scene.hpp"
#include "sphbim/types.hpp"

namespace sphbim {

/// A face of a 2D wall reaching into the support: its end points along the wall (a polygon's
/// segment is cut into equal faces meeting at its vertices) and its unit normal out of the fluid.
struct DiscreteFace {
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();
  Vec2 normal_out = Vec2::Zero();
};

/// A quadrature point of a face. The boundary sum visits it when it lies strictly inside the
/// support. In 2D every point of the faces reaching into the support, in 3D those inside it.
struct FaceQuadraturePoint {
  Vec3 position = Vec3::Zero();
  Vec3 normal_out = Vec3::Zero();
  Scalar weight = 0;     ///< a length in 2D (a face's sum to its length), an area in 3D
  std::size_t face = 0;  ///< 2D: its face, an index into SceneDiscretization::faces; 3D: 0
  bool in_support = false;
};

/// The wall as evaluated: the polygon's vertices, or for the plane x = 0 the points (0, R) and
/// (0, -R). The fluid lies on the left of every segment; an open wall continues beyond its
/// first and last vertex as rays along its first and last segment.
struct WallOutline {
  std::vector<Vec2> vertices;
  bool closed = false;
};

/// A 3D wall as triangles, counter-clockwise seen from outside the enclosed volume (mesh_wall.hpp):
/// a mesh's own, or for the plane x = 0 the square of side 2R about the drawn probe's foot.
struct WallSurface {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

struct SceneDiscretization {
  int dimension = 2;
  Scalar support_radius = 1;  ///< R
  std::size_t probe = 0;      ///< the probe whose support is drawn
  int realization = 0;        ///< of the disorder; 0 without
  int realizations = 1;       ///< the scene evaluates this many (1 without disorder)
  Scalar sigma = 0;           ///< standard deviation of the disorder, absolute (0 without)
  std::vector<Vec3> probes;   ///< every probe of the scene, in order
  /// The particles strictly inside the fluid and the support of the probe, in the order the
  /// fluid sum visits their sites.
  std::vector<Vec3> particles;
  std::vector<DiscreteFace> faces;               ///< 2D: every face reaching into the support
  std::vector<FaceQuadraturePoint> face_points;  ///< 2D: every point of those faces; 3D: above
  WallOutline wall;                              ///< 2D
  WallSurface surface;                           ///< 3D

  /// The face points the boundary sum visits.
  std::int64_t face_points_in_support() const;
};

/// The number of probes a scene evaluates.
std::size_t probe_count(const Scene& scene);
/// The realizations of the disorder a scene evaluates: 1 without disorder.
int realization_count(const Scene& scene);

/// The discretized scene about probe `probe` for realization `realization` of the disorder.
/// Validates the scene first. Throws InvalidScene: the scene's own refusals (validate), a probe
/// beyond the scene's (key "probe") or a realization beyond those evaluated (key "realization":
/// 0 without disorder, below the realizations with).
SceneDiscretization discretize(const Scene& scene, std::size_t probe = 0, int realization = 0,
                               const Limits& limits = {});

}  // namespace sphbim
