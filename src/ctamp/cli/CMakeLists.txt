# The `ctamp` executable: main.cc parses and dispatches, one *_command.cc per command family.
add_executable(ctamp_cli main.cc kinmap_command.cc filter_command.cc robot_command.cc scene_command.cc solve_command.cc demo_command.cc options.cc experiment_command.cc)
target_sources(ctamp_cli PRIVATE view_command.cc serve_command.cc)
target_include_directories(ctamp_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ctamp_cli PRIVATE ctamp CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(ctamp_cli PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(ctamp_cli PROPERTIES OUTPUT_NAME ctamp RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS ctamp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CTAMP_BUILD_TESTS)
  # End-to-end tests of the command line: exit codes and messages (tests/cli/*.sh).
  math(EXPR timeout "600 * ${CTAMP_TEST_TIMEOUT_SCALE}")
  file(GLOB cli_tests ${PROJECT_SOURCE_DIR}/tests/cli/*_test.sh)
  foreach(t IN LISTS cli_tests)
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME cli.${n} COMMAND bash ${t} $<TARGET_FILE:ctamp_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.${n} PROPERTIES LABELS "e2e;cli" TIMEOUT ${timeout})
  endforeach()
endif()
