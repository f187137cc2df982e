# sphbim-bench: the workloads of shared/bench/numpy_reference.py, timed side by side with the
# NumPy reference in the same invocation.
add_executable(sphbim-bench sphbim_bench.cpp workloads.cpp)
target_link_libraries(sphbim-bench PRIVATE sphbim::engine nlohmann_json::nlohmann_json CLI11::CLI11
                                           sphbim::warnings)
target_compile_definitions(sphbim-bench PRIVATE
  SPHBIM_NUMPY_REFERENCE="${SPHBIM_SHARED_DIR}/bench/numpy_reference.py")
