# ctamp_module(NAME name SOURCES a.cc ... DEPS ctamp_x ...)
#   One static library per module folder, ctamp_<name>; its headers are installed under
#   include/ctamp/<name>/. Dependencies between modules are declared here and only flow
#   downwards (see docs/ARCHITECTURE.md).
function(ctamp_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(target ctamp_${M_NAME})
  add_library(${target} STATIC ${M_SOURCES})
  add_library(ctamp::${M_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${M_DEPS})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # An instrumented library needs the sanitizer runtimes wherever it is linked, also in
  # find_package(ctamp) users of an installed sanitized build.
  target_link_options(${target} INTERFACE ${CTAMP_SANITIZER_LINK_FLAGS})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${M_NAME})
  install(TARGETS ${target} EXPORT ctampTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ctamp/${M_NAME}
    FILES_MATCHING PATTERN "*.h")
  set_property(GLOBAL APPEND PROPERTY CTAMP_MODULES ${target})
endfunction()

# ctamp_test(foo_test DEPS ctamp_x ... [LABELS e2e])
#   One GoogleTest binary per unit, from foo_test.cc beside the unit. Tests find the shipped
#   data through the CTAMP_DATA_DIR definition.
function(ctamp_test name)
  if(NOT CTAMP_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "DEPS;LABELS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CTAMP_DATA_DIR="${CTAMP_SOURCE_DATA_DIR}"
    CTAMP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    CTAMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(labels unit)
  if(T_LABELS)
    set(labels ${T_LABELS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${labels}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# ctamp_benchmark(foo_benchmark DEPS ctamp_x ...)
#   A Google Benchmark binary, built into build/bench/.
function(ctamp_benchmark name)
  if(NOT CTAMP_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${B_DEPS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE CTAMP_DATA_DIR="${CTAMP_SOURCE_DATA_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()
