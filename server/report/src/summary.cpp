// report_summary: the report in a few lines for a terminal.

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "report/report.hpp"

namespace sphbim::report {
namespace {

/// printf into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

double number(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

std::string cost_lines(const Json& cost) {
  if (cost["model"].is_null()) return "cost model: " + cost.value("error", std::string()) + "\n";
  const Json& m = cost["model"];
  const std::string runs = m["seconds_per_run"].is_number()
                               ? format("%.3g ns/run * N + ", 1e9 * number(m, "seconds_per_run"))
                               : std::string();
  std::string text = format(
      "cost model: t = %.3g ns/particle * P + %s%.3g ns/face * F + %.3g ns  (%lld probe "
      "evaluations)\n",
      1e9 * number(m, "seconds_per_particle"), runs.c_str(), 1e9 * number(m, "seconds_per_face"),
      1e9 * number(m, "seconds_constant"), static_cast<long long>(number(m, "samples")));
  const Json& v = cost["validation"];
  if (v.contains("error"))
    return text + "  held-out check: " + v["error"].get<std::string>() + "\n";
  text += format("  held out: %lld points, max relative error %.1f %%, median %.1f %% (%s 30 %%)\n",
                 static_cast<long long>(number(v, "held_out_points")),
                 100 * number(v, "max_relative_error"), 100 * number(v, "median_relative_error"),
                 v["within_bound"].get<bool>() ? "within" : "NOT within");
  return text + "  split: " + v["split"].get<std::string>() + "\n";
}

std::string order_line(const Json& series, const char* name, const char* x) {
  if (series["order"].is_null()) return format("  %s: no order (too few values)\n", name);
  return format("  %s: order %.2f over %s = %.3g..%.3g (%lld values)\n", name,
                number(series, "order"), x, series["fit_range"][0].get<double>(),
                series["fit_range"][1].get<double>(),
                static_cast<long long>(number(series, "fit_values")));
}

std::string matches_lines(const Json& matches) {
  std::string text = "Table I match per R/dx (faces beyond it buy no accuracy):\n";
  for (const Json& g : matches) {
    text += format("  R/dx %-7.4g", number(g, "R_over_dx"));
    if (g["R_over_dl_match"].is_null()) {
      text += "  " + g.value("note", std::string()) + "\n";
      continue;
    }
    text += format(" R/dl* %.4g (dl/dx %.3g)", number(g, "R_over_dl_match"),
                   number(g, "dl_over_dx_match"));
    if (g["at_match"].is_null()) {
      text += "; " + g.value("note", std::string()) + "\n";
      continue;
    }
    std::size_t unresolved = 0;
    for (const Json& w : g["wasted"]) unresolved += w.value("below_resolution", false) ? 1 : 0;
    text += format("; reached at R/dl %.4g; %zu finer R/dl wasted, %.3g us extra in all",
                   number(g["at_match"], "R_over_dl"), g["wasted"].size(),
                   1e6 * number(g, "wasted_seconds"));
    text += unresolved > 0 ? format(" (%zu below the timing resolution)\n", unresolved) : "\n";
  }
  return text;
}

std::string cheapest_lines(const Json& cheapest) {
  if (cheapest.is_null()) return "";
  const std::string answer = cheapest["measure"];
  std::string text = format(
      "cheapest point for target %.3g, by %s (%s); the other measures "
      "for comparison:\n",
      number(cheapest, "target"), answer.c_str(),
      cheapest["measure_label"].get<std::string>().c_str());
  // The answer's measure first.
  std::vector<std::pair<std::string, Json>> entries;
  for (const auto& [measure, entry] : cheapest["by_measure"].items()) {
    entries.emplace(measure == answer ? entries.begin() : entries.end(), measure, entry);
  }
  for (const auto& [measure, entry] : entries) {
    if (!entry["met"].get<bool>()) {
      text += "  " + measure + ": " + entry["message"].get<std::string>() + "\n";
      continue;
    }
    const Json& t = entry["seconds"];
    const Json& w = entry["interactions"];
    text += format(
        "  %s: by time R/dx %.4g R/dl %.4g (%.3g us, error %.3g); by interactions "
        "R/dx %.4g R/dl %.4g (%.4g, error %.3g)\n",
        measure.c_str(), number(t, "R_over_dx"), number(t, "R_over_dl"), 1e6 * number(t, "seconds"),
        number(t, measure.c_str()), number(w, "R_over_dx"), number(w, "R_over_dl"),
        number(w, "interactions"), number(w, measure.c_str()));
  }
  return text;
}

}  // namespace

std::string report_summary(const Json& report) {
  std::string text = format("sphbim report: %s: %lld of %lld points, %lld rows\n",
                            report["source"].get<std::string>().c_str(),
                            static_cast<long long>(number(report["points"], "with_results")),
                            static_cast<long long>(number(report["points"], "total")),
                            static_cast<long long>(number(report, "rows")));
  text += cost_lines(report["cost_model"]);
  text += "observed orders " + report["wall_probe"]["name"].get<std::string>() + " (Fig. 3):\n";
  text += order_line(report["figures"]["fig3"]["E_dx"], "E_dx", "R/dx");
  text += order_line(report["figures"]["fig3"]["E_dl"], "E_dl", "R/dl");
  text += matches_lines(report["table1_matches"]);
  text += cheapest_lines(report["cheapest"]);
  for (const auto& [measure, fronts] : report["pareto"].items()) {
    text += format("Pareto front of %s: %zu points against time, %zu against interactions\n",
                   measure.c_str(), fronts["seconds"].size(), fronts["interactions"].size());
  }
  return text;
}

}  // namespace sphbim::report
