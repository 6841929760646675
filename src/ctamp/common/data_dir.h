#pragma once

#include <filesystem>

namespace ctamp {

/// The folder holding ctamp's shipped robots, scenes and sequences: $CTAMP_DATA_DIR when set,
/// else the source tree's data/ when running from a build tree, else the installed
/// share/ctamp. Never empty; the folder may be missing if the installation is broken.
std::filesystem::path DataDir();

/// The cache folder for built kinematic maps: $CTAMP_CACHE_DIR, else $XDG_CACHE_HOME/ctamp,
/// else ~/.cache/ctamp, else ./.ctamp-cache. Not created by this call.
std::filesystem::path CacheDir();

}  // namespace ctamp
