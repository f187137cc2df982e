#include "sphbim/verification/references_1d.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace sphbim::verification {
namespace {

constexpr long double kPiLong = 3.141592653589793238462643383279502884L;

RefRule make_ref_rule(int k) {
  RefRule rule;
  for (int i = 0; i < k; ++i) {
    long double x = std::cos(kPiLong * (i + 0.75L) / (k + 0.5L));
    long double dp = 1;
    for (int it = 0; it < 100; ++it) {
      long double p0 = 1, p1 = x;
      for (int j = 2; j <= k; ++j) {
        const long double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      // p1 = P_k(x), p0 = P_{k-1}(x)
      dp = k * (x * p1 - p0) / (x * x - 1);
      const long double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-19L) break;
    }
    rule.x.push_back(static_cast<double>(x));
    rule.w.push_back(static_cast<double>(2 / ((1 - x * x) * dp * dp)));
  }
  return rule;
}

/// 2D, s = 0: twice the integral along the half line, one panel per radian of cos(k t).
double cosine_integral_through_centre(const RefKernel& kernel, double k) {
  const int panels = std::max(1, static_cast<int>(std::ceil(std::abs(k) * kernel.R)));
  const auto f = [&](long double t) { return std::cos(k * t) * kernel.W(static_cast<double>(t)); };
  const auto breaks = uniform_breaks(kernel.R / panels, kernel.R);
  return static_cast<double>(2 * ref_integrate_panels_extended(f, breaks, 32));
}

/// The breaks in xi of the line at distance s, t = s sinh(xi): at most one unit of xi apart
/// (the integrand grows like cosh(xi)^m) and one radian of cos(k t) apart.
std::vector<double> line_breaks(double k, double s, double L) {
  std::vector<double> breaks = uniform_breaks(1.0, std::asinh(L / s));
  const double radian = k == 0 ? L : 1 / std::abs(k);
  for (double t = radian; t < L; t += radian) breaks.push_back(std::asinh(t / s));
  std::sort(breaks.begin(), breaks.end());
  return breaks;
}

}  // namespace

const RefRule& ref_rule(int k) {
  static std::mutex mutex;
  static std::map<int, RefRule> rules;  // a node's address never changes: references stay valid
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = rules.find(k);
  if (it == rules.end()) it = rules.emplace(k, make_ref_rule(k)).first;
  return it->second;
}

double RefKernel::alpha() const {
  const double pi = static_cast<double>(kPiLong);
  switch (type) {
    case KernelType::wendland_c2:
      return dim == 2 ? 7.0 / pi : 21.0 / (2.0 * pi);
    case KernelType::wendland_c4:
      return dim == 2 ? 9.0 / pi : 495.0 / (32.0 * pi);
    case KernelType::wendland_c6:
      return dim == 2 ? 78.0 / (7.0 * pi) : 1365.0 / (64.0 * pi);
  }
  return 0;
}

double RefKernel::norm() const {
  return alpha() / std::pow(R, dim);
}

double RefKernel::w_gap(double e) const {
  if (e <= 0) return 0;
  const double u = 1 - e, e2 = e * e, e4 = e2 * e2;
  switch (type) {
    case KernelType::wendland_c2:
      return e4 * (1 + 4 * u);
    case KernelType::wendland_c4:
      return e4 * e2 * (1 + 6 * u + 35.0 / 3.0 * u * u);
    case KernelType::wendland_c6:
      return e4 * e4 * (1 + 8 * u + 25 * u * u + 32 * u * u * u);
  }
  return 0;
}

double RefKernel::dw_over_u_gap(double e) const {
  if (e <= 0) return 0;
  const double u = 1 - e, e2 = e * e;
  switch (type) {
    case KernelType::wendland_c2:
      return -20 * e2 * e;
    case KernelType::wendland_c4:
      return -56.0 / 3.0 * (1 + 5 * u) * e2 * e2 * e;
    case KernelType::wendland_c6:
      return -22 * (1 + 7 * u + 16 * u * u) * e2 * e2 * e2 * e;
  }
  return 0;
}

double line_cosine_integral(const RefKernel& kernel, double k, double s) {
  if (kernel.dim != 2) throw std::invalid_argument("line_cosine_integral: a 2D kernel");
  s = std::abs(s);
  const double R = kernel.R, delta = s / R;
  if (delta >= 1) return 0;
  if (delta == 0) return cosine_integral_through_centre(kernel, k);
  // t = s sinh(xi): W(sqrt(s^2 + t^2)) dt = W(s cosh(xi)) s cosh(xi) dxi is entire in xi, where
  // the integrand in t has branch points at t = +-i s (slow convergence for small s).
  const double L = R * std::sqrt((1 - delta) * (1 + delta));
  const auto f = [&](long double xi) {
    const long double sh = std::sinh(0.5L * xi);
    // 1 - delta cosh(xi), cancellation-free
    const auto e = static_cast<double>((1 - delta) - 2 * delta * sh * sh);
    return std::cos(k * s * std::sinh(xi)) * kernel.norm() * kernel.w_gap(e) * s * std::cosh(xi);
  };
  return static_cast<double>(2 * ref_integrate_panels_extended(f, line_breaks(k, s, L), 32));
}

double plane_integral(const RefKernel& kernel, double s) {
  if (kernel.dim == 2) return line_cosine_integral(kernel, 0.0, s);
  const double R = kernel.R, E = 1 - std::abs(s) / R;
  if (E <= 0) return 0;
  // 2 pi int_{|s|}^R W(r) r dr over the plane, in the gap e = 1 - r/R: a polynomial, which the
  // 16-point rule integrates exactly.
  const double pi = static_cast<double>(kPiLong);
  const auto f = [&](double e) { return 2 * pi * kernel.norm() * kernel.w_gap(e) * (1 - e); };
  return R * R * ref_integrate(f, 0.0, E, 16);
}

std::vector<double> graded_breaks(double first, double end) {
  std::vector<double> breaks = {0.0};
  for (double x = first; x < end; x *= 2) breaks.push_back(x);
  breaks.push_back(end);
  return breaks;
}

std::vector<double> uniform_breaks(double width, double end) {
  const int panels = std::max(1, static_cast<int>(std::ceil(end / width)));
  std::vector<double> breaks;
  for (int i = 0; i <= panels; ++i) breaks.push_back(end * i / panels);
  return breaks;
}

std::vector<double> smoothing_panels(std::vector<double> breaks, double d, double R) {
  const double end = d + R;
  breaks.insert(breaks.end(), {0.0, d, end});
  // Graded towards x = d from both sides: |s|^4 log|s| there (2D C2) costs a single panel's rule
  // 1e-14, a panel 2^-10 R wide makes it negligible and the others see it from afar.
  for (double h = R / 2; h >= R / 1024; h /= 2) breaks.insert(breaks.end(), {d - h, d + h});
  std::erase_if(breaks, [&](double x) { return !(x >= 0.0 && x <= end); });
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  return breaks;
}

}  // namespace sphbim::verification
