# sphbim::service — the sweep service: worker pool, HTTP API, sphbim-server. Depends on the
# report, the store, io and the engine; never on the command line.
# Debian's cpp-httplib is a compiled library: its pkg-config -D flags must match ours.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

option(SPHBIM_FUZZ "Build the libFuzzer target of the request parser (clang only)" OFF)

# The queue: worker threads claiming points from the store. No HTTP and no computation of
# its own (the compute function is given), so the queue tests (and the ThreadSanitizer
# build) need the store and nothing else.
add_library(sphbim_service_queue src/worker_pool.cpp)
add_library(sphbim::service_queue ALIAS sphbim_service_queue)
target_include_directories(sphbim_service_queue PUBLIC include)
target_link_libraries(sphbim_service_queue
  PUBLIC sphbim::store nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE sphbim::warnings)

# The adapter: request decoding, the engine as the compute function, the HTTP routes (the
# API's and the report page's).
add_library(sphbim_service
  src/submission.cpp
  src/engine_compute.cpp
  src/api.cpp
  src/openapi.cpp
  src/report_routes.cpp)
add_library(sphbim::service ALIAS sphbim_service)
target_include_directories(sphbim_service PUBLIC include)
target_link_libraries(sphbim_service
  PUBLIC sphbim::service_queue sphbim::report sphbim::store sphbim::io sphbim::engine
         PkgConfig::HTTPLIB Eigen3::Eigen
  PRIVATE sphbim::warnings)

add_executable(sphbim-server src/main.cpp)
target_link_libraries(sphbim-server
  PRIVATE sphbim::service sphbim::report sphbim::store CLI11::CLI11 sphbim::warnings)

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
