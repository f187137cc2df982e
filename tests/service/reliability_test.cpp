// The promises of docs/service.md, each against the real sphbim-server binary: kill -9 after
// a 202 and mid-sweep, failing points and retry, cancel, SIGTERM.

#include <signal.h>

#include <map>

#include "../common/point_counts.hpp"
#include "server_harness.hpp"
#include "store/store.hpp"

namespace sphbim::service::testing {
namespace {

using store::PointState;
using store::Store;
using store::testing::expect_counts_match_the_points;

/// TEST ONLY: slow points (SPHBIM_TEST_FAULTS, see engine_compute.hpp).
std::vector<std::pair<std::string, std::string>> slow(int ms) {
  return {{"SPHBIM_TEST_FAULTS", "delay_ms:" + std::to_string(ms)}};
}

std::map<std::int64_t, Json> rows_by_index(const Json& results) {
  std::map<std::int64_t, Json> rows;
  for (const Json& row : results.at("items")) rows[row.at("index")] = without_timing(row);
  return rows;
}

std::int64_t count(const Json& status, const char* state) {
  return status.at("counts").at(state).get<std::int64_t>();
}

TEST(Reliability, KillRightAfterThe202KeepsTheWholeSweep) {
  ServerHarness h;
  h.start(slow(500));
  const Json spec = grid_spec(6);
  const std::int64_t id = h.submit(spec);
  h.process().kill9();
  h.start();
  const Json status = h.status(id);
  EXPECT_EQ(status.at("total"), 36);
  EXPECT_EQ(count(status, "queued") + count(status, "running") + count(status, "done") +
                count(status, "failed") + count(status, "cancelled"),
            36);
  EXPECT_EQ(count(status, "running"), 0);  // recovery ran before the workers
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  EXPECT_EQ(h.status(id).at("state"), "done");
  EXPECT_EQ(h.results(id).at("items").size(), 36u);
}

TEST(Reliability, KillMidSweepThenRestartFinishesEveryPointExactlyOnce) {
  const Json spec = grid_spec(8);
  // The reference: the same sweep, uninterrupted.
  ServerHarness reference("reference.db");
  reference.start();
  const std::int64_t ref_id = reference.submit(spec);
  ASSERT_TRUE(eventually([&] { return reference.terminal(ref_id); }));
  const auto expected = rows_by_index(reference.results(ref_id));
  ASSERT_EQ(expected.size(), 64u);

  ServerHarness h;
  h.start(slow(15));
  const std::int64_t id = h.submit(spec);
  ASSERT_TRUE(eventually([&] { return count(h.status(id), "done") >= 10; }));
  h.process().kill9();
  // What was finished before the kill, straight from the file.
  std::map<std::int64_t, std::string> finished_before;
  {
    Store store(h.db());
    const auto page = store.points(id, PointState::done, 0, 1000);
    for (const auto& p : page.rows) finished_before[p.index] = std::to_string(*p.finished_at);
    ASSERT_LT(finished_before.size(), 64u) << "the sweep finished before the kill";
  }
  h.start();
  EXPECT_EQ(count(h.status(id), "running"), 0);
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  const Json status = h.status(id);
  EXPECT_EQ(status.at("state"), "done");
  EXPECT_EQ(count(status, "done"), 64);
  {
    Store store(h.db());
    for (const auto& p : store.points(id, std::nullopt, 0, 1000).rows) {
      EXPECT_EQ(p.state, PointState::done);
      const auto before = finished_before.find(p.index);
      if (before != finished_before.end()) {
        // A point finished before the kill was not computed again.
        EXPECT_EQ(std::to_string(*p.finished_at), before->second) << "point " << p.index;
        EXPECT_EQ(p.attempts, 1) << "point " << p.index;
      }
    }
  }
  const auto rows = rows_by_index(h.results(id));
  ASSERT_EQ(rows.size(), 64u);
  for (const auto& [index, row] : rows) {
    Json a = row, b = expected.at(index);
    EXPECT_EQ(a, b) << "point " << index;
  }
}

TEST(Reliability, KeptCountsMatchThePointsAfterKillAndRecovery) {
  ServerHarness h;
  h.start(slow(15));
  const std::int64_t id = h.submit(grid_spec(8));
  ASSERT_TRUE(eventually([&] { return count(h.status(id), "done") >= 10; }));
  h.process().kill9();
  {
    // The file as the kill left it: points running, and counts committed with them.
    Store store(h.db());
    expect_counts_match_the_points(store, id);
    EXPECT_EQ(store.sweep(id)->counts.total(), 64);
  }
  h.start();
  EXPECT_EQ(count(h.status(id), "running"), 0);
  {
    Store store(h.db());
    expect_counts_match_the_points(store, id);
  }
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  Store store(h.db());
  expect_counts_match_the_points(store, id);
  EXPECT_EQ(store.sweep(id)->counts.done, 64);
}

TEST(Reliability, FailingPointsAreMarkedWithTheirReasonAndRetryRecomputesOnlyThem) {
  ServerHarness h;
  // TEST ONLY: hashes starting with 0-3 throw, 4-7 yield a NaN (about half of the points).
  h.start({{"SPHBIM_TEST_FAULTS", "throw:0,throw:1,throw:2,throw:3,nan:4,nan:5,nan:6,nan:7"}});
  const std::int64_t id = h.submit(grid_spec(6));
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  const Json status = h.status(id);
  EXPECT_EQ(status.at("state"), "failed");
  std::int64_t expected_failures = 0;
  for (const Json& p : h.points(id)) {
    const std::string hash = p.at("hash");
    const char first = hash[0];
    if (first >= '0' && first <= '3') {
      ++expected_failures;
      EXPECT_EQ(p.at("state"), "failed");
      EXPECT_NE(p.at("reason").get<std::string>().find("test fault"), std::string::npos);
    } else if (first >= '4' && first <= '7') {
      ++expected_failures;
      EXPECT_EQ(p.at("state"), "failed");
      EXPECT_NE(p.at("reason").get<std::string>().find("non-finite"), std::string::npos);
    } else {
      EXPECT_EQ(p.at("state"), "done");
    }
  }
  ASSERT_GT(expected_failures, 0);
  EXPECT_EQ(count(status, "failed"), expected_failures);
  EXPECT_EQ(count(status, "done"), 36 - expected_failures);

  h.start();  // the same database, no faults
  const Json retried = h.post("/v1/sweeps/" + std::to_string(id) + ":retry");
  EXPECT_EQ(retried.at("requeued"), expected_failures);
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  EXPECT_EQ(h.status(id).at("state"), "done");
  for (const Json& p : h.points(id)) {
    const char first = p.at("hash").get<std::string>()[0];
    const bool failed_before = first >= '0' && first <= '7';
    EXPECT_EQ(p.at("attempts"), failed_before ? 2 : 1) << p.dump();
  }
  EXPECT_EQ(h.results(id).at("items").size(), 36u);
}

TEST(Reliability, CancelMidSweepStopsQueuedPointsAndKeepsFinishedResults) {
  ServerHarness h;
  h.start(slow(20));
  const std::int64_t id = h.submit(grid_spec(8));
  ASSERT_TRUE(eventually([&] { return count(h.status(id), "done") >= 3; }));
  const Json cancelled = h.post("/v1/sweeps/" + std::to_string(id) + ":cancel");
  EXPECT_GT(cancelled.at("cancelled_now").get<int>(), 0);
  EXPECT_EQ(count(cancelled, "queued"), 0);  // at once
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  const Json status = h.status(id);
  EXPECT_EQ(status.at("state"), "cancelled");
  EXPECT_EQ(count(status, "done") + count(status, "cancelled"), 64);
  EXPECT_EQ(static_cast<std::int64_t>(h.results(id).at("items").size()), count(status, "done"));
  // Retry resumes the cancelled points only.
  h.post("/v1/sweeps/" + std::to_string(id) + ":retry");
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  EXPECT_EQ(count(h.status(id), "done"), 64);
}

TEST(Reliability, SigtermLetsRunningPointsFinishAndExitsZero) {
  ServerHarness h;
  h.start(slow(400));
  const std::int64_t id = h.submit(grid_spec(4));
  ASSERT_TRUE(eventually([&] { return count(h.status(id), "running") >= 1; }));
  EXPECT_EQ(h.process().stop(SIGTERM, 20s), 0);
  Store store(h.db());
  const auto status = store.sweep(id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->counts.running, 0);
  EXPECT_GE(status->counts.done, 1);
  EXPECT_EQ(status->counts.total(), 16);
}

}  // namespace
}  // namespace sphbim::service::testing
