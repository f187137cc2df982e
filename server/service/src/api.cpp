#include "service/api.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include "io/result_table.hpp"
#include "io/scene_json.hpp"
#include "io/sweep_spec.hpp"
#include "report/report.hpp"
#include "report/scene_svg.hpp"
#include "report/sweep_source.hpp"
#include "service/report_routes.hpp"
#include "sphbim/discretization.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::service {

using store::Conflict;
using store::CreateOutcome;
using store::NotFound;
using store::ParameterFilter;
using store::PointRow;
using store::PointState;
using store::ResultRow;
using store::SqliteError;
using store::SweepState;
using store::SweepStatus;

namespace {

using httplib::Request;
using httplib::Response;

constexpr const char* kProblemType = "application/problem+json";
constexpr const char* kJsonType = "application/json";
constexpr const char* kCsvType = "text/csv; charset=utf-8";
constexpr std::size_t kMaxIdempotencyKeyLength = 200;
constexpr std::size_t kMaxFilters = 16;

// --- problems ----------------------------------------------------------------------------

const char* status_title(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 409:
      return "Conflict";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 415:
      return "Unsupported Media Type";
    case 422:
      return "Unprocessable Content";
    case 431:
      return "Request Header Fields Too Large";
    case 503:
      return "Service Unavailable";
    case 507:
      return "Insufficient Storage";
    default:
      return status >= 500 ? "Internal Server Error" : "Client Error";
  }
}

void write_problem(Response& res, int status, const std::string& slug, const std::string& detail,
                   const std::optional<std::string>& field = std::nullopt) {
  Json problem = {{"type", "urn:sphbim:problem:" + slug},
                  {"title", status_title(status)},
                  {"status", status},
                  {"detail", detail}};
  if (field) problem["field"] = *field;
  res.status = status;
  // Details may quote the request; invalid UTF-8 in it is replaced, never thrown about.
  res.set_content(problem.dump(-1, ' ', false, Json::error_handler_t::replace), kProblemType);
}

// --- a bounded HTTP thread pool ----------------------------------------------------------

/// httplib's own pool queues without bound; this one makes the acceptor wait instead, so
/// a flood of connections backs up in the kernel's listen queue rather than in memory.
class BoundedThreadPool : public httplib::TaskQueue {
 public:
  BoundedThreadPool(int threads, std::size_t max_queued) : max_queued_(max_queued) {
    for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { run(); });
  }
  ~BoundedThreadPool() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    std::unique_lock lock(mutex_);
    space_.wait(lock, [this] { return stopping_ || tasks_.size() < max_queued_; });
    if (stopping_) return;
    tasks_.push_back(std::move(fn));
    ready_.notify_one();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      if (stopping_ && threads_.empty()) return;
      stopping_ = true;
    }
    ready_.notify_all();
    space_.notify_all();
    for (std::thread& t : threads_) t.join();
    threads_.clear();
  }

 private:
  void run() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
        // Drain what was accepted before stopping: each task owns a socket.
        if (tasks_.empty()) return;
        task = std::move(tasks_.front());
        tasks_.pop_front();
      }
      space_.notify_one();
      task();
    }
  }

  std::size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  bool stopping_ = false;
};

// --- decoding ----------------------------------------------------------------------------

std::int64_t path_id(const Request& req) {
  std::int64_t id = 0;
  const std::string text = req.matches[1].str();
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw BadRequest("id", "the sweep id must be a positive integer");
  }
  return id;
}

/// The point index of /v1/sweeps/{id}/points/{index}/...
std::int64_t path_index(const Request& req) {
  std::int64_t index = 0;
  const std::string text = req.matches[2].str();
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw BadRequest("index", "the point index must be a non-negative integer");
  }
  return index;
}

/// Refuses query parameters an endpoint does not know: a misspelled filter is an error.
void only_params(const Request& req, std::initializer_list<const char*> known) {
  for (const auto& [name, value] : req.params) {
    bool ok = false;
    for (const char* k : known) ok = ok || name == k;
    if (!ok) throw BadRequest(name, "unknown query parameter \"" + name + "\"");
  }
}

std::optional<std::string> single_param(const Request& req, const char* name) {
  const auto n = req.get_param_value_count(name);
  if (n == 0) return std::nullopt;
  if (n > 1) throw BadRequest(name, std::string("query parameter ") + name + " given twice");
  return req.get_param_value(name);
}

std::int64_t integer_param(const Request& req, const char* name, std::int64_t fallback,
                           std::int64_t min, std::int64_t max) {
  const auto text = single_param(req, name);
  if (!text) return fallback;
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (error != std::errc() || end != text->data() + text->size() || value < min || value > max) {
    throw BadRequest(name, std::string(name) + " must be an integer in [" + std::to_string(min) +
                               ", " + std::to_string(max) + "]");
  }
  return value;
}

std::int64_t cursor_param(const Request& req) {
  return integer_param(req, "cursor", 0, 0, INT64_MAX);
}

/// `where=KEY OP VALUE`, OP one of = != < <= > >=, KEY one of the sweep's axis keys.
/// A filter on `key OP value`: an axis (a parameter, filtered in SQLite) or a result column
/// of the sweep (a probe's row, filtered as the rows stream out).
ParameterFilter parse_filter(const std::string& text, const std::vector<std::string>& axes,
                             const std::vector<std::string>& result_columns) {
  const std::size_t at = text.find_first_of("=!<>");
  if (at == std::string::npos || at == 0) {
    throw BadRequest("where",
                     "expected KEY OP VALUE with OP one of = != < <= > >=, got \"" + text + "\"");
  }
  ParameterFilter filter;
  filter.key = text.substr(0, at);
  const bool two = at + 1 < text.size() && text[at + 1] == '=';
  filter.op = text.substr(at, two ? 2 : 1);
  if (filter.op == "!" || filter.op == "==") {
    throw BadRequest("where", "unknown operator in \"" + text + "\"");
  }
  filter.text = text.substr(at + filter.op.size());
  const bool axis = std::find(axes.begin(), axes.end(), filter.key) != axes.end();
  const bool column =
      std::find(result_columns.begin(), result_columns.end(), filter.key) != result_columns.end();
  if (!axis && !column) {
    throw BadRequest("where",
                     "\"" + filter.key + "\" is neither an axis nor a result column of this sweep");
  }
  double number = 0;
  const char* begin = filter.text.data();
  const char* end = begin + filter.text.size();
  const auto [stop, error] = std::from_chars(begin, end, number);
  if (!filter.text.empty() && error == std::errc() && stop == end && std::isfinite(number)) {
    filter.number = number;
  }
  if (!axis && !filter.number) {
    throw BadRequest("where", "result column \"" + filter.key +
                                  "\" compares with a number, got \"" + filter.text + "\"");
  }
  return filter;
}

struct Filters {
  std::vector<ParameterFilter> parameters;  ///< on axes: the store selects the points
  std::vector<ParameterFilter> rows;        ///< on result columns: each probe's row
};

Filters filters_param(const Request& req, const std::vector<std::string>& axes,
                      const std::vector<std::string>& result_columns) {
  Filters filters;
  const std::size_t n = req.get_param_value_count("where");
  if (n > kMaxFilters) throw BadRequest("where", "at most 16 filters");
  for (std::size_t i = 0; i < n; ++i) {
    ParameterFilter f = parse_filter(req.get_param_value("where", i), axes, result_columns);
    const bool axis = std::find(axes.begin(), axes.end(), f.key) != axes.end();
    (axis ? filters.parameters : filters.rows).push_back(std::move(f));
  }
  return filters;
}

/// Whether a flat row passes every row filter. A null value (an undefined error, a term the
/// scene left out) passes none, as NULL compares in SQL.
bool row_passes(const Json& row, const std::vector<ParameterFilter>& filters) {
  for (const ParameterFilter& f : filters) {
    const auto it = row.find(f.key);
    if (it == row.end() || !it->is_number()) return false;
    const double v = it->get<double>();
    const double x = *f.number;
    const bool pass = f.op == "="    ? v == x
                      : f.op == "!=" ? v != x
                      : f.op == "<"  ? v < x
                      : f.op == "<=" ? v <= x
                      : f.op == ">"  ? v > x
                                     : v >= x;
    if (!pass) return false;
  }
  return true;
}

/// The shape of a sweep's results, from the spec it was stored with.
io::ResultShape stored_result_shape(store::Store& store, std::int64_t id) {
  const std::optional<std::string> spec = store.spec(id);
  if (!spec) throw NotFound("no sweep " + std::to_string(id));
  // The spec was accepted when it was submitted; the point limit of today must not refuse it.
  return io::result_shape(io::sweep_from_json(
      Json::parse(*spec), io::SweepLimits{.max_points = std::numeric_limits<std::int64_t>::max()}));
}

void require_json_body(const Request& req) {
  if (!req.has_header("Content-Type")) return;
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0) {
    throw BadRequest("Content-Type", "expected application/json, got \"" + type + "\"");
  }
}

std::optional<std::string> idempotency_key(const Request& req) {
  if (!req.has_header("Idempotency-Key")) return std::nullopt;
  if (req.get_header_value_count("Idempotency-Key") > 1) {
    throw BadRequest("Idempotency-Key", "Idempotency-Key given twice");
  }
  std::string key = req.get_header_value("Idempotency-Key");
  bool printable = !key.empty() && key.size() <= kMaxIdempotencyKeyLength;
  for (const char c : key) printable = printable && c > 0x20 && c < 0x7f;
  if (!printable) {
    throw BadRequest("Idempotency-Key", "expected 1 to 200 printable ASCII characters");
  }
  return key;
}

bool wants_csv(const Request& req) {
  if (const auto format = single_param(req, "format")) {
    if (*format == "csv") return true;
    if (*format == "json") return false;
    throw BadRequest("format", "format must be json or csv");
  }
  return req.get_header_value("Accept").find("text/csv") != std::string::npos;
}

// --- encoding ----------------------------------------------------------------------------

std::string rfc3339(double unix_seconds) {
  const auto whole = static_cast<std::time_t>(std::floor(unix_seconds));
  const int millis = static_cast<int>((unix_seconds - static_cast<double>(whole)) * 1000.0);
  std::tm utc{};
  gmtime_r(&whole, &utc);
  char text[40];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(text + n, sizeof text - n, ".%03dZ", std::min(millis, 999));
  return text;
}

Json status_json(const SweepStatus& s) {
  const std::string self = "/v1/sweeps/" + std::to_string(s.id);
  const std::int64_t finished = s.counts.done + s.counts.failed + s.counts.cancelled;
  const std::int64_t remaining = s.counts.queued + s.counts.running;
  Json eta = nullptr;
  if (is_terminal(s.state)) {
    eta = 0.0;
  } else if (s.points_per_second) {
    eta = static_cast<double>(remaining) / *s.points_per_second;
  }
  return {
      {"id", s.id},
      {"state", to_string(s.state)},
      {"created_at", rfc3339(s.created_at)},
      {"engine_version", s.engine_version},
      {"axis_keys", Json::parse(s.axis_keys)},
      {"force", s.force},
      {"cancel_requested", s.cancel_requested},
      {"total", s.total},
      {"counts",
       {{"queued", s.counts.queued},
        {"running", s.counts.running},
        {"done", s.counts.done},
        {"failed", s.counts.failed},
        {"cancelled", s.counts.cancelled}}},
      {"reused", s.reused},
      {"progress",
       s.total == 0 ? 1.0 : static_cast<double>(finished) / static_cast<double>(s.total)},
      {"points_per_second", s.points_per_second ? Json(*s.points_per_second) : Json()},
      {"eta_seconds", eta},
      {"links", {{"self", self}, {"points", self + "/points"}, {"results", self + "/results"}}}};
}

Json point_json(const PointRow& p) {
  return {{"index", p.index},
          {"hash", p.hash},
          {"parameters", Json::parse(p.parameters)},
          {"state", to_string(p.state)},
          {"attempts", p.attempts},
          {"reused", p.reused},
          {"reason", p.reason ? Json(*p.reason) : Json()},
          {"worker", p.worker ? Json(*p.worker) : Json()},
          {"finished_at", p.finished_at ? Json(rfc3339(*p.finished_at)) : Json()}};
}

Json cursor_json(const std::optional<std::int64_t>& cursor) {
  return cursor ? Json(std::to_string(*cursor)) : Json();
}

void send_json(Response& res, int status, const Json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), kJsonType);
}

}  // namespace

// --- the one place that maps exceptions to statuses ---------------------------------------

void write_exception(Response& res, std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const BadRequest& e) {
    write_problem(res, 400, "bad-request", e.what(), e.field());
  } catch (const io::InputError& e) {
    // The document itself (size, depth, syntax) is a 400; a bad value in it a 422.
    if (e.key().empty()) {
      write_problem(res, 400, "malformed-body", e.what(), "");
    } else {
      write_problem(res, 422, "invalid-sweep", e.what(), e.key());
    }
  } catch (const NotFound& e) {
    write_problem(res, 404, "not-found", e.what());
  } catch (const Conflict& e) {
    write_problem(res, 409, "conflict", e.what());
  } catch (const SqliteError& e) {
    std::cerr << "database error: " << e.what() << '\n';
    if (e.busy()) {
      res.set_header("Retry-After", "1");
      write_problem(res, 503, "busy", "the database is busy; retry shortly");
    } else if (e.full()) {
      res.set_header("Retry-After", "30");
      write_problem(res, 507, "insufficient-storage",
                    "the database is full (its disk, or its size limit): nothing of this "
                    "request was stored; what was stored before is intact. Retry once space is "
                    "freed");
    } else {
      write_problem(res, 500, "internal", "internal error");
    }
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    write_problem(res, 500, "internal", "internal error");
  } catch (...) {
    std::cerr << "internal error: unknown exception\n";
    write_problem(res, 500, "internal", "internal error");
  }
}

/// Calls `handler` with the request's body. A request with neither Content-Length nor chunked
/// Transfer-Encoding has no body (RFC 9112, section 6.3): `curl -X POST` without data sends
/// such a request, and httplib would otherwise wait for the connection to close to find its end.
void with_body(const Request& req, Response& res, const httplib::ContentReader& read,
               const httplib::Server::Handler& handler) {
  const bool chunked =
      req.get_header_value("Transfer-Encoding").find("chunked") != std::string::npos;
  if (!req.has_header("Content-Length") && !chunked) {
    handler(req, res);
    return;
  }
  Request complete = req;
  const bool whole = read([&](const char* data, std::size_t size) {
    complete.body.append(data, size);
    return true;
  });
  if (!whole) {
    // httplib has set 413 when the body exceeds the payload limit.
    if (res.status == 413) {
      write_problem(res, 413, "payload-too-large", "the request body exceeds the server's limit");
    } else {
      write_problem(res, 400, "bad-request", "the request body could not be read");
    }
    return;
  }
  handler(complete, res);
}

bool constant_time_equal(const std::string& a, const std::string& b) {
  // Every byte of the longer string is visited whatever the contents; only the length of
  // the expected token can leak, which a 256-bit random token makes harmless.
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

// --- routes ------------------------------------------------------------------------------

Api::Api(store::Store& store, WorkerPool* pool, ApiOptions options)
    : store_(store), pool_(pool), options_(std::move(options)) {
  const std::string id = R"((\d{1,18}))", index = R"((\d{1,18}))";
  routes_ = {
      {"GET", "/healthz", "/healthz"},
      {"GET", "/v1/openapi.json", "/v1/openapi.json"},
      {"POST", "/v1/sweeps", "/v1/sweeps"},
      {"POST", "/v1/sweeps:validate", "/v1/sweeps:validate"},
      {"GET", "/v1/sweeps", "/v1/sweeps"},
      {"GET", "/v1/sweeps/" + id, "/v1/sweeps/{id}"},
      {"GET", "/v1/sweeps/" + id + "/points", "/v1/sweeps/{id}/points"},
      {"GET", "/v1/sweeps/" + id + "/results", "/v1/sweeps/{id}/results"},
      {"POST", "/v1/sweeps/" + id + ":cancel", "/v1/sweeps/{id}:cancel"},
      {"POST", "/v1/sweeps/" + id + ":retry", "/v1/sweeps/{id}:retry"},
      {"DELETE", "/v1/sweeps/" + id, "/v1/sweeps/{id}"},
      {"GET", "/v1/sweeps/" + id + "/report", "/v1/sweeps/{id}/report"},
      {"GET", "/v1/sweeps/" + id + "/points/" + index + "/scene\\.svg",
       "/v1/sweeps/{id}/points/{index}/scene.svg"},
  };
}

void Api::install(httplib::Server& server) {
  using Method = void (Api::*)(const Request&, Response&);
  const Method handlers[] = {&Api::healthz,      &Api::openapi, &Api::submit, &Api::validate,
                             &Api::list,         &Api::get,     &Api::points, &Api::results,
                             &Api::cancel,       &Api::retry,   &Api::remove, &Api::report,
                             &Api::scene_picture};
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    const Route& route = routes_[i];
    httplib::Server::Handler handler = [this, method = handlers[i]](const Request& req,
                                                                    Response& res) {
      (this->*method)(req, res);
    };
    if (route.method == "GET") {
      server.Get(route.pattern, handler);
    } else if (route.method == "POST") {
      server.Post(route.pattern,
                  [handler](const Request& req, Response& res, const httplib::ContentReader& read) {
                    with_body(req, res, read, handler);
                  });
    } else {
      server.Delete(route.pattern, handler);
    }
  }
  server.set_payload_max_length(options_.limits.parse.max_bytes);
  // Small answers go out at once: with Nagle's algorithm a response written in two parts
  // waits for the client's delayed ACK, 40 ms on Linux.
  server.set_tcp_nodelay(true);
  server.new_task_queue = [threads = options_.http_threads, queued = options_.http_queue] {
    return new BoundedThreadPool(threads, queued);
  };
  server.set_pre_routing_handler([this](const Request& req, Response& res) {
    if (authorized(req)) return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("WWW-Authenticate", "Bearer");
    write_problem(res, 401, "unauthorized", "a valid Authorization: Bearer token is required",
                  "Authorization");
    return httplib::Server::HandlerResponse::Handled;
  });
  server.set_exception_handler(
      [](const Request&, Response& res, std::exception_ptr error) { write_exception(res, error); });
  // Errors httplib answers itself (no route, body too large, bad request line) get a
  // problem body too; the handlers' own problems are left as they are.
  server.set_error_handler(
      httplib::Server::HandlerWithResponse([](const Request& req, Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        if (res.status == 404) {
          write_problem(res, 404, "no-route", "no route for " + req.method + " " + req.path);
        } else {
          write_problem(res, res.status, "http", status_title(res.status));
        }
        return httplib::Server::HandlerResponse::Handled;
      }));
}

bool Api::authorized(const Request& req) const {
  // The page's files hold no data; the page sends the token itself (#token=... in its URL).
  const bool open_path = req.path == "/healthz" || is_page_path(req.path);
  if (!options_.token || (req.method == "GET" && open_path)) return true;
  if (req.get_header_value_count("Authorization") != 1) return false;
  const std::string header = req.get_header_value("Authorization");
  constexpr std::string_view scheme = "Bearer ";
  if (header.size() <= scheme.size() || header.compare(0, scheme.size(), scheme) != 0) {
    return false;
  }
  return constant_time_equal(header.substr(scheme.size()), *options_.token);
}

SweepStatus Api::status_or_throw(std::int64_t id) {
  auto status = store_.sweep(id);
  if (!status) throw NotFound("no sweep " + std::to_string(id));
  return *status;
}

void Api::healthz(const Request& req, Response& res) {
  only_params(req, {});
  send_json(res, 200,
            {{"status", "ok"},
             {"engine_version", engine_version()},
             {"schema_version", store_.schema_version()}});
}

void Api::openapi(const Request& req, Response& res) {
  only_params(req, {});
  res.set_content(openapi_document(), kJsonType);
}

void Api::submit(const Request& req, Response& res) {
  require_json_body(req);
  only_params(req, {});
  auto key = idempotency_key(req);
  DecodedSubmission decoded = decode_submission(req.body, options_.limits, 0);
  decoded.sweep.idempotency_key = std::move(key);
  const CreateOutcome outcome = store_.create_sweep(decoded.sweep);
  // The body shows the sweep as accepted: read before the workers are woken to compute it.
  const SweepStatus accepted = status_or_throw(outcome.sweep_id);
  if (pool_ != nullptr) pool_->notify();
  const std::string location = "/v1/sweeps/" + std::to_string(outcome.sweep_id);
  res.set_header("Location", location);
  if (!outcome.created) res.set_header("Idempotent-Replayed", "true");
  send_json(res, 202, status_json(accepted));
}

void Api::validate(const Request& req, Response& res) {
  require_json_body(req);
  only_params(req, {});
  const DecodedSubmission decoded = decode_submission(req.body, options_.limits);
  Json sample = Json::array();
  for (const PointSample& p : decoded.sample) {
    sample.push_back({{"index", p.index}, {"hash", p.hash}, {"parameters", p.parameters}});
  }
  send_json(res, 200,
            {{"valid", true},
             {"point_count", decoded.sweep.points.size()},
             {"axis_keys", decoded.sweep.axis_keys},
             {"force", decoded.sweep.force},
             {"engine_version", decoded.sweep.engine_version},
             {"sample", sample}});
}

void Api::list(const Request& req, Response& res) {
  only_params(req, {"state", "cursor", "limit"});
  std::optional<SweepState> state;
  if (const auto text = single_param(req, "state")) {
    state = store::sweep_state_from_string(*text);
    if (!state) {
      throw BadRequest("state", "state must be pending, running, done, failed or cancelled");
    }
  }
  std::optional<std::int64_t> cursor;
  if (req.has_param("cursor")) cursor = integer_param(req, "cursor", 0, 1, INT64_MAX);
  const auto limit =
      integer_param(req, "limit", options_.default_page_size, 1, options_.max_page_size);
  const auto page = store_.sweeps(state, cursor, limit);
  Json items = Json::array();
  for (const SweepStatus& s : page.rows) items.push_back(status_json(s));
  send_json(res, 200, {{"items", items}, {"next_cursor", cursor_json(page.next_cursor)}});
}

void Api::get(const Request& req, Response& res) {
  only_params(req, {});
  send_json(res, 200, status_json(status_or_throw(path_id(req))));
}

void Api::points(const Request& req, Response& res) {
  only_params(req, {"state", "cursor", "limit"});
  std::optional<PointState> state;
  if (const auto text = single_param(req, "state")) {
    state = store::point_state_from_string(*text);
    if (!state) {
      throw BadRequest("state", "state must be queued, running, done, failed or cancelled");
    }
  }
  const auto limit =
      integer_param(req, "limit", options_.default_page_size, 1, options_.max_page_size);
  const auto page = store_.points(path_id(req), state, cursor_param(req), limit);
  Json items = Json::array();
  for (const PointRow& p : page.rows) items.push_back(point_json(p));
  send_json(res, 200, {{"items", items}, {"next_cursor", cursor_json(page.next_cursor)}});
}

void Api::results(const Request& req, Response& res) {
  // 1. Decode: the sweep must exist, filters must name its axes or its result columns.
  only_params(req, {"format", "cursor", "limit", "where"});
  const std::int64_t id = path_id(req);
  const SweepStatus status = status_or_throw(id);
  const auto axes = Json::parse(status.axis_keys).get<std::vector<std::string>>();
  const io::ResultShape shape = stored_result_shape(store_, id);
  const std::vector<std::string>& result_columns = io::result_columns(shape);
  const bool csv = wants_csv(req);
  auto [filters, row_filters] = filters_param(req, axes, result_columns);
  const std::int64_t cursor = cursor_param(req);
  std::optional<std::int64_t> limit;
  if (req.has_param("limit")) limit = integer_param(req, "limit", 0, 1, INT64_MAX);
  // 2. The next page's cursor is known before streaming, so CSV can carry it in a header.
  std::optional<std::int64_t> next;
  if (limit) next = store_.result_cursor_after(id, filters, cursor, *limit);
  if (next) {
    res.set_header("X-Next-Cursor", std::to_string(*next));
    res.set_header("Link", "</v1/sweeps/" + std::to_string(id) +
                               "/results?cursor=" + std::to_string(*next) + ">; rel=\"next\"");
  }
  // 3. Stream: one page of rows read from SQLite per chunk, so memory stays flat.
  struct Stream {
    std::int64_t cursor = 0;
    std::optional<std::int64_t> remaining;
    bool started = false;
    std::vector<std::string> columns;
    std::vector<ParameterFilter> filters;
    std::vector<ParameterFilter> row_filters;
    io::ResultShape shape;
    std::optional<std::int64_t> next;
    bool first_row = true;
  };
  auto stream = std::make_shared<Stream>();
  stream->cursor = cursor;
  stream->remaining = limit;
  stream->filters = std::move(filters);
  stream->row_filters = std::move(row_filters);
  stream->shape = shape;
  stream->next = next;
  stream->columns = {"index", "hash"};
  stream->columns.insert(stream->columns.end(), axes.begin(), axes.end());
  for (const auto& c : result_columns) stream->columns.push_back(c);
  const std::int64_t page_size = options_.stream_page_size;
  res.set_chunked_content_provider(csv ? kCsvType : kJsonType, [this, stream, csv, id, page_size](
                                                                   std::size_t,
                                                                   httplib::DataSink& sink) {
    try {
      std::string chunk;
      if (!stream->started) {
        stream->started = true;
        chunk = csv ? io::csv_header(stream->columns)
                    : "{\"columns\":" + Json(stream->columns).dump() + ",\"items\":[";
      }
      const std::int64_t want =
          stream->remaining ? std::min(page_size, *stream->remaining) : page_size;
      const auto page = store_.results(id, stream->filters, stream->cursor, want);
      for (const ResultRow& row : page.rows) {
        const Json parameters = Json::parse(row.parameters);
        for (Json flat : io::flatten_result(parameters, Json::parse(row.result), stream->shape)) {
          if (!row_passes(flat, stream->row_filters)) continue;
          flat["index"] = row.index;
          flat["hash"] = row.hash;
          if (csv) {
            chunk += io::csv_row(stream->columns, flat);
          } else {
            chunk += stream->first_row ? "" : ",";
            chunk += flat.dump();
            stream->first_row = false;
          }
        }
      }
      if (stream->remaining) *stream->remaining -= static_cast<std::int64_t>(page.rows.size());
      const bool finished = !page.next_cursor || (stream->remaining && *stream->remaining <= 0);
      if (finished && !csv) chunk += "],\"next_cursor\":" + cursor_json(stream->next).dump() + "}";
      if (!chunk.empty() && !sink.write(chunk.data(), chunk.size())) return false;
      if (finished) {
        sink.done();
      } else {
        stream->cursor = *page.next_cursor;
      }
      return true;
    } catch (const std::exception& e) {
      // The status line is already sent: all that is left is to cut the stream short.
      std::cerr << "results stream of sweep " << id << " failed: " << e.what() << '\n';
      return false;
    }
  });
}

void Api::cancel(const Request& req, Response& res) {
  only_params(req, {});
  const std::int64_t id = path_id(req);
  const std::int64_t cancelled = store_.cancel(id);
  Json body = status_json(status_or_throw(id));
  body["cancelled_now"] = cancelled;
  send_json(res, 200, body);
}

void Api::retry(const Request& req, Response& res) {
  only_params(req, {});
  const std::int64_t id = path_id(req);
  const std::int64_t requeued = store_.retry(id);
  if (pool_ != nullptr) pool_->notify();
  Json body = status_json(status_or_throw(id));
  body["requeued"] = requeued;
  send_json(res, 200, body);
}

void Api::remove(const Request& req, Response& res) {
  only_params(req, {});
  store_.remove(path_id(req));
  res.status = 204;
}

void Api::report(const Request& req, Response& res) {
  // 1. Decode: the sweep, the target error, the point of Fig. 2.
  only_params(req, {"target", "fig2_point"});
  const std::int64_t id = path_id(req);
  status_or_throw(id);
  report::ReportOptions options;
  if (const auto text = single_param(req, "target")) {
    double target = 0;
    const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), target);
    if (error != std::errc() || end != text->data() + text->size() || !(target > 0)) {
      throw BadRequest("target", "target must be a positive number");
    }
    options.target = target;
  }
  if (req.has_param("fig2_point")) {
    options.fig2_point = integer_param(req, "fig2_point", 0, 0, INT64_MAX);
  }
  // 2. The report of the done points so far, read on one of the store's reader connections.
  Json body;
  try {
    body = report::build_report(report::sweep_from_store(store_, id), options);
  } catch (const report::SweepNotFound& e) {
    throw NotFound(e.what());
  } catch (const io::InputError& e) {
    throw BadRequest(e.key(), e.what());  // an option that does not fit the sweep
  }
  // 3. Encode; a running sweep's report changes, so nothing caches it.
  res.set_header("Cache-Control", "no-store");
  send_json(res, 200, body);
}

void Api::scene_picture(const Request& req, Response& res) {
  // 1. Decode: the sweep, its point, the probe and the realization of the picture.
  only_params(req, {"probe", "realization"});
  const std::int64_t id = path_id(req);
  const std::int64_t index = path_index(req);
  status_or_throw(id);
  const auto page = store_.points(id, std::nullopt, index, 1);
  if (page.rows.empty() || page.rows.front().index != index)
    throw NotFound("sweep " + std::to_string(id) + " has no point " + std::to_string(index));
  const auto text = store_.scene(page.rows.front().hash);
  if (!text) throw NotFound("the scene of point " + std::to_string(index) + " is not stored");
  // 2. The point's scene as the engine discretizes it. A scene the picture cannot show (3D, or
  // more particles than a picture draws) is a 422 naming its key.
  Limits limits;
  limits.max_particles = report::kMaxDrawnParticles;
  std::string svg;
  try {
    const Scene scene = io::scene_from_json(io::parse_json_text(*text), limits);
    const auto probes = static_cast<std::int64_t>(probe_count(scene));
    const std::int64_t probe = integer_param(req, "probe", 0, 0, INT64_MAX);
    if (probe >= probes)
      throw BadRequest("probe", "probe must be an integer in [0, " + std::to_string(probes - 1) +
                                    "]: the point has " + std::to_string(probes) + " probes");
    const std::int64_t realizations = realization_count(scene);
    const std::int64_t realization = integer_param(req, "realization", 0, 0, INT64_MAX);
    if (realization >= realizations)
      throw BadRequest("realization", "realization must be an integer in [0, " +
                                          std::to_string(realizations - 1) +
                                          "]: the point evaluates " + std::to_string(realizations));
    const SceneDiscretization d =
        discretize(scene, static_cast<std::size_t>(probe), static_cast<int>(realization), limits);
    svg = report::scene_svg(scene, d);
  } catch (const io::InputError& e) {
    write_problem(res, 422, "scene-not-drawable", e.what(), e.key());
    return;
  } catch (const InvalidScene& e) {
    write_problem(res, 422, "scene-not-drawable", e.what(), e.key());
    return;
  }
  // 3. Encode: an image with no script; the policy keeps it so even opened on its own.
  res.set_header("Content-Security-Policy", "default-src 'none'; style-src 'unsafe-inline'");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_content(svg, "image/svg+xml");
}

}  // namespace sphbim::service
