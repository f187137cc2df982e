#include "report/web_assets.hpp"

#include <fstream>
#include <sstream>

#include "io/json_input.hpp"

namespace sphbim::report {

std::filesystem::path default_web_root() {
  return SPHBIM_DEFAULT_WEB_ROOT;
}

const std::vector<WebAsset>& web_assets() {
  static const std::vector<WebAsset> assets = {
      {"/", "index.html", "text/html; charset=utf-8"},
      {"/web/app.js", "app.js", "text/javascript; charset=utf-8"},
      {"/web/figures.js", "figures.js", "text/javascript; charset=utf-8"},
      {"/web/style.css", "style.css", "text/css; charset=utf-8"},
      {"/web/plotly.min.js", "vendor/plotly.min.js", "text/javascript; charset=utf-8"},
  };
  return assets;
}

std::string read_web_file(const std::filesystem::path& root, const std::string& relative) {
  const std::filesystem::path file = root / relative;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw io::InputError("--web-root", file.string() +
                                           " is missing: build the sphbim_web target (it runs npm "
                                           "ci) or run scripts/setup-web and pass --web-root web");
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sphbim::report
