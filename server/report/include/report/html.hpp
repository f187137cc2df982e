#pragma once
// The report as one static HTML file, for a reader without a server: Plotly.js, the page's
// drawing code (figures.js) and the report JSON inlined; it opens from disk, offline.

#include <filesystem>
#include <string>

#include "report/sweep_rows.hpp"

namespace sphbim::report {

/// The page. Reads style.css, figures.js and vendor/plotly.min.js from `web_root`.
std::string render_static_html(const Json& report, const std::filesystem::path& web_root);

}  // namespace sphbim::report
