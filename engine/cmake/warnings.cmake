# Warnings as an interface target: every project target links it, nothing else sees it (the
# engine links it as $<BUILD_INTERFACE:...>, so it stays out of the installed package).
# Included by the top-level CMakeLists.txt and by engine/CMakeLists.txt, which also builds alone:
# defined once, whichever comes first.
if(NOT TARGET sphbim_warnings)
  add_library(sphbim_warnings INTERFACE)
  target_compile_options(sphbim_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
    -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
    # GCC 12 reports std::variant members as maybe-uninitialized at -O3 (a known false positive).
    -Wno-maybe-uninitialized)
  add_library(sphbim::warnings ALIAS sphbim_warnings)
endif()
