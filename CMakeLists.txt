cmake_minimum_required(VERSION 3.25)
include(engine/cmake/version.cmake)  # SPHBIM_VERSION, shared with the engine built alone
project(sphbim VERSION ${SPHBIM_VERSION} LANGUAGES CXX)

# Targets are the architecture, in layers (server/CMakeLists.txt, scripts/check-layers):
#   sphbim::engine   pure numerics (Eigen only), engine/
#   sphbim::io       JSON scene/sweep codec shared by the CLI and the service, server/io/
#   sphbim::store    the sweep database: SQLite, schema, queue store, .db writer, server/store/
#   sphbim::report   what each discretization costs, the paper's figures, server/report/
#   sphbim::service  worker pool and HTTP API, server/service/
#   sphbim, sphbim-server   the executables (server/cli/, server/service/)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# SPHBIM_NATIVE (-march=native for the engine) is the engine's option: engine/CMakeLists.txt.
option(SPHBIM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SPHBIM_BUILD_SERVICE "Build the HTTP sweep service" ON)
set(SPHBIM_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")

include(engine/cmake/warnings.cmake)  # sphbim::warnings

if(SPHBIM_SANITIZE)
  add_compile_options(-fsanitize=${SPHBIM_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SPHBIM_SANITIZE})
endif()

# A static `sphbim` starts without the dynamic loader: mapping six libraries and looking up
# their symbols was 2.5 ms of a 5.5 ms whole-process evaluation. SQLite and libmd are then
# linked from their archives everywhere (server/store/, server/io/). The sanitizers need their
# dynamic runtimes, so the release preset alone sets it.
option(SPHBIM_STATIC_CLI "Link the sphbim executable statically" OFF)
if(SPHBIM_STATIC_CLI AND SPHBIM_SANITIZE)
  message(FATAL_ERROR "SPHBIM_STATIC_CLI cannot be combined with SPHBIM_SANITIZE")
endif()


# The engine needs Eigen. engine/ finds it itself, since it also builds alone (cmake -S engine);
# found here as well because targets in server/ and tests/ name Eigen3::Eigen directly.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_subdirectory(engine)
add_subdirectory(verification)

# The rest needs the rest: JSON and the command line parser (server/, bench/, tests/),
# pkg-config for SQLite and cpp-httplib (the report, the service and their tests), threads
# (the service).
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
if(SPHBIM_BUILD_SERVICE)
  find_package(Threads REQUIRED)
endif()
add_subdirectory(server)
add_subdirectory(bench)

if(SPHBIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
