#include "store/store.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string_view>
#include <unordered_set>
#include <utility>

#include "store/schema.hpp"

namespace sphbim::store {

namespace {

constexpr const char* kPointStates[] = {"queued", "running", "done", "failed", "cancelled"};
constexpr const char* kSweepStates[] = {"pending", "running", "done", "failed", "cancelled"};

/// The window over which a sweep's throughput is measured.
constexpr double kThroughputWindowSeconds = 60.0;
/// ... and at most this many of the latest completions in it.
constexpr std::int64_t kThroughputSample = 256;
/// Reused points marked done inside one claim transaction before it commits and starts over.
constexpr int kReusePerTransaction = 512;
/// Rows of one multi-row INSERT of a submission (4 parameters each at most: well below
/// SQLite's limit of 32766).
constexpr int kRowsPerInsert = 64;

SweepState derive_state(const StateCounts& c, std::int64_t attempts) {
  if (c.queued + c.running > 0) {
    return c.running == 0 && attempts == 0 ? SweepState::pending : SweepState::running;
  }
  if (c.cancelled > 0) return SweepState::cancelled;
  if (c.failed > 0) return SweepState::failed;
  return SweepState::done;
}

/// Point indices of one sweep, for one statement over all of them (`idx IN json_each(?)`).
struct IndexSet {
  std::int64_t sweep_id = 0;
  std::vector<std::int64_t> indices;

  std::string json() const {
    std::string text = "[";
    for (std::size_t i = 0; i < indices.size(); ++i) {
      if (i > 0) text += ',';
      text += std::to_string(indices[i]);
    }
    return text += ']';
  }
  /// The statement just run over this set changed each of its points: anything else is a
  /// bug, and the transaction rolls back.
  void expect_changed(Connection& db) const {
    if (db.changes() != static_cast<std::int64_t>(indices.size())) {
      throw std::logic_error("a set update of sweep " + std::to_string(sweep_id) + " changed " +
                             std::to_string(db.changes()) + " of " +
                             std::to_string(indices.size()) + " points");
    }
  }
};

/// IndexSets per sweep, in the order the sweeps first appear.
struct IndexSets {
  std::vector<IndexSet> sets;
  void add(std::int64_t sweep_id, std::int64_t index) {
    if (sets.empty() || sets.back().sweep_id != sweep_id) sets.push_back({sweep_id, {}});
    sets.back().indices.push_back(index);
  }
};

/// The reads of read_done_points, inside the caller's read transaction.
bool read_done_points_on(Connection& db, std::optional<std::int64_t> sweep_id,
                         const SweepRecordFn& on_sweep, const DonePointFn& on_point) {
  SweepRecord sweep;
  {
    Statement row(db, sweep_id ? "SELECT id, spec, engine_version, total FROM sweeps WHERE id = ?1"
                               : "SELECT id, spec, engine_version, total FROM sweeps"
                                 " ORDER BY id DESC LIMIT 1");
    if (sweep_id) row.bind(1, *sweep_id);
    if (!row.step()) return false;
    sweep = {row.int64(0), row.text(1), row.text(2), row.int64(3)};
  }
  on_sweep(sweep);
  Statement points(db,
                   "SELECT p.idx, p.parameters, r.result, s.scene FROM points p"
                   " JOIN results r ON r.hash = p.hash JOIN scenes s ON s.hash = p.hash"
                   " WHERE p.sweep_id = ?1 AND p.state = 'done' ORDER BY p.idx");
  points.bind(1, sweep.id);
  while (points.step()) {
    on_point({points.int64(0), points.text(1), points.text(2), points.text(3)});
  }
  return true;
}

void require_sweep(Connection& db, std::int64_t sweep_id) {
  Statement exists(db, "SELECT 1 FROM sweeps WHERE id = ?1");
  if (!exists.bind(1, sweep_id).step()) {
    throw NotFound("no sweep " + std::to_string(sweep_id));
  }
}

}  // namespace

// The counts on a sweep's row (migration 2) are kept here, not by triggers (dropped by
// migration 3: 7-10 us per changed row per statement): every write transaction that changes
// points' states adds up its changes per sweep and applies them with one UPDATE per sweep
// before it commits. They change in the very transaction that changes the states, so they
// always sum to `total`, also after a crash (a rolled-back transaction rolls back both).
// A queued, running or failed point is never reused (only a done one is), which the deltas
// below rely on for `attempted` (running, done or failed, not reused).
struct Store::CountChanges {
  struct Delta {
    std::int64_t queued = 0, running = 0, done = 0, failed = 0, cancelled = 0, reused = 0,
                 attempted = 0;
  };
  std::map<std::int64_t, Delta> by_sweep;

  Delta& operator[](std::int64_t sweep_id) { return by_sweep[sweep_id]; }

  void apply(Connection& db) const {
    if (by_sweep.empty()) return;
    Statement update(db,
                     "UPDATE sweeps SET queued = queued + ?2, running = running + ?3,"
                     " done = done + ?4, failed = failed + ?5, cancelled = cancelled + ?6,"
                     " reused = reused + ?7, attempted = attempted + ?8 WHERE id = ?1");
    for (const auto& [sweep_id, d] : by_sweep) {
      if (d.queued == 0 && d.running == 0 && d.done == 0 && d.failed == 0 && d.cancelled == 0 &&
          d.reused == 0 && d.attempted == 0) {
        continue;
      }
      update.bind(1, sweep_id).bind(2, d.queued).bind(3, d.running).bind(4, d.done);
      update.bind(5, d.failed).bind(6, d.cancelled).bind(7, d.reused).bind(8, d.attempted);
      update.run();
      update.reset();
    }
  }
};

const char* to_string(PointState state) {
  return kPointStates[static_cast<int>(state)];
}
const char* to_string(SweepState state) {
  return kSweepStates[static_cast<int>(state)];
}

std::optional<PointState> point_state_from_string(const std::string& text) {
  for (int i = 0; i < 5; ++i) {
    if (text == kPointStates[i]) return static_cast<PointState>(i);
  }
  return std::nullopt;
}

std::optional<SweepState> sweep_state_from_string(const std::string& text) {
  for (int i = 0; i < 5; ++i) {
    if (text == kSweepStates[i]) return static_cast<SweepState>(i);
  }
  return std::nullopt;
}

bool is_terminal(SweepState state) {
  return state == SweepState::done || state == SweepState::failed || state == SweepState::cancelled;
}

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

Store::Store(std::string path, StoreOptions options) : path_(std::move(path)), options_(options) {
  if (options_.exclusive) lock_ = std::make_unique<FileLock>(path_);
  writer_ =
      std::make_unique<Connection>(path_, OpenMode::read_write_create, options_.busy_timeout_ms);
  // A submission of 10^5 points changes tens of MB of pages in one transaction: with the
  // default 2 MB page cache they spill into the WAL mid-transaction and are written twice.
  writer_->exec("PRAGMA cache_size = -65536");
  // A statement that may have to be undone alone (a multi-row update, an upsert) keeps a
  // statement journal; on a temp file that is a pwrite per changed page. In memory it is a
  // memcpy; it only ever holds one statement's pages.
  writer_->exec("PRAGMA temp_store = MEMORY");
  migrate(*writer_);
  // Commits do not checkpoint themselves (sqlite3_wal_hook replaces the autocheckpoint): a
  // checkpoint of a 10^4-point submission copies megabytes, and the commit that crossed the
  // threshold would do it holding the writer lock, before its 202 or while both workers wait.
  checkpointer_ =
      std::make_unique<Connection>(path_, OpenMode::read_write_create, options_.busy_timeout_ms);
  sqlite3_wal_hook(writer_->handle(), &Store::on_wal_commit, this);
  {
    Statement running(*writer_, "SELECT hash FROM points WHERE state = 'running'");
    while (running.step()) running_hashes_.insert(running.text(0));
  }
  checkpoint_thread_ = std::thread([this] { checkpoint_loop(); });
  // Claim tokens only need to differ between claims of one point; a random start keeps them
  // distinct across restarts too.
  std::random_device seed;
  next_token_ = static_cast<std::int64_t>((std::uint64_t{seed()} << 20) & 0x7fffffffffffULL);
}

Store::~Store() {
  {
    std::lock_guard lock(checkpoint_mutex_);
    checkpoint_stop_ = true;
  }
  checkpoint_wanted_.notify_all();
  checkpoint_thread_.join();
  // Closing the last connection checkpoints what is left and removes the WAL.
}

int Store::on_wal_commit(void* store, sqlite3*, const char*, int pages) {
  auto& self = *static_cast<Store*>(store);
  if (pages >= self.options_.checkpoint_pages) {
    {
      std::lock_guard lock(self.checkpoint_mutex_);
      self.checkpoint_pending_ = true;
    }
    self.checkpoint_wanted_.notify_one();
  }
  return SQLITE_OK;
}

void Store::checkpoint_loop() {
  for (;;) {
    {
      std::unique_lock lock(checkpoint_mutex_);
      checkpoint_wanted_.wait(lock, [this] { return checkpoint_pending_ || checkpoint_stop_; });
      if (checkpoint_stop_) return;
      checkpoint_pending_ = false;
    }
    // PASSIVE: copies what no reader still needs, never waits for (or blocks) the writer; a
    // frame it could not copy is copied by the next one.
    const int code = sqlite3_wal_checkpoint_v2(checkpointer_->handle(), nullptr,
                                               SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    if (code != SQLITE_OK && code != SQLITE_BUSY) {
      std::cerr << "checkpoint of " << path_ << " failed: " << sqlite3_errstr(code) << '\n';
    }
  }
}

template <class F>
auto Store::with_reader(F&& f) {
  std::unique_ptr<Connection> connection;
  {
    std::lock_guard lock(readers_mutex_);
    if (!idle_readers_.empty()) {
      connection = std::move(idle_readers_.back());
      idle_readers_.pop_back();
    }
  }
  if (!connection) {
    connection = std::make_unique<Connection>(path_, OpenMode::read_only, options_.busy_timeout_ms);
  }
  struct GiveBack {
    Store& store;
    std::unique_ptr<Connection>& connection;
    ~GiveBack() {
      std::lock_guard lock(store.readers_mutex_);
      if (static_cast<int>(store.idle_readers_.size()) < store.options_.readers) {
        store.idle_readers_.push_back(std::move(connection));
      }
    }
  } give_back{*this, connection};
  ReadTransaction tx(*connection);
  return f(*connection);
}

int Store::schema_version() {
  return with_reader([](Connection& db) {
    Statement version(db, "SELECT coalesce(max(version), 0) FROM schema_migrations");
    version.step();
    return static_cast<int>(version.int64(0));
  });
}

void Store::set_max_pages(std::int64_t pages) {
  std::lock_guard lock(writer_mutex_);
  writer_->exec("PRAGMA max_page_count = " + std::to_string(std::max<std::int64_t>(pages, 1)));
}

CreateOutcome Store::create_sweep(const NewSweep& sweep) {
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db);
  if (sweep.idempotency_key) {
    Statement existing(db, "SELECT id, request FROM sweeps WHERE idempotency_key = ?1");
    if (existing.bind(1, *sweep.idempotency_key).step()) {
      if (existing.text(1) != sweep.request) {
        throw Conflict("Idempotency-Key was used with another request body");
      }
      return {existing.int64(0), false};
    }
  }
  const std::string axis_keys = nlohmann::json(sweep.axis_keys).dump();
  const double now = unix_now();
  std::int64_t sweep_id = 0;
  {
    Statement insert(db,
                     "INSERT INTO sweeps (created_at, request, spec, axis_keys, engine_version,"
                     " force, idempotency_key, total) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)"
                     " RETURNING id");
    insert.bind(1, now).bind(2, sweep.request).bind(3, sweep.spec).bind(4, axis_keys);
    insert.bind(5, sweep.engine_version).bind(6, sweep.force ? 1 : 0);
    if (sweep.idempotency_key) {
      insert.bind(7, *sweep.idempotency_key);
    } else {
      insert.bind_null(7);
    }
    insert.bind(8, static_cast<std::int64_t>(sweep.points.size()));
    insert.step();
    sweep_id = insert.int64(0);
  }
  // 1. Scenes and points, kRowsPerInsert rows per statement: a statement per row cost as
  //    much again as the rows themselves. Every point is born queued.
  const auto& points = sweep.points;
  const auto insert_rows = [&](const std::string& head, const std::string& row,
                               const std::string& tail, int columns, auto bind_row) {
    const std::size_t full = points.size() / kRowsPerInsert * kRowsPerInsert;
    std::string many = head + row;
    for (int r = 1; r < kRowsPerInsert; ++r) many += "," + row;
    Statement chunk(db, many + tail);
    for (std::size_t first = 0; first < full; first += kRowsPerInsert) {
      for (int r = 0; r < kRowsPerInsert; ++r) {
        bind_row(chunk, r * columns, points[first + static_cast<std::size_t>(r)]);
      }
      chunk.run();
      chunk.reset();
    }
    Statement one(db, head + row + tail);
    for (std::size_t i = full; i < points.size(); ++i) {
      bind_row(one, 0, points[i]);
      one.run();
      one.reset();
    }
  };
  insert_rows("INSERT INTO scenes (hash, engine_version, scene) VALUES ", "(?, ?, ?)",
              " ON CONFLICT (hash) DO NOTHING", 3, [&](Statement& st, int at, const NewPoint& p) {
                st.bind(at + 1, p.hash).bind(at + 2, sweep.engine_version).bind(at + 3, p.scene);
              });
  insert_rows("INSERT INTO points (sweep_id, idx, hash, parameters, state) VALUES ",
              "(?, ?, ?, ?, 'queued')", "", 4, [&](Statement& st, int at, const NewPoint& p) {
                st.bind(at + 1, sweep_id).bind(at + 2, p.index).bind(at + 3, p.hash);
                st.bind(at + 4, p.parameters);
              });
  // 2. A point whose hash already has a result is done at once (reused), unless the sweep
  //    forces.
  std::int64_t reused = 0;
  if (!sweep.force) {
    Statement reuse(db,
                    "UPDATE points SET state = 'done', reused = 1, finished_at = ?2"
                    " WHERE sweep_id = ?1 AND state = 'queued'"
                    " AND EXISTS (SELECT 1 FROM results r WHERE r.hash = points.hash)");
    reuse.bind(1, sweep_id).bind(2, now).run();
    reused = db.changes();
  }
  CountChanges counts;
  CountChanges::Delta& d = counts[sweep_id];
  d.queued = static_cast<std::int64_t>(sweep.points.size()) - reused;
  d.done = reused;
  d.reused = reused;
  counts.apply(db);
  tx.commit();
  return {sweep_id, true};
}

std::int64_t Store::recover() {
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db);
  Statement give_up(db,
                    "UPDATE points SET state = 'failed', claim_token = NULL, finished_at = ?2,"
                    " reason = 'interrupted ' || attempts || ' times: the server stopped while"
                    " computing this point' WHERE state = 'running' AND attempts >= ?1"
                    " RETURNING sweep_id");
  CountChanges counts;
  give_up.bind(1, options_.max_attempts).bind(2, unix_now());
  while (give_up.step()) {
    CountChanges::Delta& d = counts[give_up.int64(0)];
    --d.running;
    ++d.failed;
  }
  Statement requeue(db,
                    "UPDATE points SET state = 'queued', claim_token = NULL, worker = NULL"
                    " WHERE state = 'running' RETURNING sweep_id");
  std::int64_t requeued = 0;
  while (requeue.step()) {
    CountChanges::Delta& d = counts[requeue.int64(0)];
    --d.running;
    ++d.queued;
    --d.attempted;
    ++requeued;
  }
  counts.apply(db);
  tx.commit();
  running_hashes_.clear();  // nothing is running any more
  return requeued;
}

std::optional<Claim> Store::claim(const std::string& worker) {
  auto claims = claim_batch(worker, 1);
  if (claims.empty()) return std::nullopt;
  return std::move(claims.front());
}

// The queue's transactions (claim, complete, release) commit with Durability::relaxed
// (synchronous=NORMAL in WAL mode). A kill -9 or a crash of the server loses none of them: the
// WAL pages are in the OS before COMMIT returns. A power loss may lose a suffix of the latest
// ones, and only that: a lost claim leaves its point queued, a lost completion leaves it
// running (requeued by recover() at the next start) with no result, since the result and the
// state change are in one transaction. Either way the point is computed again, never lost
// and never done twice in the database. Submissions, cancel, retry and delete stay full: a
// 202 (or 200) promises the change survives a power loss, and their fsync also makes every
// earlier relaxed transaction durable.

std::vector<Claim> Store::claim_batch(const std::string& worker, int max_points) {
  max_points = std::max(max_points, 1);
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  std::vector<Claim> claims;
  for (;;) {
    ImmediateTransaction tx(db, Durability::relaxed);
    bool exhausted = false;
    int reused = 0;
    CountChanges counts;
    QueueCursor cursor;
    std::unordered_set<std::string> taken;
    while (!exhausted && static_cast<int>(claims.size()) < max_points &&
           reused < kReusePerTransaction) {
      const int want = max_points - static_cast<int>(claims.size());
      exhausted = claim_some(db, worker, want, claims, reused, counts, cursor, taken) < want;
    }
    counts.apply(db);
    tx.commit();
    running_hashes_.merge(taken);
    if (exhausted || !claims.empty()) return claims;
  }
}

int Store::claim_some(Connection& db, const std::string& worker, int want,
                      std::vector<Claim>& claims, int& reused, CountChanges& counts,
                      QueueCursor& cursor, std::unordered_set<std::string>& taken) {
  struct Candidate {
    std::int64_t sweep_id = 0, index = 0, attempts = 0;
    std::string hash, scene;
    bool force = false, has_result = false;
  };
  // 1. The next queued points, oldest sweep first, after those looked at already. All are
  //    read before any changes: the query scans the rows the updates change.
  std::vector<Candidate> candidates;
  {
    Statement next(db,
                   "SELECT p.sweep_id, p.idx, p.hash, s.force,"
                   " EXISTS (SELECT 1 FROM results r WHERE r.hash = p.hash), p.attempts,"
                   " sc.scene FROM points p JOIN sweeps s ON s.id = p.sweep_id"
                   " JOIN scenes sc ON sc.hash = p.hash"
                   " WHERE p.state = 'queued' AND (p.sweep_id, p.idx) > (?2, ?3)"
                   " ORDER BY p.sweep_id, p.idx LIMIT ?1");
    next.bind(1, want).bind(2, cursor.sweep_id).bind(3, cursor.index);
    while (next.step()) {
      candidates.push_back({next.int64(0), next.int64(1), next.int64(5), next.text(2), next.text(6),
                            next.int64(3) != 0, next.int64(4) != 0});
    }
  }
  if (!candidates.empty()) cursor = {candidates.back().sweep_id, candidates.back().index};
  // 2. A point whose result exists is done on the way (reused); the others are claimed, each
  //    hash once: a twin of a running point (or of one claimed earlier in this transaction)
  //    stays queued and reuses that result. All claims of one call share a token: it only has
  //    to differ between claims of a point.
  const double now = unix_now();
  const std::int64_t token = ++next_token_;
  IndexSets reuse_sets, take_sets;
  for (Candidate& c : candidates) {
    if (c.has_result && !c.force) {
      // Computed meanwhile by another sweep (or an earlier point of this one).
      reuse_sets.add(c.sweep_id, c.index);
      ++reused;
      CountChanges::Delta& d = counts[c.sweep_id];
      --d.queued;
      ++d.done;
      ++d.reused;
      continue;
    }
    if (running_hashes_.contains(c.hash) || !taken.insert(c.hash).second) continue;
    take_sets.add(c.sweep_id, c.index);
    CountChanges::Delta& d = counts[c.sweep_id];
    --d.queued;
    ++d.running;
    ++d.attempted;
    claims.push_back({c.sweep_id, c.index, c.hash, std::move(c.scene), token, c.attempts + 1});
  }
  // 3. One UPDATE per sweep and kind for the whole set (a statement per point cost twice as
  //    much); every point in a set was read queued in this transaction, so each one changes.
  Statement reuse(db,
                  "UPDATE points SET state = 'done', reused = 1, finished_at = ?2"
                  " WHERE sweep_id = ?1 AND idx IN (SELECT value FROM json_each(?3))");
  Statement take(db,
                 "UPDATE points SET state = 'running', worker = ?2, claim_token = ?3,"
                 " claimed_at = ?4, attempts = attempts + 1, reason = NULL"
                 " WHERE sweep_id = ?1 AND idx IN (SELECT value FROM json_each(?5))");
  for (const IndexSet& set : reuse_sets.sets) {
    reuse.bind(1, set.sweep_id).bind(2, now).bind(3, set.json()).run();
    reuse.reset();
    set.expect_changed(db);
  }
  for (const IndexSet& set : take_sets.sets) {
    take.bind(1, set.sweep_id).bind(2, worker).bind(3, token).bind(4, now);
    take.bind(5, set.json()).run();
    take.reset();
    set.expect_changed(db);
  }
  return static_cast<int>(candidates.size());
}

bool Store::complete(const Claim& claim, const std::string& result, double seconds) {
  return complete_batch({{claim, result, {}, seconds}}) == 1;
}

bool Store::fail(const Claim& claim, const std::string& reason) {
  return complete_batch({{claim, std::nullopt, reason, 0}}) == 1;
}

std::int64_t Store::complete_batch(const std::vector<Completion>& completions) {
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db, Durability::relaxed);
  const double now = unix_now();
  // Each completion lands only if its point is still running under this very claim. A
  // failure is one UPDATE; the successes are one UPDATE per run of completions of one sweep
  // and one claim token (a claim_batch), which returns the points that landed.
  Statement fail_one(db,
                     "UPDATE points SET state = 'failed', finished_at = ?4, claim_token = NULL,"
                     " reason = ?5 WHERE sweep_id = ?1 AND idx = ?2 AND state = 'running'"
                     " AND claim_token = ?3");
  Statement finish_set(db,
                       "UPDATE points SET state = 'done', finished_at = ?3, claim_token = NULL,"
                       " reason = NULL WHERE sweep_id = ?1 AND claim_token = ?2"
                       " AND state = 'running' AND idx IN (SELECT value FROM json_each(?4))"
                       " RETURNING idx");
  // The sweep's engine version is its points' (their hashes include it), so a result is
  // stored without reading its scene row back.
  Statement sweep(db, "SELECT force, engine_version FROM sweeps WHERE id = ?1");
  // A forced recomputation replaces the stored result; otherwise the first result stands.
  Statement replace(db,
                    "INSERT INTO results (hash, engine_version, result, computed_at, seconds)"
                    " VALUES (?1, ?5, ?2, ?3, ?4)"
                    " ON CONFLICT (hash) DO UPDATE SET result = excluded.result,"
                    " computed_at = excluded.computed_at, seconds = excluded.seconds");
  Statement keep(db,
                 "INSERT INTO results (hash, engine_version, result, computed_at, seconds)"
                 " VALUES (?1, ?5, ?2, ?3, ?4) ON CONFLICT (hash) DO NOTHING");
  std::int64_t landed = 0;
  CountChanges counts;
  std::vector<const std::string*> ended;  // hashes no longer running once this commits
  for (const Completion& c : completions) {
    if (c.result) continue;
    fail_one.bind(1, c.claim.sweep_id).bind(2, c.claim.index).bind(3, c.claim.token);
    fail_one.bind(4, now).bind(5, c.reason).run();
    fail_one.reset();
    if (db.changes() != 1) continue;
    ++landed;
    ended.push_back(&c.claim.hash);
    CountChanges::Delta& d = counts[c.claim.sweep_id];
    --d.running;
    ++d.failed;
  }
  std::unordered_set<std::int64_t> finished;  // of the run below, not yet given a result
  for (std::size_t begin = 0; begin < completions.size();) {
    const Claim& first = completions[begin].claim;
    std::size_t end = begin;
    IndexSet set{first.sweep_id, {}};
    for (; end < completions.size() && completions[end].claim.sweep_id == first.sweep_id &&
           completions[end].claim.token == first.token;
         ++end) {
      if (completions[end].result) set.indices.push_back(completions[end].claim.index);
    }
    if (set.indices.empty()) {
      begin = end;
      continue;
    }
    finished.clear();
    finish_set.bind(1, set.sweep_id).bind(2, first.token).bind(3, now).bind(4, set.json());
    while (finish_set.step()) finished.insert(finish_set.int64(0));
    finish_set.reset();
    sweep.bind(1, set.sweep_id).step();
    const bool forced = sweep.int64(0) != 0;
    const std::string engine_version = sweep.text(1);
    sweep.reset();
    Statement& store = forced ? replace : keep;
    for (std::size_t i = begin; i < end; ++i) {
      const Completion& c = completions[i];
      if (!c.result || finished.erase(c.claim.index) == 0) continue;
      ++landed;
      ended.push_back(&c.claim.hash);
      CountChanges::Delta& d = counts[c.claim.sweep_id];
      --d.running;
      ++d.done;
      store.bind(1, c.claim.hash).bind(2, *c.result).bind(3, now).bind(4, c.seconds);
      store.bind(5, engine_version).run();
      store.reset();
    }
    begin = end;
  }
  counts.apply(db);
  tx.commit();
  for (const std::string* hash : ended) running_hashes_.erase(*hash);
  return landed;
}

void Store::release(const std::vector<Claim>& claims) {
  if (claims.empty()) return;
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db, Durability::relaxed);
  Statement release(db,
                    "UPDATE points SET state = 'queued', claim_token = NULL, worker = NULL,"
                    " claimed_at = NULL, attempts = attempts - 1 WHERE sweep_id = ?1"
                    " AND idx = ?2 AND state = 'running' AND claim_token = ?3");
  CountChanges counts;
  std::vector<const std::string*> ended;  // hashes no longer running once this commits
  for (const Claim& c : claims) {
    release.bind(1, c.sweep_id).bind(2, c.index).bind(3, c.token).run();
    release.reset();
    if (db.changes() != 1) continue;
    ended.push_back(&c.hash);
    CountChanges::Delta& d = counts[c.sweep_id];
    --d.running;
    ++d.queued;
    --d.attempted;
  }
  counts.apply(db);
  tx.commit();
  for (const std::string* hash : ended) running_hashes_.erase(*hash);
}

std::int64_t Store::record(std::int64_t sweep_id, const std::vector<DirectOutcome>& outcomes) {
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db);
  require_sweep(db, sweep_id);
  Statement done(db,
                 "UPDATE points SET state = 'done', attempts = attempts + 1, worker = ?3,"
                 " claimed_at = ?4, finished_at = ?4 WHERE sweep_id = ?1 AND idx = ?2"
                 " AND state = 'queued' RETURNING hash");
  Statement failed(db,
                   "UPDATE points SET state = 'failed', attempts = attempts + 1, worker = ?3,"
                   " claimed_at = ?4, finished_at = ?4, reason = ?5 WHERE sweep_id = ?1"
                   " AND idx = ?2 AND state = 'queued'");
  Statement result(db,
                   "INSERT INTO results (hash, engine_version, result, computed_at, seconds)"
                   " SELECT hash, engine_version, ?2, ?3, ?4 FROM scenes WHERE hash = ?1"
                   " ON CONFLICT (hash) DO NOTHING");
  std::int64_t changed = 0;
  CountChanges counts;
  CountChanges::Delta& d = counts[sweep_id];
  const double now = unix_now();
  for (const DirectOutcome& o : outcomes) {
    if (o.result) {
      done.bind(1, sweep_id).bind(2, o.index).bind(3, o.worker).bind(4, now);
      if (done.step()) {
        const std::string hash = done.text(0);
        done.run();
        result.bind(1, hash).bind(2, *o.result).bind(3, now).bind(4, o.seconds).run();
        result.reset();
        ++changed;
        --d.queued;
        ++d.done;
        ++d.attempted;
      }
      done.reset();
    } else {
      failed.bind(1, sweep_id).bind(2, o.index).bind(3, o.worker).bind(4, now);
      failed.bind(5, o.reason).run();
      const std::int64_t n = db.changes();
      changed += n;
      d.queued -= n;
      d.failed += n;
      d.attempted += n;
      failed.reset();
    }
  }
  counts.apply(db);
  tx.commit();
  return changed;
}

std::int64_t Store::cancel(std::int64_t sweep_id) {
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db);
  require_sweep(db, sweep_id);
  Statement flag(db, "UPDATE sweeps SET cancel_requested = 1 WHERE id = ?1");
  flag.bind(1, sweep_id).run();
  Statement stop(db,
                 "UPDATE points SET state = 'cancelled', finished_at = ?2"
                 " WHERE sweep_id = ?1 AND state = 'queued'");
  stop.bind(1, sweep_id).bind(2, unix_now()).run();
  const std::int64_t cancelled = db.changes();
  CountChanges counts;
  counts[sweep_id].queued = -cancelled;
  counts[sweep_id].cancelled = cancelled;
  counts.apply(db);
  tx.commit();
  return cancelled;
}

std::int64_t Store::retry(std::int64_t sweep_id) {
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db);
  require_sweep(db, sweep_id);
  Statement flag(db, "UPDATE sweeps SET cancel_requested = 0 WHERE id = ?1");
  flag.bind(1, sweep_id).run();
  // Failed points were attempted, cancelled ones were not: one statement per state.
  Statement requeue(db,
                    "UPDATE points SET state = 'queued', reason = NULL, finished_at = NULL"
                    " WHERE sweep_id = ?1 AND state = ?2");
  requeue.bind(1, sweep_id).bind(2, "failed").run();
  const std::int64_t failed = db.changes();
  requeue.reset();
  requeue.bind(1, sweep_id).bind(2, "cancelled").run();
  const std::int64_t cancelled = db.changes();
  requeue.reset();
  CountChanges counts;
  CountChanges::Delta& d = counts[sweep_id];
  d.failed = -failed;
  d.cancelled = -cancelled;
  d.attempted = -failed;
  d.queued = failed + cancelled;
  counts.apply(db);
  const std::int64_t requeued = failed + cancelled;
  tx.commit();
  return requeued;
}

void Store::remove(std::int64_t sweep_id) {
  std::lock_guard lock(writer_mutex_);
  Connection& db = *writer_;
  ImmediateTransaction tx(db);
  require_sweep(db, sweep_id);
  {
    Statement active(db, "SELECT queued + running FROM sweeps WHERE id = ?1");
    active.bind(1, sweep_id).step();
    if (active.int64(0) > 0) {
      throw Conflict("sweep " + std::to_string(sweep_id) +
                     " is not terminal: cancel it first, or wait for it to finish");
    }
  }
  Statement erase(db, "DELETE FROM sweeps WHERE id = ?1");
  erase.bind(1, sweep_id).run();
  tx.commit();
}

SweepStatus Store::read_status(Connection& db, std::int64_t sweep_id) {
  SweepStatus status;
  status.id = sweep_id;
  std::int64_t attempts = 0;
  {
    // The counts are kept on the sweep's row (migration 2; see CountChanges): one row, any size.
    Statement sweep(db,
                    "SELECT created_at, force, cancel_requested, engine_version, axis_keys,"
                    " total, queued, running, done, failed, cancelled, reused, attempted"
                    " FROM sweeps WHERE id = ?1");
    if (!sweep.bind(1, sweep_id).step()) throw NotFound("no sweep " + std::to_string(sweep_id));
    status.created_at = sweep.real(0);
    status.force = sweep.int64(1) != 0;
    status.cancel_requested = sweep.int64(2) != 0;
    status.engine_version = sweep.text(3);
    status.axis_keys = sweep.text(4);
    status.total = sweep.int64(5);
    status.counts = {sweep.int64(6), sweep.int64(7), sweep.int64(8), sweep.int64(9),
                     sweep.int64(10)};
    status.reused = sweep.int64(11);
    attempts = sweep.int64(12);
  }
  status.state = derive_state(status.counts, attempts);
  {
    // Throughput over the latest completions computed here (not reused): count / span, the
    // span running from the earliest claim to the latest completion among them.
    Statement rate(db,
                   "SELECT count(*), min(claimed_at), max(finished_at) FROM ("
                   " SELECT claimed_at, finished_at FROM points WHERE sweep_id = ?1"
                   " AND finished_at >= ?2 AND reused = 0 AND claimed_at IS NOT NULL"
                   " ORDER BY finished_at DESC LIMIT ?3)");
    rate.bind(1, sweep_id).bind(2, unix_now() - kThroughputWindowSeconds);
    rate.bind(3, kThroughputSample).step();
    const std::int64_t n = rate.int64(0);
    if (n >= 2 && !rate.is_null(1)) {
      const double span = rate.real(2) - rate.real(1);
      if (span > 0) status.points_per_second = static_cast<double>(n) / span;
    }
  }
  return status;
}

std::optional<SweepStatus> Store::sweep(std::int64_t sweep_id) {
  return with_reader([&](Connection& db) -> std::optional<SweepStatus> {
    try {
      return read_status(db, sweep_id);
    } catch (const NotFound&) {
      return std::nullopt;
    }
  });
}

Page<SweepStatus> Store::sweeps(std::optional<SweepState> state, std::optional<std::int64_t> cursor,
                                std::int64_t limit) {
  return with_reader([&](Connection& db) {
    Page<SweepStatus> page;
    Statement ids(db, "SELECT id FROM sweeps WHERE id <= ?1 ORDER BY id DESC");
    ids.bind(1, cursor.value_or(INT64_MAX));
    // A state is derived from the counts on each sweep's row, so the filter reads them; the
    // cursor is the next sweep that matches, and a page is empty only at the end.
    while (ids.step()) {
      const std::int64_t id = ids.int64(0);
      SweepStatus status = read_status(db, id);
      if (state && status.state != *state) continue;
      if (static_cast<std::int64_t>(page.rows.size()) == limit) {
        page.next_cursor = id;
        break;
      }
      page.rows.push_back(std::move(status));
    }
    return page;
  });
}

Page<PointRow> Store::points(std::int64_t sweep_id, std::optional<PointState> state,
                             std::int64_t cursor, std::int64_t limit) {
  return with_reader([&](Connection& db) {
    require_sweep(db, sweep_id);
    Page<PointRow> page;
    Statement rows(db,
                   "SELECT idx, hash, parameters, state, attempts, reused, reason, worker,"
                   " finished_at FROM points WHERE sweep_id = ?1 AND idx >= ?2"
                   " AND (?3 IS NULL OR state = ?3) ORDER BY idx LIMIT ?4");
    rows.bind(1, sweep_id).bind(2, cursor).bind(4, limit + 1);
    if (state) {
      rows.bind(3, to_string(*state));
    } else {
      rows.bind_null(3);
    }
    while (rows.step()) {
      if (static_cast<std::int64_t>(page.rows.size()) == limit) {
        page.next_cursor = rows.int64(0);
        break;
      }
      PointRow row;
      row.index = rows.int64(0);
      row.hash = rows.text(1);
      row.parameters = rows.text(2);
      row.state = point_state_from_string(rows.text(3)).value_or(PointState::queued);
      row.attempts = rows.int64(4);
      row.reused = rows.int64(5) != 0;
      row.reason = rows.optional_text(6);
      row.worker = rows.optional_text(7);
      if (!rows.is_null(8)) row.finished_at = rows.real(8);
      page.rows.push_back(std::move(row));
    }
    return page;
  });
}

namespace {

/// The WHERE clause of a results query: each filter adds one comparison on a bound JSON path
/// (?4, ?5, ...); operators come from a fixed list, never from the request text.
std::string results_where(const std::vector<ParameterFilter>& filters) {
  static const char* const kOps[] = {"=", "!=", "<", "<=", ">", ">="};
  std::string sql =
      " FROM points p JOIN results r ON r.hash = p.hash"
      " WHERE p.sweep_id = ?1 AND p.state = 'done' AND p.idx >= ?2";
  int parameter = 4;
  for (const ParameterFilter& f : filters) {
    bool known = false;
    for (const char* op : kOps) known = known || f.op == op;
    if (!known) throw std::invalid_argument("unknown filter operator " + f.op);
    sql += " AND json_extract(p.parameters, ?" + std::to_string(parameter) + ") " + f.op + " ?" +
           std::to_string(parameter + 1);
    parameter += 2;
  }
  return sql;
}

void bind_filters(Statement& statement, const std::vector<ParameterFilter>& filters) {
  int parameter = 4;
  for (const ParameterFilter& f : filters) {
    statement.bind(parameter, "$.\"" + f.key + "\"");
    if (f.number) {
      statement.bind(parameter + 1, *f.number);
    } else {
      statement.bind(parameter + 1, f.text);
    }
    parameter += 2;
  }
}

}  // namespace

Page<ResultRow> Store::results(std::int64_t sweep_id, const std::vector<ParameterFilter>& filters,
                               std::int64_t cursor, std::int64_t limit) {
  return with_reader([&](Connection& db) {
    require_sweep(db, sweep_id);
    Statement rows(db, "SELECT p.idx, p.hash, p.parameters, r.result" + results_where(filters) +
                           " ORDER BY p.idx LIMIT ?3");
    rows.bind(1, sweep_id).bind(2, cursor).bind(3, limit + 1);
    bind_filters(rows, filters);
    Page<ResultRow> page;
    while (rows.step()) {
      if (static_cast<std::int64_t>(page.rows.size()) == limit) {
        page.next_cursor = rows.int64(0);
        break;
      }
      page.rows.push_back({rows.int64(0), rows.text(1), rows.text(2), rows.text(3)});
    }
    return page;
  });
}

std::optional<std::int64_t> Store::result_cursor_after(std::int64_t sweep_id,
                                                       const std::vector<ParameterFilter>& filters,
                                                       std::int64_t cursor, std::int64_t count) {
  return with_reader([&](Connection& db) -> std::optional<std::int64_t> {
    require_sweep(db, sweep_id);
    Statement next(db,
                   "SELECT p.idx" + results_where(filters) + " ORDER BY p.idx LIMIT 1 OFFSET ?3");
    next.bind(1, sweep_id).bind(2, cursor).bind(3, count);
    bind_filters(next, filters);
    if (!next.step()) return std::nullopt;
    return next.int64(0);
  });
}

std::optional<std::string> Store::scene(const std::string& hash) {
  return with_reader([&](Connection& db) -> std::optional<std::string> {
    Statement scene(db, "SELECT scene FROM scenes WHERE hash = ?1");
    if (!scene.bind(1, hash).step()) return std::nullopt;
    return scene.text(0);
  });
}

std::optional<std::string> Store::spec(std::int64_t sweep_id) {
  return with_reader([&](Connection& db) -> std::optional<std::string> {
    Statement spec(db, "SELECT spec FROM sweeps WHERE id = ?1");
    if (!spec.bind(1, sweep_id).step()) return std::nullopt;
    return spec.text(0);
  });
}

bool Store::read_done_points(std::int64_t sweep_id, const SweepRecordFn& on_sweep,
                             const DonePointFn& on_point) {
  return with_reader(
      [&](Connection& db) { return read_done_points_on(db, sweep_id, on_sweep, on_point); });
}

bool read_done_points(const std::string& path, std::optional<std::int64_t> sweep_id,
                      const SweepRecordFn& on_sweep, const DonePointFn& on_point) {
  Connection db(path, OpenMode::read_only, StoreOptions{}.busy_timeout_ms);
  ReadTransaction tx(db);  // the sweep's row and its points: one snapshot of a running sweep
  return read_done_points_on(db, sweep_id, on_sweep, on_point);
}

}  // namespace sphbim::store
