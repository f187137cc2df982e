#include "report/html.hpp"

#include "report/web_assets.hpp"

namespace sphbim::report {
namespace {

/// Replaces every `from` in `text` by `to`.
std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

/// Script text that cannot close its <script> element early: "</" is written "<\/", the same
/// inside JavaScript strings and regular expressions, where alone it can occur.
std::string inline_script(const std::string& code) {
  return replace_all(code, "</", "<\\/");
}

/// JSON inside <script type="application/json">: '<' occurs only inside strings, where
/// \u003c means the same.
std::string inline_json(const Json& j) {
  return replace_all(j.dump(), "<", "\\u003c");
}

}  // namespace

std::string escape_markup(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string render_static_html(const Json& report, const std::filesystem::path& web_root) {
  const std::string title =
      "sphbim report: " + escape_markup(report.value("source", std::string()));
  std::string page = "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<title>" + title + "</title>\n";
  page += "<style>\n" + read_web_file(web_root, "style.css") + "</style>\n</head>\n<body>\n";
  page += "<header><h1>" + title + "</h1></header>\n";
  page += "<main><section id=\"report\"></section></main>\n";
  page += "<pre id=\"figure-status\" hidden></pre>\n";
  // figures.js first: it collects the page's errors from the start.
  page += "<script>\n" + inline_script(read_web_file(web_root, "figures.js")) + "\n</script>\n";
  page += "<script>\n" + inline_script(read_web_file(web_root, "vendor/plotly.min.js")) +
          "\n</script>\n";
  page +=
      "<script id=\"report-data\" type=\"application/json\">" + inline_json(report) + "</script>\n";
  page +=
      "<script>SphbimFigures.drawReport(JSON.parse(document.getElementById('report-data')"
      ".textContent), document.getElementById('report'));</script>\n";
  return page + "</body>\n</html>\n";
}

}  // namespace sphbim::report
