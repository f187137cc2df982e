# The queue against a real SQLite file; the API and reliability against the real sphbim-server.

# The worker pool only: this target also builds (and must pass) under ThreadSanitizer.
add_executable(service_queue_test queue_test.cpp)
target_link_libraries(service_queue_test
  PRIVATE sphbim::service_queue GTest::gtest_main sphbim::warnings)
gtest_discover_tests(service_queue_test DISCOVERY_MODE PRE_TEST)

if(TARGET sphbim-server)
  add_executable(service_api_test
    api_test.cpp
    engine_compute_test.cpp
    reliability_test.cpp
    hostile_input_test.cpp
    cli_database_test.cpp
    scene_route_test.cpp)
  target_link_libraries(service_api_test
    PRIVATE sphbim::service sphbim::service_tools GTest::gtest_main sphbim::warnings)
  target_compile_definitions(service_api_test
    PRIVATE SPHBIM_SERVER_BINARY="$<TARGET_FILE:sphbim-server>")
  add_dependencies(service_api_test sphbim-server)
  gtest_discover_tests(service_api_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 60)
endif()
