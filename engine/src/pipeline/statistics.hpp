#pragma once
// Errors as the results report them: relative errors without NaN, and statistics over the
// realizations of the disorder.

#include <optional>
#include <vector>

#include "sphbim/result.hpp"

namespace sphbim::detail {

/// |exact - discrete| / |exact|; undefined (no value, never NaN) when the reference is zero
/// within its error estimate: at d = R, where the boundary term vanishes and E_dl has no finite
/// limit, or where a symmetry cancels it (an odd field on the wall).
std::optional<Scalar> relative_error(Scalar exact, Scalar exact_error, Scalar discrete);

/// A value for one sample, the statistics of several (undefined samples counted apart).
ErrorValue statistics(const std::vector<std::optional<Scalar>>& samples);

}  // namespace sphbim::detail
