#pragma once
// The HTTP API: a thin adapter. Each handler decodes the request, calls the store, encodes
// the answer; one function (`write_exception`) maps every exception to an
// application/problem+json status, and a 500 never shows internals.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "service/http.hpp"
#include "service/submission.hpp"
#include "service/worker_pool.hpp"
#include "store/store.hpp"

namespace sphbim::service {

struct ApiOptions {
  /// With a token every request but GET /healthz needs "Authorization: Bearer TOKEN".
  std::optional<std::string> token;
  SubmissionLimits limits;
  std::int64_t default_page_size = 100;
  std::int64_t max_page_size = 10'000;
  /// Rows read from SQLite per chunk of a streamed results response.
  std::int64_t stream_page_size = 500;
  int http_threads = 8;
  /// Requests accepted but not yet served; the acceptor waits beyond this (back-pressure).
  std::size_t http_queue = 256;
};

/// One registered route, as the OpenAPI document names it.
struct Route {
  std::string method;        ///< GET, POST, DELETE
  std::string pattern;       ///< the regular expression given to httplib
  std::string openapi_path;  ///< e.g. /v1/sweeps/{id}:cancel
};

/// A client error outside the JSON codec (a query parameter, a header). `field` names it.
class BadRequest : public std::invalid_argument {
 public:
  BadRequest(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

class Api {
 public:
  /// `pool` may be null (a server without workers); it is notified of new work.
  Api(store::Store& store, WorkerPool* pool, ApiOptions options);

  /// Registers the routes, the auth check, the error and exception handlers, the body limit
  /// and the bounded HTTP thread pool.
  void install(httplib::Server& server);

  const std::vector<Route>& routes() const { return routes_; }

 private:
  void healthz(const httplib::Request& req, httplib::Response& res);
  void openapi(const httplib::Request& req, httplib::Response& res);
  void submit(const httplib::Request& req, httplib::Response& res);
  void validate(const httplib::Request& req, httplib::Response& res);
  void list(const httplib::Request& req, httplib::Response& res);
  void get(const httplib::Request& req, httplib::Response& res);
  void points(const httplib::Request& req, httplib::Response& res);
  void results(const httplib::Request& req, httplib::Response& res);
  void cancel(const httplib::Request& req, httplib::Response& res);
  void retry(const httplib::Request& req, httplib::Response& res);
  void remove(const httplib::Request& req, httplib::Response& res);
  void report(const httplib::Request& req, httplib::Response& res);
  void scene_picture(const httplib::Request& req, httplib::Response& res);

  bool authorized(const httplib::Request& req) const;
  store::SweepStatus status_or_throw(std::int64_t id);

  store::Store& store_;
  WorkerPool* pool_;
  ApiOptions options_;
  std::vector<Route> routes_;
};

/// The OpenAPI 3 document of the API.
const std::string& openapi_document();

/// Writes the problem+json answer for the exception in flight. The one place that maps
/// exceptions to statuses.
void write_exception(httplib::Response& res, std::exception_ptr error);

/// Compares in time independent of where the strings differ.
bool constant_time_equal(const std::string& a, const std::string& b);

}  // namespace sphbim::service
