#pragma once
// The continuous references at a probe x, on the section its wall gives (the one polar
// integrator, polar_integrator.hpp), in units of R with the field scaled to them (a term is its
// value here divided by R), not divided by gamma:
//   fluid:    int_{fluid, |y - x| < 1} c(phi(y), phi_i) grad_x W(|x - y|) dy
//   boundary: int_{wall, |y - x| < 1}  c(phi(y), phi_i) W(|x - y|) n_out(y) dS
//   smoothed: int_{fluid, |y - x| < 1} W(|x - y|) grad phi(y) dy          (for E_smooth)
// In 3D the plane's section is the meridian half plane of the normal through the probe: the
// mean of phi about that normal, and of phi cos psi and phi sin psi for the transverse
// components, are in closed form for every field, so each 3D integral is one over the
// meridian plane with the weight pi |s|.

#include <optional>
#include <span>

#include "geometry/wall_geometry.hpp"
#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

/// The requested references for the probe x (the section's, in 3D (d, 0, 0)). `gamma` gives
/// an affine field's smoothed gradient in closed form (grad phi gamma).
ReferenceSet references(const Section& section, const Kernel& unit_kernel, const Field& unit_field,
                        Operator op, const Vec3& x, ReferenceRequest request, Scalar gamma);

/// references() of each field into out[c]: WallGeometry::references of the walls that give a
/// section (the plane, a polygon).
void references_on_section(const Section& section, const Kernel& unit_kernel,
                           std::span<const Field> unit_fields, Operator op, const Vec3& x,
                           ReferenceRequest request, Scalar gamma, std::span<ReferenceSet> out);
/// gamma by the polar quadrature and grad gamma = -int_wall W n_out dS, for any kernel (the
/// geometries use their closed forms where they exist).
WallFactorAt wall_factor_by_quadrature(const Kernel& unit_kernel, const Section& section);

/// The field phi(R y) of the scene's field phi: its parameters in units of R.
Field field_in_units_of(const Field& field, Scalar R);
/// The field phi(y + t): the same family, its parameters moved (exact but for rounding).
Field field_translated(const Field& field, const Vec3& t);

}  // namespace sphbim::detail
