// A full database (SQLite's max_page_count stands in for a full disk): requests that would
// write answer 507 with a problem document, what was committed stays readable and intact,
// computed results wait in the workers, and the service goes on once space returns. In-process,
// on the server's own Api, WorkerPool and Store, so that space can be given back while it runs.

#include <gtest/gtest.h>

#include <thread>

#include "../common/grid_spec.hpp"
#include "../common/temp_dir.hpp"
#include "server_harness.hpp"
#include "service/api.hpp"
#include "service/engine_compute.hpp"
#include "service/worker_pool.hpp"
#include "store/store.hpp"

namespace sphbim::service {
namespace {

using testing::eventually;
using testing::Json;
using namespace std::chrono_literals;

/// The server's parts in this process, on a free loopback port.
class InProcessServer {
 public:
  explicit InProcessServer(const std::string& db)
      : store_(db, {.exclusive = true}),
        pool_(store_, engine_compute_factory({}, {}, {},
                                             [this](std::int64_t id) { return store_.spec(id); })),
        api_(store_, &pool_, {}) {
    api_.install(server_);
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(1ms);
  }
  ~InProcessServer() {
    server_.stop();
    thread_.join();
    pool_.stop(10s);
  }

  store::Store& store() { return store_; }
  WorkerPool& pool() { return pool_; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    return c;
  }
  std::optional<Json> get(const std::string& path) const {
    auto c = client();
    const auto res = c.Get(path.c_str());
    if (!res || res->status != 200) return std::nullopt;
    return Json::parse(res->body);
  }
  httplib::Result submit(const Json& spec) const {
    auto c = client();
    return c.Post("/v1/sweeps", spec.dump(), "application/json");
  }
  bool done(std::int64_t id) const {
    const auto status = get("/v1/sweeps/" + std::to_string(id));
    return status && status->at("state") == "done";
  }

 private:
  store::Store store_;
  WorkerPool pool_;
  Api api_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
};

std::int64_t id_of(const httplib::Result& res) {
  return Json::parse(res->body).at("id").get<std::int64_t>();
}

TEST(DiskFull, RefusesWith507LosesNothingAndGoesOnWhenSpaceReturns) {
  test_support::TempDir dir;
  InProcessServer s(dir.file("full.db"));
  s.pool().start();
  // 1. A sweep computed and stored while there is room.
  const auto first = s.submit(test_support::grid_spec(3));
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 202) << first->body;
  const std::int64_t stored = id_of(first);
  ASSERT_TRUE(eventually([&] { return s.done(stored); }));
  const auto before = s.get("/v1/sweeps/" + std::to_string(stored) + "/results");
  ASSERT_TRUE(before);

  // 2. The database may not grow: a submission of many points is refused whole.
  s.store().set_max_pages(1);
  const auto refused = s.submit(test_support::grid_spec(60));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 507) << refused->body;
  EXPECT_EQ(refused->get_header_value("Content-Type"), "application/problem+json");
  const Json problem = Json::parse(refused->body);
  EXPECT_EQ(problem.at("status"), 507);
  EXPECT_EQ(problem.at("type"), "urn:sphbim:problem:insufficient-storage");
  const auto list = s.get("/v1/sweeps");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->at("items").size(), 1u);  // nothing of the refused sweep was stored
  EXPECT_EQ(s.get("/v1/sweeps/" + std::to_string(stored) + "/results"), before);

  // 3. Space returns: the service takes the same sweep and computes it.
  s.store().set_max_pages(1'000'000);
  const auto accepted = s.submit(test_support::grid_spec(60, 2, 4));
  ASSERT_TRUE(accepted);
  ASSERT_EQ(accepted->status, 202) << accepted->body;
  EXPECT_TRUE(eventually([&] { return s.done(id_of(accepted)); }));
  EXPECT_EQ(s.get("/v1/sweeps/" + std::to_string(stored) + "/results"), before);
}

TEST(DiskFull, ComputedResultsWaitForSpaceInsteadOfFailing) {
  test_support::TempDir dir;
  InProcessServer s(dir.file("full.db"));
  // The sweep is stored, then the database fills before the workers store its results.
  const auto accepted = s.submit(test_support::grid_spec(12, 2, 4));
  ASSERT_TRUE(accepted);
  ASSERT_EQ(accepted->status, 202) << accepted->body;
  const std::int64_t id = id_of(accepted);
  s.store().set_max_pages(1);
  s.pool().start();
  s.pool().notify();
  // The workers compute, and their completions fail for want of space (the few pages SQLite
  // had free take a batch or two): the sweep stops short, and no point is failed for it.
  std::this_thread::sleep_for(1500ms);
  const auto status = s.get("/v1/sweeps/" + std::to_string(id));
  ASSERT_TRUE(status);
  EXPECT_LT(status->at("counts").at("done"), 144) << status->dump();
  EXPECT_EQ(status->at("counts").at("failed"), 0) << status->dump();
  EXPECT_EQ(status->at("state"), "running") << status->dump();
  s.store().set_max_pages(1'000'000);
  ASSERT_TRUE(eventually([&] { return s.done(id); }));
  const auto results = s.get("/v1/sweeps/" + std::to_string(id) + "/results");
  ASSERT_TRUE(results);
  EXPECT_EQ(results->at("items").size(), 144u);
}

}  // namespace
}  // namespace sphbim::service
