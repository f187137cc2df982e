#pragma once
// Reading a sweep's results into SweepRows, from every place they are kept:
//   .json  `sphbim sweep --out`: {"spec", "engine_version", "points": [{"index", "parameters",
//          "hash", "result"}]}
//   .csv   `sphbim sweep --out`: the axis keys, then io::result_columns(), one row per probe
//   .db    the service's SQLite schema (server/store/src/schema.cpp), or `sphbim sweep --out .db`,
//          read through the store (store::read_done_points)
// Bad input (a missing file, malformed content, an unknown sweep) throws io::InputError
// naming the file or the key.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "report/sweep_rows.hpp"

namespace sphbim::store {
class Store;
}

namespace sphbim::report {

/// Thrown when a database holds no sweep with the asked id (the service answers 404).
class SweepNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The results JSON document of `sphbim sweep --out FILE.json`.
SweepRows sweep_from_results_json(const Json& document, const std::string& source);

/// CSV text of `sphbim sweep --out FILE.csv` (RFC 4180). The columns that are not result
/// columns are the axis keys; consecutive rows with equal axis values form one point.
SweepRows sweep_from_csv(const std::string& text, const std::string& source);

/// The done points of sweep `sweep_id` of a service database, opened read-only (a running
/// server may keep writing). Without an id: the newest sweep. Throws SweepNotFound.
SweepRows sweep_from_database(const std::filesystem::path& db,
                              std::optional<std::int64_t> sweep_id = std::nullopt);

/// The done points of sweep `sweep_id` of the service's open store, read on one of its reader
/// connections. Throws SweepNotFound.
SweepRows sweep_from_store(store::Store& store, std::int64_t sweep_id);

/// By extension: .json, .csv or .db (also .sqlite, .sqlite3).
SweepRows load_sweep(const std::filesystem::path& file,
                     std::optional<std::int64_t> sweep_id = std::nullopt);

}  // namespace sphbim::report
