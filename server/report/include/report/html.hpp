#pragma once
// The report as one static HTML file, for a reader without a server: Plotly.js, the page's
// drawing code (figures.js) and the report JSON inlined; it opens from disk, offline.

#include <filesystem>
#include <string>

#include "report/sweep_rows.hpp"

namespace sphbim::report {

/// `text` as the content of an HTML or XML element or a quoted attribute: & < > " escaped.
std::string escape_markup(const std::string& text);

/// The page. Reads style.css, figures.js and vendor/plotly.min.js from `web_root`.
std::string render_static_html(const Json& report, const std::filesystem::path& web_root);

}  // namespace sphbim::report
