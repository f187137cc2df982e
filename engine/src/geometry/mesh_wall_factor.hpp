#pragma once
// The wall renormalisation factor of a closed triangle mesh in 3D, and its gradient:
//
//   gamma(x) = integral over the fluid of W(|y - x|) dy,   grad gamma = - sum_T n_T int_T W dS
//
// (n_T the unit normal out of the fluid) for a Wendland kernel of support radius 1. By the
// divergence theorem with F(y) = (y - x) f(r), f(r) = r^-3 int_0^r s^2 W(s) ds (div F = W,
// f = 1/(4 pi r^3) beyond the support), the fluid inside the mesh gives
//
//   gamma_in(x) = sum_T h_T int_T f(|y - x|) dS,   h_T = (a_T - x) . n_T,
//
// n_T = (b - a) x (c - a) / |...| pointing out of the enclosed volume. A triangle at distance
// >= 1 contributes its solid angle / 4 pi (solid_angle.hpp); a nearer one is integrated in
// polar coordinates about the foot of x in its plane: the radial integral is closed (a
// polynomial's divided difference, exact by Gauss-Legendre), and so is the remaining one along
// each edge beyond the support sphere (two angles); inside it the edge integral is adaptive
// Gauss-Kronrod in u = asinh(s / q) (q the distance from x to the edge's line, so an edge
// through or near x costs no more than one far away). f is bounded at r = 0, so nothing is
// singular on a face, an edge or a vertex: gamma is continuous there (1/2, alpha / 2 pi, the
// solid angle's share).
//
// When every near triangle's plane is at least 1/2 from x, gamma is instead formed as the
// (integer) winding number minus the kernel's tail beyond the mesh, so 1 - gamma keeps its
// relative accuracy as x moves to the support's edge. The fluid outside the mesh has
// gamma_out = 1 - gamma_in and grad_out = -grad_in.

#include <array>
#include <span>

#include "sphbim/kernel.hpp"

namespace sphbim::detail {

struct MeshWallFactor {
  Scalar gamma = 1;
  Scalar one_minus_gamma = 0;      ///< accurate in relative terms when gamma is near 1
  Vec3 grad_gamma = Vec3::Zero();  ///< in 1/length (support radius 1)
  Scalar error_estimate = 0;       ///< bound on |gamma - exact| (quadrature plus round-off)
  Scalar grad_error_estimate = 0;  ///< bound on each component of grad gamma's error
};

/// gamma, 1 - gamma and grad gamma at x for the closed, outward-oriented mesh (vertices,
/// triangles: indices counter-clockwise seen from outside). `unit_kernel` must have support
/// radius 1 and dimension 3 (std::invalid_argument otherwise, or for an index out of range);
/// zero-area triangles contribute nothing. Throws NumericalError if a quadrature fails.
MeshWallFactor mesh_wall_factor(const Kernel& unit_kernel, std::span<const Vec3> vertices,
                                std::span<const std::array<int, 3>> triangles, bool fluid_inside,
                                const Vec3& x);

}  // namespace sphbim::detail
