cmake_minimum_required(VERSION 3.22)
project(ctamp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CTAMP_BUILD_TESTS "Build the tests" ON)
option(CTAMP_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(CtampDependencies)
include(CtampHelpers)
if(CTAMP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

if(CTAMP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Where the shipped robots, scenes and sequences live, for the tests and the CLI.
set(CTAMP_SOURCE_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
set(CTAMP_INSTALL_DATA_DIR ${CMAKE_INSTALL_FULL_DATADIR}/ctamp)

add_subdirectory(src/ctamp)

install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ctamp)
install(EXPORT ctampTargets NAMESPACE ctamp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctamp)
configure_package_config_file(cmake/ctampConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ctampConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctamp)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ctampConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ctampConfig.cmake ${PROJECT_BINARY_DIR}/ctampConfigVersion.cmake
  cmake/CtampDependencies.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctamp)
