# The report: analysis on synthetic sweeps with known answers, the paper's Fig. 3/Fig. 4 on the
# default scene, the command, and the page in headless Chromium against a real server.
add_executable(timed_sweep timed_sweep_main.cpp)
target_link_libraries(timed_sweep PRIVATE sphbim::io sphbim::report sphbim::warnings)

add_executable(test_report_analysis analysis_test.cpp)
target_include_directories(test_report_analysis PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(test_report_analysis PRIVATE sphbim::report GTest::gtest_main sphbim::warnings)
gtest_discover_tests(test_report_analysis)

add_executable(test_report_paper paper_figures_test.cpp)
target_include_directories(test_report_paper PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(test_report_paper PRIVATE sphbim::report GTest::gtest_main sphbim::warnings)
gtest_discover_tests(test_report_paper PROPERTIES LABELS timing)

# The picture of a discretized scene: its counts, and well-formed XML by Python's parser.
find_program(SPHBIM_PYTHON3 NAMES python3)
if(NOT SPHBIM_PYTHON3)
  set(SPHBIM_PYTHON3 "")
endif()
add_executable(test_report_scene scene_svg_test.cpp)
target_include_directories(test_report_scene PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(test_report_scene PRIVATE sphbim::report GTest::gtest_main sphbim::warnings)
target_compile_definitions(test_report_scene PRIVATE SPHBIM_PYTHON3="${SPHBIM_PYTHON3}")
gtest_discover_tests(test_report_scene)

# The `sphbim report` binary on a sweep's .json, .csv and .db (written through the store).
add_executable(test_report_command report_command_test.cpp)
target_include_directories(test_report_command PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(test_report_command
  PRIVATE sphbim::io sphbim::store sphbim::report GTest::gtest_main sphbim::warnings)
target_compile_definitions(test_report_command
  PRIVATE SPHBIM_BINARY="$<TARGET_FILE:sphbim>")
add_dependencies(test_report_command sphbim)
gtest_discover_tests(test_report_command)

if(SPHBIM_BUILD_SERVICE)
  pkg_check_modules(SPHBIM_REPORT_TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  # The page of the real sphbim-server, in headless Chromium.
  find_program(CHROMIUM_BINARY NAMES chromium chromium-browser)
  if(NOT CHROMIUM_BINARY)
    set(CHROMIUM_BINARY "")
    message(STATUS "chromium not found: the page test will be skipped (apt-get install chromium)")
  endif()
  add_executable(test_report_page page_test.cpp)
  target_include_directories(test_report_page PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(test_report_page
    PRIVATE sphbim::service_tools sphbim::io PkgConfig::SPHBIM_REPORT_TEST_HTTPLIB Eigen3::Eigen
            nlohmann_json::nlohmann_json GTest::gtest_main sphbim::warnings)
  target_compile_definitions(test_report_page PRIVATE
    SPHBIM_SERVER_BINARY="$<TARGET_FILE:sphbim-server>"
    CHROMIUM_BINARY="${CHROMIUM_BINARY}"
    SPHBIM_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/screenshots")
  add_dependencies(test_report_page sphbim-server sphbim_web)
  gtest_discover_tests(test_report_page PROPERTIES TIMEOUT 300)
endif()
