# sphbim-bench: the workloads of numpy_reference.py (beside this file), timed side by side with
# the NumPy reference in the same invocation.
add_executable(sphbim-bench sphbim_bench.cpp workloads.cpp)
target_link_libraries(sphbim-bench PRIVATE sphbim::engine nlohmann_json::nlohmann_json CLI11::CLI11
                                           sphbim::warnings)
target_compile_definitions(sphbim-bench PRIVATE
  SPHBIM_NUMPY_REFERENCE="${CMAKE_CURRENT_SOURCE_DIR}/numpy_reference.py")
