#pragma once
// The page's files: web/ (index.html, app.js, figures.js, style.css) and Plotly.js from npm
// (vendor/plotly.min.js), staged by the build into one folder, the web root. The server and
// `sphbim report --html` read them from there; --web-root points elsewhere (an install, or
// web/ itself after scripts/setup-web).

#include <filesystem>
#include <string>
#include <vector>

namespace sphbim::report {

/// The folder the build staged (CMake's SPHBIM_WEB_ROOT).
std::filesystem::path default_web_root();

/// A file the page serves: its URL, its path under the web root, its content type.
struct WebAsset {
  const char* url;
  const char* file;
  const char* content_type;
};

/// Every file the page serves; nothing else under the web root is ever read.
const std::vector<WebAsset>& web_assets();

/// The text of `relative` under `root`. Throws io::InputError naming the file, with the way to
/// stage it, when it is missing.
std::string read_web_file(const std::filesystem::path& root, const std::string& relative);

}  // namespace sphbim::report
