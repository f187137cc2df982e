#pragma once
// Validation in the order the evaluator needs it: the values a scene holds (cheap, every
// scene), the wall (make_geometry, once while scenes keep it), and what depends on both (the
// probes in the fluid, the caps, the field over the supports). sphbim::validate runs all three.

#include "geometry/wall_geometry.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

/// Every value on its own and the combinations the engine evaluates: throws InvalidScene.
void check_values(const Scene& scene, const Limits& limits);

/// What needs the wall: probes outside the fluid, the particle and face caps, a field that
/// overflows or oscillates too fast within the supports, terms beyond kMaxTermMagnitude.
void check_against_geometry(const Scene& scene, const WallGeometry& geometry, const Limits& limits);

/// The standard deviation of the disorder in units of R.
Scalar disorder_sigma_over_R(const Scene& scene);

/// What a geometry is built from: the scenes that share it share their cached terms.
struct WallIdentity {
  WallSpec wall;
  Scalar R = 1;  ///< a polygon is held in units of R; the plane is the same for every R
  int dimension = 2;
  static WallIdentity of(const Scene& scene);
  bool same_as(const Scene& scene) const;
};

}  // namespace sphbim::detail
