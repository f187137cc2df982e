// The endpoints against the real server: submission, status, points, results (JSON, CSV,
// filters, pagination), idempotency, the dry run, reuse, list, delete, token, OpenAPI.

#include "service/api.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "server_harness.hpp"

namespace sphbim::service::testing {
namespace {

using store::Store;

std::int64_t count(const Json& status, const char* state) {
  return status.at("counts").at(state).get<std::int64_t>();
}

class Api : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    harness_ = new ServerHarness();
    harness_->start();
  }
  static void TearDownTestSuite() {
    delete harness_;
    harness_ = nullptr;
  }
  static ServerHarness& h() { return *harness_; }
  static ServerHarness* harness_;
};
ServerHarness* Api::harness_ = nullptr;

TEST_F(Api, SubmitAnswers202WithLocationAndTheSweepCompletes) {
  auto c = h().client();
  const auto res = c.Post("/v1/sweeps", grid_spec(3, 2, 4).dump(), "application/json");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 202) << res->body;
  const Json body = Json::parse(res->body);
  const std::int64_t id = body.at("id");
  EXPECT_EQ(res->get_header_value("Location"), "/v1/sweeps/" + std::to_string(id));
  EXPECT_EQ(body.at("total"), 9);
  ASSERT_TRUE(eventually([&] { return h().terminal(id); }));
  const Json status = h().status(id);
  EXPECT_EQ(status.at("state"), "done");
  EXPECT_EQ(count(status, "done"), 9);
  EXPECT_DOUBLE_EQ(status.at("progress").get<double>(), 1.0);
  EXPECT_EQ(status.at("eta_seconds"), 0.0);
  EXPECT_EQ(status.at("engine_version"), h().get("/healthz").at("engine_version"));
}

TEST_F(Api, CountsPerStateAlwaysSumToTheTotal) {
  const std::int64_t id = h().submit(grid_spec(10, 2.1, 6.1));
  for (;;) {
    const Json s = h().status(id);
    std::int64_t sum = 0;
    for (const auto& [state, n] : s.at("counts").items()) sum += n.get<std::int64_t>();
    ASSERT_EQ(sum, s.at("total").get<std::int64_t>());
    if (s.at("state") == "done") break;
  }
}

TEST_F(Api, ResultsAsJsonAndCsvWithFiltersAndCursorPagination) {
  const std::int64_t id = h().submit(grid_spec(4, 2, 5));
  ASSERT_TRUE(eventually([&] { return h().terminal(id); }));
  const std::string base = "/v1/sweeps/" + std::to_string(id) + "/results";
  const Json all = h().get(base);
  ASSERT_EQ(all.at("items").size(), 16u);
  EXPECT_TRUE(all.at("next_cursor").is_null());
  // Every row has its probe's position; the default probe lies on the wall, at (0, 0).
  const Json& columns = all.at("columns");
  ASSERT_GE(columns.size(), 7u);
  EXPECT_EQ(Json(std::vector<Json>(columns.begin(), columns.begin() + 7)),
            Json::parse(R"(["index", "hash", "particles.R_over_dx", "faces.R_over_dl",
                            "d_over_R", "position_x", "position_y"])"));
  for (const Json& row : all.at("items")) {
    EXPECT_EQ(row.at("position_x"), 0.0) << row.dump();
    EXPECT_EQ(row.at("position_y"), 0.0) << row.dump();
  }
  // Pages of 5 points cover everything once, in order.
  std::vector<std::int64_t> seen;
  std::string cursor = "0";
  for (;;) {
    const Json page = h().get(base + "?limit=5&cursor=" + cursor);
    for (const Json& row : page.at("items")) seen.push_back(row.at("index"));
    if (page.at("next_cursor").is_null()) break;
    cursor = page.at("next_cursor");
  }
  ASSERT_EQ(seen.size(), 16u);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], static_cast<std::int64_t>(i));
  // Filters on parameter values.
  const Json filtered =
      h().get(base + "?where=particles.R_over_dx%3E%3D4&where=faces.R_over_dl%3D2");
  ASSERT_EQ(filtered.at("items").size(), 2u);
  for (const Json& row : filtered.at("items")) {
    EXPECT_GE(row.at("particles.R_over_dx").get<double>(), 4.0);
    EXPECT_EQ(row.at("faces.R_over_dl").get<double>(), 2.0);
  }
  // CSV by Accept and by format, with the next cursor in a header.
  auto c = h().client();
  const auto csv = c.Get((base + "?limit=3").c_str(), {{"Accept", "text/csv"}});
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 200);
  EXPECT_NE(csv->get_header_value("Content-Type").find("text/csv"), std::string::npos);
  EXPECT_EQ(csv->get_header_value("X-Next-Cursor"), "3");
  EXPECT_EQ(std::count(csv->body.begin(), csv->body.end(), '\n'), 4);  // header + 3 rows
  EXPECT_EQ(csv->body.rfind(
                "index,hash,particles.R_over_dx,faces.R_over_dl,d_over_R,position_x,position_y,"
                "gamma,",
                0),
            0u)
      << csv->body.substr(0, csv->body.find('\n'));
  const auto csv2 = c.Get((base + "?format=csv").c_str());
  ASSERT_TRUE(csv2);
  EXPECT_EQ(std::count(csv2->body.begin(), csv2->body.end(), '\n'), 17);
}

TEST_F(Api, ResultsCarryStatisticsColumnsOnlyWhereRealizationsDrawThem) {
  const auto columns_of = [&](const Json& spec) {
    const std::int64_t id = h().submit(spec);
    EXPECT_TRUE(eventually([&] { return h().terminal(id); }));
    const Json page = h().get("/v1/sweeps/" + std::to_string(id) + "/results");
    for (const Json& row : page.at("items")) EXPECT_EQ(row.size(), page.at("columns").size());
    return page.at("columns").get<std::vector<std::string>>();
  };
  const auto has = [](const std::vector<std::string>& c, const char* name) {
    return std::find(c.begin(), c.end(), name) != c.end();
  };
  const auto plain = columns_of(grid_spec(2));
  EXPECT_FALSE(has(plain, "E_dx_std"));
  EXPECT_FALSE(has(plain, "E_discr_rms"));
  Json disordered = grid_spec(2);
  disordered["base"] = {{"particles", {{"disorder", {{"sigma", 0.02}, {"realizations", 4}}}}}};
  const auto statistics = columns_of(disordered);
  EXPECT_TRUE(has(statistics, "E_dx_std"));
  EXPECT_TRUE(has(statistics, "E_discr_rms"));
  // E_dl and E_smooth do not depend on the particles: never a statistics column.
  for (const auto* c : {&plain, &statistics}) {
    EXPECT_FALSE(has(*c, "E_dl_std"));
    EXPECT_FALSE(has(*c, "E_smooth_rms"));
  }
}

TEST_F(Api, WhereFiltersOnResultColumnsToo) {
  const std::int64_t id = h().submit(grid_spec(3, 2, 8));
  ASSERT_TRUE(eventually([&] { return h().terminal(id); }));
  const std::string base = "/v1/sweeps/" + std::to_string(id) + "/results";
  const Json all = h().get(base);
  std::vector<double> errors;
  for (const Json& row : all.at("items")) errors.push_back(row.at("E_discr").get<double>());
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  char threshold[32];
  std::snprintf(threshold, sizeof threshold, "%.17g", median);
  // A result column and an axis together: the rows meeting both, and only those.
  const Json below =
      h().get(base + "?where=E_discr%3C" + threshold + "&where=particles.R_over_dx%3E%3D5");
  std::size_t expected = 0;
  for (const Json& row : all.at("items")) {
    if (row.at("E_discr").get<double>() < median && row.at("particles.R_over_dx") >= 5) ++expected;
  }
  ASSERT_GT(expected, 0u);
  ASSERT_EQ(below.at("items").size(), expected);
  for (const Json& row : below.at("items")) {
    EXPECT_LT(row.at("E_discr").get<double>(), median);
    EXPECT_GE(row.at("particles.R_over_dx").get<double>(), 5.0);
  }
  const Json at_or_above = h().get(base + "?where=E_discr%3E%3D" + threshold);
  EXPECT_EQ(at_or_above.at("items").size(), all.at("items").size() - (errors.size() / 2));
  auto c = h().client();
  const auto csv = c.Get((base + "?format=csv&where=gamma%3C0.75").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(std::count(csv->body.begin(), csv->body.end(), '\n'), 10);  // every probe at the wall
}

TEST_F(Api, PointsListStateAttemptsAndFilterByState) {
  const std::int64_t id = h().submit(grid_spec(2, 3, 4));
  ASSERT_TRUE(eventually([&] { return h().terminal(id); }));
  const Json points = h().points(id, "&state=done");
  ASSERT_EQ(points.size(), 4u);
  for (const Json& p : points) {
    EXPECT_EQ(p.at("state"), "done");
    EXPECT_EQ(p.at("hash").get<std::string>().size(), 64u);
    EXPECT_TRUE(p.at("parameters").contains("particles.R_over_dx"));
  }
  EXPECT_TRUE(h().points(id, "&state=failed").empty());
}

TEST_F(Api, IdempotencyKeyReplaysAndRefusesAnotherBody) {
  auto c = h().client();
  const Json spec = grid_spec(2, 7, 8);
  const httplib::Headers key = {{"Idempotency-Key", "abc-123"}};
  const auto first = c.Post("/v1/sweeps", key, spec.dump(), "application/json");
  const auto again = c.Post("/v1/sweeps", key, spec.dump(), "application/json");
  ASSERT_TRUE(first && again);
  EXPECT_EQ(first->status, 202);
  EXPECT_EQ(again->status, 202);
  EXPECT_EQ(Json::parse(first->body).at("id"), Json::parse(again->body).at("id"));
  EXPECT_EQ(again->get_header_value("Idempotent-Replayed"), "true");
  const auto other = c.Post("/v1/sweeps", key, grid_spec(3, 7, 8).dump(), "application/json");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 409);
}

TEST_F(Api, ValidateCountsPointsAndStoresNothing) {
  const auto before = h().get("/v1/sweeps?limit=1000").at("items").size();
  const Json v = h().post("/v1/sweeps:validate", grid_spec(7, 2, 9));
  EXPECT_EQ(v.at("valid"), true);
  EXPECT_EQ(v.at("point_count"), 49);
  EXPECT_EQ(v.at("sample").size(), 10u);
  EXPECT_EQ(h().get("/v1/sweeps?limit=1000").at("items").size(), before);
}

TEST_F(Api, AnOverlappingSweepReusesComputedPointsUnlessForced) {
  const std::int64_t first = h().submit(grid_spec(3, 10, 12));
  ASSERT_TRUE(eventually([&] { return h().terminal(first); }));
  Json overlapping = grid_spec(3, 10, 12);
  overlapping["axes"][0]["linspace"]["count"] = 5;  // 10, 10.5, 11, 11.5, 12: 3 rows shared
  overlapping["axes"][0]["linspace"]["stop"] = 12;
  const Json accepted = h().post("/v1/sweeps", overlapping, 202);
  EXPECT_EQ(accepted.at("reused"), 9);
  EXPECT_EQ(count(accepted, "done"), 9);
  const std::int64_t second = accepted.at("id");
  ASSERT_TRUE(eventually([&] { return h().terminal(second); }));
  EXPECT_EQ(count(h().status(second), "done"), 15);
  Json forced = grid_spec(3, 10, 12);
  forced["force"] = true;
  const Json recomputed = h().post("/v1/sweeps", forced, 202);
  EXPECT_EQ(recomputed.at("reused"), 0);
  // The workers may claim the points before the 202 is written: judge the finished sweep.
  const std::int64_t third = recomputed.at("id");
  ASSERT_TRUE(eventually([&] { return h().terminal(third); }));
  const Json status = h().status(third);
  EXPECT_EQ(status.at("reused"), 0);  // every point computed again
  EXPECT_EQ(count(status, "done"), 9);
}

TEST_F(Api, ListIsNewestFirstWithCursorAndStateFilter) {
  const std::int64_t a = h().submit(grid_spec(1, 20, 20));
  const std::int64_t b = h().submit(grid_spec(1, 21, 21));
  ASSERT_TRUE(eventually([&] { return h().terminal(a) && h().terminal(b); }));
  const Json page = h().get("/v1/sweeps?limit=1");
  ASSERT_EQ(page.at("items").size(), 1u);
  EXPECT_EQ(page.at("items")[0].at("id"), b);
  const std::string next = page.at("next_cursor");
  EXPECT_EQ(h().get("/v1/sweeps?limit=1&cursor=" + next).at("items")[0].at("id"), a);
  for (const Json& s : h().get("/v1/sweeps?state=done&limit=1000").at("items")) {
    EXPECT_EQ(s.at("state"), "done");
  }
}

TEST_F(Api, DeleteOnlyTerminalSweeps) {
  const std::int64_t id = h().submit(grid_spec(1, 30, 30));
  ASSERT_TRUE(eventually([&] { return h().terminal(id); }));
  auto c = h().client();
  const std::string path = "/v1/sweeps/" + std::to_string(id);
  const auto gone = c.Delete(path.c_str());
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 204);
  const auto missing = c.Get(path.c_str());
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(missing->get_header_value("Content-Type"), "application/problem+json");
}

TEST(ApiAuth, TokenIsRequiredExceptForHealthz) {
  ServerHarness h;
  h.start({{"SPHBIM_TOKEN", "s3cret-token"}});
  httplib::Client c("127.0.0.1", h.process().port());
  EXPECT_EQ(c.Get("/healthz")->status, 200);
  const auto missing = c.Get("/v1/sweeps");
  EXPECT_EQ(missing->status, 401);
  EXPECT_EQ(missing->get_header_value("WWW-Authenticate"), "Bearer");
  c.set_bearer_token_auth("s3cret-tokeN");
  EXPECT_EQ(c.Get("/v1/sweeps")->status, 401);
  c.set_bearer_token_auth("s3cret-token-and-more");
  EXPECT_EQ(c.Get("/v1/sweeps")->status, 401);
  c.set_bearer_token_auth("s3cret-token");
  EXPECT_EQ(c.Get("/v1/sweeps")->status, 200);
}

TEST(ConstantTimeEqual, ComparesWholeStrings) {
  EXPECT_TRUE(constant_time_equal("abc", "abc"));
  EXPECT_FALSE(constant_time_equal("abc", "abd"));
  EXPECT_FALSE(constant_time_equal("abc", "ab"));
  EXPECT_FALSE(constant_time_equal("", "a"));
  EXPECT_TRUE(constant_time_equal("", ""));
}

/// The OpenAPI document names exactly the routes the server registers, and each of them
/// answers on the running server (a handler's answer, never httplib's "no route").
TEST_F(Api, OpenApiDocumentMatchesTheRegisteredRoutes) {
  const Json doc = h().get("/v1/openapi.json");
  EXPECT_EQ(doc.at("openapi").get<std::string>().substr(0, 2), "3.");
  std::set<std::pair<std::string, std::string>> documented;
  for (const auto& [path, item] : doc.at("paths").items()) {
    for (const auto& [method, op] : item.items()) {
      if (method == "parameters") continue;
      std::string upper = method;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(ch));
      documented.insert({upper, path});
    }
  }
  TempDir dir;
  Store store(dir.file("routes.db"));
  service::Api api(store, nullptr, {});
  std::set<std::pair<std::string, std::string>> registered;
  for (const Route& r : api.routes()) registered.insert({r.method, r.openapi_path});
  EXPECT_EQ(documented, registered);

  auto c = h().client();
  for (const auto& [method, path] : documented) {
    std::string concrete = path;
    if (const auto at = concrete.find("{id}"); at != std::string::npos) {
      concrete.replace(at, 4, "999999");
    }
    if (const auto at = concrete.find("{index}"); at != std::string::npos) {
      concrete.replace(at, 7, "0");
    }
    httplib::Result res = method == "GET"    ? c.Get(concrete.c_str())
                          : method == "POST" ? c.Post(concrete.c_str(), "{}", "application/json")
                                             : c.Delete(concrete.c_str());
    ASSERT_TRUE(res) << method << " " << concrete;
    EXPECT_EQ(res->body.find("no-route"), std::string::npos) << method << " " << concrete;
  }
}

}  // namespace
}  // namespace sphbim::service::testing
