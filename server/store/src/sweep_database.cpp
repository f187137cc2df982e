#include "store/sweep_database.hpp"

#include <stdexcept>

#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"
#include "store/points.hpp"
#include "store/store.hpp"

namespace sphbim::store {

namespace {

constexpr std::size_t kBatch = 1000;

NewSweep new_sweep(const io::Json& spec_json, const std::vector<io::SweepPoint>& points,
                   const std::vector<std::string>& axis_keys, const Limits& limits) {
  NewSweep sweep;
  sweep.request = spec_json.dump();
  sweep.spec = spec_json.dump();
  sweep.axis_keys = axis_keys;
  sweep.engine_version = engine_version();
  sweep.points.reserve(points.size());
  for (const io::SweepPoint& p : points) sweep.points.push_back(canonical_point(p, limits));
  return sweep;
}

/// The axis keys in the spec's order; from the points' parameters if the spec does not parse.
std::vector<std::string> axis_keys_of(const io::Json& spec_json,
                                      const std::vector<io::SweepPoint>& points) {
  std::vector<std::string> keys;
  try {
    io::SweepLimits unlimited;
    unlimited.max_points = INT64_MAX;
    for (const io::SweepAxis& axis : io::sweep_from_json(spec_json, unlimited).axes) {
      keys.push_back(axis.key);
    }
    return keys;
  } catch (const io::InputError&) {
    keys.clear();
  }
  if (points.empty()) return keys;
  for (const auto& [key, value] : points.front().parameters.items()) keys.push_back(key);
  return keys;
}

/// The indices of a sweep's queued points, ascending.
std::vector<std::int64_t> queued_indices(Store& store, std::int64_t sweep_id) {
  std::vector<std::int64_t> indices;
  std::int64_t cursor = 0;
  for (;;) {
    const Page<PointRow> page = store.points(sweep_id, PointState::queued, cursor, 10000);
    for (const PointRow& row : page.rows) indices.push_back(row.index);
    if (!page.next_cursor) return indices;
    cursor = *page.next_cursor;
  }
}

}  // namespace

struct SweepDatabaseWriter::Pending {
  std::vector<DirectOutcome> outcomes;
};

SweepDatabaseWriter::SweepDatabaseWriter(const std::string& path, const io::Json& spec_json,
                                         const io::SweepSpec& spec, const Limits& limits)
    : store_(std::make_unique<Store>(path, StoreOptions{.exclusive = true})),
      pending_(std::make_unique<Pending>()) {
  if (resume(spec_json.dump())) return;
  std::vector<std::string> axis_keys;
  for (const io::SweepAxis& axis : spec.axes) axis_keys.push_back(axis.key);
  std::vector<io::SweepPoint> points = io::expand_points(spec);
  sweep_id_ = store_->create_sweep(new_sweep(spec_json, points, axis_keys, limits)).sweep_id;
  // Points whose result the file already held are stored done: only the queued ones remain.
  for (const io::SweepPoint& p : points) remaining_.push_back(p.index);
  if (store_->sweep(sweep_id_)->counts.queued != static_cast<std::int64_t>(points.size())) {
    remaining_ = queued_indices(*store_, sweep_id_);
  }
}

bool SweepDatabaseWriter::resume(const std::string& spec_text) {
  // 1. The newest sweep, if any.
  const Page<SweepStatus> newest = store_->sweeps(std::nullopt, std::nullopt, 1);
  if (newest.rows.empty()) return false;
  const SweepStatus& last = newest.rows.front();
  // 2. Another spec: refused while unfinished, else a new sweep beside it.
  const bool same = store_->spec(last.id) == spec_text && last.engine_version == engine_version();
  if (!same) {
    if (is_terminal(last.state)) return false;
    throw SpecMismatch("holds sweep " + std::to_string(last.id) + ", unfinished (" +
                       std::to_string(last.counts.queued + last.counts.running) + " of " +
                       std::to_string(last.total) +
                       " points left), of another spec or engine version: finish it with the "
                       "same spec, or write to another file");
  }
  // 3. This spec: points left running by a process that died go back to the queue.
  store_->recover();
  sweep_id_ = last.id;
  resumed_ = true;
  remaining_ = queued_indices(*store_, sweep_id_);
  return true;
}

SweepDatabaseWriter::~SweepDatabaseWriter() {
  try {
    finish();
  } catch (const std::exception&) {
    // Destructors do not throw; call finish() to see the error.
  }
}

void SweepDatabaseWriter::add(const io::SweepPoint& point, const Scene& scene,
                              const SceneResult& result) {
  double seconds = 0;
  for (const ProbeResult& probe : result.probes) {
    seconds += probe.cost.fluid_seconds + probe.cost.boundary_seconds;
  }
  add_json(point.index, io::stored_result_to_json(scene, result), seconds);
}

void SweepDatabaseWriter::add_json(std::int64_t index, const io::Json& result, double seconds) {
  if (auto where = find_non_finite(result)) {
    add_failure(index, "non-finite value in the result at " + *where);
    return;
  }
  add_text(index, result.dump(), seconds);
}

void SweepDatabaseWriter::add_text(std::int64_t index, std::string result, double seconds) {
  pending_->outcomes.push_back({index, std::move(result), {}, seconds, "cli"});
  flush_if_full();
}

void SweepDatabaseWriter::add_failure(std::int64_t index, const std::string& reason) {
  pending_->outcomes.push_back({index, std::nullopt, reason, 0, "cli"});
  flush_if_full();
}

void SweepDatabaseWriter::flush_if_full() {
  if (pending_->outcomes.size() >= kBatch) finish();
}

void SweepDatabaseWriter::finish() {
  if (pending_->outcomes.empty()) return;
  store_->record(sweep_id_, pending_->outcomes);
  pending_->outcomes.clear();
}

std::int64_t write_sweep_database(const std::string& path, const io::Json& spec_json,
                                  const std::vector<io::SweepPoint>& points,
                                  const std::vector<io::Json>& results) {
  if (results.size() != points.size()) {
    throw std::invalid_argument("write_sweep_database: one result per point expected");
  }
  Store store(path);
  const std::int64_t id =
      store.create_sweep(new_sweep(spec_json, points, axis_keys_of(spec_json, points), {}))
          .sweep_id;
  std::vector<DirectOutcome> outcomes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const io::Json& r = results[i];
    const std::int64_t index = points[i].index;
    if (r.is_null()) continue;
    if (r.is_object() && r.size() == 1 && r.contains("error")) {
      const io::Json& error = r.at("error");
      outcomes.push_back({index, std::nullopt,
                          error.is_string() ? error.get<std::string>() : error.dump(), 0, "cli"});
    } else if (auto where = find_non_finite(r)) {
      outcomes.push_back(
          {index, std::nullopt, "non-finite value in the result at " + *where, 0, "cli"});
    } else {
      outcomes.push_back({index, r.dump(), {}, 0, "cli"});
    }
    if (outcomes.size() >= kBatch) {
      store.record(id, outcomes);
      outcomes.clear();
    }
  }
  store.record(id, outcomes);
  return id;
}

}  // namespace sphbim::store
