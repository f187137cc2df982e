#include "io/result_table.hpp"

#include <array>
#include <cstdio>

namespace sphbim::io {
namespace {

constexpr std::array<const char*, 4> kErrors = {"E_dx", "E_dl", "E_discr", "E_smooth"};
/// The errors whose value changes from one realization of the disorder to the next.
constexpr std::array<const char*, 2> kRandomErrors = {"E_dx", "E_discr"};
/// Statistic keys of result_to_json and the column suffix each one fills.
constexpr std::array<std::pair<const char*, const char*>, 5> kStats = {
    {{"std", "_std"}, {"rms", "_rms"}, {"min", "_min"}, {"max", "_max"}, {"stderr", "_stderr"}}};

std::vector<std::string> make_columns(ResultShape shape) {
  std::vector<std::string> columns = {"d_over_R", "position_x", "position_y"};
  if (shape.three_d) columns.emplace_back("position_z");
  for (const char* c :
       {"gamma", "fluid_exact", "fluid_discrete", "boundary_exact", "boundary_discrete"})
    columns.emplace_back(c);
  for (const char* e : kErrors) columns.emplace_back(e);
  if (shape.statistics) {
    for (const char* e : kRandomErrors) {
      for (const auto& stat : kStats) columns.push_back(std::string(e) + stat.second);
    }
  }
  for (const char* c :
       {"particles", "runs", "faces", "fluid_seconds", "boundary_seconds", "realizations"}) {
    columns.emplace_back(c);
  }
  return columns;
}

/// j[key] or null, for results that left a part out.
Json member(const Json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? Json(nullptr) : *it;
}

void flatten_errors(const Json& errors, ResultShape shape, Json& row) {
  for (const char* e : kErrors) {
    const Json value = member(errors, e);
    // One realization: a number. Several: the mean in the main column, the rest beside it.
    row[e] = value.is_object() ? member(value, "mean") : value;
  }
  if (!shape.statistics) return;
  for (const char* e : kRandomErrors) {
    const Json value = member(errors, e);
    for (const auto& [stat, suffix] : kStats) row[std::string(e) + suffix] = member(value, stat);
  }
}

Json flatten_probe(const Json& parameters, const Json& probe, ResultShape shape) {
  Json row = parameters.is_object() ? parameters : Json::object();
  row["d_over_R"] = member(probe, "d_over_R");
  // A position has the scene's dimension: a 2D probe's z is 0 where a 3D sweep asks for it.
  const Json position = member(probe, "position");
  const bool located = position.is_array() && position.size() >= 2;
  row["position_x"] = located ? position[0] : Json(nullptr);
  row["position_y"] = located ? position[1] : Json(nullptr);
  if (shape.three_d)
    row["position_z"] = !located ? Json(nullptr) : position.size() >= 3 ? position[2] : Json(0.0);
  row["gamma"] = member(probe, "gamma");
  for (const char* term : {"fluid", "boundary"}) {
    const Json t = member(probe, term);
    row[std::string(term) + "_exact"] = member(t, "exact");
    row[std::string(term) + "_discrete"] = member(t, "discrete");
  }
  flatten_errors(member(probe, "errors"), shape, row);
  const Json cost = member(probe, "cost");
  for (const char* c :
       {"particles", "runs", "faces", "fluid_seconds", "boundary_seconds", "realizations"}) {
    row[c] = member(cost, c);
  }
  return row;
}

/// A field as CSV text: numbers at full precision (%.17g round-trips a double).
std::string cell_text(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_float()) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v.get<double>());
    return buffer;
  }
  return v.dump();  // arrays and objects (an axis over probes.d_over_R) as their JSON
}

/// RFC 4180: a field holding a comma, a quote or a line break is quoted, quotes doubled.
std::string quoted(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

const std::vector<std::string>& result_columns(ResultShape shape) {
  static const std::array<std::vector<std::string>, 4> shapes = {
      make_columns({.statistics = false, .three_d = false}),
      make_columns({.statistics = true, .three_d = false}),
      make_columns({.statistics = false, .three_d = true}),
      make_columns({.statistics = true, .three_d = true})};
  return shapes[(shape.statistics ? 1 : 0) + (shape.three_d ? 2 : 0)];
}

ResultShape result_shape(const Scene& scene) {
  const DisorderSpec& d = scene.particles.disorder;
  return {.statistics = d.sigma > 0 && d.realizations > 1, .three_d = scene.dimension == 3};
}

std::vector<Json> flatten_result(const Json& parameters, const Json& result, ResultShape shape) {
  std::vector<Json> rows;
  const Json probes = member(result, "probes");
  if (!probes.is_array()) return rows;
  for (const Json& probe : probes) rows.push_back(flatten_probe(parameters, probe, shape));
  return rows;
}

std::string csv_header(const std::vector<std::string>& columns) {
  std::string line;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    line += (i == 0 ? "" : ",") + quoted(columns[i]);
  }
  return line + "\n";
}

std::string csv_row(const std::vector<std::string>& columns, const Json& flat_row) {
  std::string line;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const auto it = flat_row.is_object() ? flat_row.find(columns[i]) : flat_row.end();
    line += (i == 0 ? "" : ",") + quoted(it == flat_row.end() ? "" : cell_text(*it));
  }
  return line + "\n";
}

}  // namespace sphbim::io
