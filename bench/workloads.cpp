#include "workloads.hpp"

#include <algorithm>
#include <cmath>

#include "sphbim/evaluator.hpp"

namespace sphbim::bench {
namespace {

Scalar linspace(Scalar a, Scalar b, int n, int i) {
  return a + (b - a) * i / (n - 1);
}

MapResult map_of(Scene scene, EvaluatorOptions options = {}) {
  // One evaluator for the whole map, as a sweep uses it: 81 fluid and 91 boundary sums.
  Evaluator evaluator(options);
  MapResult out;
  scene.outputs = OutputSet{false, false, false, true, false};
  for (int a = 0; a < 81; ++a) {
    for (int b = 0; b < 91; ++b) {
      scene.particles.R_over_dx = linspace(2.0, 10.0, 81, a);
      scene.faces.R_over_dl = linspace(1.0, 10.0, 91, b);
      const ProbeResult p = evaluator.evaluate(scene).probes.front();
      out.checksum += std::abs(*p.E_discr->value);
      out.F = *p.fluid.exact;
      out.B = *p.boundary.exact;
      ++out.points;
    }
  }
  out.fluid_terms = evaluator.counters().fluid_discrete;
  out.boundary_terms = evaluator.counters().boundary_discrete;
  return out;
}

}  // namespace

MapResult run_map() {
  return map_of(Scene{});
}

MapResult run_map_polygon(MapWall wall) {
  if (wall == MapWall::plane_as_polygon) {
    EvaluatorOptions options;
    options.plane_as_polygon = true;
    return map_of(Scene{}, options);
  }
  Scene scene;
  scene.wall = PolygonSpec{{Vec2(0, 4), Vec2(0, 0), Vec2(4, 0)}};
  scene.probes = PointProbes{{Vec3::Zero()}};
  return map_of(scene);
}

namespace {
/// The disorder workload's scene before its R/dx and sigma: E_dx at 11 probes d/R = 0 ... 1,
/// 200 realizations, seed 12345 (the NumPy reference's).
Scene disorder_scene() {
  Scene scene;
  scene.outputs = OutputSet{false, true, false, false, false};
  NormalProbes probes{{}};
  for (int j = 0; j <= 10; ++j) probes.d_over_R.push_back(j / 10.0);
  scene.probes = probes;
  scene.particles.disorder.realizations = 200;
  scene.particles.disorder.seed = 12345;
  return scene;
}
}  // namespace

std::vector<DisorderRow> run_disorder() {
  Evaluator evaluator;
  std::vector<DisorderRow> rows;
  Scene scene = disorder_scene();
  for (const Scalar u : {2.0, 3.0, 4.0, 6.0, 8.0}) {
    for (const Scalar sigma : {0.01, 0.02, 0.05}) {
      scene.particles.R_over_dx = u;
      scene.particles.disorder.sigma = sigma;
      DisorderRow row{u, sigma, 0, 0};
      Scalar std_sum = 0;
      const auto result = evaluator.evaluate(scene);
      for (const auto& p : result.probes) {
        // E_dx is relative; the reference averages the absolute error |eps_dx . n|.
        const Scalar scale = std::abs(*p.fluid.exact);
        row.mean_abs_error += p.E_dx->stats->mean * scale;
        std_sum += p.E_dx->stats->std * scale;
      }
      const auto probe_count = static_cast<Scalar>(result.probes.size());
      row.mean_abs_error /= probe_count;
      row.standard_error = std_sum / probe_count / std::sqrt(200.0);
      rows.push_back(row);
    }
  }
  return rows;
}

namespace {

/// The best of 5 of sum(fluid_seconds) / sum(particles x realizations) over the probes: each
/// evaluation a fresh one (evaluate reuses nothing), so every sum is computed and timed.
Scalar seconds_per_interaction(const Scene& scene) {
  Scalar best = 0;
  for (int run = 0; run < 5; ++run) {
    Scalar seconds = 0, interactions = 0;
    for (const ProbeResult& p : evaluate(scene).probes) {
      seconds += p.cost.fluid_seconds;
      interactions += static_cast<Scalar>(p.cost.particles) * p.cost.realizations;
    }
    const Scalar v = seconds / interactions;
    best = run == 0 ? v : std::min(best, v);
  }
  return best;
}

}  // namespace

DisorderCost run_disorder_cost() {
  Scene scene;
  scene.outputs = OutputSet{false, true, false, false, false};
  scene.probes = NormalProbes{{0.0, 0.5}};
  Scene disordered = scene;
  disordered.particles.R_over_dx = 75;
  disordered.particles.disorder.sigma = 0.02;
  disordered.particles.disorder.realizations = 200;
  disordered.particles.disorder.seed = 1;
  scene.particles.R_over_dx = 2048;
  return {seconds_per_interaction(disordered), seconds_per_interaction(scene)};
}

std::vector<HighresProbe> run_highres() {
  Scene scene;
  scene.particles.R_over_dx = 2048;
  scene.probes = NormalProbes{{0.0, 0.5}};
  scene.outputs = OutputSet{true, false, false, false, false};
  std::vector<HighresProbe> out;
  for (const auto& p : evaluate(scene).probes)
    out.push_back({p.d_over_R, *p.fluid.discrete, *p.fluid.exact,
                   *p.fluid.discrete - *p.fluid.exact, static_cast<long long>(p.cost.particles)});
  return out;
}

Plane3dResult run_plane3d(int threads, int probes) {
  Scene scene;
  scene.dimension = 3;
  scene.particles.R_over_dx = 128;
  NormalProbes normal{{}};
  for (int j = 0; j < probes; ++j) normal.d_over_R.push_back(j / 10.0);
  scene.probes = normal;
  scene.outputs = OutputSet{true, true, false, false, false};
  EvaluatorOptions options;
  options.reuse_terms = false;
  options.threads = threads;
  const ProbeResult p = Evaluator(options).evaluate(scene).probes.front();
  return {*p.fluid.discrete, *p.fluid.exact, *p.E_dx->value,
          static_cast<long long>(p.cost.particles)};
}

Edge3dResult run_edge3d(Edge3dProbe probe) {
  constexpr Scalar kSide = 6.0, kPhase = 0.3;
  const Vec3 k(0.7, 0.4, 0.5), face_centre(0.0, 3.0, 3.0);
  Scene scene;
  scene.dimension = 3;
  scene.particles.R_over_dx = 32;
  scene.particles.offset = Vec3(0.5, 0.5, 0.5);
  scene.faces.R_over_dl = 32;
  if (probe == Edge3dProbe::plane) {
    // The face centre's neighbourhood seen from the plane's frame: 3R is 96 spacings, so the
    // lattice about the probe is the same, and the field's phase takes up the translation.
    scene.quantity = Gradient{SineField{1.0, k, kPhase + k.dot(face_centre)}};
    scene.probes = NormalProbes{{0.0}};
  } else {
    scene.wall = box_mesh(Vec3::Zero(), Vec3::Constant(kSide), FluidSide::inside);
    scene.quantity = Gradient{SineField{1.0, k, kPhase}};
    const Vec3 at = probe == Edge3dProbe::face   ? face_centre
                    : probe == Edge3dProbe::edge ? Vec3(0.0, 0.0, 3.0)
                                                 : Vec3::Zero();
    scene.probes = PointProbes{{at}};
  }
  EvaluatorOptions options;
  options.reuse_terms = false;
  const ProbeResult p = Evaluator(options).evaluate(scene).probes.front();
  return {*p.fluid.exact,
          *p.boundary.exact,
          *p.fluid.discrete,
          *p.E_dx->value,
          *p.E_dl->value,
          static_cast<long long>(p.cost.particles),
          static_cast<long long>(p.cost.faces),
          p.cost.fluid_seconds,
          p.cost.boundary_seconds};
}

DisorderSweepResult run_disorder_sweep(int threads) {
  std::vector<Scene> scenes;
  Scene scene = disorder_scene();
  for (const Scalar u : {16.0, 14.0, 12.0, 10.0, 8.0}) {
    for (const Scalar sigma : {0.01, 0.02, 0.05}) {
      scene.particles.R_over_dx = u;
      scene.particles.disorder.sigma = sigma;
      scenes.push_back(scene);
    }
  }
  // As `sphbim sweep --threads` runs: claims in point order, the work concurrent.
  Evaluator evaluator;
  const std::vector<SceneResult> results = evaluator.evaluate_all(scenes, threads);
  DisorderSweepResult out;
  for (const SceneResult& r : results)
    for (const ProbeResult& p : r.probes) out.checksum += p.E_dx->stats->mean;
  out.fluid_terms = evaluator.counters().fluid_discrete;
  return out;
}

}  // namespace sphbim::bench
