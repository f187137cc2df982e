#include "sphbim/verification/scenes.hpp"

#include <cmath>
#include <utility>

namespace sphbim::verification {

Scene default_scene(int dimension, OutputSet outputs) {
  Scene s;
  s.dimension = dimension;
  s.outputs = outputs;
  return s;
}

Scene exponential_layer(Scalar lambda_over_R, int dimension) {
  Scene s = default_scene(dimension);
  s.quantity = Gradient{ExponentialField{1.0, Vec3Param(-1.0 / lambda_over_R, 0.0, 0.0)}};
  return s;
}

ProbeResult probe_at(Scene scene, Scalar d_over_R) {
  scene.probes = NormalProbes{{d_over_R}};
  return evaluate(scene).probes.at(0);
}

PointProbes point_probes(const std::vector<Vec2>& points) {
  PointProbes p;
  for (const Vec2& x : points) p.points.emplace_back(x.x(), x.y(), 0.0);
  return p;
}

Scene polygon_scene(std::vector<Vec2> vertices, const std::vector<Vec2>& probes, bool closed,
                    FluidSide fluid) {
  Scene s;
  s.wall = PolygonSpec{std::move(vertices), closed, fluid};
  s.probes = point_probes(probes);
  return s;
}

std::vector<Vec2> quadrant() {
  return {Vec2(0, kArm), Vec2(0, 0), Vec2(kArm, 0)};
}

std::vector<Vec2> wedge(Scalar degrees) {
  const Scalar a = degrees * kPi / 180;
  return {Vec2(kArm * std::cos(a), kArm * std::sin(a)), Vec2(0, 0), Vec2(kArm, 0)};
}

std::vector<Vec2> step() {
  return {Vec2(-kArm, 0), Vec2(0, 0), Vec2(0, -0.5), Vec2(kArm, -0.5)};
}

std::vector<Vec2> cylinder(Scalar a, int n) {
  std::vector<Vec2> v;
  for (int i = 0; i < n; ++i) {
    const Scalar t = -2 * kPi * i / n;
    v.emplace_back(a * std::cos(t), a * std::sin(t));
  }
  return v;
}

}  // namespace sphbim::verification
