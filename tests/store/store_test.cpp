// The store against a real SQLite file: schema, submission, reuse, claims, states.

#include "store/store.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../common/point_counts.hpp"
#include "../common/temp_dir.hpp"
#include "store/schema.hpp"

namespace sphbim::store {
namespace {

using test_support::TempDir;
using testing::expect_counts_match_the_points;

NewSweep make_sweep(int points, const std::string& prefix = "h", bool force = false) {
  NewSweep sweep;
  sweep.request = R"({"n":)" + std::to_string(points) + prefix + "}";
  sweep.spec = "{}";
  sweep.axis_keys = {"x"};
  sweep.engine_version = "test";
  sweep.force = force;
  for (int i = 0; i < points; ++i) {
    sweep.points.push_back({i, prefix + std::to_string(i), R"({"x":)" + std::to_string(i) + "}",
                            R"({"x":)" + std::to_string(i) + "}"});
  }
  return sweep;
}

TEST(Store, MigrationsCreateTheSchemaOnceAndReopenCleanly) {
  TempDir dir;
  {
    Store store(dir.file("a.db"));
    EXPECT_EQ(store.schema_version(), static_cast<int>(schema_migrations().size()));
  }
  Store again(dir.file("a.db"));
  EXPECT_EQ(again.schema_version(), static_cast<int>(schema_migrations().size()));
}

TEST(Store, ConnectionsUseWalFullSyncAndForeignKeys) {
  TempDir dir;
  Store store(dir.file("a.db"));
  Connection db(dir.file("a.db"), OpenMode::read_only);
  Statement mode(db, "PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.text(0), "wal");
  Statement fk(db, "PRAGMA foreign_keys");
  ASSERT_TRUE(fk.step());
  EXPECT_EQ(fk.int64(0), 1);
  Statement sync(db, "PRAGMA synchronous");
  ASSERT_TRUE(sync.step());
  EXPECT_EQ(sync.int64(0), 2);  // FULL
}

TEST(Store, ReaderConnectionsRefuseWrites) {
  TempDir dir;
  Store store(dir.file("a.db"));
  Connection db(dir.file("a.db"), OpenMode::read_only);
  EXPECT_THROW(db.exec("DELETE FROM sweeps"), SqliteError);
}

TEST(Store, ASubmittedSweepHasAllItsPointsQueued) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto outcome = store.create_sweep(make_sweep(10));
  ASSERT_TRUE(outcome.created);
  const auto status = store.sweep(outcome.sweep_id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->total, 10);
  EXPECT_EQ(status->counts.queued, 10);
  EXPECT_EQ(status->counts.total(), status->total);
  EXPECT_EQ(status->state, SweepState::pending);
}

TEST(Store, IdempotencyKeyReplaysTheSameSweepAndRefusesAnotherBody) {
  TempDir dir;
  Store store(dir.file("a.db"));
  NewSweep sweep = make_sweep(3);
  sweep.idempotency_key = "key-1";
  const auto first = store.create_sweep(sweep);
  const auto replay = store.create_sweep(sweep);
  EXPECT_TRUE(first.created);
  EXPECT_FALSE(replay.created);
  EXPECT_EQ(first.sweep_id, replay.sweep_id);
  NewSweep other = make_sweep(4);
  other.idempotency_key = "key-1";
  EXPECT_THROW(store.create_sweep(other), Conflict);
}

TEST(Store, ClaimCompleteAndAStaleClaimCannotLand) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto id = store.create_sweep(make_sweep(1)).sweep_id;
  auto claim = store.claim("w");
  ASSERT_TRUE(claim);
  EXPECT_EQ(claim->attempts, 1);
  EXPECT_EQ(claim->scene, R"({"x":0})");
  EXPECT_FALSE(store.claim("w"));  // nothing else queued
  Claim stale = *claim;
  stale.token += 1;
  EXPECT_FALSE(store.complete(stale, R"({"r":1})", 0.1));
  EXPECT_FALSE(store.fail(stale, "no"));
  EXPECT_TRUE(store.complete(*claim, R"({"r":1})", 0.1));
  EXPECT_FALSE(store.complete(*claim, R"({"r":2})", 0.1));  // already done
  const auto status = store.sweep(id);
  EXPECT_EQ(status->counts.done, 1);
  EXPECT_EQ(status->state, SweepState::done);
  const auto results = store.results(id, {}, 0, 10);
  ASSERT_EQ(results.rows.size(), 1u);
  EXPECT_EQ(results.rows[0].result, R"({"r":1})");
}

TEST(Store, RecoveryRequeuesRunningPointsAndInvalidatesTheirClaims) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto id = store.create_sweep(make_sweep(2)).sweep_id;
  const auto claim = store.claim("w");
  ASSERT_TRUE(claim);
  EXPECT_EQ(store.recover(), 1);
  EXPECT_EQ(store.sweep(id)->counts.queued, 2);
  EXPECT_FALSE(store.complete(*claim, "{}", 0));
  const auto again = store.claim("w");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->index, claim->index);
  EXPECT_EQ(again->attempts, 2);
}

TEST(Store, APointInterruptedTooOftenFailsInsteadOfLooping) {
  TempDir dir;
  StoreOptions options;
  options.max_attempts = 2;
  Store store(dir.file("a.db"), options);
  const auto id = store.create_sweep(make_sweep(1)).sweep_id;
  ASSERT_TRUE(store.claim("w"));
  store.recover();
  ASSERT_TRUE(store.claim("w"));
  store.recover();
  const auto points = store.points(id, PointState::failed, 0, 10);
  ASSERT_EQ(points.rows.size(), 1u);
  EXPECT_NE(points.rows[0].reason->find("interrupted 2 times"), std::string::npos);
}

TEST(Store, AResultIsReusedByALaterSweepUnlessForced) {
  TempDir dir;
  Store store(dir.file("a.db"));
  store.create_sweep(make_sweep(2));
  while (auto claim = store.claim("w")) store.complete(*claim, R"({"r":1})", 0);
  NewSweep overlap = make_sweep(4);
  overlap.request += "2";
  const auto id = store.create_sweep(overlap).sweep_id;
  auto status = store.sweep(id);
  EXPECT_EQ(status->counts.done, 2);
  EXPECT_EQ(status->reused, 2);
  EXPECT_EQ(status->counts.queued, 2);
  int claimed = 0;
  while (auto claim = store.claim("w")) {
    EXPECT_GE(claim->index, 2);
    store.complete(*claim, R"({"r":2})", 0);
    ++claimed;
  }
  EXPECT_EQ(claimed, 2);
  NewSweep forced = make_sweep(2, "h", true);
  forced.request += "3";
  const auto forced_id = store.create_sweep(forced).sweep_id;
  EXPECT_EQ(store.sweep(forced_id)->counts.queued, 2);
}

TEST(Store, ADuplicatePointQueuedBehindItsTwinIsReusedAtClaim) {
  TempDir dir;
  Store store(dir.file("a.db"));
  NewSweep sweep = make_sweep(2);
  sweep.points[1].hash = sweep.points[0].hash;
  const auto id = store.create_sweep(sweep).sweep_id;
  auto claim = store.claim("w");
  ASSERT_TRUE(claim);
  store.complete(*claim, "{}", 0);
  EXPECT_FALSE(store.claim("w"));
  const auto status = store.sweep(id);
  EXPECT_EQ(status->counts.done, 2);
  EXPECT_EQ(status->reused, 1);
}

TEST(Store, CancelStopsQueuedPointsAndKeepsFinishedResults) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto id = store.create_sweep(make_sweep(5)).sweep_id;
  auto done = store.claim("w");
  store.complete(*done, R"({"r":1})", 0);
  auto running = store.claim("w");
  EXPECT_EQ(store.cancel(id), 3);
  EXPECT_FALSE(store.claim("w"));
  auto status = store.sweep(id);
  EXPECT_EQ(status->state, SweepState::running);
  EXPECT_THROW(store.remove(id), Conflict);
  EXPECT_TRUE(store.complete(*running, R"({"r":1})", 0));
  status = store.sweep(id);
  EXPECT_EQ(status->counts.done, 2);
  EXPECT_EQ(status->counts.cancelled, 3);
  EXPECT_EQ(status->state, SweepState::cancelled);
  EXPECT_EQ(store.retry(id), 3);
  EXPECT_EQ(store.sweep(id)->counts.queued, 3);
}

TEST(Store, RetryRequeuesOnlyFailedAndCancelledPoints) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto id = store.create_sweep(make_sweep(3)).sweep_id;
  auto a = store.claim("w");
  store.complete(*a, "{}", 0);
  auto b = store.claim("w");
  store.fail(*b, "boom");
  auto c = store.claim("w");
  store.complete(*c, "{}", 0);
  EXPECT_EQ(store.sweep(id)->state, SweepState::failed);
  EXPECT_EQ(store.retry(id), 1);
  auto again = store.claim("w");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->index, b->index);
}

TEST(Store, DeleteRemovesATerminalSweepButKeepsResultsForReuse) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto id = store.create_sweep(make_sweep(1)).sweep_id;
  store.complete(*store.claim("w"), "{}", 0);
  store.remove(id);
  EXPECT_FALSE(store.sweep(id));
  EXPECT_THROW(store.remove(id), NotFound);
  NewSweep again = make_sweep(1);
  again.request += "x";
  EXPECT_EQ(store.sweep(store.create_sweep(again).sweep_id)->counts.done, 1);
}

TEST(Store, PagesOfPointsAndResultsFollowTheCursor) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto id = store.create_sweep(make_sweep(25)).sweep_id;
  while (auto claim = store.claim("w")) store.complete(*claim, "{}", 0);
  std::int64_t cursor = 0;
  std::int64_t seen = 0;
  for (;;) {
    const auto page = store.results(id, {}, cursor, 10);
    for (const auto& row : page.rows) EXPECT_EQ(row.index, seen++);
    if (!page.next_cursor) break;
    cursor = *page.next_cursor;
  }
  EXPECT_EQ(seen, 25);
  ParameterFilter at_least{"x", ">=", "20", 20.0};
  EXPECT_EQ(store.results(id, {at_least}, 0, 100).rows.size(), 5u);
  ParameterFilter equal{"x", "=", "7", 7.0};
  const auto one = store.results(id, {equal}, 0, 100);
  ASSERT_EQ(one.rows.size(), 1u);
  EXPECT_EQ(one.rows[0].index, 7);
  EXPECT_EQ(store.points(id, std::nullopt, 20, 100).rows.size(), 5u);
}

TEST(Store, SweepListIsNewestFirstWithStateFilterAndCursor) {
  TempDir dir;
  Store store(dir.file("a.db"));
  for (int i = 0; i < 5; ++i) {
    NewSweep sweep = make_sweep(1, "s" + std::to_string(i));
    store.create_sweep(sweep);
  }
  store.cancel(2);
  auto page = store.sweeps(std::nullopt, std::nullopt, 2);
  ASSERT_EQ(page.rows.size(), 2u);
  EXPECT_EQ(page.rows[0].id, 5);
  ASSERT_TRUE(page.next_cursor);
  page = store.sweeps(std::nullopt, page.next_cursor, 10);
  EXPECT_EQ(page.rows.size(), 3u);
  const auto cancelled = store.sweeps(SweepState::cancelled, std::nullopt, 10);
  ASSERT_EQ(cancelled.rows.size(), 1u);
  EXPECT_EQ(cancelled.rows[0].id, 2);
  // With a filter, the cursor is the next matching sweep: no empty page before the end.
  store.cancel(4);
  auto first = store.sweeps(SweepState::cancelled, std::nullopt, 1);
  ASSERT_EQ(first.rows.size(), 1u);
  EXPECT_EQ(first.rows[0].id, 4);
  ASSERT_TRUE(first.next_cursor);
  EXPECT_EQ(*first.next_cursor, 2);
  const auto last = store.sweeps(SweepState::cancelled, first.next_cursor, 1);
  ASSERT_EQ(last.rows.size(), 1u);
  EXPECT_EQ(last.rows[0].id, 2);
  EXPECT_FALSE(last.next_cursor);
}

TEST(Store, KeptCountsFollowEveryWritePath) {
  TempDir dir;
  Store store(dir.file("a.db"));
  const auto a = store.create_sweep(make_sweep(40)).sweep_id;
  expect_counts_match_the_points(store, a);
  // Claims, completions, failures, a stale completion, a release.
  auto batch = store.claim_batch("w", 10);
  ASSERT_EQ(batch.size(), 10u);
  expect_counts_match_the_points(store, a);
  std::vector<Completion> completions;
  for (std::size_t i = 0; i < 6; ++i) completions.push_back({batch[i], R"({"r":1})", {}, 0});
  completions.push_back({batch[6], std::nullopt, "boom", 0});
  Claim stale = batch[7];
  stale.token += 1000;
  completions.push_back({stale, R"({"r":1})", {}, 0});
  EXPECT_EQ(store.complete_batch(completions), 7);
  store.release({batch[8], batch[9]});
  expect_counts_match_the_points(store, a);
  EXPECT_EQ(store.sweep(a)->state, SweepState::running);
  // A sweep reusing the finished results, and one forcing them.
  NewSweep reuse = make_sweep(10);
  reuse.request += "again";
  const auto b = store.create_sweep(reuse).sweep_id;
  expect_counts_match_the_points(store, b);
  EXPECT_EQ(store.sweep(b)->reused, 6);
  EXPECT_EQ(store.sweep(b)->state, SweepState::pending);
  // Cancel, retry, recovery (requeue and give up), the CLI's direct outcomes.
  store.claim_batch("w", 3);
  EXPECT_GT(store.cancel(a), 0);
  expect_counts_match_the_points(store, a);
  EXPECT_GT(store.retry(a), 0);
  expect_counts_match_the_points(store, a);
  store.claim_batch("w", 5);
  EXPECT_GT(store.recover(), 0);
  expect_counts_match_the_points(store, a);
  expect_counts_match_the_points(store, b);
  const auto queued = store.points(b, PointState::queued, 0, 100);
  std::vector<DirectOutcome> outcomes;
  for (const auto& p : queued.rows) {
    outcomes.push_back({p.index, p.index % 2 ? std::optional<std::string>("{}") : std::nullopt,
                        "cli failure", 0, "cli"});
  }
  EXPECT_EQ(store.record(b, outcomes), static_cast<std::int64_t>(outcomes.size()));
  expect_counts_match_the_points(store, b);
  // Delete: the other sweep's counts are untouched.
  while (!store.claim_batch("w", 100).empty()) {
  }
  store.recover();
  store.cancel(a);
  store.remove(a);
  expect_counts_match_the_points(store, b);
}

TEST(Store, MigrationTwoCountsTheSweepsOfAnOlderFile) {
  TempDir dir;
  const std::string path = dir.file("v1.db");
  {
    // A file as the first release wrote it: migration 1 only, a sweep with points in every
    // state, whose counts nothing kept.
    Connection db(path, OpenMode::read_write_create);
    db.exec(
        "CREATE TABLE schema_migrations (version INTEGER PRIMARY KEY, applied_at REAL NOT NULL)"
        " STRICT");
    db.exec(std::string(schema_migrations().at(0)));
    db.exec("INSERT INTO schema_migrations VALUES (1, 0)");
    db.exec(
        "INSERT INTO sweeps (id, created_at, request, spec, axis_keys, engine_version, total)"
        " VALUES (1, 0, '{}', '{}', '[]', 'test', 6)");
    const char* states[] = {"queued", "queued", "running", "done", "failed", "cancelled"};
    for (int i = 0; i < 6; ++i) {
      db.exec("INSERT INTO scenes VALUES ('h" + std::to_string(i) + "', 'test', '{}')");
      db.exec("INSERT INTO points (sweep_id, idx, hash, parameters, state, reused) VALUES (1, " +
              std::to_string(i) + ", 'h" + std::to_string(i) + "', '{}', '" + states[i] + "', " +
              (i == 3 ? "1" : "0") + ")");
    }
  }
  Store store(path);
  EXPECT_EQ(store.schema_version(), static_cast<int>(schema_migrations().size()));
  const auto status = store.sweep(1);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->counts.queued, 2);
  EXPECT_EQ(status->counts.running, 1);
  EXPECT_EQ(status->counts.done, 1);
  EXPECT_EQ(status->counts.failed, 1);
  EXPECT_EQ(status->counts.cancelled, 1);
  EXPECT_EQ(status->reused, 1);
  EXPECT_EQ(status->state, SweepState::running);
  expect_counts_match_the_points(store, 1);
}

TEST(Store, ClaimsTakeEachHashOncePerBatchAndReuseTheRest) {
  TempDir dir;
  Store store(dir.file("a.db"));
  NewSweep sweep = make_sweep(6);
  sweep.points[3].hash = sweep.points[1].hash;  // a twin inside the batch
  const auto id = store.create_sweep(sweep).sweep_id;
  const auto batch = store.claim_batch("w", 6);
  ASSERT_EQ(batch.size(), 5u);
  for (const Claim& c : batch) EXPECT_NE(c.index, 3);
  std::vector<Completion> completions;
  for (const Claim& c : batch) completions.push_back({c, "{}", {}, 0});
  EXPECT_EQ(store.complete_batch(completions), 5);
  EXPECT_TRUE(store.claim_batch("w", 6).empty());  // the twin is done on the way, reused
  const auto status = store.sweep(id);
  EXPECT_EQ(status->counts.done, 6);
  EXPECT_EQ(status->reused, 1);
  expect_counts_match_the_points(store, id);
}

TEST(Store, ATwinOfARunningPointWaitsForItsResultAlsoAfterAReopen) {
  TempDir dir;
  NewSweep sweep = make_sweep(3);
  sweep.points[2].hash = sweep.points[0].hash;
  std::int64_t id = 0;
  Claim first;
  {
    Store store(dir.file("a.db"));
    id = store.create_sweep(sweep).sweep_id;
    const auto batch = store.claim_batch("w", 1);
    ASSERT_EQ(batch.size(), 1u);
    first = batch[0];
    ASSERT_EQ(first.index, 0);
    // Point 1 is claimed; point 2 (the twin of the running point 0) is not, in a later claim.
    const auto next = store.claim_batch("w", 5);
    ASSERT_EQ(next.size(), 1u);
    EXPECT_EQ(next[0].index, 1);
    store.complete(next[0], "{}", 0);
  }
  // Another Store on the file (no recovery): point 0 is still running, its twin still waits.
  Store store(dir.file("a.db"));
  EXPECT_TRUE(store.claim_batch("w", 5).empty());
  EXPECT_TRUE(store.complete(first, "{}", 0));
  EXPECT_TRUE(store.claim_batch("w", 5).empty());  // the twin is done on the way, reused
  const auto status = store.sweep(id);
  EXPECT_EQ(status->counts.done, 3);
  EXPECT_EQ(status->reused, 1);
  expect_counts_match_the_points(store, id);
}

TEST(Connection, StatementsOfTheSameTextReuseAPreparedOneAndMayOverlap) {
  TempDir dir;
  Connection db(dir.file("c.db"), OpenMode::read_write_create);
  db.exec("CREATE TABLE t (x INTEGER)");
  db.exec("INSERT INTO t VALUES (1), (2)");
  for (int round = 0; round < 3; ++round) {
    Statement outer(db, "SELECT x FROM t ORDER BY x");
    ASSERT_TRUE(outer.step());
    EXPECT_EQ(outer.int64(0), 1);
    {
      Statement inner(db, "SELECT x FROM t ORDER BY x");  // the same text, still in use above
      ASSERT_TRUE(inner.step());
      EXPECT_EQ(inner.int64(0), 1);
    }
    ASSERT_TRUE(outer.step());
    EXPECT_EQ(outer.int64(0), 2);
    EXPECT_FALSE(outer.step());
  }
  Statement bound(db, "SELECT ?1");
  EXPECT_TRUE(bound.bind(1, 7).step());
  EXPECT_EQ(bound.int64(0), 7);
}

TEST(Connection, DurabilityIsSetPerTransactionAndFullByDefault) {
  TempDir dir;
  Connection db(dir.file("d.db"), OpenMode::read_write_create);
  const auto synchronous = [&] {
    Statement q(db, "PRAGMA synchronous");
    q.step();
    return q.int64(0);
  };
  EXPECT_EQ(synchronous(), 2);  // FULL
  {
    ImmediateTransaction tx(db, Durability::relaxed);
    EXPECT_EQ(synchronous(), 1);  // NORMAL
    tx.commit();
  }
  {
    ImmediateTransaction tx(db);
    EXPECT_EQ(synchronous(), 2);
    tx.commit();
  }
}

}  // namespace
}  // namespace sphbim::store
