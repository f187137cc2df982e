# The queue against a real SQLite file; the API and reliability against the real sphbim-server.

# The worker pool only: this target also builds (and must pass) under ThreadSanitizer.
add_executable(service_queue_test queue_test.cpp)
target_link_libraries(service_queue_test
  PRIVATE sphbim::service_queue GTest::gtest_main sphbim::warnings)
gtest_discover_tests(service_queue_test DISCOVERY_MODE PRE_TEST)

if(TARGET sphbim-server AND TARGET sphbim)
  add_executable(service_api_test
    api_test.cpp
    engine_compute_test.cpp
    reliability_test.cpp
    hostile_input_test.cpp
    cli_database_test.cpp
    disk_full_test.cpp
    readme_examples_test.cpp
    contract_test.cpp
    scene_route_test.cpp)
  target_link_libraries(service_api_test
    PRIVATE sphbim::service sphbim::service_tools GTest::gtest_main sphbim::warnings)
  target_compile_definitions(service_api_test
    PRIVATE SPHBIM_SERVER_BINARY="$<TARGET_FILE:sphbim-server>"
            SPHBIM_CLI_BINARY="$<TARGET_FILE:sphbim>"
            SPHBIM_README="${PROJECT_SOURCE_DIR}/README.md")
  add_dependencies(service_api_test sphbim-server sphbim)
  # The contract test runs Ajv with node, from the node_modules that the sphbim_web target's
  # `npm ci` installs (web/package-lock.json pins ajv); without either it fails, saying so.
  find_program(SPHBIM_NODE node)
  set(node_program "${SPHBIM_NODE}")
  if(NOT SPHBIM_NODE)
    set(node_program "")
  endif()
  target_compile_definitions(service_api_test PRIVATE
    SPHBIM_NODE="${node_program}"
    SPHBIM_NODE_MODULES="${CMAKE_BINARY_DIR}/web-npm/node_modules"
    SPHBIM_CONTRACT_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/contract_check.cjs")
  add_dependencies(service_api_test sphbim_web)
  gtest_discover_tests(service_api_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 60)

  # The OpenAPI document as the built server serves it, linted by @redocly/cli (pinned in
  # web/package-lock.json) with the recommended rules, every warning an error.
  add_test(NAME openapi_lint
    COMMAND "${PROJECT_SOURCE_DIR}/scripts/check-openapi" "${CMAKE_BINARY_DIR}")
  set_tests_properties(openapi_lint PROPERTIES TIMEOUT 120)
endif()
