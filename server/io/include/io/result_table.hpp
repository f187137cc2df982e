#pragma once
// Flat rows of results, one per (point, probe), for CSV and for tabular JSON. The columns are
// the sweep's axis keys, then the fixed result columns of `result_columns()`.

#include <string>
#include <vector>

#include "io/json_input.hpp"

namespace sphbim::io {

/// Fixed result columns, in order: d_over_R, position_x, position_y, gamma, fluid_exact,
/// fluid_discrete, boundary_exact, boundary_discrete, E_dx, E_dl, E_discr, E_smooth (the mean with
/// disorder), their _std, _rms, _min, _max, _stderr with disorder, particles, faces, fluid_seconds,
/// boundary_seconds, realizations.
const std::vector<std::string>& result_columns();

/// One flat JSON object per probe of `result` (the output of result_to_json), each starting
/// with the point's parameters (axis key -> value). Missing values are null.
std::vector<Json> flatten_result(const Json& parameters, const Json& result);

/// CSV with RFC 4180 quoting. `columns` gives the order; a null or absent value is empty.
/// Each returns one line ending in "\n"; numbers are written with %.17g (they round-trip).
std::string csv_header(const std::vector<std::string>& columns);
std::string csv_row(const std::vector<std::string>& columns, const Json& flat_row);

}  // namespace sphbim::io
