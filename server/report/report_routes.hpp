#pragma once
// The page and the report on sphbim-server:
//   GET /                          the page (web/index.html)
//   GET /web/{app.js,figures.js,style.css,plotly.min.js}   its files (web_assets())
//   GET /v1/sweeps/{id}/report     the report JSON of the sweep's done points so far;
//                                  ?target=E (cheapest point), ?fig2_point=N
// A thin adapter: decode, report::build_report, encode. Errors are thrown as the service's
// BadRequest and NotFound, for the exception handler Api::install sets (problem+json).

#include <filesystem>
#include <string>
#include <vector>

#include "report/web_assets.hpp"
#include "service/http.hpp"

namespace sphbim::report {

struct ReportRoutesOptions {
  std::filesystem::path database;  ///< the server's --db, read with connections of our own
  std::filesystem::path web_root = default_web_root();
};

/// One route, as the OpenAPI document names it (the shape of service::Route).
struct ReportRoute {
  std::string method, pattern, openapi_path;
};

/// The routes add_report_routes registers.
const std::vector<ReportRoute>& report_routes();

/// Registers the routes on `server`. The page's files are read once, here; a missing one is
/// answered 404 with the way to stage it (the API keeps working).
void add_report_routes(httplib::Server& server, const ReportRoutesOptions& options);

}  // namespace sphbim::report
