# libFuzzer target of the request parser (POST /v1/sweeps bodies). Clang only; run_fuzz.sh
# configures a clang build with the whole tree instrumented and runs it for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPHBIM_FUZZ needs clang: configure with CC=clang CXX=clang++")
endif()
add_executable(request_fuzzer request_fuzzer.cpp)
target_link_libraries(request_fuzzer PRIVATE sphbim::service)
target_compile_options(request_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(request_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
