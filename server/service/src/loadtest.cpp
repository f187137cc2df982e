// sphbim-loadtest: numbers for the README, measured against the real binaries.
//
//   sphbim-loadtest --server PATH/sphbim-server --cli PATH/sphbim [--connections 4]
//                   [--get-seconds 3] [--submissions 200] [--workers 2]
//
// 1. throughput: a 10 000-point sweep through the service (POST to last point done), against
//    the same spec run in-process by `sphbim sweep`, and the ratio;
// 2. under load: while both workers compute large sweeps, `connections` closed-loop clients
//    submit small sweeps (submissions/s, POST p50/p99) and then read GET /v1/sweeps/{id}
//    (requests/s, p50/p99). Bounded: each client has one request in flight.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <thread>

#include "service/http.hpp"
#include "service/tools/server_process.hpp"

namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using sphbim::service::tools::ServerProcess;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

Json grid_spec(double start, double stop, int n) {
  return {{"axes",
           {{{"key", "particles.R_over_dx"},
             {"linspace", {{"start", start}, {"stop", stop}, {"count", n}}}},
            {{"key", "faces.R_over_dl"},
             {"linspace", {{"start", start}, {"stop", stop}, {"count", n}}}}}}};
}

struct Percentiles {
  double p50 = 0, p99 = 0;
  std::size_t count = 0;
};

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  return p;
}

httplib::Client client(int port) {
  httplib::Client c("127.0.0.1", port);
  c.set_keep_alive(true);
  c.set_read_timeout(30, 0);
  return c;
}

std::int64_t submit(httplib::Client& c, const Json& spec) {
  const auto res = c.Post("/v1/sweeps", spec.dump(), "application/json");
  if (!res || res->status != 202) throw std::runtime_error("submission refused");
  return Json::parse(res->body).at("id").get<std::int64_t>();
}

Json status(httplib::Client& c, std::int64_t id) {
  const auto res = c.Get("/v1/sweeps/" + std::to_string(id));
  if (!res || res->status != 200) throw std::runtime_error("GET failed");
  return Json::parse(res->body);
}

bool terminal(const Json& s) {
  const std::string state = s.at("state");
  return state == "done" || state == "failed" || state == "cancelled";
}

/// Runs `body(client, latencies)` on `connections` threads and merges the latencies.
template <class F>
std::vector<double> on_clients(int port, int connections, F body) {
  std::vector<std::vector<double>> latencies(static_cast<std::size_t>(connections));
  std::vector<std::thread> threads;
  for (int i = 0; i < connections; ++i) {
    threads.emplace_back([&, i] {
      httplib::Client c = client(port);
      body(c, latencies[static_cast<std::size_t>(i)], i);
    });
  }
  for (auto& t : threads) t.join();
  std::vector<double> all;
  for (auto& l : latencies) all.insert(all.end(), l.begin(), l.end());
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  std::string server, cli;
  int connections = 4, submissions = 200, workers = 2;
  double get_seconds = 3;
  CLI::App app{"sphbim-loadtest: throughput and latency of sphbim-server"};
  app.add_option("--server", server, "path of sphbim-server")->required();
  app.add_option("--cli", cli, "path of sphbim (for the in-process baseline)")->required();
  app.add_option("--connections", connections, "concurrent clients")->capture_default_str();
  app.add_option("--submissions", submissions, "small sweeps submitted under load")
      ->capture_default_str();
  app.add_option("--get-seconds", get_seconds, "duration of the GET phase")->capture_default_str();
  app.add_option("--workers", workers, "server workers")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const auto dir = std::filesystem::temp_directory_path() /
                   ("sphbim-loadtest-" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  ServerProcess process({server,
                         (dir / "load.db").string(),
                         {"--workers", std::to_string(workers)},
                         {},
                         (dir / "server.log").string()});
  const int port = process.port();
  httplib::Client c = client(port);

  // 1. Throughput: 10 000 points, service against in-process.
  const Json spec = grid_spec(2, 8, 100);
  const auto t0 = Clock::now();
  const std::int64_t id = submit(c, spec);
  const double accepted = seconds_since(t0);
  while (!terminal(status(c, id))) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double service_seconds = seconds_since(t0);
  const auto spec_path = dir / "spec.json";
  std::FILE* f = std::fopen(spec_path.c_str(), "w");
  std::fputs(spec.dump().c_str(), f);
  std::fclose(f);
  // One thread, as the README's figure says: the service's workers are its parallelism.
  const std::string command = "'" + cli + "' sweep '" + spec_path.string() +
                              "' --threads 1 --out '" + (dir / "out.csv").string() +
                              "' 2>/dev/null";
  const auto t1 = Clock::now();
  if (std::system(command.c_str()) != 0) throw std::runtime_error("sphbim sweep failed");
  const double cli_seconds = seconds_since(t1);
  std::printf("throughput, 10000-point sweep (%d workers):\n", workers);
  std::printf("  service  %8.0f points/s  (%.3f s from POST to done; 202 after %.3f s)\n",
              10000 / service_seconds, service_seconds, accepted);
  std::printf("  cli      %8.0f points/s  (%.3f s, sphbim sweep --threads 1, one process)\n",
              10000 / cli_seconds, cli_seconds);
  std::printf("  ratio    %8.2f  (service / cli)\n", cli_seconds / service_seconds);

  // 2. Under load: large sweeps keep both workers busy meanwhile (three of 90 000 points, the
  //    server's default limit per sweep: one lasts about as long as the POST phase).
  std::int64_t big = 0;
  for (int k = 0; k < 3; ++k) {
    big = submit(c, grid_spec(2.005 + 0.001 * k, 8.005 + 0.001 * k, 300));
  }
  while (status(c, big - 2).at("counts").at("running").get<int>() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::atomic<int> next{0};
  const auto ts = Clock::now();
  const auto posts = on_clients(port, connections, [&](httplib::Client& h, auto& lat, int) {
    for (int k; (k = next++) < submissions;) {
      const auto t = Clock::now();
      submit(h, grid_spec(10.0 + k, 10.0 + k, 1));
      lat.push_back(seconds_since(t));
    }
  });
  const double submit_seconds = seconds_since(ts);
  const auto tg = Clock::now();
  const auto gets = on_clients(port, connections, [&](httplib::Client& h, auto& lat, int) {
    while (seconds_since(tg) < get_seconds) {
      const auto t = Clock::now();
      status(h, big);
      lat.push_back(seconds_since(t));
    }
  });
  const double get_elapsed = seconds_since(tg);
  const Json after = status(c, big);
  const auto p = percentiles(posts);
  const auto g = percentiles(gets);
  std::printf("under load (%d clients, workers computing three sweeps of %lld points):\n",
              connections, static_cast<long long>(after.at("total").get<std::int64_t>()));
  std::printf("  POST /v1/sweeps      %8.1f submissions/s  p50 %.2f ms  p99 %.2f ms  (%zu)\n",
              static_cast<double>(p.count) / submit_seconds, p.p50 * 1e3, p.p99 * 1e3, p.count);
  std::printf("  GET /v1/sweeps/{id}  %8.1f requests/s     p50 %.2f ms  p99 %.2f ms  (%zu)\n",
              static_cast<double>(g.count) / get_elapsed, g.p50 * 1e3, g.p99 * 1e3, g.count);
  std::int64_t load_done = 0, load_total = 0;
  for (std::int64_t id_k = big - 2; id_k <= big; ++id_k) {
    const Json s = status(c, id_k);
    load_done += s.at("counts").at("done").get<std::int64_t>();
    load_total += s.at("total").get<std::int64_t>();
  }
  std::printf("  workers still computing at the end: %s (%lld of %lld load points done)\n",
              load_done < load_total ? "yes" : "no", static_cast<long long>(load_done),
              static_cast<long long>(load_total));
  process.stop(SIGTERM, std::chrono::seconds(30));
  std::filesystem::remove_all(dir);
  return 0;
}
