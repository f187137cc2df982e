#pragma once
// Independent references in one dimension, shared by the stability catalogue and the engine
// tests. They share no numerical code with the engine: their own Gauss-Legendre rule (Newton on
// P_k in long double), their own kernel formulas (typed again from formulas.md) and their own
// substitutions. A reference that checks the engine is never computed by the engine.
//
// Lengths are absolute: a RefKernel carries its support radius R. S(s) is the kernel integrated
// over the line (2D) or the plane (3D) at distance |s| from its centre, |grad gamma| of a planar
// wall at distance |s|; every smoothed gradient of a field of x alone reduces to it.

#include <algorithm>
#include <vector>

#include "sphbim/kernel.hpp"

namespace sphbim::verification {

// ---------------------------------------------------------------------------------------------
// Gauss-Legendre rule

/// Nodes and weights on [-1, 1] of the k-point Gauss-Legendre rule: exact for every polynomial
/// of degree 2k - 1.
struct RefRule {
  std::vector<double> x, w;
};

/// The k-point rule (k >= 1), by Newton's iteration on P_k in long double; computed once per k.
const RefRule& ref_rule(int k);

/// The integral of f over [a, b] by the k-point rule, accumulated in long double.
template <class F>
double ref_integrate(const F& f, double a, double b, int k) {
  const RefRule& rule = ref_rule(k);
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  long double sum = 0;
  for (int i = 0; i < k; ++i) sum += static_cast<long double>(rule.w[i]) * f(c + h * rule.x[i]);
  return static_cast<double>(sum * h);
}

/// The integral of f over [breaks.front(), breaks.back()], k points on each panel between
/// successive breaks (ascending).
template <class F>
double ref_integrate_panels(const F& f, const std::vector<double>& breaks, int k) {
  long double total = 0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i)
    total += ref_integrate(f, breaks[i], breaks[i + 1], k);
  return static_cast<double>(total);
}

/// ref_integrate_panels with the nodes and the sum in long double, for f(long double): a node
/// rounded to double is off the rule's by an ulp, which a fast integrand (100 cos(100 x), of
/// slope 1e4) turns into noise of 1e-14 on an integral of 1e-5.
template <class F>
long double ref_integrate_panels_extended(const F& f, const std::vector<double>& breaks, int k) {
  const RefRule& rule = ref_rule(k);
  long double total = 0;
  for (std::size_t p = 0; p + 1 < breaks.size(); ++p) {
    const long double a = breaks[p], b = breaks[p + 1], c = 0.5L * (a + b), h = 0.5L * (b - a);
    long double sum = 0;
    for (int i = 0; i < k; ++i) sum += static_cast<long double>(rule.w[i]) * f(c + h * rule.x[i]);
    total += sum * h;
  }
  return total;
}

// ---------------------------------------------------------------------------------------------
// Kernels, typed again from formulas.md

struct RefKernel {
  KernelType type = KernelType::wendland_c2;
  double R = 1;
  int dim = 2;

  /// alpha_n: the normalisation of w in dimension n.
  double alpha() const;
  /// alpha_n / R^n
  double norm() const;
  /// w(u) in terms of the gap e = 1 - u, exact near the edge of the support.
  double w_gap(double e) const;
  /// w'(u) / u in terms of the gap.
  double dw_over_u_gap(double e) const;
  double W(double r) const { return norm() * w_gap(1 - r / R); }
  /// W'(r) / r, the factor of (x_i - x_j) in grad_i W_ij.
  double G(double r) const { return norm() / (R * R) * dw_over_u_gap(1 - r / R); }
};

// ---------------------------------------------------------------------------------------------
// Integrals of the kernel over a line or a plane

/// S(s): the integral of W over the line (2D) or the plane (3D) at distance |s| from the
/// kernel's centre, in 1/length; 0 for |s| >= R.
double plane_integral(const RefKernel& kernel, double s);

/// C_k(s): the integral of cos(k t) W(sqrt(s^2 + t^2)) dt along the line at distance |s| from
/// the kernel's centre (2D): what that line sees of cos(k y). C_0 = S.
double line_cosine_integral(const RefKernel& kernel, double k, double s);

// ---------------------------------------------------------------------------------------------
// The smoothed gradient of a field of x alone, wall x = 0, fluid x > 0, probe at (d, 0[, 0])

/// Breaks graded on a layer at x = 0: 0, first, 2 first, 4 first, ... below `end`.
std::vector<double> graded_breaks(double first, double end);
/// Breaks of ceil(end / width) equal panels on [0, end], each at most `width` long.
std::vector<double> uniform_breaks(double width, double end);

/// The panels of [0, d + R]: `breaks` inside it, 0, d + R, and d (where S(x - d) has its
/// |s|^4 log|s| in 2D and a kink in 3D) with panels graded towards it down to 2^-10 R.
std::vector<double> smoothing_panels(std::vector<double> breaks, double d, double R);

/// gamma <d phi/dx> = int_Omega W d phi/dx where d phi/dx = g(x) cos(k_y y) plus a part odd in
/// y (which the support's symmetry cancels): a field of x alone (k_y = 0, g = phi'), or in 2D
/// one like sin(x + y). The kernel integrated over each line (plane) x = const is C_{k_y}(x - d),
/// so it is int_0^{d+R} g(x) C_{k_y}(x - d) dx. g is called with a long double x (write it in
/// long double: a fast g is the integrand's delicate factor). `breaks` make each panel smooth
/// for g (a layer's grading, an oscillation's phase); 32 points each.
template <class Profile>
double smoothed_gradient_1d(const RefKernel& kernel, const Profile& g, double d,
                            std::vector<double> breaks = {}, double k_y = 0.0) {
  const auto f = [&](long double x) {
    const auto s = static_cast<double>(x - d);
    return g(x) * (k_y == 0.0 ? plane_integral(kernel, s) : line_cosine_integral(kernel, k_y, s));
  };
  const auto panels = smoothing_panels(std::move(breaks), d, kernel.R);
  return static_cast<double>(ref_integrate_panels_extended(f, panels, 32));
}

}  // namespace sphbim::verification
