# The store against a real SQLite file: schema, submission, reuse, claims, states, and the
# .db writer of `sphbim sweep --out FILE.db`. This target also builds (and must pass) under
# ThreadSanitizer.
add_executable(test_store
  store_test.cpp
  sweep_database_test.cpp)
target_link_libraries(test_store
  PRIVATE sphbim::store sphbim::io sphbim::engine nlohmann_json::nlohmann_json
          GTest::gtest_main sphbim::warnings)
gtest_discover_tests(test_store DISCOVERY_MODE PRE_TEST)
