#pragma once
// Writes an in-process sweep (the CLI's `sphbim sweep --out FILE.db`) into a database of the
// service's schema, so that `sphbim-server --db FILE.db` serves it: its results, its points'
// states, and any point left uncomputed, which the server's workers then pick up.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/json_input.hpp"
#include "io/sweep_spec.hpp"
#include "sphbim/result.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::store {

class Store;

/// The file holds an unfinished sweep of another spec: writing this one beside it would mix
/// two runs' points in one resume.
class SpecMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Streams results into the file: the sweep and all its points are stored (queued) at
/// construction; each add() marks its point done (or failed); results are committed in
/// batches, and what is pending at finish() or destruction. A point whose hash already has
/// a result in the file is stored done at once, as the server would.
///
/// Resume: if the file's newest sweep has the same spec text (spec_json.dump()) and engine
/// version, that sweep is continued instead of a new one created: its points still queued (or
/// left running by a process that died) are remaining(), its done and failed points stay. A
/// newest sweep of another spec that is unfinished is refused (SpecMismatch); a finished one
/// gets one more sweep beside it.
class SweepDatabaseWriter {
 public:
  SweepDatabaseWriter(const std::string& path, const io::Json& spec_json, const io::SweepSpec& spec,
                      const Limits& limits = {});
  ~SweepDatabaseWriter();
  SweepDatabaseWriter(const SweepDatabaseWriter&) = delete;
  SweepDatabaseWriter& operator=(const SweepDatabaseWriter&) = delete;

  /// The shape of the CLI's SweepSink::add.
  void add(const io::SweepPoint& point, const Scene& scene, const SceneResult& result);
  /// A result JSON as io::result_to_json gives it; a non-finite number fails the point.
  void add_json(std::int64_t index, const io::Json& result, double seconds = 0);
  /// A result's text as add_json stores it, checked finite by the caller.
  void add_text(std::int64_t index, std::string result, double seconds = 0);
  void add_failure(std::int64_t index, const std::string& reason);
  /// Commits what is pending.
  void finish();

  std::int64_t sweep_id() const { return sweep_id_; }
  /// Whether an interrupted sweep of the file is being continued.
  bool resumed() const { return resumed_; }
  /// The indices still to compute, ascending: every point of a new sweep, the queued ones of
  /// a resumed one.
  const std::vector<std::int64_t>& remaining() const { return remaining_; }

 private:
  /// Continues the newest sweep if it is this spec's; false if there is none to continue.
  bool resume(const std::string& spec_text);
  void flush_if_full();

  std::unique_ptr<Store> store_;
  std::int64_t sweep_id_ = 0;
  bool resumed_ = false;
  std::vector<std::int64_t> remaining_;
  struct Pending;
  std::unique_ptr<Pending> pending_;
};

/// Everything at once: `results[i]` belongs to `points[i]` and is the object io::result_to_json
/// gave, or {"error": "reason"} for a failed point, or null for a point not computed (left
/// queued). `spec_json` is the spec as the user wrote it. Returns the new sweep's id; the file
/// is created if missing, and an existing file of this schema gets one more sweep.
std::int64_t write_sweep_database(const std::string& path, const io::Json& spec_json,
                                  const std::vector<io::SweepPoint>& points,
                                  const std::vector<io::Json>& results);

}  // namespace sphbim::store
