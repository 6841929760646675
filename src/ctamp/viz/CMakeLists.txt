# The viewer: C++ that computes the frames and writes the HTML, and the JavaScript of viewer/
# (three.js + OrbitControls) bundled by esbuild at build time and compiled into the library
# as a string (viewer_bundle.cc, generated), so every page `ctamp view` writes is
# self-contained and the binary needs no file at run time.
find_program(CTAMP_NODE node)
find_program(CTAMP_NPM npm)
if(NOT CTAMP_NODE OR NOT CTAMP_NPM)
  message(FATAL_ERROR
    "ctamp: the viewer is bundled with node and npm at build time, and they were not found "
    "(node: '${CTAMP_NODE}', npm: '${CTAMP_NPM}'). Run scripts/setup.sh, which installs "
    "Debian's nodejs and npm.")
endif()

set(viewer_source ${PROJECT_SOURCE_DIR}/viewer)
set(viewer_work ${CMAKE_CURRENT_BINARY_DIR}/viewer)
# npm works in the build tree, so that the source tree stays clean and each build directory
# has its own node_modules (pinned by the committed package-lock.json).
configure_file(${viewer_source}/package.json ${viewer_work}/package.json COPYONLY)
configure_file(${viewer_source}/package-lock.json ${viewer_work}/package-lock.json COPYONLY)
configure_file(${viewer_source}/bundle.mjs ${viewer_work}/bundle.mjs COPYONLY)
add_custom_command(
  OUTPUT ${viewer_work}/node_modules/.package-lock.json
  COMMAND ${CTAMP_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${viewer_work}
  DEPENDS ${viewer_source}/package.json ${viewer_source}/package-lock.json
  COMMENT "viewer: npm ci (three, esbuild from package-lock.json)"
  VERBATIM)
file(GLOB viewer_js CONFIGURE_DEPENDS ${viewer_source}/src/*.js)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cc ${viewer_work}/dist/viewer.js
  COMMAND ${CTAMP_NODE} ${viewer_work}/bundle.mjs ${viewer_source}/src/main.js
          ${viewer_work}/dist/viewer.js ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cc
  DEPENDS ${viewer_js} ${viewer_source}/bundle.mjs ${viewer_work}/node_modules/.package-lock.json
  COMMENT "viewer: esbuild bundle of viewer/src/main.js"
  VERBATIM)

ctamp_module(NAME viz
  SOURCES replay.cc viewer.cc ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cc
  DEPS ctamp_collision ctamp_motion ctamp_constraints ctamp_filter ctamp_kinmap ctamp_robot
       ctamp_scene ctamp_symbolic nlohmann_json::nlohmann_json fmt::fmt)

ctamp_test(replay_test DEPS ctamp_viz ctamp_io)
ctamp_test(viewer_test DEPS ctamp_viz ctamp_io)

if(CTAMP_BUILD_TESTS)
  # The page in a real browser (headless Chromium): tests/viewer/viewer_test.sh.
  math(EXPR timeout "900 * ${CTAMP_TEST_TIMEOUT_SCALE}")
  add_test(NAME viewer.browser
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/viewer/viewer_test.sh $<TARGET_FILE:ctamp_cli>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
  set_tests_properties(viewer.browser PROPERTIES LABELS "e2e;viewer" TIMEOUT ${timeout})
endif()
