# sphbim::io — the JSON edge shared by the command line and the HTTP service: scene and sweep
# codecs, result tables. Includes read "io/scene_json.hpp".
find_package(OpenSSL REQUIRED)  # SHA-256 of the point hash

add_library(sphbim_io
  json_input.cpp
  json_read.cpp
  scene_json.cpp
  sweep_spec.cpp
  result_table.cpp)
add_library(sphbim::io ALIAS sphbim_io)
target_include_directories(sphbim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sphbim_io
  PUBLIC sphbim::engine nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto sphbim::warnings)
