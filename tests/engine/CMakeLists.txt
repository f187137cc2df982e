# The engine's GoogleTest suites, <topic>_test.cpp like every suite of tests/.
add_executable(engine_tests
  kernel_test.cpp
  quadrature_test.cpp
  wall_test.cpp
  polygon_wall_test.cpp
  field_test.cpp
  references_test.cpp
  sums_test.cpp
  errors_convergence_test.cpp
  table1_test.cpp
  invariance_test.cpp
  disorder_test.cpp
  evaluator_reuse_test.cpp
  validation_test.cpp
  disorder_generator_test.cpp
  stiff_and_extreme_test.cpp
  stability_test.cpp
  plane_3d_test.cpp
  polygon_geometry_test.cpp
  verification_test.cpp
  pipeline_test.cpp
  discretization_test.cpp
  threads_test.cpp
  task_team_test.cpp
  solid_angle_test.cpp
  triangle_rules_test.cpp
  triangle_mesh_test.cpp
  mesh_wall_factor_test.cpp
  mesh_boundary_reference_test.cpp
  mesh_lattice_test.cpp
  mesh_wall_test.cpp
  mesh_fluid_reference_test.cpp
  divergence_3d_test.cpp)
# Some suites check internal headers of the engine (engine/src: the quadrature, the disorder
# generator, the geometries and the sums). sphbim::verification gives the suites the exact sum,
# the independent 1D references, the scene builders and the order fit the stability catalogue
# uses; stability_test.cpp runs the catalogue, verification_test.cpp checks those pieces.
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/common
                                                ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(engine_tests PRIVATE sphbim::engine sphbim::verification GTest::gtest_main
                                           sphbim::warnings)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
