#pragma once
// A sweep's results as the report reads them: flat rows, one per (point, probe), with the
// axis keys and the result columns of io::result_columns(), grouped by point. Every source
// (the JSON or CSV of `sphbim sweep`, a SQLite database of the service) becomes this.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/json_input.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::report {

using Json = io::Json;

/// A value the results left out (an output not asked for, an empty CSV cell).
inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

/// One probe of one point: the result columns the report uses (kMissing when absent).
struct Row {
  std::size_t point = 0;  ///< position in SweepRows::points
  double d_over_R = kMissing;
  double position_x = kMissing, position_y = kMissing;
  double fluid_exact = kMissing, fluid_discrete = kMissing;
  double boundary_exact = kMissing, boundary_discrete = kMissing;
  double E_dx = kMissing, E_dl = kMissing;
  double E_discr = kMissing;      ///< signed; the mean over realizations with disorder
  double E_discr_rms = kMissing;  ///< RMS over realizations (disorder only)
  double particles = kMissing;    ///< inside the support, mean over realizations
  double runs = kMissing;         ///< loops of the fluid sum (files before engine 0.2: missing)
  double faces = kMissing;
  double realizations = 1;
  double fluid_seconds = kMissing;  ///< all realizations; minimum over timing repetitions
  double boundary_seconds = kMissing;
};

/// A point of the sweep: its parameters and the discretization they give.
struct Point {
  std::int64_t index = 0;  ///< the sweep's point index
  Json parameters = Json::object();
  double R_over_dx = kMissing;
  double R_over_dl = kMissing;
};

struct SweepRows {
  std::string source;  ///< where the rows came from, for the report's header
  std::string engine_version;
  std::vector<std::string> axis_keys;
  Json base_scene = Json::object();  ///< the spec's base scene JSON
  bool base_scene_known = false;     ///< false for a CSV, which does not carry the spec
  std::int64_t total_points = 0;     ///< points of the sweep, done or not
  std::vector<Point> points;         ///< points with results, in index order
  std::vector<Row> rows;             ///< grouped by point, in point order
};

/// Appends one point and its flat rows (io::flatten_result of its result). R/dx and R/dl
/// come from the parameters when they are axes, else from `scene` (the point's scene JSON,
/// null if unknown), else from the base scene.
void add_point(SweepRows& sweep, std::int64_t index, const Json& parameters,
               const std::vector<Json>& flat_rows, const Json& scene = nullptr);

/// The result columns a Row holds, by their io::result_columns() name.
struct RowColumn {
  const char* name;
  double Row::*member;
};
const std::vector<RowColumn>& row_columns();

/// A row from a flat JSON row (the columns of io::result_columns()); `point` is set by the
/// caller. Null or absent values stay kMissing.
Row row_from_flat(const Json& flat_row);

/// The base scene of `sweep` as an engine Scene (the default scene when it is not known).
Scene base_scene(const SweepRows& sweep);

}  // namespace sphbim::report
