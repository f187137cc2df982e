#pragma once
// The boundary reference of a closed triangle mesh at a probe x, in units of R (support radius 1)
// with the field scaled to them, not divided by gamma (as references.hpp defines it):
//
//   B(x) = sum_T n_out,T int_{T, |y - x| < 1} c(phi(y), phi_i) W(|x - y|) dS
//
// with n_out,T the triangle's unit normal out of the fluid (the mesh's outward normal when the
// fluid is inside, its opposite when outside) and c the operator's combination.
//
// Each triangle is split, about the foot p of x in its plane, into the signed triangles p A B of
// its edges (the sign of p's side of the edge's line, so they add up to the triangle wherever p
// lies). Each p A B within the disc |y - p| < rho_c = sqrt(1 - h^2) (h the plane's distance) is
//   - a fan, where the edge lies inside the disc: y = p + t (E(s) - p), E(s) the edge's point at
//     s along it from the foot of p on its line, t in [0, 1], dS = t |d| dt ds (d the signed
//     distance of p from the line);
//   - a circular sector, where the edge is beyond the disc: polar (phi, rho) about p with
//     rho in [0, rho_c], phi = atan(s / |d|) over that part of the edge.
// In both the integrand is smooth (W is a polynomial in the gap 1 - r, and its kink at r = 0
// has the size h^3): each is nested adaptive Gauss-Kronrod (quadrature.hpp), the inner variable
// with panels at |h| (where r turns from h to rho) and the field's panels (polar_integrator.hpp).
// An edge whose line passes through p contributes d = 0 times a bounded integral, nothing: x on
// a face, an edge or a vertex needs no special case.
//
// The tolerance policy is the polar integrator's: a first pass measures the scale, the sum over
// the pieces of the integral of |c W|; every piece then gets a share of the absolute budget
// kReferenceTolerance times that scale (plus the floor that the rounding of phi_i in c sets).
// A piece's estimate is its outer rule's plus the outer length times the largest inner
// estimate (the outer weights are positive and sum to that length), so it bounds the
// propagated inner error; the estimates add over the pieces.

#include <array>
#include <span>

#include "numerics/references.hpp"

namespace sphbim::detail {

/// B at x for the closed mesh (vertices, triangles counter-clockwise seen from outside, in units
/// of R, as mesh_wall_factor takes them), the fluid inside or outside it, for the unit kernel
/// (support 1, dimension 3) and the field in units of R. The estimate bounds the max norm of the
/// error. Throws std::invalid_argument for another kernel or a vertex index out of range,
/// NumericalError when a piece does not reach its share of the budget. Zero-area triangles
/// contribute nothing.
ReferenceValue mesh_boundary_reference(const Kernel& unit_kernel, const Field& unit_field,
                                       Operator op, std::span<const Vec3> vertices,
                                       std::span<const std::array<int, 3>> triangles,
                                       bool fluid_inside, const Vec3& x);

}  // namespace sphbim::detail
