#pragma once
// The discrete terms of the SPH-BIM gradient, in units of R, before division by gamma:
//   fluid:    sum_j c(phi_j, phi_i) grad_i W_ij h^n          (grad_i W_ij = W'(r)/r (x_i - x_j))
//   boundary: sum_s c(phi_s, phi_i) W_is n_s w_s             (n_s out of the fluid)
// with c the operator's combination and n the dimension. Vectors of `dimension` components.
// The fluid sum is the same for every wall: one pair term, a loop for a run of the ordered
// lattice (its sites computed, its fixed coordinates hoisted) and one for a stretch of a
// disordered cloud (every coordinate loaded), each in SIMD lanes, the runs with Neumaier
// compensation.

#include <cstdint>
#include <vector>

#include "geometry/wall_geometry.hpp"
#include "numerics/disorder.hpp"
#include "pipeline/task_team.hpp"
#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

struct VectorSample {
  Vec3 value = Vec3::Zero();
  std::int64_t points = 0;  ///< particles or face points inside the support
  std::int64_t runs = 0;    ///< SIMD loops of a fluid sum: lattice runs or cloud blocks
};

/// Scratch of an ordered sum split over a team: the runs of the support, and each run's sum.
struct RunSplit {
  TaskTeam* team = nullptr;  ///< none, or one member: the runs streamed and summed in turn
  std::vector<SiteRun> runs;
  std::vector<Vec3> run_sums;
};

/// The ordered lattice: the sites strictly inside the fluid and the support of x, streamed
/// from the geometry run by run. With a team of several threads (split), the runs are first
/// collected, each run summed by some member into its own slot, and the slots added with
/// compensation in run order: each run's sum and the order of the compensated sum are those of
/// the streamed sum, so the bits are the same for every number of threads.
VectorSample fluid_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                       const WallGeometry& geometry, const Lattice& lattice, const Vec3& x,
                       RunSplit* split = nullptr);

/// A disordered realization: the cloud's particles of `stretches` (those within reach of x),
/// with field number `c` of the cloud (unit_field).
VectorSample fluid_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                       const Lattice& lattice, const ParticleCloud& cloud, std::size_t c,
                       const std::vector<Stretch>& stretches, const Vec3& x);

/// The face points strictly inside the support of x, as the geometry gives them.
VectorSample boundary_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                          const WallGeometry& geometry, const FaceLayout& faces, const Vec3& x);

}  // namespace sphbim::detail
