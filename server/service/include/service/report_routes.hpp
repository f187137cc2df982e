#pragma once
// The page on sphbim-server: GET / (web/index.html) and its files under /web/
// (report::web_assets()), read once from the web root. They hold no data, so the service serves
// them without a token; the page then asks GET /v1/sweeps and GET /v1/sweeps/{id}/report
// (api.cpp, which calls report::build_report) with the token of its URL fragment (#token=...).

#include <filesystem>
#include <string>

#include "report/web_assets.hpp"
#include "service/http.hpp"

namespace sphbim::service {

/// Registers the page's routes on `server`. A file missing from `web_root` is logged once
/// and answered 503 with the way to stage it; the API keeps working.
void add_page_routes(httplib::Server& server,
                     const std::filesystem::path& web_root = report::default_web_root());

/// True for the paths add_page_routes serves.
bool is_page_path(const std::string& path);

}  // namespace sphbim::service
