# Fuzz targets, one per loader (docs/RELIABILITY.md, "Fuzzing"): <name>_fuzzer.cc defines
# LLVMFuzzerTestOneInput, the seeds are corpus/<name>/, the crashes found so far
# tests/data/bad/fuzz/<name>/.
#  * CTAMP_FUZZ=ON (clang, `make fuzz`): fuzz/<name>_fuzzer, libFuzzer executables.
#  * otherwise, with the tests: <name>_replay, the same entry point with replay_main.cc, and
#    the ctest test fuzz.replay.<name> replaying every seed and regression input.
set(CTAMP_FUZZ_TARGETS sequence scene robot_profile kinmap pddl mesh goal)
set(fuzz_deps_sequence ctamp_symbolic ctamp_scene)
set(fuzz_deps_scene ctamp_scene)
set(fuzz_deps_robot_profile ctamp_robot)
set(fuzz_deps_kinmap ctamp_kinmap ZLIB::ZLIB)
set(fuzz_deps_pddl ctamp_pddl)
set(fuzz_deps_mesh ctamp_robot)
set(fuzz_deps_goal ctamp_task)

foreach(t IN LISTS CTAMP_FUZZ_TARGETS)
  if(CTAMP_FUZZ)
    set(exe ${t}_fuzzer)
    add_executable(${exe} ${t}_fuzzer.cc)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  elseif(CTAMP_BUILD_TESTS)
    set(exe ${t}_replay)
    add_executable(${exe} ${t}_fuzzer.cc replay_main.cc)
  else()
    continue()
  endif()
  target_link_libraries(${exe} PRIVATE ${fuzz_deps_${t}})
  target_compile_options(${exe} PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(${exe} PRIVATE CTAMP_DATA_DIR="${CTAMP_SOURCE_DATA_DIR}"
    CTAMP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  if(NOT CTAMP_FUZZ)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set(regressions ${PROJECT_SOURCE_DIR}/tests/data/bad/fuzz/${t})
    if(EXISTS ${regressions})
      list(APPEND inputs ${regressions})
    endif()
    add_test(NAME fuzz.replay.${t} COMMAND ${exe} ${inputs})
    set_tests_properties(fuzz.replay.${t} PROPERTIES LABELS "unit;fuzz")
  endif()
endforeach()
