// sphbim-server: the sweep service.
//
//   sphbim-server --db PATH [--bind 127.0.0.1] [--port 8080] [--workers 2] [--token TOKEN]
//                 [--web-root DIR] [--time-min-seconds S]
//
// GET / is the page (sweeps with live progress, the report's figures), served from --web-root.
//
// The first line on standard output is "sphbim-server listening on http://HOST:PORT", printed
// once the socket is bound; with --port 0 the system picks a free port and this line names it.
// SIGTERM or SIGINT: stop accepting, let the running points finish (bounded by
// --grace-seconds), exit 0.

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "report/timing.hpp"
#include "report/web_assets.hpp"
#include "service/api.hpp"
#include "service/engine_compute.hpp"
#include "service/report_routes.hpp"
#include "service/worker_pool.hpp"
#include "store/store.hpp"

namespace {

using namespace sphbim::service;

struct Options {
  std::string db;
  std::string bind = "127.0.0.1";
  int port = 8080;
  int workers = 2;
  std::string token;
  std::int64_t max_points = 100'000;
  std::size_t max_body_bytes = 8u << 20;
  int max_depth = 32;
  int http_threads = 8;
  double grace_seconds = 30;
  std::string web_root = sphbim::report::default_web_root().string();
  // 0: one run per sum, so that the service's tests see the first claim after a restart in
  // time (the report's README section); sweeps meant for the cost report pass 2e-4.
  double time_min_seconds = 0;
};

sigset_t termination_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  return set;
}

TestFaults test_faults_from_environment() {
  const char* text = std::getenv("SPHBIM_TEST_FAULTS");
  if (text == nullptr || *text == '\0') return {};
  std::cerr << "sphbim-server: SPHBIM_TEST_FAULTS is set: test faults are injected (" << text
            << ")\n";
  return parse_test_faults(text);
}

int serve(const Options& o) {
  // 1. The database: migrations, then recovery, before any worker exists.
  sphbim::store::Store store(o.db, {.exclusive = true});
  if (const auto requeued = store.recover(); requeued > 0) {
    std::cerr << "sphbim-server: recovered " << requeued << " interrupted point(s)\n";
  }
  // 2. Workers (not started yet) and the API.
  WorkerPoolOptions pool_options;
  pool_options.workers = o.workers;
  WorkerPool pool(store,
                  engine_compute_factory({}, test_faults_from_environment(),
                                         sphbim::report::sweep_timing(o.time_min_seconds),
                                         [&store](std::int64_t id) { return store.spec(id); }),
                  pool_options);
  ApiOptions api_options;
  if (!o.token.empty()) api_options.token = o.token;
  api_options.limits.max_points = o.max_points;
  api_options.limits.parse.max_bytes = o.max_body_bytes;
  api_options.limits.parse.max_depth = o.max_depth;
  api_options.http_threads = o.http_threads;
  Api api(store, &pool, api_options);
  httplib::Server server;
  api.install(server);
  add_page_routes(server, o.web_root);
  // 3. Bind, announce, start the workers, serve until a signal stops the server.
  const int port = o.port == 0 ? server.bind_to_any_port(o.bind) : o.port;
  if (o.port != 0 && !server.bind_to_port(o.bind, o.port)) {
    std::cerr << "sphbim-server: cannot bind " << o.bind << ":" << o.port << '\n';
    return 1;
  }
  if (port < 0) {
    std::cerr << "sphbim-server: cannot bind " << o.bind << '\n';
    return 1;
  }
  std::cout << "sphbim-server listening on http://" << o.bind << ":" << port << std::endl;
  pool.start();
  std::atomic<bool> listening_done{false};
  std::thread signals([&] {
    const sigset_t set = termination_signals();
    int signal = 0;
    sigwait(&set, &signal);
    std::cerr << "sphbim-server: signal " << signal << ", shutting down\n";
    // stop() only acts once listening has begun; wait for that (or for its end).
    while (!server.is_running() && !listening_done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    server.stop();
  });
  const bool listened = server.listen_after_bind();
  listening_done = true;
  // 4. Drain: the running points finish within the grace period.
  const auto grace = std::chrono::milliseconds(static_cast<long>(o.grace_seconds * 1000));
  const bool drained = pool.stop(grace);
  if (!listened) {
    std::cerr << "sphbim-server: the listener failed\n";
    std::_Exit(1);
  }
  signals.join();
  if (!drained) {
    // A point is still computing; it stays "running" in the database and recovery at the
    // next start requeues it. Exit without unwinding the threads that are still inside it.
    std::cerr << "sphbim-server: grace period over with points still running\n";
    std::cout.flush();
    std::_Exit(0);
  }
  std::cerr << "sphbim-server: stopped\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Signals are handled by one thread with sigwait: block them before any thread starts.
  const sigset_t set = termination_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  Options o;
  CLI::App app{"sphbim-server: the HTTP sweep service"};
  app.add_option("--db", o.db, "SQLite database file (created if missing)")->required();
  app.add_option("--bind", o.bind, "address to listen on")->capture_default_str();
  app.add_option("--port", o.port, "port; 0 picks a free one (printed on the first line)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--workers", o.workers, "worker threads computing points")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--token", o.token,
                 "require Authorization: Bearer TOKEN (default: $SPHBIM_TOKEN)");
  app.add_option("--max-points", o.max_points, "points per sweep at most")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1'000'000}))
      ->capture_default_str();
  app.add_option("--max-body-bytes", o.max_body_bytes, "request body size at most")
      ->capture_default_str();
  app.add_option("--max-depth", o.max_depth, "JSON nesting depth at most")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--http-threads", o.http_threads, "threads serving requests")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--grace-seconds", o.grace_seconds,
                 "on SIGTERM, how long running points may take to finish")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--web-root", o.web_root, "folder of the page's files (the build stages it)")
      ->capture_default_str();
  app.add_option("--time-min-seconds", o.time_min_seconds, sphbim::report::kTimingOptionHelp)
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (o.token.empty()) {
    if (const char* env = std::getenv("SPHBIM_TOKEN"); env != nullptr) o.token = env;
  }
  try {
    return serve(o);
  } catch (const sphbim::store::DatabaseInUse& e) {
    std::cerr << "sphbim-server: --db: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sphbim-server: " << e.what() << '\n';
    return 1;
  }
}
