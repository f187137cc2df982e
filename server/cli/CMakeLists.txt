# The `sphbim` command line: one file per subcommand, registered in main.cpp.
add_library(sphbim_cli_core STATIC
  cli_support.cpp
  sweep_runner.cpp
  sweep_writers.cpp)
add_library(sphbim::cli_core ALIAS sphbim_cli_core)
target_include_directories(sphbim_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sphbim_cli_core PUBLIC sphbim::io CLI11::CLI11 PRIVATE sphbim::warnings)

add_executable(sphbim
  main.cpp
  table1_command.cpp
  eval_command.cpp
  sweep_command.cpp
  stability_command.cpp)
target_link_libraries(sphbim PRIVATE sphbim::cli_core sphbim::report sphbim::verification sphbim::warnings)

# `sphbim sweep --out FILE.db` writes the service's SQLite schema.
if(SPHBIM_BUILD_SERVICE)
  target_link_libraries(sphbim_cli_core PUBLIC sphbim::service)
  target_compile_definitions(sphbim_cli_core PUBLIC SPHBIM_WITH_DATABASE)
endif()
