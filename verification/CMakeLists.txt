# sphbim::verification — the stability catalogue: scenes at the edges of what the engine accepts,
# each with the behaviour it must show. Linked by the engine tests and by `sphbim stability`;
# not part of the engine library.
add_library(sphbim_verification src/stability.cpp)
add_library(sphbim::verification ALIAS sphbim_verification)
target_include_directories(sphbim_verification PUBLIC include PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(sphbim_verification PUBLIC sphbim::engine PRIVATE sphbim::warnings)
