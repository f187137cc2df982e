# sphbim::report — what each discretization costs, and the paper's figures, from a sweep's
# results: cost model, Pareto fronts, cheapest point for a target error, Table I matches,
# observed orders, figure data; the JSON report and the static HTML file. No HTTP, no command
# line: the `report` subcommand is the CLI's (its report_command.cpp), the page's routes
# and GET /v1/sweeps/{id}/report the service's. Includes read "report/report.hpp".

# --- the page's files: web/ plus Plotly.js from npm, staged in the build tree ------------
# `npm ci` installs the version pinned by web/package-lock.json; the minified Plotly is never
# committed. The executables find the staged folder through SPHBIM_DEFAULT_WEB_ROOT
# (--web-root overrides it).
set(SPHBIM_WEB_SOURCE "${PROJECT_SOURCE_DIR}/web")
set(SPHBIM_WEB_ROOT "${CMAKE_BINARY_DIR}/web" CACHE PATH "Where the build stages the web page")
find_program(SPHBIM_NPM npm)
set(web_files index.html app.js figures.js style.css)
set(staged_files)
foreach(file IN LISTS web_files)
  add_custom_command(
    OUTPUT "${SPHBIM_WEB_ROOT}/${file}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${SPHBIM_WEB_SOURCE}/${file}"
            "${SPHBIM_WEB_ROOT}/${file}"
    DEPENDS "${SPHBIM_WEB_SOURCE}/${file}"
    COMMENT "Staging web/${file}")
  list(APPEND staged_files "${SPHBIM_WEB_ROOT}/${file}")
endforeach()
if(SPHBIM_NPM)
  # The devDependencies (@redocly/cli and ajv, for the OpenAPI lint and contract tests) only
  # when the tests are built.
  set(npm_omit)
  if(NOT SPHBIM_BUILD_TESTS)
    set(npm_omit --omit=dev)
  endif()
  set(npm_dir "${CMAKE_BINARY_DIR}/web-npm")
  set(plotly_installed "${npm_dir}/node_modules/plotly.js-dist-min/plotly.min.js")
  add_custom_command(
    OUTPUT "${plotly_installed}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${npm_dir}"
    COMMAND ${CMAKE_COMMAND} -E copy "${SPHBIM_WEB_SOURCE}/package.json"
            "${SPHBIM_WEB_SOURCE}/package-lock.json" "${npm_dir}/"
    COMMAND ${SPHBIM_NPM} ci --no-audit --no-fund --loglevel=error ${npm_omit}
    COMMAND ${CMAKE_COMMAND} -E touch "${plotly_installed}"
    WORKING_DIRECTORY "${npm_dir}"
    DEPENDS "${SPHBIM_WEB_SOURCE}/package.json" "${SPHBIM_WEB_SOURCE}/package-lock.json"
    COMMENT "npm ci: Plotly.js (and the test tools) as pinned by web/package-lock.json")
  add_custom_command(
    OUTPUT "${SPHBIM_WEB_ROOT}/vendor/plotly.min.js"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${plotly_installed}"
            "${SPHBIM_WEB_ROOT}/vendor/plotly.min.js"
    DEPENDS "${plotly_installed}")
  list(APPEND staged_files "${SPHBIM_WEB_ROOT}/vendor/plotly.min.js")
else()
  message(WARNING "npm not found: the web page and `sphbim report --html` need Plotly.js; "
                  "install npm (Debian package) or run scripts/setup-web and pass --web-root")
endif()
add_custom_target(sphbim_web ALL DEPENDS ${staged_files})

# --- the report library ---------------------------------------------------------------
add_library(sphbim_report
  src/sweep_rows.cpp
  src/sweep_source.cpp
  src/cost_model.cpp
  src/pareto.cpp
  src/convergence.cpp
  src/report.cpp
  src/web_assets.cpp
  src/html.cpp
  src/summary.cpp
  src/scene_svg.cpp
  src/scene_vtk.cpp)
add_library(sphbim::report ALIAS sphbim_report)
target_include_directories(sphbim_report PUBLIC include)
target_link_libraries(sphbim_report
  PUBLIC sphbim::io sphbim::engine nlohmann_json::nlohmann_json
  # .db files are read through the store; the cost model's least squares use Eigen.
  PRIVATE sphbim::store Eigen3::Eigen sphbim::warnings)
target_compile_definitions(sphbim_report PRIVATE SPHBIM_DEFAULT_WEB_ROOT="${SPHBIM_WEB_ROOT}")
add_dependencies(sphbim_report sphbim_web)
