// The worker pool against a real SQLite file, with an injected computation: every point
// computed exactly once, failures isolated with their reason, prompt and bounded stop.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "../common/temp_dir.hpp"
#include "service/worker_pool.hpp"
#include "store/store.hpp"

namespace sphbim::service {
namespace {

using namespace std::chrono_literals;
using store::Claim;
using store::NewSweep;
using store::PointState;
using store::Store;
using store::SweepState;
using test_support::TempDir;

constexpr auto kDeadline = 20s;

NewSweep make_sweep(int points, const std::string& tag = "") {
  NewSweep sweep;
  sweep.request = "{\"tag\":\"" + tag + "\"}";
  sweep.spec = "{}";
  sweep.axis_keys = {"x"};
  sweep.engine_version = "test";
  for (int i = 0; i < points; ++i) {
    const std::string scene = R"({"x":)" + std::to_string(i) + "}";
    sweep.points.push_back({i, tag + "h" + std::to_string(i), scene, scene});
  }
  return sweep;
}

/// Polls `condition` until it holds or the deadline passes.
template <class F>
bool eventually(F condition, std::chrono::steady_clock::duration deadline = kDeadline) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return condition();
}

/// Counts the calls per x, thread-safely.
struct CallLog {
  std::mutex mutex;
  std::map<int, int> calls;
  void record(int x) {
    std::lock_guard lock(mutex);
    ++calls[x];
  }
  std::map<int, int> snapshot() {
    std::lock_guard lock(mutex);
    return calls;
  }
};

bool finished(Store& store, std::int64_t id) {
  const auto status = store.sweep(id);
  return status && is_terminal(status->state);
}

TEST(WorkerPool, EveryPointIsComputedExactlyOnceByConcurrentWorkers) {
  TempDir dir;
  Store store(dir.file("q.db"));
  const auto id = store.create_sweep(make_sweep(200)).sweep_id;
  CallLog log;
  WorkerPoolOptions options;
  options.workers = 4;
  WorkerPool pool(
      store,
      [&log] {
        return [&log](const Claim& point) {
          const Json scene = Json::parse(point.scene);
          const int x = scene.at("x").get<int>();
          log.record(x);
          return Json{{"square", x * x}};
        };
      },
      options);
  pool.start();
  ASSERT_TRUE(eventually([&] { return finished(store, id); }));
  EXPECT_TRUE(pool.stop(5s));
  const auto calls = log.snapshot();
  EXPECT_EQ(calls.size(), 200u);
  for (const auto& [x, n] : calls) EXPECT_EQ(n, 1) << "x = " << x;
  const auto status = store.sweep(id);
  EXPECT_EQ(status->counts.done, 200);
  EXPECT_EQ(pool.points_computed(), 200);
  const auto results = store.results(id, {}, 0, 1000);
  ASSERT_EQ(results.rows.size(), 200u);
  for (const auto& row : results.rows) {
    EXPECT_EQ(Json::parse(row.result).at("square"), row.index * row.index);
  }
}

TEST(WorkerPool, AThrowingOrNonFinitePointFailsWithItsReasonAndTheRestCompletes) {
  TempDir dir;
  Store store(dir.file("q.db"));
  const auto id = store.create_sweep(make_sweep(30)).sweep_id;
  WorkerPool pool(store, [] {
    return [](const Claim& point) {
      const Json scene = Json::parse(point.scene);
      const int x = scene.at("x").get<int>();
      if (x == 3) throw std::runtime_error("the engine refused x = 3");
      if (x == 7) return Json{{"value", std::numeric_limits<double>::quiet_NaN()}};
      if (x == 9)
        return Json{{"nested", {{"list", {1.0, std::numeric_limits<double>::infinity()}}}}};
      return Json{{"value", 1.0 * x}};
    };
  });
  pool.start();
  ASSERT_TRUE(eventually([&] { return finished(store, id); }));
  pool.stop(5s);
  const auto status = store.sweep(id);
  EXPECT_EQ(status->state, SweepState::failed);
  EXPECT_EQ(status->counts.done, 27);
  EXPECT_EQ(status->counts.failed, 3);
  const auto failed = store.points(id, PointState::failed, 0, 10);
  ASSERT_EQ(failed.rows.size(), 3u);
  EXPECT_EQ(*failed.rows[0].reason, "the engine refused x = 3");
  EXPECT_EQ(*failed.rows[1].reason, "non-finite value in the result at /value");
  EXPECT_EQ(*failed.rows[2].reason, "non-finite value in the result at /nested/list/1");
}

TEST(WorkerPool, RetryRecomputesOnlyTheFailedPoints) {
  TempDir dir;
  Store store(dir.file("q.db"));
  const auto id = store.create_sweep(make_sweep(20)).sweep_id;
  std::atomic<bool> broken{true};
  CallLog log;
  WorkerPool pool(store, [&] {
    return [&](const Claim& point) {
      const Json scene = Json::parse(point.scene);
      const int x = scene.at("x").get<int>();
      log.record(x);
      if (broken && x % 5 == 0) throw std::runtime_error("broken");
      return Json{{"value", x}};
    };
  });
  pool.start();
  ASSERT_TRUE(eventually([&] { return finished(store, id); }));
  EXPECT_EQ(store.sweep(id)->counts.failed, 4);
  broken = false;
  EXPECT_EQ(store.retry(id), 4);
  pool.notify();
  ASSERT_TRUE(eventually([&] { return store.sweep(id)->state == SweepState::done; }));
  pool.stop(5s);
  for (const auto& [x, n] : log.snapshot()) EXPECT_EQ(n, x % 5 == 0 ? 2 : 1) << "x = " << x;
}

TEST(WorkerPool, CancelStopsQueuedPointsPromptly) {
  TempDir dir;
  Store store(dir.file("q.db"));
  const auto id = store.create_sweep(make_sweep(500)).sweep_id;
  std::atomic<int> started{0};
  WorkerPool pool(store, [&] {
    return [&](const Claim& point) {
      const Json scene = Json::parse(point.scene);
      ++started;
      std::this_thread::sleep_for(2ms);
      return Json{{"value", scene.at("x")}};
    };
  });
  pool.start();
  ASSERT_TRUE(eventually([&] { return started.load() >= 4; }));
  store.cancel(id);
  ASSERT_TRUE(eventually([&] { return finished(store, id); }));
  const int computed_at_cancel = started.load();
  pool.stop(5s);
  const auto status = store.sweep(id);
  EXPECT_EQ(status->state, SweepState::cancelled);
  EXPECT_EQ(status->counts.total(), 500);
  EXPECT_GT(status->counts.cancelled, 400);
  EXPECT_EQ(status->counts.done, computed_at_cancel);
  EXPECT_EQ(static_cast<std::int64_t>(store.results(id, {}, 0, 1000).rows.size()),
            status->counts.done);
}

TEST(WorkerPool, StopLetsTheRunningPointFinish) {
  TempDir dir;
  Store store(dir.file("q.db"));
  const auto id = store.create_sweep(make_sweep(3)).sweep_id;
  std::atomic<bool> inside{false};
  WorkerPoolOptions options;
  options.workers = 1;
  WorkerPool pool(
      store,
      [&] {
        return [&](const Claim& point) {
          const Json scene = Json::parse(point.scene);
          inside = true;
          std::this_thread::sleep_for(100ms);
          return Json{{"value", scene.at("x")}};
        };
      },
      options);
  pool.start();
  ASSERT_TRUE(eventually([&] { return inside.load(); }));
  EXPECT_TRUE(pool.stop(5s));
  const auto status = store.sweep(id);
  EXPECT_EQ(status->counts.running, 0);
  EXPECT_GE(status->counts.done, 1);
  EXPECT_EQ(status->counts.total(), 3);
}

TEST(WorkerPool, StatusCountsAlwaysSumToTheTotalWhileWorkersRun) {
  TempDir dir;
  Store store(dir.file("q.db"));
  const auto id = store.create_sweep(make_sweep(300)).sweep_id;
  WorkerPoolOptions options;
  options.workers = 3;
  WorkerPool pool(
      store,
      [] {
        return [](const Claim& point) {
          const Json scene = Json::parse(point.scene);
          return Json{{"value", scene.at("x")}};
        };
      },
      options);
  pool.start();
  for (;;) {
    const auto status = store.sweep(id);
    ASSERT_EQ(status->counts.total(), 300);
    if (is_terminal(status->state)) break;
  }
  pool.stop(5s);
  EXPECT_EQ(store.sweep(id)->counts.done, 300);
}

TEST(WorkerPool, TwoSweepsSharingPointsComputeEachHashOnce) {
  TempDir dir;
  Store store(dir.file("q.db"));
  NewSweep first = make_sweep(50, "a");
  NewSweep second = make_sweep(50, "b");
  for (auto& p : second.points) p.hash = "ah" + std::to_string(p.index);  // same points
  const auto a = store.create_sweep(first).sweep_id;
  const auto b = store.create_sweep(second).sweep_id;
  CallLog log;
  WorkerPool pool(store, [&] {
    return [&](const Claim& point) {
      const Json scene = Json::parse(point.scene);
      log.record(scene.at("x").get<int>());
      return Json{{"value", scene.at("x")}};
    };
  });
  pool.start();
  ASSERT_TRUE(eventually([&] { return finished(store, a) && finished(store, b); }));
  pool.stop(5s);
  for (const auto& [x, n] : log.snapshot()) EXPECT_EQ(n, 1) << "x = " << x;
  EXPECT_EQ(store.sweep(b)->counts.done, 50);
}

}  // namespace
}  // namespace sphbim::service
