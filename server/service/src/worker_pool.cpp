#include "service/worker_pool.hpp"

#include <algorithm>
#include <iostream>

#include "store/points.hpp"

namespace sphbim::service {

using store::Claim;
using store::Completion;

namespace {

/// Reasons are stored and shown to users; keep them short.
constexpr std::size_t kMaxReasonLength = 1000;
/// After a database error a worker waits this long before trying again.
constexpr std::chrono::milliseconds kErrorBackoff{500};
constexpr int kCompletionAttempts = 5;

std::string shorten(std::string reason) {
  if (reason.size() > kMaxReasonLength) reason.resize(kMaxReasonLength);
  return reason;
}

}  // namespace

WorkerPool::WorkerPool(store::Store& store, ComputeFactory factory, WorkerPoolOptions options)
    : store_(store), factory_(std::move(factory)), options_(std::move(options)) {}

WorkerPool::~WorkerPool() {
  stop(std::chrono::hours(24));
}

void WorkerPool::start() {
  std::lock_guard lock(mutex_);
  stopping_ = false;
  start_generation_ = generation_;
  for (int i = 0; i < options_.workers; ++i) {
    ++running_threads_;
    threads_.emplace_back([this, i] { run(i); });
  }
}

void WorkerPool::notify() {
  {
    std::lock_guard lock(mutex_);
    ++generation_;
  }
  wake_.notify_all();
}

bool WorkerPool::stop(std::chrono::milliseconds grace) {
  std::unique_lock lock(mutex_);
  stopping_ = true;
  wake_.notify_all();
  const bool all = exited_.wait_for(lock, grace, [this] { return running_threads_ == 0; });
  std::vector<std::thread> threads = std::move(threads_);
  threads_.clear();
  lock.unlock();
  for (std::thread& t : threads) {
    if (all) {
      t.join();
    } else {
      t.detach();
    }
  }
  return all;
}

bool WorkerPool::stopping() {
  std::lock_guard lock(mutex_);
  return stopping_;
}

void WorkerPool::run(int worker) {
  const std::string name = options_.name_prefix + "-" + std::to_string(worker);
  ComputeFn compute;
  try {
    compute = factory_();
  } catch (const std::exception& e) {
    std::cerr << name << ": cannot start: " << e.what() << '\n';
  }
  double seconds_per_point = 0;  // running mean of this worker's computations
  {
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, options_.start_delay,
                   [this] { return stopping_ || generation_ != start_generation_; });
  }
  while (compute) {
    std::uint64_t seen = 0;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) break;
      seen = generation_;
    }
    // 1. Claim a batch sized from the measured cost of a point.
    const double target = std::chrono::duration<double>(options_.batch_target).count();
    const int batch = seconds_per_point <= 0
                          ? 1
                          : static_cast<int>(std::clamp(target / seconds_per_point, 1.0,
                                                        static_cast<double>(options_.max_batch)));
    std::vector<Claim> claims;
    try {
      claims = store_.claim_batch(name, batch);
    } catch (const std::exception& e) {
      std::cerr << name << ": claim failed: " << e.what() << '\n';
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, kErrorBackoff, [this] { return stopping_; });
      continue;
    }
    if (claims.empty()) {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, options_.idle_poll,
                     [this, seen] { return stopping_ || generation_ != seen; });
      continue;
    }
    // 2. Compute with no transaction open.
    ++busy_;
    const auto started = std::chrono::steady_clock::now();
    std::vector<Completion> completions = compute_batch(compute, claims);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    --busy_;
    if (!completions.empty()) {
      const double per_point = elapsed / static_cast<double>(completions.size());
      seconds_per_point =
          seconds_per_point <= 0 ? per_point : 0.7 * seconds_per_point + 0.3 * per_point;
    }
    // 3. Complete in one transaction; give back what a stop left uncomputed.
    complete(completions);
    if (completions.size() < claims.size()) {
      try {
        store_.release(
            {claims.begin() + static_cast<std::ptrdiff_t>(completions.size()), claims.end()});
      } catch (const std::exception& e) {
        std::cerr << name << ": release failed: " << e.what() << '\n';
      }
    }
  }
  std::lock_guard lock(mutex_);
  --running_threads_;
  exited_.notify_all();
}

std::vector<Completion> WorkerPool::compute_batch(const ComputeFn& compute,
                                                  const std::vector<Claim>& claims) {
  std::vector<Completion> completions;
  for (const Claim& claim : claims) {
    if (!completions.empty() && stopping()) break;
    Completion c{claim, std::nullopt, {}, 0};
    const auto started = std::chrono::steady_clock::now();
    try {
      const Json output = compute(claim);
      if (auto where = store::find_non_finite(output)) {
        c.reason = "non-finite value in the result at " + *where;
      } else {
        c.result = output.dump();
      }
    } catch (const std::exception& e) {
      c.reason = e.what();
      if (c.reason.empty()) c.reason = "the computation threw an exception without a message";
    } catch (...) {
      c.reason = "the computation threw an unknown exception";
    }
    c.reason = shorten(std::move(c.reason));
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    completions.push_back(std::move(c));
  }
  return completions;
}

void WorkerPool::complete(const std::vector<Completion>& completions) {
  // A database error is retried a few times; if it persists the points stay running, and
  // recovery at the next start requeues them. A full database is waited out instead: the
  // results are held here until space returns, unless the server stops first.
  bool reported_full = false;
  for (int attempt = 1;; ++attempt) {
    try {
      store_.complete_batch(completions);
      for (const Completion& c : completions) ++(c.result ? computed_ : failed_);
      if (reported_full) std::cerr << "the database has space again: results stored\n";
      return;
    } catch (const store::SqliteError& e) {
      if (!e.full()) {
        std::cerr << "completing " << completions.size() << " point(s) failed: " << e.what()
                  << '\n';
        if (attempt >= kCompletionAttempts) return;
      } else if (!reported_full) {
        std::cerr << "the database is full: " << completions.size() << " result(s) wait for space ("
                  << e.what() << ")\n";
        reported_full = true;
      }
    } catch (const std::exception& e) {
      std::cerr << "completing " << completions.size() << " point(s) failed: " << e.what() << '\n';
      if (attempt >= kCompletionAttempts) return;
    }
    std::unique_lock lock(mutex_);
    if (wake_.wait_for(lock, kErrorBackoff, [this] { return stopping_; })) return;
  }
}

}  // namespace sphbim::service
