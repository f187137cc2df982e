// report-page-server: sphbim-server's composition (store, recovery, workers, API) plus the
// report's routes, for the page test until server/service/main.cpp calls add_report_routes.
// Same first line: "sphbim-server listening on http://HOST:PORT". Ends on SIGTERM/SIGKILL.
//
//   report-page-server --db PATH [--port 0] [--workers 2] [--web-root DIR]

#include <CLI/CLI.hpp>
#include <iostream>

#include "report/report_routes.hpp"
#include "service/api.hpp"
#include "service/engine_compute.hpp"
#include "service/store.hpp"
#include "service/worker_pool.hpp"

int main(int argc, char** argv) {
  using namespace sphbim::service;
  std::string db, web_root = sphbim::report::default_web_root().string();
  int port = 0, workers = 2;
  CLI::App app{"report-page-server: the service with the report's page (tests)"};
  app.add_option("--db", db)->required();
  app.add_option("--port", port);
  app.add_option("--workers", workers);
  app.add_option("--web-root", web_root);
  CLI11_PARSE(app, argc, argv);

  Store store(db);
  store.recover();
  WorkerPoolOptions pool_options;
  pool_options.workers = workers;
  WorkerPool pool(store, engine_compute_factory({}, {}), pool_options);
  Api api(store, &pool, ApiOptions{});
  httplib::Server server;
  api.install(server);
  sphbim::report::add_report_routes(server, {db, web_root});
  const int bound = port == 0 ? server.bind_to_any_port("127.0.0.1")
                              : (server.bind_to_port("127.0.0.1", port) ? port : -1);
  if (bound < 0) return 1;
  std::cout << "sphbim-server listening on http://127.0.0.1:" << bound << std::endl;
  pool.start();
  server.listen_after_bind();
  return 0;
}
