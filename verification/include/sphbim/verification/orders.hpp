#pragma once
// Observed orders as the catalogue prints them; the fit is the engine's (sphbim::observed_orders).

#include <string>

#include "sphbim/convergence.hpp"

namespace sphbim::verification {

/// "fitted 2.003 (local 1.998 2.007)".
std::string to_string(const ObservedOrders& orders);

}  // namespace sphbim::verification
