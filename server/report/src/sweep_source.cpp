#include "report/sweep_source.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "io/result_table.hpp"
#include "store/store.hpp"

namespace sphbim::report {
namespace {

// --- JSON --------------------------------------------------------------------------------

Json parse_document(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw io::InputError(source, std::string("malformed JSON: ") + e.what());
  }
}

/// The spec's base scene, if the spec has one.
void take_spec(SweepRows& sweep, const Json& spec) {
  if (!spec.is_object()) return;
  const auto base = spec.find("base");
  sweep.base_scene = base != spec.end() && base->is_object() ? *base : Json::object();
  sweep.base_scene_known = true;
  if (const auto axes = spec.find("axes"); axes != spec.end() && axes->is_array()) {
    for (const Json& axis : *axes) {
      if (axis.is_object() && axis.contains("key") && axis["key"].is_string()) {
        sweep.axis_keys.push_back(axis["key"].get<std::string>());
      }
    }
  }
}

/// Adds one point from its parameters, its result (the JSON of io::result_to_json or of
/// io::stored_result_to_json) and its scene (null if unknown).
void add_result(SweepRows& sweep, std::int64_t index, const Json& parameters, const Json& result,
                const Json& scene) {
  // Every column the report reads, statistics included: they are null where a point has none.
  add_point(sweep, index, parameters, io::flatten_result(parameters, result, {.statistics = true}),
            scene);
}

/// ... a result of `sphbim sweep --out FILE.json`, which carries its scene.
void add_result(SweepRows& sweep, std::int64_t index, const Json& parameters, const Json& result) {
  const auto scene = result.find("scene");
  add_result(sweep, index, parameters, result, scene != result.end() ? *scene : Json(nullptr));
}

// --- CSV (RFC 4180) ------------------------------------------------------------------------

/// Reads one record from `text` at `pos` into `cells`; false at the end of the text.
bool next_record(const std::string& text, std::size_t& pos, std::vector<std::string>& cells) {
  if (pos >= text.size()) return false;
  cells.clear();
  std::string cell;
  bool quoted = false;
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (quoted) {
      if (c != '"') {
        cell += c;
      } else if (pos + 1 < text.size() && text[pos + 1] == '"') {
        cell += '"';  // a doubled quote inside a quoted field
        ++pos;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') ++pos;
      ++pos;
      break;
    } else {
      cell += c;
    }
  }
  cells.push_back(std::move(cell));
  return true;
}

/// A CSV cell as a number, or kMissing when it is empty or not a number.
double cell_number(const std::string& cell) {
  double value = kMissing;
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, value);
  return ec == std::errc() && ptr == end ? value : kMissing;
}

/// An axis cell as the JSON value it was written from (see io::csv_row).
Json cell_value(const std::string& cell) {
  if (cell.empty()) return nullptr;
  std::int64_t integer = 0;
  const char* end = cell.data() + cell.size();
  if (const auto [ptr, ec] = std::from_chars(cell.data(), end, integer);
      ec == std::errc() && ptr == end) {
    return integer;  // written from an integer (a double with an integral value reads back so)
  }
  if (const double number = cell_number(cell); !std::isnan(number)) return number;
  if (cell == "true" || cell == "false") return cell == "true";
  if (cell.front() == '[' || cell.front() == '{') {
    Json parsed = Json::parse(cell, nullptr, false);
    if (!parsed.is_discarded()) return parsed;
  }
  return cell;
}

struct CsvLayout {
  std::vector<std::size_t> axis_columns;
  std::vector<std::pair<std::size_t, double Row::*>> row_columns;
};

CsvLayout csv_layout(const std::vector<std::string>& header, SweepRows& sweep) {
  // Any column a result can have is not an axis (position_x, _y among them).
  const auto& results = io::result_columns({.statistics = true});
  std::unordered_map<std::string, double Row::*> members;
  for (const RowColumn& c : row_columns()) members.emplace(c.name, c.member);
  CsvLayout layout;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (std::find(results.begin(), results.end(), header[i]) == results.end()) {
      layout.axis_columns.push_back(i);
      sweep.axis_keys.push_back(header[i]);
    } else if (const auto m = members.find(header[i]); m != members.end()) {
      layout.row_columns.emplace_back(i, m->second);
    }
  }
  if (layout.row_columns.empty()) {
    throw io::InputError(sweep.source,
                         "no result columns in the CSV header (expected d_over_R, "
                         "E_discr, particles, ... as `sphbim sweep` writes them)");
  }
  return layout;
}

Json axis_parameters(const CsvLayout& layout, const SweepRows& sweep,
                     const std::vector<std::string>& cells) {
  Json parameters = Json::object();
  for (std::size_t a = 0; a < layout.axis_columns.size(); ++a) {
    parameters[sweep.axis_keys[a]] = cell_value(cells[layout.axis_columns[a]]);
  }
  return parameters;
}

// --- a sweep database, through the store ------------------------------------------------------

/// The rows of one sweep of a database. `read(on_sweep, on_point)` is a read of the store's:
/// on_sweep with the sweep's row, then on_point per done point; false if there is no such sweep.
template <class Read>
SweepRows sweep_from_store_reads(const std::string& file_name, std::optional<std::int64_t> sweep_id,
                                 Read&& read) {
  SweepRows sweep;
  const auto on_sweep = [&](const store::SweepRecord& s) {
    take_spec(sweep, Json::parse(s.spec, nullptr, false));
    sweep.engine_version = s.engine_version;
    sweep.total_points = s.total;
    sweep.source = file_name + ", sweep " + std::to_string(s.id);
  };
  const auto on_point = [&](const store::DonePoint& p) {
    // The stored result has no scene (io::stored_result_to_json): it is the point's row in
    // `scenes`.
    add_result(sweep, p.index, Json::parse(p.parameters, nullptr, false),
               Json::parse(p.result, nullptr, false), Json::parse(p.scene, nullptr, false));
  };
  if (!read(on_sweep, on_point)) {
    throw SweepNotFound(sweep_id ? "no sweep " + std::to_string(*sweep_id)
                                 : std::string("the database holds no sweep"));
  }
  return sweep;
}

}  // namespace

SweepRows sweep_from_results_json(const Json& document, const std::string& source) {
  if (!document.is_object() || !document.contains("points") || !document["points"].is_array()) {
    throw io::InputError(source,
                         "not a sweep results document (expected {\"spec\", "
                         "\"engine_version\", \"points\": [...]})");
  }
  SweepRows sweep;
  sweep.source = source;
  if (const auto spec = document.find("spec"); spec != document.end()) take_spec(sweep, *spec);
  if (const auto v = document.find("engine_version"); v != document.end() && v->is_string()) {
    sweep.engine_version = v->get<std::string>();
  }
  static const Json empty = Json::object();
  const auto member = [](const Json& p, const char* key) -> const Json& {
    const auto it = p.find(key);
    return it != p.end() ? *it : empty;
  };
  const Json& points = document["points"];
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Json& p = points[i];
    const auto index = p.value("index", static_cast<std::int64_t>(i));
    add_result(sweep, index, member(p, "parameters"), member(p, "result"));
  }
  sweep.total_points = static_cast<std::int64_t>(sweep.points.size());
  return sweep;
}

SweepRows sweep_from_csv(const std::string& text, const std::string& source) {
  SweepRows sweep;
  sweep.source = source;
  std::size_t pos = 0;
  std::vector<std::string> cells;
  if (!next_record(text, pos, cells)) throw io::InputError(source, "empty CSV file");
  const CsvLayout layout = csv_layout(cells, sweep);
  const std::size_t width = cells.size();
  std::vector<std::string> previous_axes;
  std::vector<std::string> axes;
  for (std::int64_t line = 2; next_record(text, pos, cells); ++line) {
    if (cells.size() == 1 && cells[0].empty()) continue;  // a trailing blank line
    if (cells.size() != width) {
      throw io::InputError(
          source + ":" + std::to_string(line),
          "expected " + std::to_string(width) + " fields, found " + std::to_string(cells.size()));
    }
    axes.clear();
    for (const std::size_t a : layout.axis_columns) axes.push_back(cells[a]);
    // 1. A new point starts where the axis values change.
    if (sweep.points.empty() || axes != previous_axes) {
      add_point(sweep, static_cast<std::int64_t>(sweep.points.size()),
                axis_parameters(layout, sweep, cells), {});
      previous_axes = axes;
    }
    // 2. The row's result columns.
    Row row;
    row.point = sweep.points.size() - 1;
    for (const auto& [column, member] : layout.row_columns)
      row.*member = cell_number(cells[column]);
    if (std::isnan(row.realizations)) row.realizations = 1;
    sweep.rows.push_back(row);
  }
  sweep.total_points = static_cast<std::int64_t>(sweep.points.size());
  return sweep;
}

SweepRows sweep_from_database(const std::filesystem::path& db_path,
                              std::optional<std::int64_t> sweep_id) {
  if (!std::filesystem::exists(db_path)) {
    throw io::InputError(db_path.string(), "no such database file");
  }
  try {
    return sweep_from_store_reads(
        db_path.filename().string(), sweep_id, [&](const auto& on_sweep, const auto& on_point) {
          return store::read_done_points(db_path.string(), sweep_id, on_sweep, on_point);
        });
  } catch (const store::SqliteError& e) {
    if (e.cannot_open()) {
      throw io::InputError(db_path.string(), "cannot open the database: " + e.detail());
    }
    throw io::InputError("database", "not a sphbim sweep database (" + e.detail() + ")");
  }
}

SweepRows sweep_from_store(store::Store& store, std::int64_t sweep_id) {
  const std::string file_name = std::filesystem::path(store.path()).filename().string();
  return sweep_from_store_reads(file_name, sweep_id,
                                [&](const auto& on_sweep, const auto& on_point) {
                                  return store.read_done_points(sweep_id, on_sweep, on_point);
                                });
}

SweepRows load_sweep(const std::filesystem::path& file, std::optional<std::int64_t> sweep_id) {
  const std::string ext = file.extension().string();
  if (ext == ".db" || ext == ".sqlite" || ext == ".sqlite3") {
    return sweep_from_database(file, sweep_id);
  }
  if (ext != ".json" && ext != ".csv") {
    throw io::InputError(file.string(), "unsupported extension (expected .json, .csv or .db)");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::InputError(file.string(), "cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string source = file.filename().string();
  if (ext == ".csv") return sweep_from_csv(text.str(), source);
  return sweep_from_results_json(parse_document(text.str(), file.string()), source);
}

}  // namespace sphbim::report
