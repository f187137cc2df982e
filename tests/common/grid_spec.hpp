#pragma once
// The sweep spec the store and service suites compute for real: a product grid over R/dx and
// R/dl of n x n points of the engine.

#include <nlohmann/json.hpp>

namespace sphbim::test_support {

/// A product grid over R/dx and R/dl of n x n points of the real engine.
inline nlohmann::json grid_spec(int n, double start = 2.0, double stop = 5.0) {
  return {{"axes",
           {{{"key", "particles.R_over_dx"},
             {"linspace", {{"start", start}, {"stop", stop}, {"count", n}}}},
            {{"key", "faces.R_over_dl"},
             {"linspace", {{"start", start}, {"stop", stop}, {"count", n}}}}}}};
}

}  // namespace sphbim::test_support
