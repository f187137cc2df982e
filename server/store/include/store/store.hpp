#pragma once
// The sweep store: sweeps, their points, the canonical scene of every point and the results,
// in one SQLite file. One writer connection behind a mutex (every write a short BEGIN
// IMMEDIATE transaction) and a small pool of reader connections for the GET handlers.
//
// A point's identity is its hash (the canonical scene and the engine version); results are
// keyed by it, so a point computed once, in any sweep, is reused by every later sweep that
// contains it, unless the sweep asks `force`.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_set>
#include <vector>

#include "store/file_lock.hpp"
#include "store/sqlite.hpp"

namespace sphbim::store {

enum class PointState { queued, running, done, failed, cancelled };
const char* to_string(PointState state);
std::optional<PointState> point_state_from_string(const std::string& text);

/// A sweep's state, derived from its points' states (never stored, so it cannot drift).
///   pending   points queued, none ever claimed
///   running   points queued or running
///   done | failed | cancelled  terminal: nothing queued or running; cancelled wins over
///             failed, failed over done
enum class SweepState { pending, running, done, failed, cancelled };
const char* to_string(SweepState state);
std::optional<SweepState> sweep_state_from_string(const std::string& text);
bool is_terminal(SweepState state);

/// Errors the API maps to HTTP statuses.
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class Conflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NewPoint {
  std::int64_t index = 0;
  std::string hash;
  std::string parameters;  ///< JSON object text: axis key -> value
  std::string scene;       ///< canonical scene JSON text
};

struct NewSweep {
  std::string request;  ///< canonical request JSON: equal text means an idempotent replay
  std::string spec;     ///< the sweep spec JSON text
  std::vector<std::string> axis_keys;
  std::string engine_version;
  bool force = false;
  std::optional<std::string> idempotency_key;
  std::vector<NewPoint> points;
};

struct CreateOutcome {
  std::int64_t sweep_id = 0;
  bool created = false;  ///< false: an Idempotency-Key replay of an existing sweep
};

struct StateCounts {
  std::int64_t queued = 0, running = 0, done = 0, failed = 0, cancelled = 0;
  std::int64_t total() const { return queued + running + done + failed + cancelled; }
};

struct SweepStatus {
  std::int64_t id = 0;
  double created_at = 0;  ///< unix seconds
  SweepState state = SweepState::pending;
  StateCounts counts;
  std::int64_t total = 0;
  std::int64_t reused = 0;  ///< done points taken from earlier results
  bool force = false;
  bool cancel_requested = false;
  std::string engine_version;
  std::string axis_keys;  ///< JSON array text
  /// Measured throughput of this sweep over the last minute of completions (points/s), if
  /// at least two points completed in it.
  std::optional<double> points_per_second;
};

/// A point handed to a worker. `token` proves the claim is still its own at completion; the
/// claims made together share one (it only has to differ between claims of one point).
struct Claim {
  std::int64_t sweep_id = 0;
  std::int64_t index = 0;
  std::string hash;
  std::string scene;
  std::int64_t token = 0;
  std::int64_t attempts = 0;
};

/// A point's outcome computed outside the queue: a result, or a failure reason.
struct DirectOutcome {
  std::int64_t index = 0;
  std::optional<std::string> result;
  std::string reason;  ///< when `result` is empty
  double seconds = 0;
  std::string worker = "cli";
};

/// The outcome of a claim: a result (JSON text) or a failure reason.
struct Completion {
  Claim claim;
  std::optional<std::string> result;
  std::string reason;
  double seconds = 0;
};

struct PointRow {
  std::int64_t index = 0;
  std::string hash;
  std::string parameters;
  PointState state = PointState::queued;
  std::int64_t attempts = 0;
  bool reused = false;
  std::optional<std::string> reason;
  std::optional<std::string> worker;
  std::optional<double> finished_at;
};

struct ResultRow {
  std::int64_t index = 0;
  std::string hash;
  std::string parameters;
  std::string result;  ///< result JSON text
};

/// A filter on a parameter value: `parameters[key] op value`.
struct ParameterFilter {
  std::string key;
  std::string op;  ///< one of = != < <= > >=
  std::string text;
  std::optional<double> number;  ///< set when the value is a number
};

/// A sweep's row as the report reads it (read_done_points).
struct SweepRecord {
  std::int64_t id = 0;
  std::string spec;  ///< the spec JSON text it was submitted with
  std::string engine_version;
  std::int64_t total = 0;  ///< points, done or not
};

/// A done point as the report reads it, all JSON text: the result is stored without its scene
/// (io::stored_result_to_json), the scene is the point's row in `scenes`.
struct DonePoint {
  std::int64_t index = 0;
  std::string parameters;
  std::string result;
  std::string scene;
};

using SweepRecordFn = std::function<void(const SweepRecord&)>;
using DonePointFn = std::function<void(const DonePoint&)>;

template <class Row>
struct Page {
  std::vector<Row> rows;
  std::optional<std::int64_t> next_cursor;
};

struct StoreOptions {
  int readers = 4;
  int busy_timeout_ms = 10000;
  /// A point found running at startup this many times is failed instead of requeued: it
  /// has brought the server down repeatedly.
  std::int64_t max_attempts = 3;
  /// The WAL is checkpointed (copied into the database file) by a thread of the store's own
  /// once it holds this many pages, instead of by whichever commit crosses the threshold
  /// while holding the writer lock.
  int checkpoint_pages = 1000;
  /// Hold the file for this process alone (store::FileLock) while the store is open: the
  /// server and the CLI's .db writer do; readers of a finished file need not.
  bool exclusive = false;
};

class Store {
 public:
  explicit Store(std::string path, StoreOptions options = {});
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const { return path_; }
  /// Schema version after the migrations ran.
  int schema_version();
  /// A quota: the database file may hold at most `pages` pages (SQLite's max_page_count, never
  /// below its present size). Past it every write fails as on a full disk (SqliteError::full).
  void set_max_pages(std::int64_t pages);

  // --- writes (writer connection, BEGIN IMMEDIATE) ---

  /// Stores the sweep and all its points in one transaction. A point whose hash already has
  /// a result is stored done (unless `force`). Same Idempotency-Key and same request: the
  /// existing sweep; same key and another request: Conflict.
  CreateOutcome create_sweep(const NewSweep& sweep);

  /// At startup, before any worker: running points go back to queued (or to failed after
  /// `max_attempts`). Returns the number of points requeued.
  std::int64_t recover();

  /// Claims the next queued point (oldest sweep first). Points whose result already exists
  /// are marked done on the way without being handed out; a point whose hash is being
  /// computed by another worker waits, so that it can reuse that result.
  std::optional<Claim> claim(const std::string& worker);

  /// Up to `max_points` claims in one transaction (fewer if the queue runs dry).
  std::vector<Claim> claim_batch(const std::string& worker, int max_points);

  /// Completes a claim. False (and nothing written) if the claim is no longer this one's.
  bool complete(const Claim& claim, const std::string& result, double seconds);
  bool fail(const Claim& claim, const std::string& reason);
  /// Completes many claims in one transaction; each lands only if it is still its own.
  /// Returns the number that landed.
  std::int64_t complete_batch(const std::vector<Completion>& completions);
  /// Gives claims back to the queue untouched (a stopping worker's unstarted points).
  void release(const std::vector<Claim>& claims);

  /// Outcomes computed outside the queue (the CLI's `sphbim sweep --out FILE.db`), written
  /// in one transaction. Only queued points change; returns the number changed.
  std::int64_t record(std::int64_t sweep_id, const std::vector<DirectOutcome>& outcomes);

  /// Queued points become cancelled at once; running ones finish. Returns points cancelled.
  std::int64_t cancel(std::int64_t sweep_id);
  /// Failed and cancelled points go back to the queue. Returns points requeued.
  std::int64_t retry(std::int64_t sweep_id);
  /// Deletes a terminal sweep and its points (results stay, for reuse). Conflict otherwise.
  void remove(std::int64_t sweep_id);

  // --- reads (reader connections) ---

  std::optional<SweepStatus> sweep(std::int64_t sweep_id);
  /// Newest first; the cursor is the id to continue below.
  Page<SweepStatus> sweeps(std::optional<SweepState> state, std::optional<std::int64_t> cursor,
                           std::int64_t limit);
  /// By index; the cursor is the index to continue from.
  Page<PointRow> points(std::int64_t sweep_id, std::optional<PointState> state, std::int64_t cursor,
                        std::int64_t limit);
  Page<ResultRow> results(std::int64_t sweep_id, const std::vector<ParameterFilter>& filters,
                          std::int64_t cursor, std::int64_t limit);
  /// The cursor of the page after `count` matching results from `cursor`, if there is one.
  std::optional<std::int64_t> result_cursor_after(std::int64_t sweep_id,
                                                  const std::vector<ParameterFilter>& filters,
                                                  std::int64_t cursor, std::int64_t count);
  /// The canonical scene stored for a point hash.
  std::optional<std::string> scene(const std::string& hash);
  /// The spec a sweep was submitted with (JSON text), if the sweep exists.
  std::optional<std::string> spec(std::int64_t sweep_id);
  /// Sweep `sweep_id`'s row to `on_sweep`, then each of its done points to `on_point` in index
  /// order, from one snapshot. False, calling neither, if there is no such sweep.
  bool read_done_points(std::int64_t sweep_id, const SweepRecordFn& on_sweep,
                        const DonePointFn& on_point);

 private:
  /// Per-sweep changes of the state counts on the sweeps' rows, made by one write transaction
  /// and applied in it (one UPDATE per sweep) before it commits.
  struct CountChanges;
  /// Runs `f(Connection&)` on an idle reader connection (opening one if none is idle).
  template <class F>
  auto with_reader(F&& f);
  SweepStatus read_status(Connection& db, std::int64_t sweep_id);
  /// Where a claim transaction has looked at the queue so far (sweep id, index).
  struct QueueCursor {
    std::int64_t sweep_id = 0, index = -1;
  };
  /// One step of claim_batch inside its transaction: looks at up to `want` queued points
  /// after `cursor`, claims or reuses them, and moves `cursor` past them. Returns the number
  /// looked at (fewer than `want`: queue dry). The state changes it makes (claims and reuses)
  /// are added to `counts`, per sweep; the hashes it claims to `taken`.
  int claim_some(Connection& db, const std::string& worker, int want, std::vector<Claim>& claims,
                 int& reused, CountChanges& counts, QueueCursor& cursor,
                 std::unordered_set<std::string>& taken);
  /// The checkpointer thread: waits for the writer's commits to grow the WAL past
  /// `checkpoint_pages`, then runs a PASSIVE checkpoint on its own connection, which copies
  /// pages while the writer goes on committing.
  void checkpoint_loop();
  static int on_wal_commit(void* store, sqlite3* db, const char* name, int pages);

  std::string path_;
  StoreOptions options_;
  /// Declared before the connections: taken before they open, dropped after they close.
  std::unique_ptr<FileLock> lock_;
  std::mutex checkpoint_mutex_;
  std::condition_variable checkpoint_wanted_;
  bool checkpoint_pending_ = false;
  bool checkpoint_stop_ = false;
  std::unique_ptr<Connection> checkpointer_;
  std::thread checkpoint_thread_;
  std::mutex writer_mutex_;
  std::unique_ptr<Connection> writer_;
  /// The hashes of the points running now, kept with the writer (under writer_mutex_, changed
  /// only after the transaction that changes the points commits): a queued point whose hash is
  /// running waits, to reuse that result. An index of running points by hash cost a random
  /// insert and delete per point. Another process claiming from the same file is not seen:
  /// a twin may then be computed twice, and the first result stands.
  std::unordered_set<std::string> running_hashes_;
  std::mutex readers_mutex_;
  std::vector<std::unique_ptr<Connection>> idle_readers_;
  std::int64_t next_token_ = 0;
};

/// Store::read_done_points on a database file of this schema, opened read-only without a
/// Store (no migrations, no writer; a running server may keep writing): sweep `sweep_id`, or
/// the newest one without an id. Throws SqliteError for a file that is not such a database.
bool read_done_points(const std::string& path, std::optional<std::int64_t> sweep_id,
                      const SweepRecordFn& on_sweep, const DonePointFn& on_point);

/// Unix time in seconds with sub-second resolution.
double unix_now();

}  // namespace sphbim::store
