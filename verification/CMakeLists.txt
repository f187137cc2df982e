# sphbim::verification — the stability catalogue (scenes at the edges of what the engine accepts,
# each with the behaviour it must show) and the pieces it shares with the engine tests: an exact
# summation, independent 1D references, the scene builders and the observed-order fit. It uses
# the engine's public headers only, so a reference that checks the engine is never computed by
# the engine. Linked by the engine tests and by `sphbim stability`; not part of the engine library.
add_library(sphbim_verification
  src/exact_sum.cpp
  src/orders.cpp
  src/references_1d.cpp
  src/results.cpp
  src/scenes.cpp
  src/stability.cpp)
add_library(sphbim::verification ALIAS sphbim_verification)
target_include_directories(sphbim_verification PUBLIC include)
target_link_libraries(sphbim_verification PUBLIC sphbim::engine PRIVATE sphbim::warnings)
