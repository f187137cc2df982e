#include "service/report_routes.hpp"

#include <iostream>
#include <memory>
#include <vector>

#include "io/json_input.hpp"

namespace sphbim::service {
namespace {

/// A page file held in memory, or why it is missing.
struct LoadedAsset {
  report::WebAsset asset;
  std::string body;
  bool missing = false;
};

std::vector<LoadedAsset> load_assets(const std::filesystem::path& root) {
  std::vector<LoadedAsset> loaded;
  for (const report::WebAsset& asset : report::web_assets()) {
    LoadedAsset a{asset, {}, false};
    try {
      a.body = report::read_web_file(root, asset.file);
    } catch (const io::InputError& e) {
      std::cerr << "sphbim-server: the page cannot be served: " << e.what() << '\n';
      a.missing = true;
    }
    loaded.push_back(std::move(a));
  }
  return loaded;
}

/// The URL as an httplib pattern (a regular expression): dots escaped.
std::string url_pattern(const std::string& url) {
  std::string pattern;
  for (const char c : url) pattern += c == '.' ? std::string("\\.") : std::string(1, c);
  return pattern;
}

}  // namespace

bool is_page_path(const std::string& path) {
  for (const report::WebAsset& a : report::web_assets()) {
    if (path == a.url) return true;
  }
  return false;
}

void add_page_routes(httplib::Server& server, const std::filesystem::path& web_root) {
  const auto assets = std::make_shared<const std::vector<LoadedAsset>>(load_assets(web_root));
  for (std::size_t i = 0; i < assets->size(); ++i) {
    server.Get(url_pattern((*assets)[i].asset.url),
               [assets, i](const httplib::Request&, httplib::Response& res) {
                 const LoadedAsset& a = (*assets)[i];
                 if (a.missing) {
                   res.status = 503;
                   res.set_content(
                       "The page is not staged on this server: build the sphbim_web target or "
                       "run scripts/setup-web, and see --web-root.\n",
                       "text/plain; charset=utf-8");
                   return;
                 }
                 res.set_content(a.body, a.asset.content_type);
               });
  }
}

}  // namespace sphbim::service
