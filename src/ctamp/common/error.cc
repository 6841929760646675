#include "ctamp/common/error.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace ctamp {
namespace {

std::string FormatInputError(const std::string& file, int line, const std::string& field,
                             const std::string& what) {
  // A stream rather than operator+ chains: GCC 12 warns (-Wrestrict, a false positive) on the
  // inlined concatenations.
  std::ostringstream out;
  out << file;
  if (line > 0) out << ':' << line;
  out << ": ";
  if (!field.empty()) out << field << ": ";
  out << what;
  // One line, whatever bytes the bad input held: control characters (a NUL, a newline in a
  // quoted YAML key, terminal escapes) are shown as \xNN.
  std::string text;
  for (const char c : out.str()) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      text += {'\\', 'x', kHex[u >> 4], kHex[u & 15]};
    } else {
      text += c;
    }
  }
  return text;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& what)
    : std::runtime_error(FormatInputError(file, line, field, what)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

void RequireInputFile(const std::filesystem::path& path, std::string_view kind) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw InputError(path.string(), 0, "file",
                     "cannot open the " + std::string(kind) + " file: no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(path.string(), 0, "file",
                     "is a directory, not a " + std::string(kind) + " file");
  }
}

void DemandFailed(const char* condition, const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "ctamp: internal error: %s:%d: CTAMP_DEMAND(%s) failed%s%s\n", file, line,
               condition, message.empty() ? "" : ": ", message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace ctamp
