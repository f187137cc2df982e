#include "service/worker_pool.hpp"

#include <cmath>
#include <iostream>

namespace sphbim::service {

namespace {

/// Reasons are stored and shown to users; keep them short.
constexpr std::size_t kMaxReasonLength = 1000;
/// After a database error a worker waits this long before trying again.
constexpr std::chrono::milliseconds kErrorBackoff{500};
constexpr int kCompletionAttempts = 5;

std::optional<std::string> find_non_finite_at(const Json& value, const std::string& path) {
  if (value.is_number_float()) {
    if (!std::isfinite(value.get<double>())) return path.empty() ? std::string("/") : path;
    return std::nullopt;
  }
  if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      if (auto found = find_non_finite_at(item, path + "/" + key)) return found;
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (auto found = find_non_finite_at(value[i], path + "/" + std::to_string(i))) return found;
    }
  }
  return std::nullopt;
}

std::string shorten(std::string reason) {
  if (reason.size() > kMaxReasonLength) reason.resize(kMaxReasonLength);
  return reason;
}

}  // namespace

std::optional<std::string> find_non_finite(const Json& value) {
  return find_non_finite_at(value, "");
}

WorkerPool::WorkerPool(Store& store, ComputeFactory factory, WorkerPoolOptions options)
    : store_(store), factory_(std::move(factory)), options_(std::move(options)) {}

WorkerPool::~WorkerPool() {
  stop(std::chrono::hours(24));
}

void WorkerPool::start() {
  std::lock_guard lock(mutex_);
  stopping_ = false;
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

void WorkerPool::run(int worker) {
  const std::string name = options_.name_prefix + "-" + std::to_string(worker);
  ComputeFn compute;
  try {
    compute = factory_();
  } catch (const std::exception& e) {
    std::cerr << name << ": cannot start: " << e.what() << '\n';
  }
  while (compute) {
    std::uint64_t seen = 0;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) break;
      seen = generation_;
    }
    std::optional<Claim> claim;
    try {
      claim = store_.claim(name);
    } catch (const std::exception& e) {
      std::cerr << name << ": claim failed: " << e.what() << '\n';
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, kErrorBackoff, [this] { return stopping_; });
      continue;
    }
    if (!claim) {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, options_.idle_poll,
                     [this, seen] { return stopping_ || generation_ != seen; });
      continue;
    }
    ++busy_;
    process(compute, *claim);
    --busy_;
  }
  std::lock_guard lock(mutex_);
  --running_threads_;
  exited_.notify_all();
}

void WorkerPool::process(const ComputeFn& compute, const Claim& claim) {
  // 1. Compute, with no transaction open.
  std::optional<std::string> result;
  std::string reason;
  const auto started = std::chrono::steady_clock::now();
  try {
    const Json output = compute(Json::parse(claim.scene));
    if (auto where = find_non_finite(output)) {
      reason = "non-finite value in the result at " + *where;
    } else {
      result = output.dump();
    }
  } catch (const std::exception& e) {
    reason = e.what();
    if (reason.empty()) reason = "the computation threw an exception without a message";
  } catch (...) {
    reason = "the computation threw an unknown exception";
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  // 2. Complete in its own transaction, if the claim is still ours. A database error is
  //    retried a few times; if it persists the point stays running, and recovery at the next
  //    start requeues it.
  for (int attempt = 1;; ++attempt) {
    try {
      if (result) {
        if (store_.complete(claim, *result, seconds)) ++computed_;
      } else {
        if (store_.fail(claim, shorten(reason))) ++failed_;
      }
      return;
    } catch (const std::exception& e) {
      std::cerr << "completing point " << claim.index << " of sweep " << claim.sweep_id
                << " failed: " << e.what() << '\n';
      if (attempt == kCompletionAttempts) return;
      std::this_thread::sleep_for(kErrorBackoff);
    }
  }
}

}  // namespace sphbim::service
