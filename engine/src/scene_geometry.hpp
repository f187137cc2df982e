#pragma once
// Typed scene values turned into the geometry the sums use. One place, so validate() and the
// evaluator never disagree on what a scene means.

#include <algorithm>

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

inline Kernel kernel_of(const Scene& s) {
  return make_kernel(s.kernel.type, s.kernel.R, s.dimension);
}

}  // namespace sphbim::detail
