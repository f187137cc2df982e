#include "store/schema.hpp"

#include <string>

#include "store/store.hpp"

namespace sphbim::store {

namespace {

// Migration 1: sweeps, the canonical scene of every point hash, points, results.
//  - scenes and results are keyed by the point hash (canonical scene + engine version), so a
//    result is shared by every sweep that contains its point and survives a sweep's deletion;
//  - points reference their scene, so each result can be reproduced from the database alone;
//  - a sweep's state is derived from its points' states and is never stored.
constexpr std::string_view kMigration1 = R"sql(
CREATE TABLE sweeps (
  id               INTEGER PRIMARY KEY AUTOINCREMENT,
  created_at       REAL    NOT NULL,
  request          TEXT    NOT NULL,
  spec             TEXT    NOT NULL,
  axis_keys        TEXT    NOT NULL,
  engine_version   TEXT    NOT NULL,
  force            INTEGER NOT NULL DEFAULT 0 CHECK (force IN (0, 1)),
  cancel_requested INTEGER NOT NULL DEFAULT 0 CHECK (cancel_requested IN (0, 1)),
  idempotency_key  TEXT    UNIQUE,
  total            INTEGER NOT NULL CHECK (total >= 0)
) STRICT;

CREATE TABLE scenes (
  hash           TEXT PRIMARY KEY,
  engine_version TEXT NOT NULL,
  scene          TEXT NOT NULL
) STRICT;

CREATE TABLE points (
  sweep_id    INTEGER NOT NULL REFERENCES sweeps (id) ON DELETE CASCADE,
  idx         INTEGER NOT NULL,
  hash        TEXT    NOT NULL REFERENCES scenes (hash),
  parameters  TEXT    NOT NULL,
  state       TEXT    NOT NULL
              CHECK (state IN ('queued', 'running', 'done', 'failed', 'cancelled')),
  attempts    INTEGER NOT NULL DEFAULT 0,
  reused      INTEGER NOT NULL DEFAULT 0 CHECK (reused IN (0, 1)),
  worker      TEXT,
  claim_token INTEGER,
  claimed_at  REAL,
  finished_at REAL,
  reason      TEXT,
  PRIMARY KEY (sweep_id, idx)
) STRICT;

CREATE INDEX points_queued   ON points (sweep_id, idx) WHERE state = 'queued';
CREATE INDEX points_by_state ON points (sweep_id, state, idx);
CREATE INDEX points_finished ON points (sweep_id, finished_at);
CREATE INDEX points_by_hash  ON points (hash);
CREATE INDEX points_reused   ON points (sweep_id) WHERE reused = 1;

CREATE TABLE results (
  hash           TEXT PRIMARY KEY REFERENCES scenes (hash),
  engine_version TEXT NOT NULL,
  result         TEXT NOT NULL,
  computed_at    REAL NOT NULL,
  seconds        REAL NOT NULL
) STRICT;
)sql";

// Migration 2: counts of a sweep's points per state, kept on the sweep's row by triggers, so
// a status is one row read instead of a count over the points (15-40 ms at 90 000 points).
// The triggers run inside the statement that changes a point, so the counts change in the
// very transaction that changes the states: they always sum to `total`, also after a crash
// (a rolled-back transaction rolls back both). `attempted` counts the points claimed or
// finished here (running, done or failed, not reused): it tells a pending sweep from a
// running one. Existing sweeps are counted once, here.
constexpr std::string_view kMigration2 = R"sql(
ALTER TABLE sweeps ADD COLUMN queued    INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweeps ADD COLUMN running   INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweeps ADD COLUMN done      INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweeps ADD COLUMN failed    INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweeps ADD COLUMN cancelled INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweeps ADD COLUMN reused    INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweeps ADD COLUMN attempted INTEGER NOT NULL DEFAULT 0;

UPDATE sweeps SET
  queued    = (SELECT count(*) FROM points WHERE sweep_id = sweeps.id AND state = 'queued'),
  running   = (SELECT count(*) FROM points WHERE sweep_id = sweeps.id AND state = 'running'),
  done      = (SELECT count(*) FROM points WHERE sweep_id = sweeps.id AND state = 'done'),
  failed    = (SELECT count(*) FROM points WHERE sweep_id = sweeps.id AND state = 'failed'),
  cancelled = (SELECT count(*) FROM points WHERE sweep_id = sweeps.id AND state = 'cancelled'),
  reused    = (SELECT count(*) FROM points WHERE sweep_id = sweeps.id AND reused = 1),
  attempted = (SELECT count(*) FROM points WHERE sweep_id = sweeps.id
                 AND state IN ('running', 'done', 'failed') AND reused = 0);

CREATE TRIGGER points_counted_insert AFTER INSERT ON points BEGIN
  UPDATE sweeps SET
    queued    = queued    + (NEW.state = 'queued'),
    running   = running   + (NEW.state = 'running'),
    done      = done      + (NEW.state = 'done'),
    failed    = failed    + (NEW.state = 'failed'),
    cancelled = cancelled + (NEW.state = 'cancelled'),
    reused    = reused    + (NEW.reused = 1),
    attempted = attempted + (NEW.state IN ('running', 'done', 'failed') AND NEW.reused = 0)
  WHERE id = NEW.sweep_id;
END;

CREATE TRIGGER points_counted_update AFTER UPDATE OF state, reused ON points
WHEN OLD.state IS NOT NEW.state OR OLD.reused IS NOT NEW.reused
BEGIN
  UPDATE sweeps SET
    queued    = queued    + (NEW.state = 'queued')    - (OLD.state = 'queued'),
    running   = running   + (NEW.state = 'running')   - (OLD.state = 'running'),
    done      = done      + (NEW.state = 'done')      - (OLD.state = 'done'),
    failed    = failed    + (NEW.state = 'failed')    - (OLD.state = 'failed'),
    cancelled = cancelled + (NEW.state = 'cancelled') - (OLD.state = 'cancelled'),
    reused    = reused    + (NEW.reused = 1)          - (OLD.reused = 1),
    attempted = attempted
                + (NEW.state IN ('running', 'done', 'failed') AND NEW.reused = 0)
                - (OLD.state IN ('running', 'done', 'failed') AND OLD.reused = 0)
  WHERE id = NEW.sweep_id;
END;

-- A point never moves to another sweep.
CREATE TRIGGER points_stay_in_their_sweep BEFORE UPDATE OF sweep_id ON points
WHEN OLD.sweep_id IS NOT NEW.sweep_id
BEGIN
  SELECT RAISE(ABORT, 'a point cannot move to another sweep');
END;

CREATE TRIGGER points_counted_delete AFTER DELETE ON points BEGIN
  UPDATE sweeps SET
    queued    = queued    - (OLD.state = 'queued'),
    running   = running   - (OLD.state = 'running'),
    done      = done      - (OLD.state = 'done'),
    failed    = failed    - (OLD.state = 'failed'),
    cancelled = cancelled - (OLD.state = 'cancelled'),
    reused    = reused    - (OLD.reused = 1),
    attempted = attempted - (OLD.state IN ('running', 'done', 'failed') AND OLD.reused = 0)
  WHERE id = OLD.sweep_id;
END;
)sql";

// Migration 3: the counts of migration 2 are kept by the store (Store::CountChanges: one
// UPDATE of the sweep's row per write transaction, in that transaction) rather than by
// triggers, which cost 7-10 us per changed point per statement. The counts themselves, and
// the trigger that keeps a point in its sweep, stay.
constexpr std::string_view kMigration3 = R"sql(
DROP TRIGGER points_counted_insert;
DROP TRIGGER points_counted_update;
DROP TRIGGER points_counted_delete;
)sql";

// Migration 4: fewer index entries to change per point, each transition of a point's state
// having cost a delete and an insert in every index that holds the state or finished_at:
//  - points_reused served the counts before migration 2; nothing reads it since;
//  - points_by_state and points_by_hash go: cancel reads points_queued, retry and the
//    points listing read the primary key; the store keeps the hashes of the running points
//    in memory (a twin waits for them), and recovery at startup scans the table once;
//  - points_finished only holds finished points: a queued point is in no index but the
//    primary key and points_queued.
constexpr std::string_view kMigration4 = R"sql(
DROP INDEX points_reused;
DROP INDEX points_by_state;
DROP INDEX points_by_hash;
DROP INDEX points_finished;
CREATE INDEX points_finished ON points (sweep_id, finished_at) WHERE finished_at IS NOT NULL;
)sql";

}  // namespace

const std::vector<std::string_view>& schema_migrations() {
  static const std::vector<std::string_view> migrations = {kMigration1, kMigration2, kMigration3,
                                                           kMigration4};
  return migrations;
}

int migrate(Connection& db) {
  {
    ImmediateTransaction tx(db);
    db.exec(
        "CREATE TABLE IF NOT EXISTS schema_migrations ("
        " version INTEGER PRIMARY KEY, applied_at REAL NOT NULL) STRICT");
    tx.commit();
  }
  const auto& migrations = schema_migrations();
  const int known = static_cast<int>(migrations.size());
  for (;;) {
    ImmediateTransaction tx(db);
    int version = 0;
    {
      Statement current(db, "SELECT coalesce(max(version), 0) FROM schema_migrations");
      current.step();
      version = static_cast<int>(current.int64(0));
    }
    if (version > known) {
      throw SqliteError(SQLITE_ERROR, "the database has schema version " + std::to_string(version) +
                                          "; this build knows up to " + std::to_string(known));
    }
    if (version == known) return version;
    db.exec(std::string(migrations[static_cast<std::size_t>(version)]));
    Statement record(db, "INSERT INTO schema_migrations (version, applied_at) VALUES (?1, ?2)");
    record.bind(1, version + 1).bind(2, unix_now()).run();
    tx.commit();
  }
}

}  // namespace sphbim::store
