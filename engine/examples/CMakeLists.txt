# A program using the installed engine, as any other project would. Build it against an
# install prefix (scripts/check-install does exactly this):
#   cmake -S engine/examples -B build/example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build/example && build/example/wall_errors
cmake_minimum_required(VERSION 3.25)
project(sphbim_example LANGUAGES CXX)

find_package(sphbim REQUIRED)

add_executable(wall_errors wall_errors.cpp)
target_link_libraries(wall_errors PRIVATE sphbim::engine)
