#pragma once
// A team of threads for one evaluation: run(tasks, work) calls work(task, member) for every
// task in [0, tasks), spread over the team's members (the calling thread is member 0), and
// returns when all are done. The tasks are fixed by the problem, never by the team's size, and
// each writes only its own slot: whoever runs a task, the caller's reduction over the slots in
// task order gives the same bits for any number of threads.
//
// On Linux each member runs on a core of its own while a run lasts: the caller on its present
// core, member m on the m-th core after it among those the caller may use (cycling if there are
// fewer cores than members), the caller's own affinity restored when the run returns. Left to the
// scheduler, a woken worker was often queued on its waker's core for several ticks while the other
// core idled: on the two-core virtual machine one evaluation of eight 3 ms sums got 1.1-1.4x from
// two threads instead of 1.8x.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace sphbim::detail {

class TaskTeam {
 public:
  /// A team of `threads` members (at least 1): threads - 1 are started here and wait.
  explicit TaskTeam(int threads);
  ~TaskTeam();
  TaskTeam(const TaskTeam&) = delete;
  TaskTeam& operator=(const TaskTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs work(task, member) for every task; the first exception thrown is rethrown here once
  /// every task has ended. Not reentrant: one run at a time per team. Allocates nothing (its
  /// two affinity calls are system calls).
  template <class Work>
  void run(std::size_t tasks, Work&& work) {
    if (tasks == 0) return;
    if (workers_.empty() || tasks == 1) {
      for (std::size_t t = 0; t < tasks; ++t) work(t, 0);
      return;
    }
    using W = std::remove_reference_t<Work>;
    run_erased(tasks, &work, [](void* w, std::size_t t, int m) { (*static_cast<W*>(w))(t, m); });
  }

 private:
  using Call = void (*)(void*, std::size_t, int);
  void run_erased(std::size_t tasks, void* work, Call call);
  void serve(int member);
  void take_tasks(int member);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // The current run, guarded by mutex_ but for next_: the tasks are taken without a lock (a
  // contended mutex per task costs more than a task on a virtual machine's two cores).
  std::size_t generation_ = 0, tasks_ = 0;
  std::atomic<std::size_t> next_{0};
  int busy_ = 0;       ///< workers inside the current run
  bool open_ = false;  ///< a run is on and may be entered: from its start until busy_ is 0
  void* work_ = nullptr;
  Call call_ = nullptr;
  std::exception_ptr error_;
  std::vector<int> cores_;  ///< each member's core in the current run, -1 for none
  bool stop_ = false;
};

}  // namespace sphbim::detail
