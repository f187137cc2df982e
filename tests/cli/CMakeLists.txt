# The `sphbim` binary run for real (SPHBIM_BINARY): every subcommand, its outputs and statuses.
add_executable(test_cli cli_test.cpp stability_cli_test.cpp scene_cli_test.cpp)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(test_cli PRIVATE sphbim::io GTest::gtest_main sphbim::warnings)
target_compile_definitions(test_cli PRIVATE SPHBIM_BINARY="$<TARGET_FILE:sphbim>")
add_dependencies(test_cli sphbim)
gtest_discover_tests(test_cli)
