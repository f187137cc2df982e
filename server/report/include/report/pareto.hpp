#pragma once
// Error against cost: the Pareto front of a sweep's points and the cheapest point meeting a
// target error. A point is a (cost, error) pair; a missing value (NaN) takes no part.

#include <cstddef>
#include <optional>
#include <vector>

namespace sphbim::report {

/// Positions of the points no other point beats: none is at most as costly and strictly more
/// accurate, or strictly cheaper and as accurate. Of points equal in both, the first is kept.
/// Sorted by increasing cost (hence decreasing error). O(n log n).
std::vector<std::size_t> pareto_front(const std::vector<double>& cost,
                                      const std::vector<double>& error);

/// The cheapest point with error <= target (ties: the more accurate, then the first), or
/// nothing when no point meets the target.
std::optional<std::size_t> cheapest_meeting(const std::vector<double>& cost,
                                            const std::vector<double>& error, double target);

}  // namespace sphbim::report
