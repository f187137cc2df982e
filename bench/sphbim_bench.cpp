// sphbim-bench: runs the workloads of bench/numpy_reference.py on the engine and, when
// python3 with NumPy and SciPy is installed, the NumPy reference on the same workload in the
// same invocation; prints both times, their ratio and whether the numbers agree. The 3D
// workload has no NumPy counterpart: its time is ours alone, with its peak memory.

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "workloads.hpp"

namespace {

using Json = nlohmann::json;
using sphbim::Scalar;
using Clock = std::chrono::steady_clock;

/// The median of `v` (the upper one of an even count).
Scalar median(std::vector<Scalar> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Median wall time of `repetitions` runs of `work` (each run starts from scratch).
Scalar median_seconds(int repetitions, const std::function<void()>& work) {
  std::vector<Scalar> times;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = Clock::now();
    work();
    times.push_back(std::chrono::duration<Scalar>(Clock::now() - start).count());
  }
  return median(std::move(times));
}

std::optional<std::string> run_command(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return std::nullopt;
  std::string out;
  std::array<char, 4096> buffer{};
  while (const std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe.get()))
    out.append(buffer.data(), n);
  if (pclose(pipe.release()) != 0) return std::nullopt;
  return out;
}

/// A python3 that imports numpy and scipy: Debian's first, then whatever is on PATH.
std::optional<std::string> find_python(const std::string& requested) {
  std::vector<std::string> candidates;
  if (!requested.empty()) candidates.push_back(requested);
  candidates.insert(candidates.end(), {"/usr/bin/python3", "python3"});
  for (const auto& python : candidates)
    if (run_command(python + " -c 'import numpy, scipy' 2>/dev/null")) return python;
  return std::nullopt;
}

std::string sci(Scalar x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", x);
  return text;
}

Scalar relative_difference(Scalar a, Scalar b) {
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

struct Outcome {
  std::string workload;
  Scalar ours_seconds = 0;
  std::optional<Scalar> reference_seconds;
  bool agree = true;
  std::string agreement;  ///< what was compared, and how closely
  Json ours;
};

Outcome bench_map(int reps, const std::optional<Json>& ref) {
  sphbim::bench::MapResult result;
  Outcome o{"map", median_seconds(reps, [&] { result = sphbim::bench::run_map(); }), {}, true, "",
            {}};
  o.ours = {{"points", result.points},
            {"checksum", result.checksum},
            {"F", result.F},
            {"B", result.B},
            {"fluid_terms_computed", result.fluid_terms},
            {"boundary_terms_computed", result.boundary_terms}};
  if (ref) {
    const Scalar diff = relative_difference(result.checksum, (*ref)["checksum"].get<Scalar>());
    o.agree = diff <= 1e-9 && (*ref)["points"].get<int>() == result.points;
    o.agreement = "checksum relative difference " + sci(diff) + " (limit 1e-9)";
  }
  return o;
}

Outcome bench_disorder(int reps, const std::optional<Json>& ref) {
  std::vector<sphbim::bench::DisorderRow> rows;
  Outcome o{"disorder", median_seconds(reps, [&] { rows = sphbim::bench::run_disorder(); }),
            {},         true,
            "",         Json::array()};
  Scalar worst_z = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    o.ours.push_back({{"R_over_dx", r.R_over_dx},
                      {"sigma", r.sigma},
                      {"mean_abs_error", r.mean_abs_error},
                      {"standard_error", r.standard_error}});
    if (ref) {
      const Scalar theirs = (*ref)["rows"][i][2].get<Scalar>();
      // Two independent estimates of the same mean: their difference has sqrt(2) x the error.
      worst_z = std::max(worst_z,
                         std::abs(r.mean_abs_error - theirs) / (std::sqrt(2.0) * r.standard_error));
    }
  }
  if (ref) {
    o.agree = worst_z <= 4.0;
    o.agreement =
        "largest difference of the 15 means: " + sci(worst_z) + " standard errors (limit 4)";
  }
  return o;
}

Outcome bench_highres(int reps, const std::optional<Json>& ref) {
  std::vector<sphbim::bench::HighresProbe> probes;
  Outcome o{"highres", median_seconds(reps, [&] { probes = sphbim::bench::run_highres(); }),
            {},        true,
            "",        Json::array()};
  Scalar worst_sum = 0, worst_error = 0;
  for (const auto& p : probes) {
    o.ours.push_back({{"d_over_R", p.d_over_R},
                      {"discrete", p.discrete},
                      {"exact", p.exact},
                      {"error", p.error},
                      {"particles", p.particles}});
    if (ref) {
      char key[16];
      std::snprintf(key, sizeof key, "%.1f", p.d_over_R);
      const Scalar their_error = (*ref)["errors"][key].get<Scalar>();
      // The reference prints discrete - exact; with our exact term that gives its discrete sum.
      worst_sum = std::max(worst_sum, relative_difference(p.discrete, p.exact + their_error));
      worst_error = std::max(worst_error, std::abs(p.error - their_error) / std::abs(p.exact));
    }
  }
  if (ref) {
    o.agree = worst_sum <= 1e-9;
    o.agreement = "discrete sums agree to " + sci(worst_sum) +
                  " relative (limit 1e-9); the errors (1e-7 of the term) differ by " +
                  sci(worst_error) + " of the term: round-off of two 10^7-term sums";
  }
  return o;
}

/// The map through the polygon geometry, timed side by side with the plane geometry in this
/// run, the two interleaved repetition by repetition so that both see the same load: the plane
/// as a polygon (the same numbers through the general geometry) and the corner of a fluid
/// quadrant. No NumPy counterpart.
Outcome bench_corner(int reps) {
  using sphbim::bench::MapWall;
  sphbim::bench::MapResult plane, plane_polygon, corner;
  std::vector<Scalar> t_plane, t_polygon, t_corner;
  for (int r = 0; r < reps; ++r) {
    t_plane.push_back(median_seconds(1, [&] { plane = sphbim::bench::run_map(); }));
    t_polygon.push_back(median_seconds(
        1, [&] { plane_polygon = sphbim::bench::run_map_polygon(MapWall::plane_as_polygon); }));
    t_corner.push_back(
        median_seconds(1, [&] { corner = sphbim::bench::run_map_polygon(MapWall::corner); }));
  }
  const Scalar plane_s = median(t_plane), polygon_s = median(t_polygon);
  Outcome o{"corner", median(t_corner), {}, true, "", {}};
  // The two geometries give the same sums; their references agree to ~1e-10 of |F|.
  const Scalar diff =
      std::abs(plane_polygon.checksum - plane.checksum) / (plane.points * std::abs(plane.F));
  o.agree = diff <= 1e-9 && plane_polygon.points == plane.points;
  o.ours = {{"points", corner.points},
            {"checksum", corner.checksum},
            {"fluid_terms_computed", corner.fluid_terms},
            {"boundary_terms_computed", corner.boundary_terms},
            {"plane_map_seconds", plane_s},
            {"plane_map_through_polygon_seconds", polygon_s},
            {"polygon_over_plane", polygon_s / plane_s}};
  char text[256];
  std::snprintf(text, sizeof text,
                "7371-point map at a 90-degree corner, the probe at the corner; the plane's map "
                "through the polygon geometry %.2fx the plane geometry's time (%.2f vs %.2f ms), "
                "same E_discr sum to %.1e of |F| (limit 1e-9)",
                polygon_s / plane_s, 1e3 * polygon_s, 1e3 * plane_s, diff);
  o.agreement = text;
  return o;
}

/// Peak resident set size of this process so far, in bytes (Linux reports kilobytes).
long long peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<long long>(usage.ru_maxrss) * 1024;
}

Outcome bench_plane3d(int reps) {
  sphbim::bench::Plane3dResult r;
  const long long rss_before = peak_rss_bytes();
  Outcome o{
      "plane3d", median_seconds(reps, [&] { r = sphbim::bench::run_plane3d(); }), {}, true, "", {}};
  const long long rss_after = peak_rss_bytes();
  o.ours = {{"R_over_dx", 128},
            {"particles", r.particles},
            {"discrete", r.discrete},
            {"exact", r.exact},
            {"E_dx", r.E_dx},
            {"peak_rss_bytes", rss_after},
            {"peak_rss_growth_bytes", rss_after - rss_before}};
  o.agreement = "no NumPy 3D workload: our time alone; " + std::to_string(r.particles) +
                " particles streamed, peak RSS " + std::to_string(rss_after / (1024 * 1024)) +
                " MiB (+" + std::to_string((rss_after - rss_before) / 1024) + " KiB), E_dx " +
                sci(r.E_dx);
  return o;
}

/// edge3d: the cube mesh's face centre, edge and corner, beside the 3D plane, each evaluated
/// whole (references and sums) in turn, repetition by repetition, so that all four see the same
/// load. The face centre sees the plane within the support: its fluid sum must be the plane's
/// (the same lattice about the probe, summed in another order), and its references, from the
/// mesh's adaptive quadrature, the plane's closed forms. No NumPy counterpart.
Outcome bench_edge3d(int reps) {
  using sphbim::bench::Edge3dProbe;
  using sphbim::bench::Edge3dResult;
  constexpr std::array<Edge3dProbe, 4> probes{Edge3dProbe::plane, Edge3dProbe::face,
                                              Edge3dProbe::edge, Edge3dProbe::corner};
  constexpr std::array<const char*, 4> names{"plane", "face", "edge", "corner"};
  std::array<Edge3dResult, 4> results;
  std::array<std::vector<Scalar>, 4> times;
  for (int r = 0; r < reps; ++r)
    for (std::size_t i = 0; i < probes.size(); ++i)
      times[i].push_back(
          median_seconds(1, [&] { results[i] = sphbim::bench::run_edge3d(probes[i]); }));
  const Edge3dResult &plane = results[0], &face = results[1];
  const Scalar sum_diff = relative_difference(face.fluid_discrete, plane.fluid_discrete);
  const Scalar ref_diff =
      std::max(relative_difference(face.F, plane.F), relative_difference(face.B, plane.B));
  const Scalar plane_s = median(times[0]);
  Outcome o{"edge3d", 0.0, {}, true, "", {}};
  o.agree = sum_diff <= 1e-12 && ref_diff <= 1e-10 && face.particles == plane.particles;
  Json rows = Json::object();
  std::string text = "R/dx = R/dl = 32, whole evaluations:";
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const Edge3dResult& e = results[i];
    const Scalar seconds = median(times[i]);
    if (i > 0) o.ours_seconds += seconds;
    rows[names[i]] = {{"seconds", seconds},
                      {"over_plane", seconds / plane_s},
                      {"fluid_sum_seconds", e.fluid_seconds},
                      {"boundary_sum_seconds", e.boundary_seconds},
                      {"particles", e.particles},
                      {"face_points", e.face_points},
                      {"E_dx", e.E_dx},
                      {"E_dl", e.E_dl}};
    char part[160];
    std::snprintf(part, sizeof part, "%s %s %.1f ms (%.1fx the plane; E_dx %.1e, E_dl %.1e)",
                  i > 0 ? ";" : "", names[i], 1e3 * seconds, seconds / plane_s, e.E_dx, e.E_dl);
    text += part;
  }
  o.ours = {{"R_over_dx", 32}, {"R_over_dl", 32}, {"probes", rows}};
  text += "; the face centre's fluid sum is the plane's to " + sci(sum_diff) +
          " (limit 1e-12), its references the plane's to " + sci(ref_diff) + " (limit 1e-10)";
  o.agreement = text;
  return o;
}

/// The disordered sum's cost per interaction against the ordered one's, measured in this run.
Outcome bench_disorder_cost(int reps) {
  sphbim::bench::DisorderCost r;
  Outcome o{"disorder_cost",
            median_seconds(reps, [&] { r = sphbim::bench::run_disorder_cost(); }),
            {},
            true,
            "",
            {}};
  const Scalar ratio = r.disordered_seconds / r.ordered_seconds;
  o.ours = {{"disordered_seconds_per_interaction", r.disordered_seconds},
            {"ordered_seconds_per_interaction", r.ordered_seconds},
            {"ratio", ratio}};
  char text[160];
  std::snprintf(text, sizeof text,
                "per interaction: disordered %.2f ns (R/dx 75, sigma 0.02 R, 200 realizations), "
                "ordered %.3f ns (R/dx 2048), ratio %.1fx",
                1e9 * r.disordered_seconds, 1e9 * r.ordered_seconds, ratio);
  o.agreement = text;
  return o;
}

/// threads: the disorder sweep and the 3D plane's one evaluation, at 1 and at 2 threads in the
/// same run (the median of `reps` each, the two counts alternating), and the speed-ups; the
/// numbers must be the same bits at both counts.
Outcome bench_threads(int reps) {
  using sphbim::bench::DisorderSweepResult;
  using sphbim::bench::Plane3dResult;
  std::array<std::vector<Scalar>, 2> sweep_times, eval_times;
  std::array<DisorderSweepResult, 2> sweeps;
  std::array<Plane3dResult, 2> evals;
  for (int r = 0; r < reps; ++r) {
    for (int t = 0; t < 2; ++t) {
      sweep_times[t].push_back(
          median_seconds(1, [&] { sweeps[t] = sphbim::bench::run_disorder_sweep(t + 1); }));
      eval_times[t].push_back(
          median_seconds(1, [&] { evals[t] = sphbim::bench::run_plane3d(t + 1, 8); }));
    }
  }
  const Scalar s1 = median(sweep_times[0]), s2 = median(sweep_times[1]);
  const Scalar e1 = median(eval_times[0]), e2 = median(eval_times[1]);
  Outcome o{"threads", s2 + e2, {}, true, "", {}};
  o.agree = sweeps[0].checksum == sweeps[1].checksum &&
            sweeps[0].fluid_terms == sweeps[1].fluid_terms &&
            evals[0].discrete == evals[1].discrete;
  o.ours = {{"disorder_sweep_seconds", {s1, s2}},
            {"disorder_sweep_speedup", s1 / s2},
            {"disorder_sweep_fluid_terms", {sweeps[0].fluid_terms, sweeps[1].fluid_terms}},
            {"plane3d_seconds", {e1, e2}},
            {"plane3d_speedup", e1 / e2},
            {"same_bits", o.agree}};
  char text[256];
  std::snprintf(text, sizeof text,
                "disorder sweep %.3f s -> %.3f s (%.2fx); plane3d eval (8 probes) %.3f s -> %.3f s "
                "(%.2fx); "
                "1 -> 2 threads, %s",
                s1, s2, s1 / s2, e1, e2, e1 / e2, o.agree ? "same bits" : "BITS DIFFER");
  o.agreement = text;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphbim-bench: the NumPy reference's workloads, side by side with it"};
  std::vector<std::string> workloads{"map",    "disorder", "highres",      "plane3d",
                                     "corner", "edge3d",   "disorder_cost"};
  int repetitions = 5;
  std::string reference = SPHBIM_NUMPY_REFERENCE, python;
  bool no_reference = false, json = false, require_reference = false;
  app.add_option(
         "--workload", workloads,
         "map, disorder, highres, plane3d, corner, edge3d, disorder_cost, threads (default: "
         "all but threads)")
      ->check(CLI::IsMember({"map", "disorder", "highres", "plane3d", "corner", "edge3d",
                             "disorder_cost", "threads"}));
  app.add_option("--repetitions", repetitions, "runs of each workload; the median is reported")
      ->check(CLI::Range(1, 1000));
  app.add_option("--reference", reference, "path of numpy_reference.py");
  app.add_option("--python", python, "python3 with numpy and scipy");
  app.add_flag("--no-reference", no_reference, "do not run the NumPy reference");
  app.add_flag("--require-reference", require_reference,
               "fail (exit 1) when no python3 with numpy and scipy is found")
      ->excludes("--no-reference");
  app.add_flag("--json", json, "print the results as JSON");
  CLI11_PARSE(app, argc, argv);

  std::optional<std::string> py;
  if (!no_reference) {
    py = find_python(python);
    if (!py && require_reference) {
      std::cerr << "sphbim-bench: no python3 with numpy and scipy (--require-reference)\n";
      return 1;
    }
    if (!py)
      std::cerr << "sphbim-bench: no python3 with numpy and scipy: reporting our times only\n";
  }
  Json report = Json::array();
  bool all_agree = true, all_fast = true;
  for (const auto& w : workloads) {
    if (w == "plane3d" || w == "corner" || w == "edge3d" || w == "disorder_cost" ||
        w == "threads") {
      // No NumPy counterpart: our time alone, said so.
      const Outcome o = w == "plane3d"         ? bench_plane3d(repetitions)
                        : w == "corner"        ? bench_corner(repetitions)
                        : w == "edge3d"        ? bench_edge3d(repetitions)
                        : w == "disorder_cost" ? bench_disorder_cost(repetitions)
                                               : bench_threads(repetitions);
      all_agree = all_agree && o.agree;
      report.push_back({{"workload", o.workload},
                        {"sphbim_seconds", o.ours_seconds},
                        {"result", o.ours},
                        {"numpy_seconds", nullptr},
                        {"note", o.agreement}});
      if (!json)
        std::printf(
            "%-9s sphbim %9.3f ms (median of %d)   numpy -   (no such workload in the "
            "reference)\n             %s\n",
            w.c_str(), 1e3 * o.ours_seconds, repetitions, o.agreement.c_str());
      continue;
    }
    std::optional<Json> ref;
    if (py) {
      const auto out = run_command(*py + " '" + reference + "' " + w);
      if (!out) {
        std::cerr << "sphbim-bench: the NumPy reference failed on " << w << "\n";
        return 1;
      }
      ref = Json::parse(*out);
    }
    Outcome o = w == "map"        ? bench_map(repetitions, ref)
                : w == "disorder" ? bench_disorder(repetitions, ref)
                                  : bench_highres(repetitions, ref);
    if (ref) o.reference_seconds = (*ref)["seconds"].get<Scalar>();
    all_agree = all_agree && o.agree;
    Json row = {{"workload", o.workload}, {"sphbim_seconds", o.ours_seconds}, {"result", o.ours}};
    if (o.reference_seconds) {
      const Scalar ratio = *o.reference_seconds / o.ours_seconds;
      all_fast = all_fast && ratio >= 100.0;
      row["numpy_seconds"] = *o.reference_seconds;
      row["ratio"] = ratio;
      row["agree"] = o.agree;
      row["agreement"] = o.agreement;
    }
    report.push_back(row);
    if (!json) {
      std::printf("%-9s sphbim %9.3f ms (median of %d)", w.c_str(), 1e3 * o.ours_seconds,
                  repetitions);
      if (o.reference_seconds)
        std::printf("   numpy %8.3f s   ratio %7.0fx   %s\n             %s\n", *o.reference_seconds,
                    *o.reference_seconds / o.ours_seconds,
                    o.agree ? "same numbers" : "NUMBERS DIFFER", o.agreement.c_str());
      else
        std::printf("\n");
    }
  }
  if (json) std::cout << report.dump(2) << "\n";
  if (!all_agree) return 2;
  if (!all_fast && !json) std::printf("note: a workload is below the 100x target\n");
  return 0;
}
