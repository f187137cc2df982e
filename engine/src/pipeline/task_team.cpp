#include "pipeline/task_team.hpp"

#include <algorithm>

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

namespace sphbim::detail {
namespace {

#ifdef __linux__
using CoreSet = cpu_set_t;

CoreSet cores_of_this_thread() {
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

void pin_to(int core) {
  if (core < 0) return;
  CoreSet one;
  CPU_ZERO(&one);
  CPU_SET(core, &one);
  set_cores(one);
}

/// The members' cores for a run from this thread: member 0 stays on the caller's present core,
/// member m takes the m-th after it among the caller's cores, cycling. Starting from the
/// caller's core lets teams of concurrent callers spread over the machine instead of all
/// taking its first cores. -1 everywhere if the cores cannot be read.
void plan_cores(const CoreSet& allowed, std::vector<int>& cores) {
  std::fill(cores.begin(), cores.end(), -1);
  const int count = CPU_COUNT(&allowed);
  if (count == 0) return;
  int listed[CPU_SETSIZE];
  int n = 0, start = 0;
  const int here = sched_getcpu();
  for (int c = 0; c < CPU_SETSIZE && n < count; ++c) {
    if (!CPU_ISSET(c, &allowed)) continue;
    if (c == here) start = n;
    listed[n++] = c;
  }
  for (std::size_t m = 0; m < cores.size(); ++m)
    cores[m] = listed[(start + static_cast<int>(m)) % n];
}
#endif

}  // namespace

TaskTeam::TaskTeam(int threads) : cores_(static_cast<std::size_t>(std::max(threads, 1)), -1) {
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
  const CoreSet callers = cores_of_this_thread();
#endif
  {
    const std::lock_guard lock(mutex_);
#ifdef __linux__
    plan_cores(callers, cores_);
    pin_to(cores_[0]);
#endif
    tasks_ = tasks;
    next_.store(0, std::memory_order_relaxed);
    work_ = work;
    call_ = call;
    error_ = nullptr;
    ++generation_;
    open_ = true;
  }
  wake_.notify_all();
  take_tasks(0);
  std::unique_lock lock(mutex_);
  // Every task was taken, and each taker finishes its task before it leaves: once no worker is
  // inside this run, every task is done (and its slot visible here, through the lock).
  done_.wait(lock, [this] { return busy_ == 0; });
  // Closed: a worker that wakes only now must not enter it (the next run rewrites its fields).
  open_ = false;
#ifdef __linux__
  set_cores(callers);
#endif
  work_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void TaskTeam::serve(int member) {
  std::size_t seen = 0;
  [[maybe_unused]] int pinned = -1;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (open_ && generation_ != seen); });
    if (stop_) return;
    seen = generation_;
    ++busy_;
    [[maybe_unused]] const int core = cores_[static_cast<std::size_t>(member)];
    lock.unlock();
#ifdef __linux__
    if (core != pinned) pin_to(core), pinned = core;
#endif
    take_tasks(member);
    lock.lock();
    if (--busy_ == 0) done_.notify_all();
  }
}

void TaskTeam::take_tasks(int member) {
  // tasks_, work_ and call_ were set before the run opened, seen under the lock, and are not
  // written again until every member that entered it has left and it is closed.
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
