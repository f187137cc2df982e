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
    next_ = finished_ = 0;
    work_ = work;
    call_ = call;
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  take_tasks(0);
  std::unique_lock lock(mutex_);
  // Every task finished and no worker still inside this run: the next run may reuse the slots.
  done_.wait(lock, [this] { return finished_ == tasks_ && busy_ == 0; });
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
    --busy_;
    if (finished_ == tasks_ && busy_ == 0) done_.notify_all();
  }
}

void TaskTeam::take_tasks(int member) {
  std::unique_lock lock(mutex_);
  while (next_ < tasks_) {
    const std::size_t task = next_++;
    void* const work = work_;
    const Call call = call_;
    lock.unlock();
    std::exception_ptr error;
    try {
      call(work, task, member);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !error_) error_ = error;
    ++finished_;
  }
  if (finished_ == tasks_ && busy_ == 0) done_.notify_all();
}

}  // namespace sphbim::detail
