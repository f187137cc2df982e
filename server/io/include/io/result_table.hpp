#pragma once
// Flat rows of results, one per (point, probe), for CSV and for tabular JSON. The columns are
// the sweep's axis keys, then the result columns of `result_columns(shape)`: those every
// result has, and the statistics only when the sweep's scenes draw several realizations.

#include <string>
#include <vector>

#include "io/json_input.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::io {

/// What a sweep's results hold beyond the columns every result has.
struct ResultShape {
  /// Some scene draws several realizations of a disordered lattice. E_dx and E_discr, the
  /// errors the disorder moves, then get their statistics beside the mean. E_dl and E_smooth
  /// do not depend on the particles: they are one number in every result.
  bool statistics = false;
  /// Some scene is 3D: its probes have a z coordinate, position_z beside position_y.
  bool three_d = false;
};

/// The result columns, in order: d_over_R, position_x, position_y (with `shape.three_d`
/// position_z), gamma, fluid_exact,
/// fluid_discrete, boundary_exact, boundary_discrete, E_dx, E_dl, E_discr, E_smooth (the mean
/// over realizations with disorder); with `shape.statistics` E_dx and E_discr's _std, _rms, _min,
/// _max, _stderr; then particles, runs, faces, fluid_seconds, boundary_seconds, realizations.
const std::vector<std::string>& result_columns(ResultShape shape);

/// The shape of one scene's result.
ResultShape result_shape(const Scene& scene);

/// One flat JSON object per probe of `result` (the output of result_to_json), each starting
/// with the point's parameters (axis key -> value), then exactly the columns of
/// result_columns(shape). Missing values are null.
std::vector<Json> flatten_result(const Json& parameters, const Json& result, ResultShape shape);

/// CSV with RFC 4180 quoting. `columns` gives the order; a null or absent value is empty.
/// Each returns one line ending in "\n"; numbers are written with %.17g (they round-trip).
std::string csv_header(const std::vector<std::string>& columns);
std::string csv_row(const std::vector<std::string>& columns, const Json& flat_row);

}  // namespace sphbim::io
