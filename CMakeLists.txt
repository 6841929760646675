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
option(CTAMP_SANITIZE "Build every target with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CTAMP_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)

# Sanitizers (docs/RELIABILITY.md): every target of this project is instrumented, the
# third-party libraries are not. A report aborts the process (-fno-sanitize-recover=all).
# Timeouts of the slow tests are multiplied by CTAMP_TEST_TIMEOUT_SCALE.
set(CTAMP_TEST_TIMEOUT_SCALE 1)
set(CTAMP_SANITIZER_LINK_FLAGS "")
if(CTAMP_SANITIZE AND CTAMP_FUZZ)
  message(FATAL_ERROR "ctamp: CTAMP_SANITIZE and CTAMP_FUZZ are separate builds; pick one")
endif()
if(CTAMP_SANITIZE)
  set(CTAMP_SANITIZER_LINK_FLAGS -fsanitize=address,undefined)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(${CTAMP_SANITIZER_LINK_FLAGS})
  set(CTAMP_TEST_TIMEOUT_SCALE 2)
endif()
if(CTAMP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ctamp: CTAMP_FUZZ needs clang (make fuzz sets CXX=clang++-14)")
  endif()
  # The libraries get the coverage hooks, only the fuzz/ executables link libFuzzer's main.
  set(CTAMP_SANITIZER_LINK_FLAGS -fsanitize=address,undefined)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(${CTAMP_SANITIZER_LINK_FLAGS})
endif()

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
add_subdirectory(fuzz)
# Coarse kinematic maps (seconds to build) for the Python and service tests.
set(CTAMP_TEST_MAPS ${PROJECT_BINARY_DIR}/test_maps.ctkm)
option(CTAMP_BUILD_PYTHON "Build the Python package (python/, pybind11)" ON)
if(CTAMP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(CTAMP_BUILD_TESTS)
  add_subdirectory(tests/service)
endif()

# The sources follow .clang-format; checked where clang-format is installed (scripts/format.sh),
# once: not again in the sanitizer build, where it checks nothing new.
if(CTAMP_BUILD_TESTS)
  find_program(CTAMP_CLANG_FORMAT NAMES clang-format clang-format-14)
  if(CTAMP_CLANG_FORMAT AND NOT CTAMP_SANITIZE)
    add_test(NAME style.clang_format COMMAND ${CMAKE_COMMAND} -E env
      CLANG_FORMAT=${CTAMP_CLANG_FORMAT} bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
  endif()
  # The docs stand alone: no citation of files outside the repository, no broken link.
  add_test(NAME docs.links COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_docs.py
    ${PROJECT_SOURCE_DIR})
  # The default robot's URDF is what its generator writes (the generator documents it).
  add_test(NAME robot.urdf_generated COMMAND bash -c
    "python3 make_justin_torso.py | diff - justin_torso.urdf"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/data/robots)
endif()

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
