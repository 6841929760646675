#include "ctamp/common/data_dir.h"

#include <cstdlib>

#ifndef CTAMP_SOURCE_DATA_DIR
#error "CTAMP_SOURCE_DATA_DIR must be defined by the build"
#endif
#ifndef CTAMP_INSTALL_DATA_DIR
#error "CTAMP_INSTALL_DATA_DIR must be defined by the build"
#endif

namespace ctamp {

std::filesystem::path DataDir() {
  if (const char* env = std::getenv("CTAMP_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::filesystem::path source = CTAMP_SOURCE_DATA_DIR;
  std::error_code ec;
  if (std::filesystem::is_directory(source / "robots", ec)) return source;
  return CTAMP_INSTALL_DATA_DIR;
}

std::filesystem::path CacheDir() {
  if (const char* env = std::getenv("CTAMP_CACHE_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::filesystem::path(xdg) / "ctamp";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::filesystem::path(home) / ".cache" / "ctamp";
  }
  return ".ctamp-cache";
}

}  // namespace ctamp
