# End-to-end tests of `ctamp serve` (docs/service.md), clients written with Python's socket
# module: the golden comparison with `solve --json`/`filter --json`, the security rules,
# SIGTERM, and the load test (10,000 requests from 8 loopback clients).
if(NOT CTAMP_PYTHON3)
  find_program(CTAMP_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
endif()

# Coarse maps for these tests and the Python package's: the fixture ctamp_test_maps.
add_test(NAME service.maps COMMAND $<TARGET_FILE:ctamp_cli> kinmap build --resolution 0.1
  --angle-step 0.2 --quiet --out ${CTAMP_TEST_MAPS})
set_tests_properties(service.maps PROPERTIES FIXTURES_SETUP ctamp_test_maps LABELS "e2e;service")

math(EXPR timeout "600 * ${CTAMP_TEST_TIMEOUT_SCALE}")
file(GLOB service_tests ${CMAKE_CURRENT_SOURCE_DIR}/*_test.py)
# Under the sanitizers (10x slower) the load test sends 1,000 requests and skips its memory
# check (the allocator's quarantine keeps freed memory); the release build sends 10,000.
set(load_test_args "")
if(CTAMP_SANITIZE)
  set(load_test_args 1000 --sanitizer)
endif()
foreach(t IN LISTS service_tests)
  get_filename_component(n ${t} NAME_WE)
  set(args "")
  if(n STREQUAL "load_test")
    set(args ${load_test_args})
  endif()
  add_test(NAME service.${n}
    COMMAND ${CTAMP_PYTHON3} ${t} $<TARGET_FILE:ctamp_cli> ${CTAMP_TEST_MAPS} ${args}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(service.${n} PROPERTIES LABELS "e2e;service" TIMEOUT ${timeout}
    FIXTURES_REQUIRED ctamp_test_maps)
endforeach()
