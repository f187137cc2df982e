#include "pipeline/task_team.hpp"

namespace sphbim::detail {

TaskTeam::TaskTeam(int threads) {
  for (int m = 1; m < threads; ++m) workers_.emplace_back([this, m] { serve(m); });
}

TaskTeam::~TaskTeam() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void TaskTeam::run_erased(std::size_t tasks, void* work, Call call) {
  {
    const std::lock_guard lock(mutex_);
    tasks_ = tasks;
    next_.store(0, std::memory_order_relaxed);
    work_ = work;
    call_ = call;
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  take_tasks(0);
  std::unique_lock lock(mutex_);
  // Every task was taken, and each taker finishes its task before it leaves: once no worker is
  // inside this run, every task is done (and its slot visible here, through the lock).
  done_.wait(lock, [this] { return busy_ == 0; });
  work_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void TaskTeam::serve(int member) {
  std::size_t seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    ++busy_;
    lock.unlock();
    take_tasks(member);
    lock.lock();
    if (--busy_ == 0) done_.notify_all();
  }
}

void TaskTeam::take_tasks(int member) {
  // tasks_, work_ and call_ were set before this run's generation, seen under the lock.
  for (;;) {
    const std::size_t task = next_.fetch_add(1, std::memory_order_relaxed);
    if (task >= tasks_) return;
    try {
      call_(work_, task, member);
    } catch (...) {
      const std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

}  // namespace sphbim::detail
