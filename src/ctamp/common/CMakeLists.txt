# build_commit.cc is regenerated at every build (cmake/BuildCommit.cmake), rewritten only when
# the commit changed.
set(CTAMP_BUILD_COMMIT_CC ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc)
add_custom_target(ctamp_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CTAMP_BUILD_COMMIT_CC}
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildCommit.cmake
  BYPRODUCTS ${CTAMP_BUILD_COMMIT_CC}
  COMMENT "" VERBATIM)
ctamp_module(NAME common
  SOURCES error.cc progress.cc data_dir.cc interrupt.cc atomic_file.cc shard.cc cpu_time.cc
          ${CTAMP_BUILD_COMMIT_CC}
  DEPS Threads::Threads)
add_dependencies(ctamp_common ctamp_build_commit)
target_compile_definitions(ctamp_common PRIVATE
  CTAMP_SOURCE_DATA_DIR="${CTAMP_SOURCE_DATA_DIR}"
  CTAMP_INSTALL_DATA_DIR="${CTAMP_INSTALL_DATA_DIR}")
ctamp_test(error_test DEPS ctamp_common)
ctamp_test(atomic_file_test DEPS ctamp_common)
ctamp_test(shard_test DEPS ctamp_common)
