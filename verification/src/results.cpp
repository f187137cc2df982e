#include "sphbim/verification/results.hpp"

#include <limits>

namespace sphbim::verification {

Scalar error_value(const std::optional<ErrorValue>& error) {
  if (error && error->value) return *error->value;
  if (error && error->stats) return error->stats->mean;
  return std::numeric_limits<Scalar>::quiet_NaN();
}

}  // namespace sphbim::verification
