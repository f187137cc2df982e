#pragma once
// N worker threads taking points from the SQLite queue. Each worker claims a point in one
// short transaction, computes with no transaction open, and completes it in another; the
// completion lands only if the claim is still its own. A computation that throws, or whose
// result holds a non-finite number, fails that point with the reason and nothing else.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "store/store.hpp"

namespace sphbim::service {

using Json = nlohmann::json;

/// Computes one point: its claim in (sweep, index, hash and canonical scene text), its result
/// JSON out; throws on failure. Called by one thread only: each worker gets its own from the
/// factory (and so its own sphbim::Evaluator in production).
using ComputeFn = std::function<Json(const store::Claim& point)>;
using ComputeFactory = std::function<ComputeFn()>;

struct WorkerPoolOptions {
  int workers = 2;
  /// How long an idle worker waits before looking at the queue again when nobody notifies
  /// it (another process may have written to the database).
  std::chrono::milliseconds idle_poll{250};
  /// After start() a worker waits this long (or until notify()) before its first claim, so
  /// that the state recovery left behind can be read before the queue moves: the claims
  /// commit in microseconds (Durability::relaxed), and a restarted server would otherwise
  /// show points running again before its first status request is answered.
  std::chrono::milliseconds start_delay{250};
  std::string name_prefix = "worker";
  /// Points are claimed and completed in batches sized so that a batch computes in about
  /// this long (one transaction per batch instead of per point); a slow point goes alone.
  /// The target also bounds how long a cancel waits for the points already claimed.
  std::chrono::milliseconds batch_target{50};
  /// A cheap point (tens of microseconds) is bounded by this instead: one claim and one
  /// completion transaction per this many points.
  int max_batch = 1024;
};

class WorkerPool {
 public:
  WorkerPool(store::Store& store, ComputeFactory factory, WorkerPoolOptions options = {});
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void start();
  /// Wakes idle workers: call after new points were queued.
  void notify();
  /// Stops claiming; waits up to `grace` for the running points to finish. Returns true if
  /// every worker finished (and was joined). On false the stragglers are detached and their
  /// points stay running in the database, for recovery at the next start.
  bool stop(std::chrono::milliseconds grace);

  std::int64_t points_computed() const { return computed_.load(); }
  std::int64_t points_failed() const { return failed_.load(); }
  int busy_workers() const { return busy_.load(); }

 private:
  void run(int worker);
  /// Computes the claims in order; stops early when asked to stop. Returns the completions
  /// of the points computed.
  std::vector<store::Completion> compute_batch(const ComputeFn& compute,
                                               const std::vector<store::Claim>& claims);
  bool stopping();
  void complete(const std::vector<store::Completion>& completions);

  store::Store& store_;
  ComputeFactory factory_;
  WorkerPoolOptions options_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable exited_;
  bool stopping_ = false;
  std::uint64_t generation_ = 0;
  std::uint64_t start_generation_ = 0;
  int running_threads_ = 0;
  std::atomic<std::int64_t> computed_{0};
  std::atomic<std::int64_t> failed_{0};
  std::atomic<int> busy_{0};
};

}  // namespace sphbim::service
