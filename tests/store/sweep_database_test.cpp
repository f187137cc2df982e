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

}  // namespace
}  // namespace sphbim::store
