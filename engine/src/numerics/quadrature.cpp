#include "numerics/quadrature.hpp"

namespace sphbim {

GaussRule gauss_legendre(int k) {
  if (k < 1) throw std::invalid_argument("gauss_legendre: k must be at least 1");
  GaussRule rule;
  rule.nodes.resize(k);
  rule.weights.resize(k);
  for (int i = 0; i < (k + 1) / 2; ++i) {
    // Tricomi's initial guess, then Newton on P_k; converges in a few steps for any k.
    Scalar x = std::cos(kPi * (i + 0.75) / (k + 0.5));
    Scalar dp = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      Scalar p0 = 1, p1 = x;
      for (int n = 2; n <= k; ++n) {
        const Scalar p2 = ((2.0 * n - 1.0) * x * p1 - (n - 1.0) * p0) / n;
        p0 = p1;
        p1 = p2;
      }
      const Scalar pk = k == 1 ? x : p1;
      const Scalar pkm1 = k == 1 ? 1.0 : p0;
      dp = k * (x * pk - pkm1) / (x * x - 1.0);
      const Scalar step = pk / dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    // Recompute P'_k at the converged node for the weight.
    Scalar p0 = 1, p1 = x;
    for (int n = 2; n <= k; ++n) {
      const Scalar p2 = ((2.0 * n - 1.0) * x * p1 - (n - 1.0) * p0) / n;
      p0 = p1;
      p1 = p2;
    }
    dp = k == 1 ? 1.0 : k * (x * p1 - p0) / (x * x - 1.0);
    const Scalar w = 2.0 / ((1.0 - x * x) * dp * dp);
    rule.nodes[i] = -x;
    rule.nodes[k - 1 - i] = x;
    rule.weights[i] = rule.weights[k - 1 - i] = w;
  }
  if (k % 2 == 1) rule.nodes[k / 2] = 0.0;
  return rule;
}

}  // namespace sphbim
