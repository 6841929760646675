#pragma once

// What keeps `ctamp serve` safe by default (docs/service.md): the files a request may name
// lie under allowed roots, and a server reachable from other machines demands a token that
// only its owner can read.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ctamp::service {

/// The folders under which a request's files must lie.
class AllowedRoots {
 public:
  /// Keeps the canonical form of each root.
  /// @throws InputError naming --root for a root that is not an existing folder.
  explicit AllowedRoots(const std::vector<std::filesystem::path>& roots);

  /// The canonical path of `file` (relative paths from the working folder, symlinks
  /// resolved) when it lies under a root; so `..` and a symlink out of the roots are refused
  /// whether or not their target exists.
  /// @throws RpcError(kInvalidParams, data {field}) naming `field` and the path as given.
  std::filesystem::path Check(const std::filesystem::path& file, std::string_view field) const;

  /// The canonical roots.
  const std::vector<std::filesystem::path>& roots() const { return roots_; }

 private:
  std::vector<std::filesystem::path> roots_;
};

/// The token of --token-file: its first line without surrounding blanks.
/// @throws InputError naming --token-file when the file cannot be read, can be read or
/// written by its group or others (chmod 600 it), or holds fewer than 16 characters.
std::string ReadTokenFile(const std::filesystem::path& file);

}  // namespace ctamp::service
