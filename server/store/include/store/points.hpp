#pragma once
// A sweep's points and outcomes as the store keeps them, for every writer of the database
// (the service's submissions and workers, the CLI's `sphbim sweep --out FILE.db`):
//   - a point is its canonical scene text and the hash of that text (its identity);
//   - a result holding a non-finite number is stored as a failure, never as a result.

#include <optional>
#include <string>
#include <vector>

#include "io/json_input.hpp"
#include "io/sweep_spec.hpp"
#include "sphbim/scene.hpp"
#include "store/store.hpp"

namespace sphbim::store {

/// The canonical scene text and hash of one expanded point (throws InputError for a bad one).
NewPoint canonical_point(const io::SweepPoint& point, const Limits& limits);

/// canonical_point of every point of the spec, in order; the texts of sweeps over number
/// keys are cut from the canonical base instead of parsing each point (io::PointTexts),
/// with the same text, hash and refusals.
std::vector<NewPoint> canonical_points(const io::SweepSpec& spec, const Limits& limits);

/// The path of the first non-finite number in `value` ("probes/0/errors/E_dx"), if any.
std::optional<std::string> find_non_finite(const io::Json& value);

}  // namespace sphbim::store
