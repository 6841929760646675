#include "ctamp/service/security.h"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <system_error>

#include "ctamp/common/error.h"
#include "ctamp/service/rpc.h"

namespace ctamp::service {

namespace fs = std::filesystem;

namespace {

/// True when `path` is `root` or lies below it, component by component.
bool IsUnder(const fs::path& path, const fs::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p) {
    if (r->empty()) continue;  // the trailing "" of a root ending in '/'
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

}  // namespace

AllowedRoots::AllowedRoots(const std::vector<fs::path>& roots) {
  for (const fs::path& root : roots) {
    std::error_code ec;
    const fs::path canonical = fs::canonical(root, ec);
    if (ec || !fs::is_directory(canonical)) {
      throw InputError("--root", 0, "root", "'" + root.string() + "' is not an existing folder");
    }
    roots_.push_back(canonical);
  }
}

fs::path AllowedRoots::Check(const fs::path& file, std::string_view field) const {
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (!ec && std::any_of(roots_.begin(), roots_.end(),
                         [&](const fs::path& root) { return IsUnder(resolved, root); })) {
    return resolved;
  }
  throw RpcError{.code = ErrorCode::kInvalidParams,
                 .message = std::string(field) + ": '" + file.string() +
                            "' is outside the server's allowed roots (ctamp serve --root)",
                 .data = Json{{"field", std::string(field)}}};
}

std::string ReadTokenFile(const fs::path& file) {
  const auto fail = [&](const std::string& what) {
    return InputError("--token-file", 0, "token-file", "'" + file.string() + "' " + what);
  };
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) throw fail("is not a readable file");
  if ((st.st_mode & 077) != 0) {
    throw fail("is readable or writable by others: make it owner-only (chmod 600)");
  }
  std::ifstream in(file);
  std::string token;
  if (!in || !std::getline(in, token)) throw fail("cannot be read");
  const auto first = token.find_first_not_of(" \t\r");
  const auto last = token.find_last_not_of(" \t\r");
  token = first == std::string::npos ? "" : token.substr(first, last - first + 1);
  if (token.size() < 16)
    throw fail("must hold a token of at least 16 characters on its first line");
  return token;
}

}  // namespace ctamp::service
