#pragma once
// Wall renormalisation gamma(x) = integral of W over the fluid inside the support, and its
// gradient, for the infinite planar wall x = 0 (fluid x > 0). delta = d/R.
//
// 2D Wendland C2 closed form (Leroy et al. 2014):
//   gamma = 1/2 + asin(delta)/pi
//           + [(22d - 60d^3 - 97d^5) sqrt(1-d^2) + (126d^5 + 15d^7) acosh(1/d)] / (6 pi)
// It cancels as delta -> 1 (1 - gamma ~ (1-delta)^5.5), so beyond delta = 0.75 and for the
// other kernels the tail 1 - gamma is integrated directly in a cancellation-free form.

#include "sphbim/kernel.hpp"

namespace sphbim {

struct WallFactor {
  Scalar gamma = 1;
  Scalar one_minus_gamma = 0;    ///< accurate in relative terms, also as delta -> 1
  Scalar grad_gamma_normal = 0;  ///< |grad gamma| (points into the fluid), in 1/length
};

/// gamma, 1 - gamma and |grad gamma| at distance d = delta R from a planar wall.
WallFactor plane_wall_factor(const Kernel& kernel, Scalar delta);

/// The paper's closed form (2D, Wendland C2) as written, for tests: it loses relative
/// accuracy of 1 - gamma near delta = 1.
Scalar gamma_plane_2d_c2_closed_form(Scalar delta);
/// R |grad gamma| closed form, 2D Wendland C2.
Scalar grad_gamma_plane_2d_c2_closed_form(Scalar delta);
/// 3D Wendland C2 polynomial.
Scalar gamma_plane_3d_c2_polynomial(Scalar delta);

}  // namespace sphbim
