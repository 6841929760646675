#pragma once

// The three tiers of failure (docs/ARCHITECTURE.md):
//  1. the caller broke a contract (bad file, bad option): throw InputError;
//  2. our own invariant broke: CTAMP_DEMAND aborts with a message;
//  3. an expected outcome (no IK, LP infeasible, timeout): a status value, not this file.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ctamp {

/// Bad input from a user's file or option. The message names the file, the line (when the
/// format has lines; 0 otherwise) and the field, as `file:line: field: what`.
/// `main` maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  /// @param file   the file (or "--option" for a command-line option) holding the bad value.
  /// @param line   1-based line number, 0 when unknown or not applicable.
  /// @param field  the key, column or parameter that is wrong.
  /// @param what   what is wrong with it, in words.
  InputError(std::string file, int line, std::string field, const std::string& what);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

/// Checks, before a loader opens `path`, that it names a file: throws InputError(path, 0, "file",
/// ...) when it does not exist or is a directory (an ifstream opens a directory and reads
/// nothing, or throws from the read). `kind` names the file in the message, e.g. "scene".
void RequireInputFile(const std::filesystem::path& path, std::string_view kind);

/// Aborts the process with the failed condition, file and line. For invariants of ctamp's
/// own code only, never for user input.
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line,
                               const std::string& message);

}  // namespace ctamp

#define CTAMP_DEMAND(cond)                                             \
  do {                                                                 \
    if (!(cond)) ::ctamp::DemandFailed(#cond, __FILE__, __LINE__, ""); \
  } while (false)

#define CTAMP_DEMAND_MSG(cond, msg)                                       \
  do {                                                                    \
    if (!(cond)) ::ctamp::DemandFailed(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)
