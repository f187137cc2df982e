#pragma once
// Reading a result as the checks do: one helper for every error value, so that an error the
// scene did not ask for, or one that is undefined, is never read as a number.

#include <optional>

#include "sphbim/result.hpp"

namespace sphbim::verification {

/// The value of an error: one realization's, or the mean over several (as the result tables
/// give it); NaN where there is none (the outputs did not ask for it, or its reference is zero
/// within its estimate): every ordered comparison with it fails.
Scalar error_value(const std::optional<ErrorValue>& error);

}  // namespace sphbim::verification
