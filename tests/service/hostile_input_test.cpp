// Hostile input: every request below is answered with a 4xx problem, and the server keeps
// serving afterwards.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "server_harness.hpp"

namespace sphbim::service::testing {
namespace {

class Hostile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    harness_ = new ServerHarness();
    harness_->start({},
                    {"--max-points", "1000", "--max-body-bytes", "100000", "--max-depth", "32"});
  }
  static void TearDownTestSuite() {
    delete harness_;
    harness_ = nullptr;
  }
  static ServerHarness& h() { return *harness_; }

  /// Expects a 4xx (or exactly `status`) with a problem body, and a healthy server after.
  static void expect_refused(const httplib::Result& res, int status, const std::string& what,
                             const std::string& field = "") {
    ASSERT_TRUE(res) << what;
    if (status != 0) {
      EXPECT_EQ(res->status, status) << what << ": " << res->body;
    } else {
      EXPECT_GE(res->status, 400) << what;
      EXPECT_LT(res->status, 500) << what;
    }
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/problem+json") << what;
    EXPECT_EQ(res->body.find("std::"), std::string::npos) << what;  // no internals
    if (!field.empty()) {
      EXPECT_EQ(Json::parse(res->body).at("field"), field) << what;
    }
    auto c = h().client();
    const auto health = c.Get("/healthz");
    ASSERT_TRUE(health) << "after " << what;
    EXPECT_EQ(health->status, 200) << "after " << what;
  }

  static httplib::Result post(const std::string& body, const char* path = "/v1/sweeps",
                              const char* type = "application/json") {
    auto c = h().client();
    return c.Post(path, body, type);
  }

  static ServerHarness* harness_;
};
ServerHarness* Hostile::harness_ = nullptr;

TEST_F(Hostile, OversizeBody) {
  expect_refused(post(std::string(200000, ' ') + "{}"), 413, "oversize body");
}

TEST_F(Hostile, DeepNesting) {
  expect_refused(post(std::string(5000, '[') + std::string(5000, ']')), 400, "deep arrays");
  std::string objects;
  for (int i = 0; i < 2000; ++i) objects += "{\"a\":";
  objects += "1" + std::string(2000, '}');
  expect_refused(post(objects), 400, "deep objects");
}

TEST_F(Hostile, MalformedJson) {
  for (const char* body : {"", "{", "{\"axes\": [}", "nul", "{\"a\":1,}", "\xff\xfe{}",
                           "{\"axes\":[],\"axes\":[]}", "[1, 2] trailing"}) {
    expect_refused(post(body), 400, std::string("malformed: ") + body);
  }
}

TEST_F(Hostile, NanAndInfinity) {
  for (const char* body :
       {R"({"base": {"kernel": {"R": NaN}}})", R"({"base": {"kernel": {"R": Infinity}}})",
        R"({"base": {"kernel": {"R": 1e999}}})"}) {
    expect_refused(post(body), 0, std::string("non-finite: ") + body);
  }
}

TEST_F(Hostile, WrongTypesAndUnknownKeys) {
  expect_refused(post(R"({"axes": "particles.R_over_dx"})"), 422, "axes as a string", "axes");
  expect_refused(post(R"({"force": "yes"})"), 422, "force as a string", "force");
  expect_refused(post(R"({"bogus": 1})"), 422, "unknown key");
  expect_refused(post(R"({"base": {"kernel": {"R": -1}}})"), 422, "negative R");
  expect_refused(post(R"({"axes": [{"key": "particles.R_over_dxx", "list": [2]}]})"), 422,
                 "misspelled axis key");
  expect_refused(post(R"([1, 2, 3])"), 400, "an array");
  expect_refused(post(R"({"axes": [{"key": "particles.R_over_dx", "list": [2, -1]}]})"), 422,
                 "a bad point");
}

TEST_F(Hostile, KernelRadiusOutsideWhatADoubleHolds) {
  // Lengths are computed in units of R and terms are |phi| / R: R, 1/R and the terms must be
  // doubles. The base's key is named with its place in the request.
  expect_refused(post(R"({"base": {"kernel": {"R": 1e-301}}})"), 422, "R below 1e-300",
                 "base.kernel.R");
  expect_refused(post(R"({"base": {"kernel": {"R": 1e301}}})"), 422, "R above 1e300",
                 "base.kernel.R");
  expect_refused(post(R"({"base": {"kernel": {"R": 1e-200}, "field": {"c": 1e101, "g": [0, 0]}}})"),
                 422, "|phi| / R above 1e300", "base.kernel.R");
  // An axis value out of range is named by its axis, with the scene key in the detail.
  const auto axis = post(R"({"axes": [{"key": "kernel.R", "list": [1, 1e-301]}]})");
  expect_refused(axis, 422, "an axis value of R below 1e-300", "axes[0]");
  ASSERT_TRUE(axis);
  EXPECT_NE(Json::parse(axis->body).at("detail").get<std::string>().find("kernel.R"),
            std::string::npos)
      << axis->body;
}

TEST_F(Hostile, AMeshFileOfTheHostIsNeverRead) {
  // The file exists on the server's machine: the service still refuses to read it.
  expect_refused(post(R"({"base": {"dimension": 3,
                                   "wall": {"type": "mesh", "file": "/etc/hostname"},
                                   "probes": {"points": [[0, 0, 0]]}}})"),
                 422, "a mesh file", "base.wall.file");
}

TEST_F(Hostile, TooManyPoints) {
  expect_refused(post(grid_spec(40).dump()), 422, "1600 points over a limit of 1000");
  expect_refused(post(grid_spec(40).dump(), "/v1/sweeps:validate"), 422, "validate too");
}

TEST_F(Hostile, PathAbuse) {
  auto c = h().client();
  for (const char* path :
       {"/v1/sweeps/../../etc/passwd", "/v1/sweeps/%2e%2e/x", "/v1/sweeps/99999999999999999999999",
        "/v1/sweeps/abc", "/v1/sweeps/1%00", "/v1/sweeps/-1", "/v1/sweeps/1/results/../points",
        "//v1//sweeps", "/v1/sweeps/999999"}) {
    expect_refused(c.Get(path), 0, std::string("GET ") + path);
  }
  expect_refused(c.Put("/v1/sweeps", "{}", "application/json"), 0, "PUT");
  expect_refused(c.Post("/v1/sweeps/1:explode", "{}", "application/json"), 0, "unknown verb");
}

TEST_F(Hostile, QueryAndHeaderAbuse) {
  auto c = h().client();
  const std::int64_t id = h().submit(grid_spec(1));
  const std::string base = "/v1/sweeps/" + std::to_string(id);
  expect_refused(c.Get((base + "/results?limit=-1").c_str()), 400, "negative limit", "limit");
  expect_refused(c.Get((base + "/results?limit=abc").c_str()), 400, "text limit", "limit");
  expect_refused(c.Get((base + "/results?cursor=1e9").c_str()), 400, "float cursor", "cursor");
  expect_refused(c.Get((base + "/results?format=xml").c_str()), 400, "format", "format");
  expect_refused(c.Get((base + "/results?where=nokey=1").c_str()), 400, "filter key", "where");
  expect_refused(c.Get((base + "/results?where=garbage").c_str()), 400, "filter", "where");
  // A result column the sweep has not (no disorder: no statistics) and a text value.
  expect_refused(c.Get((base + "/results?where=E_dx_std%3C1").c_str()), 400, "absent column",
                 "where");
  expect_refused(c.Get((base + "/results?where=E_discr%3Csmall").c_str()), 400, "text value",
                 "where");
  expect_refused(c.Get((base + "/results?bogus=1").c_str()), 400, "unknown param", "bogus");
  expect_refused(c.Get((base + "/points?state=sleeping").c_str()), 400, "state", "state");
  expect_refused(c.Get("/v1/sweeps?limit=0"), 400, "limit 0", "limit");
  expect_refused(c.Get("/v1/sweeps?state=1"), 400, "list state", "state");
  expect_refused(c.Post("/v1/sweeps", {{"Idempotency-Key", std::string(300, 'k')}},
                        grid_spec(1).dump(), "application/json"),
                 400, "long idempotency key", "Idempotency-Key");
  expect_refused(
      c.Post("/v1/sweeps", {{"Idempotency-Key", "a b"}}, grid_spec(1).dump(), "application/json"),
      400, "idempotency key with a space", "Idempotency-Key");
  expect_refused(post(grid_spec(1).dump(), "/v1/sweeps", "text/plain"), 400, "content type",
                 "Content-Type");
  expect_refused(c.Get("/v1/sweeps", {{"X-Big", std::string(20000, 'x')}}), 0, "huge header");
}

TEST_F(Hostile, GarbageOnTheSocketLeavesTheServerServing) {
  for (const std::string& garbage :
       {std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11), std::string("GET\r\n\r\n"),
        std::string("POST /v1/sweeps HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n"),
        std::string("POST /v1/sweeps HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n")}) {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(h().process().port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ASSERT_GT(::send(s, garbage.data(), garbage.size(), 0), 0);
    ::shutdown(s, SHUT_WR);
    char buffer[512];
    while (::recv(s, buffer, sizeof buffer, 0) > 0) {
    }
    ::close(s);
  }
  auto c = h().client();
  const auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(HostileAuth, WrongOrMissingTokenIsRefusedEverywhere) {
  ServerHarness h;
  h.start({}, {"--token", "right"});
  httplib::Client c("127.0.0.1", h.process().port());
  for (const auto& headers : {httplib::Headers{}, httplib::Headers{{"Authorization", "Bearer"}},
                              httplib::Headers{{"Authorization", "Bearer wrong"}},
                              httplib::Headers{{"Authorization", "Basic cmlnaHQ="}},
                              httplib::Headers{{"Authorization", "bearer right"}}}) {
    for (const char* path : {"/v1/sweeps", "/v1/sweeps/1", "/v1/openapi.json"}) {
      const auto res = c.Get(path, headers);
      ASSERT_TRUE(res);
      EXPECT_EQ(res->status, 401) << path;
    }
    const auto post = c.Post("/v1/sweeps", headers, grid_spec(1).dump(), "application/json");
    ASSERT_TRUE(post);
    EXPECT_EQ(post->status, 401);
  }
  EXPECT_EQ(c.Get("/v1/sweeps", {{"Authorization", "Bearer right"}})->status, 200);
}

}  // namespace
}  // namespace sphbim::service::testing
