# The engine's GoogleTest suites, one file per engine source (style.md: tests mirror the engine).
add_executable(engine_tests
  test_kernel.cpp
  test_quadrature.cpp
  test_wall.cpp
  test_polygon_wall.cpp
  test_field.cpp
  test_references.cpp
  test_discrete_sums.cpp
  test_errors_convergence.cpp
  test_table1.cpp
  test_invariance.cpp
  test_disorder.cpp
  test_evaluator_reuse.cpp
  test_validation.cpp
  test_lattice.cpp
  test_stiff_and_extreme.cpp
  test_stability.cpp
  test_plane_3d.cpp
  test_general_wall.cpp
  test_verification.cpp
  test_pipeline.cpp)
# Some suites check internal headers of the engine (engine/src: the quadrature, the disorder
# generator, the geometries and the sums). sphbim::verification gives the suites the exact sum,
# the independent 1D references, the scene builders and the order fit the stability catalogue
# uses; test_stability.cpp runs the catalogue, test_verification.cpp checks those pieces.
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(engine_tests PRIVATE sphbim::engine sphbim::verification GTest::gtest_main
                                           sphbim::warnings)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
