#include "pipeline/task_team.hpp"

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

namespace sphbim::detail {
namespace {

#ifdef __linux__
/// The calling thread's cores, which its threads inherit.
using CoreSet = cpu_set_t;

CoreSet current_cores() {
  CoreSet cores;
  CPU_ZERO(&cores);
  if (pthread_getaffinity_np(pthread_self(), sizeof cores, &cores) != 0) CPU_ZERO(&cores);
  return cores;
}

void set_cores(const CoreSet& cores) {
  // A refusal (a container's policy) leaves the thread where the scheduler puts it: the same
  // bits, at worst the unpinned speed.
  if (CPU_COUNT(&cores) > 0) pthread_setaffinity_np(pthread_self(), sizeof cores, &cores);
}

/// Member m's core: the m-th of `allowed`, cycling.
CoreSet core_of_member(const CoreSet& allowed, int member) {
  CoreSet one;
  CPU_ZERO(&one);
  const int count = CPU_COUNT(&allowed);
  if (count == 0) return one;
  int k = member % count;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &allowed) && k-- == 0) {
      CPU_SET(c, &one);
      break;
    }
  }
  return one;
}
#endif

}  // namespace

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
#ifdef __linux__
  const CoreSet callers = current_cores();
  set_cores(core_of_member(callers, 0));
#endif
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
#ifdef __linux__
  set_cores(callers);
#endif
  work_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void TaskTeam::serve(int member) {
#ifdef __linux__
  set_cores(core_of_member(current_cores(), member));
#endif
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
