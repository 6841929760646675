#pragma once

// The s-expression reader under the PDDL parser (pddl.h): a tokenizer and reader written by hand,
// because Debian packages no maintained PDDL parser (the planners that ship one, such as Fast
// Downward's translator, are not libraries). Every token and list keeps its line and column so
// that every message can point at the text.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ctamp::pddl {

/// A name (any run of characters other than blanks, parentheses and ';', lower-cased) or a
/// parenthesised list, with the 1-based line and column (in bytes) where it starts.
struct SExpr {
  bool is_list = false;
  std::string atom{};          ///< the name, lower-cased; empty for a list
  std::vector<SExpr> items{};  ///< the list's elements; empty for a name
  int line = 0;
  int column = 0;
};

/// Limits that keep a hostile file from exhausting the stack (formulas are walked recursively).
inline constexpr int kMaxNesting = 256;

/// Reads every top-level expression of `text`; `;` starts a comment up to the end of the line.
/// @throws InputError(file, line, "column C", ...) for a ')' that closes nothing, a '(' never
/// closed (at the line and column where it opened), or lists nested deeper than kMaxNesting.
std::vector<SExpr> ReadSExprs(std::string_view text, const std::filesystem::path& file);

/// The expression as text, on one line (for messages and tests): `(a (b c))`.
std::string ToString(const SExpr& expr);

}  // namespace ctamp::pddl
