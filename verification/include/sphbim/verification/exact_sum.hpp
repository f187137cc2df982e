#pragma once
// Shewchuk's exact summation (Python's math.fsum), the reference every compensated sum of the
// engine is measured against: the running sum is held exactly, as non-overlapping partials.

#include <vector>

namespace sphbim::verification {

/// The exact sum of finite doubles, correctly rounded on request.
class ExactSum {
 public:
  /// Adds x exactly: the partials, increasing in magnitude and non-overlapping, still sum to
  /// the exact total.
  void add(double x);
  /// The exact total rounded to the nearest double (ties to even, across partials).
  double value() const;

 private:
  std::vector<double> partials_;
};

}  // namespace sphbim::verification
