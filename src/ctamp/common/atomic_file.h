#pragma once

// The one way ctamp writes an output file: the whole content goes to a temporary file beside
// the target, which is renamed over it when complete (rename is atomic within one file
// system). A reader never sees a half-written file, an interrupted writer leaves none behind,
// and writers that share a folder (experiment shards on several nodes of a cluster, over NFS)
// never share a temporary file.

#include <filesystem>
#include <string>
#include <string_view>

namespace ctamp {

/// A temporary file name beside `path`, unique across processes, threads and hosts:
/// `<path>.tmp.<host>.<pid>.<counter>.<random hex>`.
std::filesystem::path UniqueTempPath(const std::filesystem::path& path);

/// Writes `bytes` to `path` through UniqueTempPath(path), flushed and then renamed over
/// `path`. Creates the parent folder when missing. The temporary file is removed on failure.
/// @throws InputError naming `path` when the folder, the file or the rename fails.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace ctamp
