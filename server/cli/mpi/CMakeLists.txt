# `sphbim-mpi`: one sweep across the ranks of an MPI job (mpirun, srun), a peer of the `sphbim`
# command line at the cli layer: it uses the command line's sweep writers and the report, the
# store, io and the engine; never the service. Built when CMake finds MPI (libopenmpi-dev).
add_executable(sphbim-mpi
  src/mpi_main.cpp
  src/coordinator.cpp
  src/worker.cpp
  src/protocol.cpp)
target_link_libraries(sphbim-mpi
  PRIVATE sphbim::cli_core sphbim::report sphbim::io sphbim::engine MPI::MPI_CXX
          sphbim::warnings)
