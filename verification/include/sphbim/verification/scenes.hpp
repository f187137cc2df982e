#pragma once
// The scenes the stability catalogue and the engine tests build alike: the default scene in 2
// or 3 dimensions, the exponential layer, polygon walls (a quadrant, a wedge, a step, an N-gon
// cylinder) with probes at 2D points.

#include <vector>

#include "sphbim/evaluator.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::verification {

/// The default scene (phi = 1 + x, R = 1, R/dx = R/dl = 4, Wendland C2, a probe at the wall) in
/// 2 or 3 dimensions.
Scene default_scene(int dimension = 2, OutputSet outputs = {});

/// The default scene with phi = exp(-x / lambda): a layer of thickness lambda = lambda_over_R R
/// at the wall.
Scene exponential_layer(Scalar lambda_over_R, int dimension = 2);

/// The one probe at d/R of a plane scene, evaluated.
ProbeResult probe_at(Scene scene, Scalar d_over_R);

/// Probes at 2D points of the scene frame (z = 0).
PointProbes point_probes(const std::vector<Vec2>& points);

/// A polygon wall with probes at 2D points, the field and discretisation of the default scene.
Scene polygon_scene(std::vector<Vec2> vertices, const std::vector<Vec2>& probes,
                    bool closed = false, FluidSide fluid = FluidSide::inside);

/// The length of the open walls' arms below, in R: beyond the support of any probe within 4 R
/// of the corner, so the arms act as infinite.
inline constexpr Scalar kArm = 5;

/// The fluid quadrant x > 0, y > 0 as an open wall (corner at the origin).
std::vector<Vec2> quadrant();
/// A wedge of opening `degrees` between the x axis and the ray at that angle (tip at the origin).
std::vector<Vec2> wedge(Scalar degrees);
/// A convex step: the floor y = 0 for x < 0, a riser to y = -R/2, then the floor y = -R/2
/// (fluid above): the fluid turns a 270-degree corner at the origin, a 90-degree one below.
std::vector<Vec2> step();
/// A cylinder of radius a as an N-gon centred at the origin, clockwise (for the fluid outside),
/// a vertex at (a, 0).
std::vector<Vec2> cylinder(Scalar a, int n);

}  // namespace sphbim::verification
