# The engine's build: part of the whole project (add_subdirectory(engine) at the top level), or
# alone, as a library others install and use (README, "The engine as a library"):
#   cmake -S engine -B build/engine && cmake --build build/engine
#   cmake --install build/engine --prefix PREFIX
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/cmake/version.cmake)
project(sphbim_engine VERSION ${SPHBIM_VERSION} LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL)
  # Alone: what the whole project's CMakeLists.txt sets otherwise.
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

option(SPHBIM_NATIVE "Optimise the engine for the building machine (-march=native)" OFF)
option(SPHBIM_ENGINE_INSTALL "Generate the engine's install rules and CMake package"
       ${PROJECT_IS_TOP_LEVEL})

include(${CMAKE_CURRENT_LIST_DIR}/cmake/warnings.cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# --- the source list: one block, the only place the engine's files are named ---------------
# sphbim::engine — pure numerics. Links Eigen only; no I/O, no JSON, no HTTP, no SQL.
add_library(sphbim_engine
  # the public interface: scenes, kernels, fields, walls, the evaluator, Table I, the
  # discretized scene about a probe (Fig. 1)
  src/kernel.cpp
  src/field.cpp
  src/scene.cpp
  src/wall.cpp
  src/polygon_wall.cpp
  src/evaluator.cpp
  src/table1.cpp
  src/convergence.cpp
  src/discretization.cpp
  # the pipeline's parts
  src/pipeline/statistics.cpp
  src/geometry/lattice.cpp
  src/geometry/faces.cpp
  src/geometry/wall_geometry.cpp
  src/geometry/plane_geometry.cpp
  src/geometry/polygon_geometry.cpp
  src/geometry/triangle_mesh.cpp
  src/geometry/mesh_generators.cpp
  src/geometry/mesh_wall_factor.cpp
  src/geometry/mesh_lattice.cpp
  src/geometry/mesh_geometry.cpp
  src/numerics/quadrature.cpp
  src/numerics/triangle_rules.cpp
  src/numerics/polar_integrator.cpp
  src/numerics/references.cpp
  src/numerics/mesh_boundary_reference.cpp
  src/numerics/mesh_fluid_reference.cpp
  src/numerics/sums.cpp
  src/numerics/disorder.cpp
  src/pipeline/task_team.cpp)
add_library(sphbim::engine ALIAS sphbim_engine)
# Installed as sphbim::engine too (the export's namespace + this name).
set_target_properties(sphbim_engine PROPERTIES EXPORT_NAME engine)
target_compile_features(sphbim_engine PUBLIC cxx_std_20)
# The public headers are include/sphbim/…; src/ holds the private ones (the engine's tests add
# it to their own include path).
target_include_directories(sphbim_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE src)
target_link_libraries(sphbim_engine
  PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:sphbim::warnings>)
target_compile_definitions(sphbim_engine PRIVATE SPHBIM_VERSION="${PROJECT_VERSION}")
# errno-free sqrt and `omp simd` reductions let the lattice sums vectorise; no flag that
# changes results elsewhere (no -ffast-math).
target_compile_options(sphbim_engine PRIVATE -fno-math-errno -fopenmp-simd)
if(SPHBIM_NATIVE)
  target_compile_options(sphbim_engine PRIVATE -march=native)
endif()
# The disorder draw is the same bits in a SIMD lane and in a scalar register only if no a * b + c
# is fused on one path and not the other: GCC contracts to FMA under -march=native even with
# -std=c++20 (numerics/disorder.hpp).
set_source_files_properties(src/numerics/disorder.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# A mesh's face points are those of for_each_subdivision_point wherever that is compiled, and its
# exact orientation filter's error bound assumes rounded products (geometry/mesh_lattice.hpp).
set_source_files_properties(src/geometry/mesh_lattice.cpp PROPERTIES COMPILE_OPTIONS
                                                                    -ffp-contract=off)

# --- install: the library, include/sphbim/ whole, and the package sphbim ---------------------
# A consumer: find_package(sphbim REQUIRED), target_link_libraries(app PRIVATE sphbim::engine),
# #include <sphbim/sphbim.hpp>. engine/examples/ is one; scripts/check-install builds it.
if(SPHBIM_ENGINE_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/sphbim)

  install(TARGETS sphbim_engine EXPORT sphbimTargets
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/sphbim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT sphbimTargets NAMESPACE sphbim:: DESTINATION ${package_dir})

  configure_package_config_file(cmake/sphbimConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/sphbimConfig.cmake INSTALL_DESTINATION ${package_dir})
  # 0.x: a new minor version may change the API.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sphbimConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sphbimConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/sphbimConfigVersion.cmake
          DESTINATION ${package_dir})
endif()
