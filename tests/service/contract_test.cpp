// The contract any client can rely on: every endpoint of the real server is exercised with
// successes and errors, and every answer is held to the schema that the served OpenAPI document
// gives for its operation, status and content type, by a real JSON-schema validator (Ajv, run
// by tests/service/contract_check.cjs on the recorded exchanges). The valid requests are held
// to the document's request schemas too.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "server_harness.hpp"

namespace sphbim::service::testing {
namespace {

constexpr const char* kToken = "contract-token";

/// The request of one exchange.
class Call {
 public:
  /// `path` is the document's path of the operation (e.g. /v1/sweeps/{id}), `url` what is asked.
  Call(std::string method, std::string path, std::string url)
      : method_(std::move(method)), path_(std::move(path)), url_(std::move(url)) {}
  Call& body(std::string text, std::string content_type = "application/json") {
    body_ = std::move(text);
    content_type_ = std::move(content_type);
    return *this;
  }
  Call& header(const std::string& name, const std::string& value) {
    headers_.emplace(name, value);
    return *this;
  }
  /// Without the token.
  Call& anonymous() {
    with_token_ = false;
    return *this;
  }
  /// A request meant to be valid: its body is held to the operation's request schema.
  Call& valid() {
    valid_request_ = true;
    return *this;
  }

  std::string method_, path_, url_;
  std::optional<std::string> body_;
  std::string content_type_ = "application/json";
  httplib::Headers headers_;
  bool with_token_ = true;
  bool valid_request_ = false;
};

/// Sends requests to the server and keeps each exchange for the contract check.
class Recorder {
 public:
  explicit Recorder(ServerHarness& h) : h_(h) {}

  /// Sends `call` and expects `status`; returns the body parsed when it is JSON.
  Json send(const Call& call, int status) {
    httplib::Client c("127.0.0.1", h_.process().port());
    c.set_read_timeout(30, 0);
    if (call.with_token_) c.set_bearer_token_auth(kToken);
    const httplib::Result res = [&] {
      if (call.method_ == "GET") return c.Get(call.url_.c_str(), call.headers_);
      if (call.method_ == "POST") {
        return c.Post(call.url_.c_str(), call.headers_, call.body_.value_or(""),
                      call.content_type_.c_str());
      }
      return c.Delete(call.url_.c_str(), call.headers_);
    }();
    EXPECT_TRUE(res) << call.method_ << " " << call.url_;
    if (!res) return Json();
    EXPECT_EQ(res->status, status) << call.method_ << " " << call.url_ << ": " << res->body;
    Json exchange = {{"method", call.method_},
                     {"path", call.path_},
                     {"url", call.url_},
                     {"status", res->status},
                     {"content_type", res->get_header_value("Content-Type")},
                     {"body", res->body}};
    if (call.valid_request_ && call.body_) exchange["request_body"] = *call.body_;
    exchanges_.push_back(exchange);
    const bool json = res->get_header_value("Content-Type").find("json") != std::string::npos;
    return json && !res->body.empty() ? Json::parse(res->body, nullptr, false) : Json();
  }

  Json get(const std::string& path, const std::string& url, int status = 200) {
    return send(Call("GET", path, url), status);
  }
  /// A JSON body, held to the request schema when it is meant to succeed.
  Json post(const std::string& path, const std::string& url, const Json& body, int status) {
    Call call("POST", path, url);
    call.body(body.dump());
    if (status < 300) call.valid();
    return send(call, status);
  }

  const Json& exchanges() const { return exchanges_; }

 private:
  ServerHarness& h_;
  Json exchanges_ = Json::array();
};

/// A 3 x 3 grid over R/dx and R/dl with three probes per point (Fig. 2 has a profile).
Json profile_grid() {
  Json spec = grid_spec(3, 2, 4);
  spec["base"] = {{"probes", {{"d_over_R", {0.0, 0.25, 0.5}}}}};
  return spec;
}

/// Several realizations (statistics columns) and a string axis (kernel names in the rows).
Json disorder_sweep() {
  return Json::parse(R"({
    "base": {"particles": {"R_over_dx": 3, "disorder": {"sigma": 0.05, "realizations": 3}}},
    "axes": [{"key": "kernel.type", "list": ["wendland_c2", "wendland_c4"]}]})");
}

std::string sweep_path(std::int64_t id, const std::string& tail = "") {
  return "/v1/sweeps/" + std::to_string(id) + tail;
}

/// Runs the checker on the recorded exchanges; its output and exit status.
std::pair<int, std::string> run_contract_check(const TempDir& dir, const Json& recorded) {
  const std::string exchanges = dir.file("exchanges.json");
  std::ofstream(exchanges) << recorded.dump();
  const std::string command = std::string("'") + SPHBIM_NODE + "' '" + SPHBIM_CONTRACT_CHECK +
                              "' '" + SPHBIM_NODE_MODULES + "' '" + exchanges + "' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "cannot run " + command};
  std::string output;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

void exercise_service(Recorder& r) {
  r.get("/healthz", "/healthz");
  r.get("/healthz", "/healthz?verbose=1", 400);
  r.get("/v1/openapi.json", "/v1/openapi.json");
  r.get("/v1/openapi.json", "/v1/openapi.json?format=yaml", 400);
  r.send(Call("GET", "/v1/openapi.json", "/v1/openapi.json").anonymous(), 401);
}

/// The submissions and the dry run, successes and refusals; returns the ids of the three
/// small sweeps (profile grid, disorder, one default point).
std::vector<std::int64_t> exercise_submission(Recorder& r) {
  std::vector<std::int64_t> ids;
  for (const Json& spec : {profile_grid(), disorder_sweep(), Json::object()}) {
    ids.push_back(r.post("/v1/sweeps", "/v1/sweeps", spec, 202).at("id").get<std::int64_t>());
  }
  Call keyed("POST", "/v1/sweeps", "/v1/sweeps");
  keyed.body(grid_spec(2).dump()).header("Idempotency-Key", "contract-1").valid();
  r.send(keyed, 202);
  r.send(keyed, 202);  // the replay
  r.send(keyed.body(grid_spec(2, 2, 6).dump()), 409);
  const std::string oversize = std::string(200000, ' ') + "{}";
  const Json unknown_axis = Json::parse(R"({"axes": [{"key": "particles.nope", "list": [1]}]})");
  for (const char* path : {"/v1/sweeps", "/v1/sweeps:validate"}) {
    r.send(Call("POST", path, path).body("{\"axes\": ["), 400);
    r.send(Call("POST", path, path).body("{}", "text/plain"), 400);
    r.post(path, path, unknown_axis, 422);
    r.send(Call("POST", path, path).body(oversize), 413);
    r.send(Call("POST", path, path).body("{}").anonymous(), 401);
  }
  r.post("/v1/sweeps:validate", "/v1/sweeps:validate", profile_grid(), 200);
  r.post("/v1/sweeps:validate", "/v1/sweeps:validate", disorder_sweep(), 200);
  r.get("/v1/sweeps", "/v1/sweeps");
  r.get("/v1/sweeps", "/v1/sweeps?limit=1");  // a next_cursor
  r.get("/v1/sweeps", "/v1/sweeps?state=done&limit=2");
  r.get("/v1/sweeps", "/v1/sweeps?state=bogus", 400);
  return ids;
}

/// Status, points, results and report of a done sweep.
void exercise_done_sweep(Recorder& r, std::int64_t id) {
  const std::string s = "/v1/sweeps/{id}";
  r.get(s, sweep_path(id));
  r.get(s + "/points", sweep_path(id, "/points"));
  r.get(s + "/points", sweep_path(id, "/points?limit=2&state=done"));
  r.get(s + "/results", sweep_path(id, "/results"));
  r.get(s + "/results", sweep_path(id, "/results?limit=2"));
  r.get(s + "/results", sweep_path(id, "/results?format=csv"));
  r.get(s + "/report", sweep_path(id, "/report"));
  r.get(s + "/report", sweep_path(id, "/report?target=0.05"));
  r.get(s + "/report", sweep_path(id, "/report?target=1e-300&fig2_point=0"));
  r.get(s + "/results", sweep_path(id, "/results?where=E_discr%3C1"));
  const std::string scene = s + "/points/{index}/scene.svg";
  r.get(scene, sweep_path(id, "/points/0/scene.svg"));
  r.get(scene, sweep_path(id, "/points/0/scene.svg?probe=99"), 400);
  r.get(scene, sweep_path(id, "/points/99999/scene.svg"), 404);
}

/// The answers every {id} route gives for a missing sweep and a bad query.
void exercise_refusals(Recorder& r, std::int64_t id) {
  const std::string s = "/v1/sweeps/{id}";
  for (const char* tail : {"", "/points", "/results", "/report"}) {
    r.get(s + tail, sweep_path(999999, tail), 404);
    r.get(s + tail, sweep_path(id, std::string(tail) + "?bogus=1"), 400);
  }
  r.get(s + "/points", sweep_path(id, "/points?state=nope"), 400);
  r.get(s + "/results", sweep_path(id, "/results?where=nope>1"), 400);
  r.get(s + "/results", sweep_path(id, "/results?where=particles.R_over_dx%3E%3D3"));
  r.get(s + "/report", sweep_path(id, "/report?target=-1"), 400);
  r.get(s + "/report", sweep_path(id, "/report?fig2_point=12345"), 400);
  for (const char* verb : {":cancel", ":retry"}) {
    r.send(Call("POST", s + verb, sweep_path(999999, verb)).body("{}"), 404);
    r.send(Call("POST", s + verb, sweep_path(id, std::string(verb) + "?bogus=1")).body("{}"), 400);
  }
  r.send(Call("DELETE", s, sweep_path(999999)), 404);
  r.send(Call("DELETE", s, sweep_path(id, "?bogus=1")), 400);
  r.send(Call("GET", s, sweep_path(id)).anonymous(), 401);
}

/// A sweep too large to finish during the test: status while running, delete refused,
/// cancel, retry, cancel again, delete.
void exercise_lifecycle(Recorder& r, const ServerHarness& h) {
  const std::string s = "/v1/sweeps/{id}";
  const std::int64_t id =
      r.post("/v1/sweeps", "/v1/sweeps", grid_spec(40, 2, 8), 202).at("id").get<std::int64_t>();
  r.get(s, sweep_path(id));
  r.send(Call("DELETE", s, sweep_path(id)), 409);
  r.send(Call("POST", s + ":cancel", sweep_path(id, ":cancel")).body("{}"), 200);
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  r.get(s + "/points", sweep_path(id, "/points?state=cancelled&limit=3"));
  r.send(Call("POST", s + ":retry", sweep_path(id, ":retry")).body("{}"), 200);
  r.send(Call("POST", s + ":cancel", sweep_path(id, ":cancel")).body("{}"), 200);
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  r.get(s + "/report", sweep_path(id, "/report"));
  r.send(Call("DELETE", s, sweep_path(id)), 204);
}

TEST(Contract, EveryAnswerMatchesTheSchemaOfTheServedDocument) {
  // 1. The checker and its validator must be there: CI has them, so a gap is a failure.
  ASSERT_STRNE(SPHBIM_NODE, "") << "node was not found when CMake configured the build: install "
                                   "nodejs (scripts/setup-debian) and configure again";
  ASSERT_TRUE(std::filesystem::exists(std::filesystem::path(SPHBIM_NODE_MODULES) / "ajv"))
      << "no ajv in " << SPHBIM_NODE_MODULES
      << ": the sphbim_web target installs it (npm ci of web/package-lock.json)";
  // 2. Every endpoint, with successes and errors.
  ServerHarness h;
  // Each point takes 5 ms more, so that the large sweep is still running when it is deleted.
  h.start({{"SPHBIM_TOKEN", kToken}, {"SPHBIM_TEST_FAULTS", "delay_ms:5"}},
          {"--max-body-bytes", "100000"});
  h.use_token(kToken);
  Recorder r(h);
  exercise_service(r);
  const std::vector<std::int64_t> ids = exercise_submission(r);
  for (const std::int64_t id : ids) {
    ASSERT_TRUE(eventually([&] { return h.terminal(id); })) << "sweep " << id;
    exercise_done_sweep(r, id);
  }
  exercise_refusals(r, ids.front());
  exercise_lifecycle(r, h);
  r.send(Call("DELETE", "/v1/sweeps/{id}", sweep_path(ids.back())), 204);
  // 3. The check, against the document exactly as the server serves it.
  auto c = h.client();
  const auto document = c.Get("/v1/openapi.json");
  ASSERT_TRUE(document);
  const auto [status, output] =
      run_contract_check(h.dir(), {{"openapi", document->body}, {"exchanges", r.exchanges()}});
  EXPECT_EQ(status, 0) << output;
  std::cout << output.substr(output.rfind('\n', output.size() - 2) + 1);  // "N exchanges, ..."
  EXPECT_NE(output.find(std::to_string(r.exchanges().size()) + " exchanges, 0 failures"),
            std::string::npos)
      << output;
}

}  // namespace
}  // namespace sphbim::service::testing
