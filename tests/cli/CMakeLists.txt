# The `sphbim` binary run for real (SPHBIM_BINARY): every subcommand, its outputs and statuses.
add_executable(test_cli cli_test.cpp stability_cli_test.cpp scene_cli_test.cpp mesh_cli_test.cpp)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(test_cli PRIVATE sphbim::io GTest::gtest_main sphbim::warnings)
# The .vtp files of `sphbim scene --vtk` are read back by VTK itself: python3-vtk9 installs into
# Debian's own python3 (scripts/packages.txt).
target_compile_definitions(
  test_cli PRIVATE SPHBIM_BINARY="$<TARGET_FILE:sphbim>"
                   SPHBIM_VTP_READER="/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/read_vtp.py")
add_dependencies(test_cli sphbim)
gtest_discover_tests(test_cli)

# sphbim-mpi under mpirun (3 ranks on any machine: --oversubscribe), against `sphbim sweep`.
if(TARGET sphbim-mpi)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  foreach(case identical_csv identical_json identical_db resume_after_killed_rank
               serial_resumes_the_same_file another_spec_is_refused failed_point_recorded
               bad_input)
    add_test(NAME mpi_sweep.${case}
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_sweep_test.py
                     $<TARGET_FILE:sphbim> $<TARGET_FILE:sphbim-mpi> ${case})
    # Open MPI refuses root unless told; CI's containers run as root.
    set_tests_properties(mpi_sweep.${case} PROPERTIES
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
      TIMEOUT 300)
  endforeach()
endif()
