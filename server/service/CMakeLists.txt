# sphbim::service — the sweep service: SQLite store, worker pool, HTTP API, sphbim-server.
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
# Debian's cpp-httplib is a compiled library: its pkg-config -D flags must match ours.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

option(SPHBIM_FUZZ "Build the libFuzzer target of the request parser (clang only)" OFF)

# The core: store and queue. No engine, no JSON codec, no HTTP, so the queue tests (and the
# ThreadSanitizer build) need nothing else.
add_library(sphbim_service_core
  src/sqlite.cpp
  src/schema.cpp
  src/store.cpp
  src/worker_pool.cpp)
add_library(sphbim::service_core ALIAS sphbim_service_core)
target_link_libraries(sphbim_service_core
  PUBLIC sphbim_server_headers PkgConfig::SQLITE nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE sphbim::warnings)

# The adapter: request decoding, the engine as the compute function, the HTTP routes.
add_library(sphbim_service
  src/submission.cpp
  src/engine_compute.cpp
  src/api.cpp
  src/openapi.cpp
  src/sweep_database.cpp)
add_library(sphbim::service ALIAS sphbim_service)
target_link_libraries(sphbim_service
  PUBLIC sphbim::service_core sphbim::io sphbim::engine PkgConfig::HTTPLIB
  PRIVATE sphbim::report_routes sphbim::warnings)

add_executable(sphbim-server src/main.cpp)
target_link_libraries(sphbim-server
  PRIVATE sphbim::service sphbim::report_routes CLI11::CLI11 sphbim::warnings)

# Runs the real server as a child process on a free port: for the tests and the load client.
add_library(sphbim_service_tools src/tools/server_process.cpp)
add_library(sphbim::service_tools ALIAS sphbim_service_tools)
target_include_directories(sphbim_service_tools PUBLIC include)
target_link_libraries(sphbim_service_tools PRIVATE sphbim::warnings)

# A small load client: submissions/s and GET latency percentiles, service vs in-process.
add_executable(sphbim-loadtest src/loadtest.cpp)
target_link_libraries(sphbim-loadtest
  PRIVATE sphbim::service_tools PkgConfig::HTTPLIB Eigen3::Eigen nlohmann_json::nlohmann_json
          Threads::Threads CLI11::CLI11 sphbim::warnings)

if(SPHBIM_FUZZ)
  add_subdirectory(fuzz)
endif()
