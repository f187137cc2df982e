#include "sphbim/verification/orders.hpp"

#include <charconv>

namespace sphbim::verification {
namespace {

std::string fixed3(double x) {
  char buffer[64];
  const auto [end, error] =
      std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed, 3);
  return error == std::errc{} ? std::string(buffer, end) : std::string("(unprintable)");
}

}  // namespace

std::string to_string(const ObservedOrders& orders) {
  std::string text = "fitted ";
  text.append(fixed3(orders.fitted)).append(" (local");
  for (const double l : orders.local) text.append(" ").append(fixed3(l));
  return text.append(")");
}

}  // namespace sphbim::verification
