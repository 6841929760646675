# A program outside ctamp that uses the installed library:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<ctamp's install prefix>
#   cmake --build build-example && build-example/solve_sequence
cmake_minimum_required(VERSION 3.22)
project(ctamp_example CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(ctamp REQUIRED)
add_executable(solve_sequence solve_sequence.cc)
target_link_libraries(solve_sequence PRIVATE ctamp::ctamp)
