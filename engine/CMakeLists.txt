# sphbim::engine — pure numerics. Links Eigen only; no I/O, no JSON, no HTTP, no SQL.
add_library(sphbim_engine
  # the public interface: scenes, kernels, fields, walls, the evaluator, Table I
  src/kernel.cpp
  src/field.cpp
  src/scene.cpp
  src/wall.cpp
  src/polygon_wall.cpp
  src/evaluator.cpp
  src/table1.cpp
  # the pipeline's parts
  src/pipeline/statistics.cpp
  src/geometry/lattice.cpp
  src/geometry/faces.cpp
  src/geometry/wall_geometry.cpp
  src/geometry/plane_geometry.cpp
  src/geometry/polygon_geometry.cpp
  src/numerics/quadrature.cpp
  src/numerics/polar_integrator.cpp
  src/numerics/references.cpp
  src/numerics/sums.cpp
  src/numerics/disorder.cpp)
add_library(sphbim::engine ALIAS sphbim_engine)
target_include_directories(sphbim_engine PUBLIC include PRIVATE src)
target_link_libraries(sphbim_engine PUBLIC Eigen3::Eigen PRIVATE sphbim::warnings)
target_compile_definitions(sphbim_engine PRIVATE SPHBIM_VERSION="${PROJECT_VERSION}")
# errno-free sqrt and `omp simd` reductions let the lattice sums vectorise; no flag that
# changes results elsewhere (no -ffast-math).
target_compile_options(sphbim_engine PRIVATE -fno-math-errno -fopenmp-simd)
if(SPHBIM_NATIVE)
  target_compile_options(sphbim_engine PRIVATE -march=native)
endif()
