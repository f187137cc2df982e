#include "sphbim/table1.hpp"

#include <cmath>
#include <string>

#include "sphbim/evaluator.hpp"

namespace sphbim {
namespace {

/// |eps_dx . n| at the wall: the absolute particle-quadrature error (RMS over realizations).
Scalar particle_error(Evaluator& evaluator, Scene scene) {
  scene.outputs = OutputSet{false, true, false, false, false};
  const ProbeResult p = evaluator.evaluate(scene).probes.front();
  if (p.E_dx->stats) return p.E_dx->stats->rms * std::abs(*p.fluid.exact);
  return std::abs(*p.fluid.exact - *p.fluid.discrete);
}

/// |eps_dl . n| at the wall for faces of R/dl.
Scalar face_error(Evaluator& evaluator, Scene scene, Scalar R_over_dl) {
  scene.outputs = OutputSet{false, false, true, false, false};
  scene.faces.R_over_dl = R_over_dl;
  const ProbeResult p = evaluator.evaluate(scene).probes.front();
  return std::abs(*p.boundary.exact - *p.boundary.discrete);
}

}  // namespace

const std::vector<PaperTable1Entry>& paper_table1() {
  static const std::vector<PaperTable1Entry> table = {
      {2.0, 1.25, 1.6}, {2.5, 1.35, 1.85}, {3.0, 1.51, 2.0}, {3.5, 1.63, 2.14}, {4.0, 1.77, 2.26}};
  return table;
}

std::vector<Table1Row> solve_table1(const Scene& base, const std::vector<Scalar>& R_over_dx,
                                    const Table1Options& options) {
  if (!(options.scan_step > 0.0) || !(options.R_over_dl_max > options.R_over_dl_min) ||
      !(options.R_over_dl_min > 0.0))
    throw InvalidScene("table1", "the R/dl search interval must be positive and increasing");
  Scene scene = base;
  if (std::holds_alternative<PlaneWall>(base.wall)) {
    scene.probes = NormalProbes{{0.0}};
  } else if (const auto* points = std::get_if<PointProbes>(&base.probes);
             points != nullptr && !points->points.empty()) {
    scene.probes = PointProbes{{points->points.front()}};  // a wall has no one normal line
  }
  Evaluator evaluator;  // the wall references are computed once for every R/dx and R/dl
  std::vector<Table1Row> rows;
  for (const Scalar u : R_over_dx) {
    if (!std::isfinite(u) || !(u > 0.0))
      throw InvalidScene("R_over_dx", "must be positive and finite");
    scene.particles.R_over_dx = u;
    const Scalar target = particle_error(evaluator, scene);
    // f > 0 where the faces are the larger error. Scan upward to the first sign change:
    // |eps_dl| oscillates with R/dl, the first crossing is the coarsest sufficient faces.
    auto f = [&](Scalar v) { return face_error(evaluator, scene, v) - target; };
    Scalar lo = options.R_over_dl_min;
    if (!(f(lo) > 0.0))
      throw NumericalError(
          "table1: at R/dx = " + std::to_string(u) +
          " the faces are already as accurate as the particles at the smallest R/dl");
    Scalar hi = lo;
    while (f(hi) > 0.0) {
      lo = hi;
      hi += options.scan_step;
      if (hi > options.R_over_dl_max)
        throw NumericalError("table1: no crossing below R/dl = " +
                             std::to_string(options.R_over_dl_max));
    }
    while (hi - lo > options.tolerance) {  // bisection keeps f(lo) > 0 >= f(hi)
      const Scalar mid = 0.5 * (lo + hi);
      (f(mid) > 0.0 ? lo : hi) = mid;
    }
    const Scalar v = 0.5 * (lo + hi);
    rows.push_back(
        {u, v, u / v, target,
         scene.particles.disorder.sigma > 0.0 ? scene.particles.disorder.realizations : 1});
  }
  return rows;
}

}  // namespace sphbim
