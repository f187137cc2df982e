# The edge: the JSON codec (pure, no engine work) and the `sphbim` binary run for real.
add_executable(test_server_io
  json_input_test.cpp
  scene_json_test.cpp
  sweep_spec_test.cpp
  result_table_test.cpp)
target_link_libraries(test_server_io PRIVATE sphbim::io GTest::gtest_main sphbim::warnings)
gtest_discover_tests(test_server_io)

add_executable(test_server_cli cli_test.cpp)
target_sources(test_server_cli PRIVATE stability_cli_test.cpp)
target_link_libraries(test_server_cli PRIVATE sphbim::io GTest::gtest_main sphbim::warnings)
target_compile_definitions(test_server_cli PRIVATE SPHBIM_BINARY="$<TARGET_FILE:sphbim>")
add_dependencies(test_server_cli sphbim)
gtest_discover_tests(test_server_cli)
