#include "ctamp/pddl/sexpr.h"

#include <string>

#include "ctamp/common/error.h"

namespace ctamp::pddl {
namespace {

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

bool EndsName(char c) { return IsBlank(c) || c == '(' || c == ')' || c == ';'; }

char Lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::string Column(int column) { return "column " + std::to_string(column); }

}  // namespace

std::vector<SExpr> ReadSExprs(std::string_view text, const std::filesystem::path& file) {
  // An explicit stack of open lists rather than recursion: the nesting limit is then a message,
  // not a stack overflow, and the unclosed list is at hand for its message.
  std::vector<SExpr> open;
  std::vector<SExpr> top;
  int line = 1;
  int column = 1;
  std::size_t i = 0;
  // For the unclosed-parenthesis message: the innermost list (not a top-level one) still open
  // when a later line starts left of it, which in an indented file is where a ')' is missing.
  int suspect_line = 0, suspect_column = 0, suspect_seen_at = 0;
  int last_token_line = 0;
  auto emit = [&](SExpr expr) {
    if (open.empty()) {
      top.push_back(std::move(expr));
    } else {
      open.back().items.push_back(std::move(expr));
    }
  };
  while (i < text.size()) {
    const char c = text[i];
    if (!IsBlank(c) && c != ';' && line != last_token_line) {
      last_token_line = line;
      for (std::size_t k = open.size(); c != ')' && suspect_line == 0 && k > 1; --k) {
        const SExpr& list = open[k - 1];
        if (list.line < line && column < list.column) {
          suspect_line = list.line;
          suspect_column = list.column;
          suspect_seen_at = line;
        }
      }
    }
    if (c == '\n') {
      ++line;
      column = 1;
      ++i;
    } else if (IsBlank(c)) {
      ++column;
      ++i;
    } else if (c == ';') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '(') {
      if (static_cast<int>(open.size()) >= kMaxNesting) {
        throw InputError(file.string(), line, Column(column),
                         "lists nested deeper than " + std::to_string(kMaxNesting));
      }
      open.push_back(SExpr{.is_list = true, .line = line, .column = column});
      ++column;
      ++i;
    } else if (c == ')') {
      if (open.empty()) {
        throw InputError(file.string(), line, Column(column), "unexpected ')': it closes nothing");
      }
      SExpr done = std::move(open.back());
      open.pop_back();
      emit(std::move(done));
      ++column;
      ++i;
    } else {
      SExpr name{.line = line, .column = column};
      while (i < text.size() && !EndsName(text[i])) {
        name.atom += Lower(text[i]);
        ++column;
        ++i;
      }
      emit(std::move(name));
    }
  }
  if (!open.empty()) {
    const SExpr& unclosed = open.back();
    std::string hint;
    if (suspect_line > 0) {
      hint = "; perhaps the '(' at line " + std::to_string(suspect_line) + ", column " +
             std::to_string(suspect_column) + " lacks its ')': line " +
             std::to_string(suspect_seen_at) + " starts left of it";
    }
    throw InputError(file.string(), unclosed.line, Column(unclosed.column),
                     "'(' opened here is never closed (the file ends at line " +
                         std::to_string(line) + ")" + hint);
  }
  return top;
}

std::string ToString(const SExpr& expr) {
  if (!expr.is_list) return expr.atom;
  std::string out = "(";
  for (std::size_t k = 0; k < expr.items.size(); ++k) {
    if (k > 0) out += ' ';
    out += ToString(expr.items[k]);
  }
  return out + ")";
}

}  // namespace ctamp::pddl
