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
#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

struct VectorSample {
  Vec3 value = Vec3::Zero();
  std::int64_t points = 0;  ///< particles or face points inside the support
  std::int64_t runs = 0;    ///< SIMD loops of a fluid sum: lattice runs or cloud blocks
};

/// The ordered lattice: the sites strictly inside the fluid and the support of x, streamed
/// from the geometry run by run.
VectorSample fluid_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                       const WallGeometry& geometry, const Lattice& lattice, const Vec3& x);

/// A disordered realization: the cloud's particles of `stretches` (those within reach of x),
/// with field number `c` of the cloud (unit_field).
VectorSample fluid_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                       const Lattice& lattice, const ParticleCloud& cloud, std::size_t c,
                       const std::vector<Stretch>& stretches, const Vec3& x);

/// The face points strictly inside the support of x, as the geometry gives them.
VectorSample boundary_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                          const WallGeometry& geometry, const FaceLayout& faces, const Vec3& x);

}  // namespace sphbim::detail
