ctamp_module(NAME common SOURCES error.cc progress.cc data_dir.cc interrupt.cc DEPS Threads::Threads)
target_compile_definitions(ctamp_common PRIVATE
  CTAMP_SOURCE_DATA_DIR="${CTAMP_SOURCE_DATA_DIR}"
  CTAMP_INSTALL_DATA_DIR="${CTAMP_INSTALL_DATA_DIR}")
ctamp_test(error_test DEPS ctamp_common)
