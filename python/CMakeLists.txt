# The Python package `ctamp` (docs/python.md): the pybind11 extension `_ctamp` and the pure
# Python part, assembled in build/python/ctamp/ so that `PYTHONPATH=build/python python3 -c
# "import ctamp"` works from the build tree. Debian's pybind11-dev, python3-dev, python3-numpy
# and python3-pytest (scripts/setup.sh).
if(CTAMP_SANITIZE OR CTAMP_FUZZ)
  # An instrumented extension cannot be loaded into an uninstrumented interpreter.
  message(STATUS "ctamp: the Python package is not built in sanitizer and fuzz builds")
  return()
endif()

# Debian's interpreter, which has the Debian numpy and pytest, unless one is named: an
# interpreter earlier on PATH (pyenv, a venv) may lack them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(package_dir ${PROJECT_BINARY_DIR}/python/ctamp)
pybind11_add_module(ctamp_python MODULE src/ctamp_module.cc)
target_link_libraries(ctamp_python PRIVATE ctamp_service ctamp_io ctamp_reasoner ctamp_problem ctamp_task)
target_compile_options(ctamp_python PRIVATE -Wall -Wextra)
set_target_properties(ctamp_python PROPERTIES OUTPUT_NAME _ctamp
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure Python files, copied beside the extension whenever they change.
set(python_files __init__.py _ctamp.pyi __init__.pyi py.typed)
set(copied "")
foreach(f IN LISTS python_files)
  add_custom_command(OUTPUT ${package_dir}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/ctamp/${f} ${package_dir}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ctamp/${f})
  list(APPEND copied ${package_dir}/${f})
endforeach()
add_custom_target(ctamp_python_files ALL DEPENDS ${copied})
add_dependencies(ctamp_python ctamp_python_files)

if(CTAMP_BUILD_TESTS)
  # One CTest test per pytest file (python.test_*), run against the built package.
  file(GLOB python_tests ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  math(EXPR timeout "600 * ${CTAMP_TEST_TIMEOUT_SCALE}")
  foreach(t IN LISTS python_tests)
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME python.${n}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${n} PROPERTIES LABELS "python" TIMEOUT ${timeout}
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CTAMP_BINARY=$<TARGET_FILE:ctamp_cli>")
  endforeach()
endif()

if(CTAMP_BUILD_TESTS)
  # The coarse maps of the fixture ctamp_test_maps (tests/service/CMakeLists.txt).
  foreach(t IN LISTS python_tests)
    get_filename_component(n ${t} NAME_WE)
    set_tests_properties(python.${n} PROPERTIES FIXTURES_REQUIRED ctamp_test_maps)
    set_property(TEST python.${n} APPEND PROPERTY ENVIRONMENT "CTAMP_TEST_MAPS=${CTAMP_TEST_MAPS}")
  endforeach()
endif()

if(CTAMP_BUILD_TESTS)
  # The example runs (it exits 1 when no skeleton is solved).
  add_test(NAME python.example
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/check_skeletons.py
      --maps ${CTAMP_TEST_MAPS} --solve 1
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.example PROPERTIES LABELS "python" TIMEOUT ${timeout}
    FIXTURES_REQUIRED ctamp_test_maps ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
