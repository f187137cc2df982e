// The team that splits one evaluation: every task runs once, whatever the team's size; the first
// exception comes back to the caller; and on Linux the members of a run sit on different cores,
// the caller's own affinity given back when the run returns.
#include "pipeline/task_team.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

namespace sphbim::test {
namespace {

using detail::TaskTeam;

TEST(TaskTeam, RunsEveryTaskOnceForEverySize) {
  for (const int threads : {1, 2, 3}) {
    TaskTeam team(threads);
    EXPECT_EQ(team.size(), threads);
    for (const std::size_t tasks : {std::size_t{1}, std::size_t{2}, std::size_t{97}}) {
      std::vector<std::atomic<int>> runs(tasks);
      std::atomic<int> bad_member{0};
      team.run(tasks, [&](std::size_t t, int member) {
        runs[t].fetch_add(1);
        if (member < 0 || member >= threads) bad_member.fetch_add(1);
      });
      for (std::size_t t = 0; t < tasks; ++t) EXPECT_EQ(runs[t].load(), 1) << threads << " " << t;
      EXPECT_EQ(bad_member.load(), 0);
    }
  }
}

TEST(TaskTeam, RethrowsTheFirstErrorAfterEveryTaskEnded) {
  TaskTeam team(2);
  std::atomic<int> ended{0};
  EXPECT_THROW(team.run(16,
                        [&](std::size_t t, int) {
                          ended.fetch_add(1);
                          if (t == 3) throw std::runtime_error("task 3");
                        }),
               std::runtime_error);
  EXPECT_EQ(ended.load(), 16);
  // The team is still usable.
  std::atomic<int> again{0};
  team.run(4, [&](std::size_t, int) { again.fetch_add(1); });
  EXPECT_EQ(again.load(), 4);
}

#ifdef __linux__
cpu_set_t own_cores() {
  cpu_set_t s;
  CPU_ZERO(&s);
  pthread_getaffinity_np(pthread_self(), sizeof s, &s);
  return s;
}

TEST(TaskTeam, MembersOfARunSitOnDifferentCoresAndTheCallersAffinityComesBack) {
  const cpu_set_t before = own_cores();
  if (CPU_COUNT(&before) < 2) GTEST_SKIP() << "one core: nothing to spread";
  TaskTeam team(2);
  // Two tasks that wait for each other: each member must take one.
  std::atomic<int> started{0};
  int core[2] = {-1, -1}, member_of[2] = {-1, -1};
  team.run(2, [&](std::size_t t, int member) {
    started.fetch_add(1);
    while (started.load() < 2) {
    }
    core[t] = sched_getcpu();
    member_of[t] = member;
  });
  EXPECT_NE(member_of[0], member_of[1]);
  EXPECT_NE(core[0], core[1]);
  EXPECT_TRUE(CPU_ISSET(core[0], &before) && CPU_ISSET(core[1], &before));
  const cpu_set_t after = own_cores();
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
}
#endif

}  // namespace
}  // namespace sphbim::test
