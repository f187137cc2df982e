#include "geometry/lattice.hpp"

#include <algorithm>

namespace sphbim::detail {

void merge_intervals(std::vector<std::int64_t>& intervals) {
  const std::size_t n = intervals.size() / 2;
  if (n < 2) return;
  // Insertion sort by the lower end, in place: a line meets few balls, and nothing allocates.
  for (std::size_t p = 1; p < n; ++p) {
    const std::int64_t lo = intervals[2 * p], hi = intervals[2 * p + 1];
    std::size_t q = p;
    for (; q > 0 && intervals[2 * q - 2] > lo; --q) {
      intervals[2 * q] = intervals[2 * q - 2];
      intervals[2 * q + 1] = intervals[2 * q - 1];
    }
    intervals[2 * q] = lo;
    intervals[2 * q + 1] = hi;
  }
  std::size_t merged = 0;
  for (std::size_t p = 1; p < n; ++p) {
    const std::int64_t lo = intervals[2 * p], hi = intervals[2 * p + 1];
    if (lo <= intervals[2 * merged + 1] + 1) {
      intervals[2 * merged + 1] = std::max(intervals[2 * merged + 1], hi);
    } else {
      ++merged;
      intervals[2 * merged] = lo;
      intervals[2 * merged + 1] = hi;
    }
  }
  intervals.resize(2 * (merged + 1));
}

void add_intersection(std::int64_t i, std::int64_t k, const std::vector<std::int64_t>& a,
                      const std::vector<std::int64_t>& b, std::vector<SiteRun>& out) {
  std::size_t p = 0, q = 0;
  while (p < a.size() && q < b.size()) {
    const std::int64_t lo = std::max(a[p], b[q]), hi = std::min(a[p + 1], b[q + 1]);
    if (lo <= hi) out.push_back({i, k, lo, hi - lo + 1});
    // The interval that ends first cannot meet any later one of the other list.
    if (a[p + 1] < b[q + 1]) {
      p += 2;
    } else {
      q += 2;
    }
  }
}

}  // namespace sphbim::detail
