# The `sphbim` command line: one file per subcommand, registered in main.cpp. Depends on the
# report, the store, io and the engine; never on the service.
add_library(sphbim_cli_core STATIC
  src/cli_support.cpp
  src/sweep_runner.cpp
  src/sweep_writers.cpp)
add_library(sphbim::cli_core ALIAS sphbim_cli_core)
target_include_directories(sphbim_cli_core PUBLIC include)
target_link_libraries(sphbim_cli_core
  PUBLIC sphbim::io sphbim::engine CLI11::CLI11
  # `sphbim sweep --out FILE.db` writes the service's SQLite schema through the store.
  PRIVATE sphbim::store sphbim::warnings)

add_executable(sphbim
  src/main.cpp
  src/table1_command.cpp
  src/eval_command.cpp
  src/sweep_command.cpp
  src/report_command.cpp
  src/stability_command.cpp
  src/scene_command.cpp
  src/mesh_command.cpp)
target_link_libraries(sphbim
  PRIVATE sphbim::cli_core sphbim::report sphbim::io sphbim::engine sphbim::verification
          sphbim::warnings)
if(SPHBIM_STATIC_CLI)
  # SQLite's archive refers to dlopen (its extensions, unused here), so the linker warns that a
  # static binary needs the glibc it was linked with for that; nothing else is loaded.
  target_link_options(sphbim PRIVATE -static)
endif()

# `sphbim-mpi` (server/cli/mpi/), when MPI is found: the sweep across an MPI job's ranks.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_subdirectory(mpi)
endif()
