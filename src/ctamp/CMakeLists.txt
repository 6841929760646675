# The modules, bottom-up: each folder is one library ctamp_<folder> (see its CMakeLists.txt),
# and may depend only on the folders listed before it.
set(CTAMP_MODULE_ORDER
  common pddl geometry robot scene collision symbolic problem kinmap constraints filter motion search
  reasoner task io service experiments viz)
foreach(m IN LISTS CTAMP_MODULE_ORDER)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

# ctamp::ctamp, the whole library, for find_package(ctamp) users.
get_property(modules GLOBAL PROPERTY CTAMP_MODULES)
add_library(ctamp INTERFACE)
add_library(ctamp::ctamp ALIAS ctamp)
target_link_libraries(ctamp INTERFACE ${modules})
install(TARGETS ctamp EXPORT ctampTargets)

add_subdirectory(cli)
