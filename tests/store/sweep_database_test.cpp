// The CLI's database output: the streaming writer of `sphbim sweep --out FILE.db` records each
// point in a file of the service schema (tests/service/cli_database_test.cpp: the real server
// serves such a file).

#include "store/sweep_database.hpp"

#include <gtest/gtest.h>

#include "../common/grid_spec.hpp"
#include "../common/temp_dir.hpp"
#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"
#include "store/store.hpp"

namespace sphbim::store {
namespace {

using io::Json;
using test_support::grid_spec;
using test_support::TempDir;

TEST(SweepDatabase, TheStreamingWriterRecordsEachPoint) {
  TempDir dir;
  const Json spec = grid_spec(3, 3, 4);
  const io::SweepSpec parsed = io::sweep_from_json(spec);
  std::int64_t id = 0;
  {
    SweepDatabaseWriter writer(dir.file("w.db"), spec, parsed);
    id = writer.sweep_id();
    Evaluator evaluator;
    for (const auto& p : io::expand_points(parsed)) {
      const Scene scene = io::scene_from_json(p.scene);
      writer.add(p, scene, evaluator.evaluate(scene));
    }
    writer.finish();
  }
  Store store(dir.file("w.db"));
  const auto status = store.sweep(id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->counts.done, 9);
  EXPECT_EQ(status->state, SweepState::done);
}

// An interrupted sweep (a killed process) resumes: the same spec on the same file continues its
// sweep, and only the points it is missing remain; another spec is refused while it is unfinished.
TEST(SweepDatabase, TheSameSpecResumesTheUnfinishedSweep) {
  TempDir dir;
  const Json spec = grid_spec(3, 3, 4);
  const io::SweepSpec parsed = io::sweep_from_json(spec);
  const auto points = io::expand_points(parsed);
  Evaluator evaluator;
  const auto add = [&](SweepDatabaseWriter& writer, const io::SweepPoint& p) {
    const Scene scene = io::scene_from_json(p.scene);
    writer.add(p, scene, evaluator.evaluate(scene));
  };
  std::int64_t id = 0;
  {
    SweepDatabaseWriter writer(dir.file("w.db"), spec, parsed);
    EXPECT_FALSE(writer.resumed());
    EXPECT_EQ(writer.remaining().size(), 9u);
    id = writer.sweep_id();
    for (const std::size_t i : {0u, 1u, 4u, 8u}) add(writer, points[i]);
    writer.add_failure(5, "out of memory");
  }
  // Another spec is refused, naming the unfinished sweep; the file keeps its one sweep.
  EXPECT_THROW(
      SweepDatabaseWriter(dir.file("w.db"), grid_spec(2), io::sweep_from_json(grid_spec(2))),
      SpecMismatch);
  {
    SweepDatabaseWriter writer(dir.file("w.db"), spec, parsed);
    EXPECT_TRUE(writer.resumed());
    EXPECT_EQ(writer.sweep_id(), id);
    EXPECT_EQ(writer.remaining(), (std::vector<std::int64_t>{2, 3, 6, 7}));
    for (const std::int64_t i : writer.remaining())
      add(writer, points[static_cast<std::size_t>(i)]);
  }
  Store store(dir.file("w.db"));
  const auto status = store.sweep(id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->counts.done, 8);
  EXPECT_EQ(status->counts.failed, 1);
  EXPECT_EQ(store.sweeps(std::nullopt, std::nullopt, 10).rows.size(), 1u);
  // Finished, it resumes with nothing to do; another spec then gets a sweep of its own.
  EXPECT_TRUE(SweepDatabaseWriter(dir.file("w.db"), spec, parsed).remaining().empty());
  SweepDatabaseWriter other(dir.file("w.db"), grid_spec(2), io::sweep_from_json(grid_spec(2)));
  EXPECT_FALSE(other.resumed());
  EXPECT_NE(other.sweep_id(), id);
}

}  // namespace
}  // namespace sphbim::store
