#pragma once
// The fluid and smoothed references of a closed triangle mesh at a probe x, in units of R
// (support radius 1) with the field scaled to them, not divided by gamma (as references.hpp
// defines them):
//
//   F(x) = int_{fluid, |y - x| < 1} c(phi(y), phi_i) grad_x W(|x - y|) dy
//   S(x) = int_{fluid, |y - x| < 1} W(|x - y|) grad phi(y) dy
//
// By signed cones: the indicator of the enclosed volume is the sum over the triangles T of
// sign(h_T) times the cone from x over T up to T (h_T = (a_T - x) . n_T; a ray from x crosses
// the mesh outward where h > 0 and inward where h < 0). Every direction through the mesh
// carries the winding number w(x) of x, so with FULL the integral over the whole unit ball,
//
//   inside(x) = w(x) FULL - sum_T sign(h_T) int_{directions through T} int_{r_T}^{1} ... r^2 dr,
//
// r_T = |h_T| / cos theta the distance to T's plane along the direction, theta its angle from
// the foot's direction: only triangles that reach into the unit ball count, and of those only
// the part within the disc of radius rho_c = sqrt(1 - h^2) about the foot. That part is split
// as mesh_boundary_reference splits it: signed triangles of the foot and each edge, a fan where
// the edge is inside the disc (theta up to the edge, atan(|d| / (|h| cos phi)) at azimuth phi
// from the edge's normal) and a sector where it is beyond (theta up to acos |h|). Azimuth,
// polar angle and radius are nested adaptive Gauss-Kronrod (quadrature.hpp); the integrand is
// smooth in each. FULL is the same nesting over the whole sphere of directions. The fluid
// outside the mesh is FULL minus the inside.
//
// A probe on the wall (the plane of a triangle that holds it computes to h = 0 exactly) is
// taken as the limit from x - delta N, N the angle-weighted normal of the triangles about x
// (inside the mesh as delta -> 0, winding 1): such a triangle's cone shrinks to the cone from
// the virtual probe x - N over its tangent wedge at x (the whole plane, a half plane or the
// angle at a vertex), r from 0; by the signed decomposition about that probe's foot it is the
// fans of the wedge's rays and the half-ball over the wedge's directions. F and S are
// continuous in x, so the limit is their value there (for the fluid outside too: FULL minus
// the inside). An edge's distance from the foot is computed in the order of its vertices'
// indices, so the two triangles on it cancel exactly however near x it passes.
//
// Cones do not shrink with the distance from x to an edge: a rounding of the edge's line of
// eps times the mesh's size seen from dist away moves its cone's face by eps size / dist.
// Where the arithmetic is not exact (a mesh off the axes) a probe within about
// 1e4 eps size of an edge or vertex that is not in it loses digits accordingly.
//
// The cones reach behind the wall, where their parts cancel. An exponential layer that decays
// into the fluid grows there by up to e^(|k| R), beyond the digits of the cancellation, so it is
// integrated as its MirroredLayer (reference_terms.hpp) about the bound max_linear_over_fluid of
// its exponent over the fluid in the support: the same values in the fluid, none larger behind
// the wall. The mirror's kink is a break of the radial lines, and of the polar integrals where it
// meets a line's end.
//
// The tolerance policy is the polar integrator's and mesh_boundary_reference's: a first pass
// measures the scale, the sum over the pieces of the integral of |integrand|; every piece gets
// a share of kReferenceTolerance times that scale (plus the floor of its data's rounding). A
// level's estimate is its own rule's plus its length times the largest estimate of the level
// inside it, so it bounds the propagated error; the estimates add over the pieces.

#include <array>
#include <span>

#include "numerics/references.hpp"

namespace sphbim::detail {

/// F at x for the closed mesh (vertices, triangles counter-clockwise seen from outside, in
/// units of R), the fluid inside or outside it, for the unit kernel (support 1, dimension 3) and
/// the field in units of R. The estimate bounds the max norm of the error. Throws
/// std::invalid_argument for another kernel or a vertex index out of range, NumericalError when
/// a piece does not reach its share of the budget. Zero-area triangles contribute nothing.
ReferenceValue mesh_fluid_reference(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                                    std::span<const Vec3> vertices,
                                    std::span<const std::array<int, 3>> triangles,
                                    bool fluid_inside, const Vec3& x);

/// S at x, as mesh_fluid_reference takes its arguments.
ReferenceValue mesh_smoothed_reference(const Kernel& unit_kernel, const Field& unit_field,
                                       std::span<const Vec3> vertices,
                                       std::span<const std::array<int, 3>> triangles,
                                       bool fluid_inside, const Vec3& x);

}  // namespace sphbim::detail
