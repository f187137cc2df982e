#pragma once
// The stability catalogue: scenes at the edges of what the engine accepts (stiff and everyday
// fields at the wall, extreme ratios, long sums, probes at the wall and at the edge of the
// support, huge and tiny lengths; the 3D planar wall and the polygon walls in groups of their
// own), each with the behaviour it must show: a value within a tolerance, a bound, an observed
// order, or a refusal with a named reason. `sphbim stability` prints it case by case and the
// engine tests assert that every case passes.

#include <functional>
#include <string>
#include <vector>

#include "sphbim/types.hpp"

namespace sphbim::verification {

/// What a case expects.
enum class ExpectationKind { value, bound, order, refusal };

const char* to_string(ExpectationKind kind);

/// What running a case showed.
struct StabilityOutcome {
  bool passed = false;
  std::string observed;  ///< the measured numbers, or the exception and its message
};

struct StabilityCase {
  std::string name;   ///< snake_case, unique
  std::string group;  ///< "stiff", "ratios", "probes", "lengths", "round-off", "refusal", "3d",
                      ///< "walls", "walls3d"
  ExpectationKind kind = ExpectationKind::value;
  std::string expectation;  ///< in words, with its tolerance
  std::function<StabilityOutcome()> run;
};

struct StabilityResult {
  std::string name, group, expectation;
  ExpectationKind kind = ExpectationKind::value;
  StabilityOutcome outcome;
  Scalar seconds = 0;
};

/// Every case, in a fixed order.
const std::vector<StabilityCase>& stability_catalogue();

/// Runs one case; an unexpected exception is a failure whose observation names it.
StabilityResult run_stability_case(const StabilityCase& c);

/// Runs every case of the catalogue.
std::vector<StabilityResult> run_stability_catalogue();

}  // namespace sphbim::verification
