#pragma once
// The discrete terms of the SPH-BIM gradient for the planar wall, before division by gamma:
//   fluid:    sum_j  c(phi_j, phi_i) grad_i W_ij dx^n        (grad_i W_ij = W'(r)/r (x_i - x_j))
//   boundary: sum_s  c(phi_s, phi_i) W_is n_s w_s            (n_s = -e_x, out of the fluid)
// with c the operator's combination, n = 2 or 3 (w_s = dl or dl^2 times the Gauss weights).
// Components along e_x. The dimension is the kernel's.

#include <cstdint>
#include <vector>

#include "lattice.hpp"
#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

struct DiscreteSample {
  Scalar value = 0;         ///< component along e_x, not yet divided by gamma
  std::int64_t points = 0;  ///< particles or face quadrature points inside the support
};

struct FaceGeometry {
  Scalar dl = 1;
  Scalar offset = 0;
  int points_per_face = 1;  ///< per direction: k x k points on a square face in 3D
  int dimension = 2;
};

/// Ordered lattice, one probe at (d, 0) (or (d, 0, 0)) of the probe frame (the field is
/// evaluated there too). In 3D nothing is stored: the sites are visited line by line.
DiscreteSample fluid_sum_ordered(const Kernel& kernel, const Field& field, Operator op,
                                 const LatticeGeometry& lattice, Scalar d);

/// Disordered lattice: for every realization r, every probe p: out[r * probes + p].
/// `cloud` is scratch storage reused across calls.
void fluid_sums_disordered(const Kernel& kernel, const Field& field, Operator op,
                           const LatticeGeometry& lattice, const std::vector<Scalar>& d,
                           DisorderDraw draw, int realizations, ParticleCloud& cloud,
                           std::vector<DiscreteSample>& out, std::int64_t& particles_generated);

DiscreteSample boundary_sum(const Kernel& kernel, const Field& field, Operator op,
                            const FaceGeometry& faces, Scalar d);

}  // namespace sphbim::detail
