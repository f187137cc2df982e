# sphbim::io — the JSON edge shared by the command line and the HTTP service: scene and sweep
# codecs, result tables. Depends on the engine only. Includes read "io/scene_json.hpp".
pkg_check_modules(LIBMD REQUIRED IMPORTED_TARGET libmd)  # SHA-256 of the point hash
if(SPHBIM_STATIC_CLI)  # the static sphbim links libmd's archive (CMakeLists.txt)
  find_library(SPHBIM_LIBMD_ARCHIVE NAMES libmd.a HINTS ${LIBMD_LIBRARY_DIRS} REQUIRED)
  set_property(TARGET PkgConfig::LIBMD PROPERTY INTERFACE_LINK_LIBRARIES ${SPHBIM_LIBMD_ARCHIVE})
endif()

add_library(sphbim_io
  src/json_input.cpp
  src/json_read.cpp
  src/mesh_file.cpp
  src/scene_json.cpp
  src/sweep_spec.cpp
  src/result_table.cpp)
add_library(sphbim::io ALIAS sphbim_io)
target_include_directories(sphbim_io PUBLIC include)
target_link_libraries(sphbim_io
  PUBLIC sphbim::engine nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::LIBMD sphbim::warnings)
