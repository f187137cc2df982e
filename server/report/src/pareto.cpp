#include "report/pareto.hpp"

#include <algorithm>
#include <cmath>

namespace sphbim::report {
namespace {

bool usable(double cost, double error) {
  return std::isfinite(cost) && std::isfinite(error);
}

/// Positions of the usable points, by increasing cost, then error, then position.
std::vector<std::size_t> by_cost(const std::vector<double>& cost,
                                 const std::vector<double>& error) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < cost.size(); ++i) {
    if (usable(cost[i], error[i])) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (cost[a] != cost[b]) return cost[a] < cost[b];
    if (error[a] != error[b]) return error[a] < error[b];
    return a < b;
  });
  return order;
}

}  // namespace

std::vector<std::size_t> pareto_front(const std::vector<double>& cost,
                                      const std::vector<double>& error) {
  std::vector<std::size_t> front;
  // Scanning by cost, a point is on the front when it beats the error of every cheaper one.
  for (const std::size_t i : by_cost(cost, error)) {
    if (front.empty() || error[i] < error[front.back()]) front.push_back(i);
  }
  return front;
}

std::optional<std::size_t> cheapest_meeting(const std::vector<double>& cost,
                                            const std::vector<double>& error, double target) {
  for (const std::size_t i : by_cost(cost, error)) {
    if (error[i] <= target) return i;
  }
  return std::nullopt;
}

}  // namespace sphbim::report
