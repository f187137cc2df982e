// The store against a real SQLite file: schema, submission, reuse, claims, states.

#include "service/store.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "service/schema.hpp"
#include "temp_dir.hpp"

namespace sphbim::service {
namespace {

using testing::TempDir;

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
}

}  // namespace
}  // namespace sphbim::service
