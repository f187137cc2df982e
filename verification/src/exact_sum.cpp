#include "sphbim/verification/exact_sum.hpp"

#include <cmath>
#include <utility>

namespace sphbim::verification {

void ExactSum::add(double x) {
  std::size_t kept = 0;
  for (double y : partials_) {
    if (std::abs(x) < std::abs(y)) std::swap(x, y);
    // Two-sum with |x| >= |y|: hi + lo is x + y exactly.
    const double hi = x + y, lo = y - (hi - x);
    if (lo != 0.0) partials_[kept++] = lo;
    x = hi;
  }
  partials_.resize(kept);
  partials_.push_back(x);
}

double ExactSum::value() const {
  if (partials_.empty()) return 0.0;
  std::size_t n = partials_.size();
  double hi = partials_[--n], lo = 0.0;
  // From the largest partial down, until an addition is inexact: the rest cannot change the
  // rounding except at a tie.
  while (n > 0) {
    const double x = hi, y = partials_[--n];
    hi = x + y;
    lo = y - (hi - x);
    if (lo != 0.0) break;
  }
  // A tie broken by the partials below: round away from it when they push the same way as lo.
  if (n > 0 && ((lo < 0.0 && partials_[n - 1] < 0.0) || (lo > 0.0 && partials_[n - 1] > 0.0))) {
    const double y = 2.0 * lo, x = hi + y;
    if (y == x - hi) hi = x;
  }
  return hi;
}

}  // namespace sphbim::verification
