#pragma once
// Drives the real sphbim-server (path from the build: SPHBIM_SERVER_BINARY) on a free
// loopback port, with a database in a temp folder. Conditions are awaited by polling with a
// deadline, never by fixed sleeps.

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "../common/grid_spec.hpp"
#include "../common/temp_dir.hpp"
#include "service/http.hpp"
#include "service/tools/server_process.hpp"

namespace sphbim::service::testing {

using test_support::grid_spec;
using test_support::TempDir;

using Json = nlohmann::json;
using namespace std::chrono_literals;

inline constexpr auto kDeadline = 30s;

template <class F>
bool eventually(F condition, std::chrono::steady_clock::duration deadline = kDeadline) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

class ServerHarness {
 public:
  explicit ServerHarness(std::string db_name = "service.db") : db_(dir_.file(db_name)) {}

  /// Starts (or restarts) the server on the same database.
  void start(std::vector<std::pair<std::string, std::string>> env = {},
             std::vector<std::string> args = {}) {
    server_.reset();
    tools::ServerProcessOptions o;
    o.binary = SPHBIM_SERVER_BINARY;
    o.db = db_;
    o.args = std::move(args);
    o.env = std::move(env);
    o.log = dir_.file("server.log");
    server_ = std::make_unique<tools::ServerProcess>(o);
  }

  tools::ServerProcess& process() { return *server_; }
  const std::string& db() const { return db_; }
  const TempDir& dir() const { return dir_; }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(30, 0);
    if (!token_.empty()) c.set_bearer_token_auth(token_.c_str());
    return c;
  }
  void use_token(std::string token) { token_ = std::move(token); }

  Json get(const std::string& path) const {
    auto c = client();
    const auto res = c.Get(path.c_str());
    EXPECT_TRUE(res) << path;
    if (!res) return Json();
    EXPECT_EQ(res->status, 200) << path << ": " << res->body;
    return Json::parse(res->body);
  }

  Json post(const std::string& path, const Json& body = Json::object(), int expected = 200) const {
    auto c = client();
    const auto res = c.Post(path.c_str(), body.dump(), "application/json");
    EXPECT_TRUE(res) << path;
    if (!res) return Json();
    EXPECT_EQ(res->status, expected) << path << ": " << res->body;
    return res->body.empty() ? Json() : Json::parse(res->body);
  }

  std::int64_t submit(const Json& spec) const {
    return post("/v1/sweeps", spec, 202).at("id").get<std::int64_t>();
  }

  Json status(std::int64_t id) const { return get("/v1/sweeps/" + std::to_string(id)); }

  bool terminal(std::int64_t id) const {
    const std::string state = status(id).at("state");
    return state == "done" || state == "failed" || state == "cancelled";
  }

  /// Every point of the sweep (one request; the test sweeps are small).
  Json points(std::int64_t id, const std::string& query = "") const {
    return get("/v1/sweeps/" + std::to_string(id) + "/points?limit=10000" + query).at("items");
  }

  Json results(std::int64_t id) const {
    return get("/v1/sweeps/" + std::to_string(id) + "/results");
  }

 private:
  TempDir dir_;
  std::string db_;
  std::string token_;
  std::unique_ptr<tools::ServerProcess> server_;
};

/// A result row without what legitimately differs between two runs (measured times).
inline Json without_timing(Json row) {
  for (auto it = row.begin(); it != row.end();) {
    if (it.key().ends_with("_seconds")) {
      it = row.erase(it);
    } else {
      ++it;
    }
  }
  return row;
}

}  // namespace sphbim::service::testing
