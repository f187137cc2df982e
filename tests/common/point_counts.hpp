#pragma once
// The counts per state of a sweep straight from its points (a GROUP BY, as the status was
// once computed), to check the counts the store keeps against.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "store/sqlite.hpp"
#include "store/store.hpp"

namespace sphbim::store::testing {

inline StateCounts counted(const std::string& db_path, std::int64_t sweep_id) {
  Connection db(db_path, OpenMode::read_only);
  Statement q(db, "SELECT state, count(*) FROM points WHERE sweep_id = ?1 GROUP BY state");
  q.bind(1, sweep_id);
  StateCounts c;
  while (q.step()) {
    const std::string state = q.text(0);
    std::int64_t& n = state == "queued"    ? c.queued
                      : state == "running" ? c.running
                      : state == "done"    ? c.done
                      : state == "failed"  ? c.failed
                                           : c.cancelled;
    n = q.int64(1);
  }
  return c;
}

inline void expect_counts_match_the_points(Store& store, std::int64_t sweep_id) {
  const auto status = store.sweep(sweep_id);
  ASSERT_TRUE(status);
  const StateCounts c = counted(store.path(), sweep_id);
  EXPECT_EQ(status->counts.queued, c.queued) << "sweep " << sweep_id;
  EXPECT_EQ(status->counts.running, c.running) << "sweep " << sweep_id;
  EXPECT_EQ(status->counts.done, c.done) << "sweep " << sweep_id;
  EXPECT_EQ(status->counts.failed, c.failed) << "sweep " << sweep_id;
  EXPECT_EQ(status->counts.cancelled, c.cancelled) << "sweep " << sweep_id;
  EXPECT_EQ(status->counts.total(), status->total) << "sweep " << sweep_id;
}

}  // namespace sphbim::store::testing
