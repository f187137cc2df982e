#include "report/report_routes.hpp"

#include <charconv>
#include <iostream>
#include <memory>

#include "report/report.hpp"
#include "report/sweep_source.hpp"
#include "service/api.hpp"

namespace sphbim::report {
namespace {

using httplib::Request;
using httplib::Response;

constexpr const char* kReportPattern = R"(/v1/sweeps/(\d{1,18})/report)";

/// A page file held in memory, or why it is missing.
struct LoadedAsset {
  WebAsset asset;
  std::string body;
  std::string missing;  ///< set when the file could not be read
};

std::vector<LoadedAsset> load_assets(const std::filesystem::path& root) {
  std::vector<LoadedAsset> loaded;
  for (const WebAsset& asset : web_assets()) {
    LoadedAsset a{asset, {}, {}};
    try {
      a.body = read_web_file(root, asset.file);
    } catch (const io::InputError& e) {
      std::cerr << "sphbim-server: the page cannot be served: " << e.what() << '\n';
      a.missing = "the page is not staged on this server (see its log)";
    }
    loaded.push_back(std::move(a));
  }
  return loaded;
}

template <class T>
std::optional<T> number_param(const Request& req, const char* name) {
  if (!req.has_param(name)) return std::nullopt;
  if (req.get_param_value_count(name) != 1) {
    throw service::BadRequest(name, std::string(name) + " may be given once");
  }
  const std::string text = req.get_param_value(name);
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw service::BadRequest(name, std::string(name) + " must be a number");
  }
  return value;
}

void check_params(const Request& req) {
  for (const auto& [name, value] : req.params) {
    if (name != "target" && name != "fig2_point") {
      throw service::BadRequest(name,
                                "unknown query parameter " + name + " (known: target, fig2_point)");
    }
  }
}

void serve_report(const Request& req, Response& res, const std::filesystem::path& database) {
  // 1. Decode.
  check_params(req);
  std::int64_t id = 0;
  const std::string id_text = req.matches[1];
  std::from_chars(id_text.data(), id_text.data() + id_text.size(), id);
  ReportOptions options;
  options.target = number_param<double>(req, "target");
  options.fig2_point = number_param<std::int64_t>(req, "fig2_point");
  // 2. Read the sweep and report.
  Json report;
  try {
    report = build_report(sweep_from_database(database, id), options);
  } catch (const SweepNotFound& e) {
    throw service::NotFound(e.what());
  } catch (const io::InputError& e) {
    throw service::BadRequest(e.key(), e.what());
  }
  // 3. Encode; a running sweep's report changes, so nothing caches it.
  res.set_header("Cache-Control", "no-store");
  res.set_content(report.dump(), "application/json");
}

/// The URL as an httplib pattern (a regular expression): dots escaped.
std::string url_pattern(const std::string& url) {
  std::string pattern;
  for (const char c : url) pattern += c == '.' ? std::string("\\.") : std::string(1, c);
  return pattern;
}

}  // namespace

const std::vector<ReportRoute>& report_routes() {
  static const std::vector<ReportRoute> routes = [] {
    std::vector<ReportRoute> r;
    for (const WebAsset& a : web_assets()) r.push_back({"GET", url_pattern(a.url), a.url});
    r.push_back({"GET", kReportPattern, "/v1/sweeps/{id}/report"});
    return r;
  }();
  return routes;
}

void add_report_routes(httplib::Server& server, const ReportRoutesOptions& options) {
  auto assets = std::make_shared<const std::vector<LoadedAsset>>(load_assets(options.web_root));
  for (std::size_t i = 0; i < assets->size(); ++i) {
    server.Get(url_pattern((*assets)[i].asset.url), [assets, i](const Request&, Response& res) {
      const LoadedAsset& a = (*assets)[i];
      if (!a.missing.empty()) throw service::NotFound(a.missing);
      res.set_content(a.body, a.asset.content_type);
    });
  }
  server.Get(kReportPattern, [database = options.database](const Request& req, Response& res) {
    serve_report(req, res, database);
  });
}

}  // namespace sphbim::report
