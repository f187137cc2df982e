#include "sphbim/verification/orders.hpp"

#include <charconv>
#include <cmath>

namespace sphbim::verification {
namespace {

std::string fixed3(double x) {
  char buffer[64];
  const auto [end, error] =
      std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed, 3);
  return error == std::errc{} ? std::string(buffer, end) : std::string("(unprintable)");
}

}  // namespace

Orders observed_orders(const std::vector<double>& n, const std::vector<double>& e) {
  Orders o;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const auto m = static_cast<double>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(std::abs(e[i]));
    sx += x, sy += y, sxx += x * x, sxy += x * y;
    if (i > 0) o.local.push_back(-std::log(std::abs(e[i] / e[i - 1])) / std::log(n[i] / n[i - 1]));
  }
  o.fitted = -(m * sxy - sx * sy) / (m * sxx - sx * sx);
  return o;
}

std::string to_string(const Orders& orders) {
  std::string text = "fitted ";
  text.append(fixed3(orders.fitted)).append(" (local");
  for (const double l : orders.local) text.append(" ").append(fixed3(l));
  return text.append(")");
}

}  // namespace sphbim::verification
