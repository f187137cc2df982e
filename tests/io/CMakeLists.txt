# The JSON codec: scenes, sweep specs, result tables (pure, no engine work).
add_executable(test_io
  json_input_test.cpp
  mesh_file_test.cpp
  scene_json_test.cpp
  sweep_spec_test.cpp
  result_table_test.cpp)
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(test_io PRIVATE sphbim::io GTest::gtest_main sphbim::warnings)
gtest_discover_tests(test_io)
