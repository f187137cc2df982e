# Warnings as an interface target: every project target links it, nothing else sees it (the
# engine links it as $<BUILD_INTERFACE:...>, so it stays out of the installed package).
# Included by the top-level CMakeLists.txt and by engine/CMakeLists.txt, which also builds alone:
# defined once, whichever comes first.
if(NOT TARGET sphbim_warnings)
  add_library(sphbim_warnings INTERFACE)
  target_compile_options(sphbim_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
    -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
    # GCC 12's known false positives at -O3, on std::variant members (maybe-uninitialized) and
    # inside std::string's replace (restrict, GCC bug 105329). Clang has neither option, and
    # reports each `omp simd` loop it leaves scalar (the sanitizer and fuzzer builds): a request
    # not met there, not a defect; the release build is GCC's.
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict>
    $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
  add_library(sphbim::warnings ALIAS sphbim_warnings)
endif()
