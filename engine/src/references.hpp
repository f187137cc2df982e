#pragma once
// Continuous references of the planar-wall scene at a probe (d, 0) (or (d, 0, 0) in 3D, where
// the integrals are reduced to the meridian plane by the closed-form mean of the field about
// the wall normal through the probe), not divided by gamma:
//   fluid:    int_Omega  c(phi(x'), phi_i) grad_x W(x - x') dx'
//   boundary: int_dOmega c(phi(x'), phi_i) W(x - x') n_out dGamma
//   smoothed: int_Omega  W(x - x') grad phi(x') dx'   (= fluid + boundary)
// by nested adaptive Gauss-Kronrod quadrature whose error estimate is checked: a reference
// that cannot reach its tolerance throws NumericalError instead of returning a guess.

#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

struct ReferenceValue {
  Scalar value = 0;           ///< component along e_x
  Scalar error_estimate = 0;  ///< absolute
};

/// Requested relative accuracy of the references (relative to the integral of |integrand|).
inline constexpr Scalar kReferenceTolerance = 1e-13;

ReferenceValue fluid_reference(const Kernel& kernel, const Field& field, Operator op, Scalar d);
ReferenceValue boundary_reference(const Kernel& kernel, const Field& field, Operator op, Scalar d);

/// int_Omega W(x - x') d phi/dx(x') dx' (gamma times the smoothed gradient, e_x component):
/// fluid + boundary by the divergence theorem, for every operator, but integrated directly,
/// so the smoothing error does not inherit the cancellation of two terms of size |phi| / R.
ReferenceValue smoothed_gradient_reference(const Kernel& kernel, const Field& field, Scalar d);

}  // namespace sphbim::detail
