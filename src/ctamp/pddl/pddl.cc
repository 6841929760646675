#include "ctamp/pddl/pddl.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "ctamp/common/error.h"
#include "ctamp/pddl/sexpr.h"

namespace ctamp::pddl {
namespace {

constexpr std::string_view kSupportedRequirements[] = {
    ":strips", ":typing", ":negative-preconditions", ":equality", ":disjunctive-preconditions"};

// Constructs of richer PDDL fragments, named in the message when a file uses one.
constexpr std::string_view kUnsupportedHeads[] = {
    "forall",   "exists",     "when", "either",     "increase",     "decrease", "assign",
    "scale-up", "scale-down", ">",    "<",          ">=",           "<=",       "+",
    "-",        "*",          "/",    "preference", "at-most-once", "sometime", "always"};

constexpr std::string_view kUnsupportedSections[] = {
    ":functions", ":derived", ":durative-action",       ":constraints",
    ":metric",    ":length",  ":timed-initial-literals"};

/// More disjuncts than this in a normalised formula is an error, not an exponential blow-up.
constexpr std::size_t kMaxDisjuncts = 4096;

bool IsLetter(char c) { return c >= 'a' && c <= 'z'; }
bool IsNameChar(char c) { return IsLetter(c) || (c >= '0' && c <= '9') || c == '-' || c == '_'; }

// PDDL's name: a letter, then letters, digits, '-' and '_' (the reader has lower-cased it).
bool IsName(std::string_view s) {
  if (s.empty() || !IsLetter(s[0])) return false;
  return std::all_of(s.begin() + 1, s.end(), IsNameChar);
}

// Words that open a formula: a predicate of that name could never be written in one.
bool IsReserved(std::string_view s) {
  return s == "and" || s == "or" || s == "not" || s == "imply" ||
         std::find(std::begin(kUnsupportedHeads), std::end(kUnsupportedHeads), s) !=
             std::end(kUnsupportedHeads);
}

bool IsVariable(std::string_view s) { return s.size() > 1 && s[0] == '?' && IsName(s.substr(1)); }

template <class Range>
std::string JoinNames(const Range& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ' ';
    out += n;
  }
  return out;
}

template <class Range>
bool Contains(const Range& range, std::string_view s) {
  return std::find(std::begin(range), std::end(range), s) != std::end(range);
}

bool SameLiteral(const Literal& a, const Literal& b) {
  return a.negated == b.negated && a.atom.predicate == b.atom.predicate &&
         a.atom.args == b.atom.args;
}

bool SameConjunction(const Conjunction& a, const Conjunction& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), SameLiteral);
}

void AppendUnique(const Literal& literal, Conjunction* conjunction) {
  for (const Literal& l : *conjunction) {
    if (SameLiteral(l, literal)) return;
  }
  conjunction->push_back(literal);
}

void AppendUnique(Conjunction conjunction, std::vector<Conjunction>* dnf) {
  for (const Conjunction& c : *dnf) {
    if (SameConjunction(c, conjunction)) return;
  }
  dnf->push_back(std::move(conjunction));
}

/// What a formula's names may refer to: the action's parameters (none in a problem), and the
/// objects (the domain's constants, with the problem's objects in a problem).
struct Scope {
  const std::vector<TypedName>* params = nullptr;
  std::map<std::string, std::string> objects{};  // name -> type
  std::string where;                             // "action 'stack'" or "the goal", for messages
};

// Where an atom stands, for what its arguments may be.
enum class Use { kCondition, kEffect, kInit };

class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : file_(file) {}

  [[noreturn]] void Fail(const SExpr& at, const std::string& what) const {
    throw InputError(file_.string(), at.line, "column " + std::to_string(at.column), what);
  }

  // The single `(define (KIND NAME) ...)` of a file; returns its items after the header and
  // sets *name.
  std::vector<SExpr> Define(std::string_view text, const std::string& kind, std::string* name,
                            int* line) {
    std::vector<SExpr> top = ReadSExprs(text, file_);
    if (top.empty()) {
      throw InputError(file_.string(), 1, "column 1",
                       "no (define (" + kind + " NAME) ...) in the file");
    }
    const SExpr& define = top[0];
    if (top.size() > 1) Fail(top[1], "text after the end of (define ...)");
    if (!define.is_list || define.items.empty() || define.items[0].is_list ||
        define.items[0].atom != "define") {
      Fail(define, "expected (define (" + kind + " NAME) ...), found " + Brief(define));
    }
    if (define.items.size() < 2 || !define.items[1].is_list || define.items[1].items.size() != 2 ||
        define.items[1].items[0].atom != kind || define.items[1].items[1].is_list) {
      const SExpr& at = define.items.size() < 2 ? define : define.items[1];
      Fail(at, "expected (" + kind + " NAME) after 'define'" +
                   (define.items.size() < 2 ? std::string() : ", found " + Brief(at)));
    }
    const SExpr& n = define.items[1].items[1];
    RequireName(n, kind + " name");
    *name = n.atom;
    *line = define.line;
    return std::vector<SExpr>(define.items.begin() + 2, define.items.end());
  }

  // A section `(:keyword ...)`: returns the keyword, after checking the shape.
  std::string SectionKeyword(const SExpr& section, std::string_view allowed) const {
    if (!section.is_list || section.items.empty() || section.items[0].is_list ||
        section.items[0].atom.empty() || section.items[0].atom[0] != ':') {
      Fail(section, "expected a section (:keyword ...), found " + Brief(section));
    }
    const std::string& keyword = section.items[0].atom;
    if (Contains(kUnsupportedSections, keyword)) {
      Fail(section.items[0], "unsupported construct '" + keyword +
                                 "': ctamp reads STRIPS with typing, negative preconditions, "
                                 "equality and disjunctive preconditions (docs/formats/pddl.md)");
    }
    if (allowed.find(" " + keyword + " ") == std::string_view::npos) {
      Fail(section.items[0], "unknown section '" + keyword + "' (expected one of" +
                                 std::string(allowed.substr(0, allowed.size() - 1)) + ")");
    }
    return keyword;
  }

  std::vector<std::string> Requirements(const SExpr& section) const {
    std::vector<std::string> out;
    for (std::size_t k = 1; k < section.items.size(); ++k) {
      const SExpr& r = section.items[k];
      if (r.is_list || r.atom.empty() || r.atom[0] != ':') {
        Fail(r, "expected a requirement such as :strips, found " + Brief(r));
      }
      if (!Contains(kSupportedRequirements, r.atom)) {
        Fail(r, "unsupported requirement '" + r.atom +
                    "' (supported: " + JoinNames(kSupportedRequirements) + ")");
      }
      if (!Contains(out, r.atom)) out.push_back(r.atom);
    }
    return out;
  }

  // `a b - t c` or `?x ?y - t ?z`; the types are checked by the caller.
  std::vector<TypedName> TypedList(const std::vector<SExpr>& items, std::size_t begin,
                                   bool variables, const std::string& what) const {
    std::vector<TypedName> out;
    std::size_t untyped = 0;  // first name still waiting for its type
    for (std::size_t k = begin; k < items.size(); ++k) {
      const SExpr& item = items[k];
      if (!item.is_list && item.atom == "-") {
        if (untyped == out.size()) Fail(item, "'-' with no " + what + " before it");
        if (k + 1 == items.size()) Fail(item, "'-' with no type after it");
        const SExpr& type = items[k + 1];
        if (type.is_list) {
          if (!type.items.empty() && !type.items[0].is_list && type.items[0].atom == "either") {
            Fail(type, "unsupported construct 'either': give each name one type");
          }
          Fail(type, "expected a type name after '-', found " + Brief(type));
        }
        RequireName(type, "type name");
        for (; untyped < out.size(); ++untyped) out[untyped].type = type.atom;
        ++k;
        continue;
      }
      if (item.is_list) Fail(item, "expected a " + what + ", found " + Brief(item));
      if (variables) {
        if (!IsVariable(item.atom))
          Fail(item, "expected a variable ?name, found '" + item.atom + "'");
      } else {
        RequireName(item, what);
      }
      out.push_back(TypedName{.name = item.atom, .line = item.line, .column = item.column});
    }
    return out;
  }

  void RequireName(const SExpr& at, const std::string& what) const {
    if (at.is_list) Fail(at, "expected a " + what + ", found " + Brief(at));
    if (!IsName(at.atom)) {
      Fail(at, "'" + at.atom + "' is not a valid " + what +
                   " (a letter, then letters, digits, '-' or '_')");
    }
  }

  void RequireDeclaredType(const TypeHierarchy& types, const TypedName& n) const {
    if (!types.Declared(n.type)) {
      throw InputError(file_.string(), n.line, "column " + std::to_string(n.column),
                       "undeclared type '" + n.type + "' of '" + n.name + "'");
    }
  }

  // The items of an `:types` section, checked: parents declared (anywhere in the list), no
  // type declared twice, no cycle.
  std::vector<TypedName> Types(const SExpr& section) const {
    std::vector<TypedName> declared = TypedList(section.items, 1, false, "type name");
    std::vector<TypedName> out;
    std::map<std::string, std::string> parent;
    for (const TypedName& t : declared) {
      if (t.name == "object") {
        if (t.type != "object") Fail(At(t), "the type 'object' is the root: it has no parent");
        continue;
      }
      if (parent.count(t.name)) Fail(At(t), "type '" + t.name + "' declared twice");
      parent[t.name] = t.type;
      out.push_back(t);
    }
    for (const TypedName& t : out) {
      if (t.type != "object" && !parent.count(t.type)) {
        Fail(At(t), "undeclared type '" + t.type + "' (parent of '" + t.name + "')");
      }
      std::string up = t.type;
      for (std::size_t steps = 0; up != "object"; ++steps) {
        if (up == t.name || steps > parent.size()) {
          Fail(At(t), "type '" + t.name + "' is its own ancestor");
        }
        up = parent[up];
      }
    }
    return out;
  }

  std::vector<TypedName> Objects(const SExpr& section, const TypeHierarchy& types,
                                 const std::string& what,
                                 std::map<std::string, std::string>* known) const {
    std::vector<TypedName> out = TypedList(section.items, 1, false, what);
    for (const TypedName& o : out) {
      RequireDeclaredType(types, o);
      if (known->count(o.name)) {
        const auto first = std::find_if(out.begin(), out.end(),
                                        [&](const TypedName& x) { return x.name == o.name; });
        Fail(At(o),
             "'" + o.name + "' declared twice (first at line " + std::to_string(first->line) + ")");
      }
      (*known)[o.name] = o.type;
    }
    return out;
  }

  std::vector<PredicateDecl> Predicates(const SExpr& section, const TypeHierarchy& types) const {
    std::vector<PredicateDecl> out;
    for (std::size_t k = 1; k < section.items.size(); ++k) {
      const SExpr& p = section.items[k];
      if (!p.is_list || p.items.empty())
        Fail(p, "expected (predicate ?param ...), found " + Brief(p));
      RequireName(p.items[0], "predicate name");
      if (IsReserved(p.items[0].atom)) {
        Fail(p.items[0], "'" + p.items[0].atom + "' is a reserved word, not a predicate name");
      }
      PredicateDecl decl;
      decl.name = p.items[0].atom;
      decl.line = p.line;
      for (const PredicateDecl& d : out) {
        if (d.name == decl.name) {
          Fail(p.items[0], "predicate '" + decl.name + "' declared twice (first at line " +
                               std::to_string(d.line) + ")");
        }
      }
      decl.params = Parameters(p.items, 1, types);
      out.push_back(std::move(decl));
    }
    return out;
  }

  std::vector<TypedName> Parameters(const std::vector<SExpr>& items, std::size_t begin,
                                    const TypeHierarchy& types) const {
    std::vector<TypedName> params = TypedList(items, begin, true, "parameter");
    for (std::size_t i = 0; i < params.size(); ++i) {
      RequireDeclaredType(types, params[i]);
      for (std::size_t j = 0; j < i; ++j) {
        if (params[j].name == params[i].name) {
          Fail(At(params[i]), "parameter '" + params[i].name + "' given twice");
        }
      }
    }
    return params;
  }

  // An atom `(p t...)` with its names checked against the predicates and the scope. An object
  // must be of the predicate's parameter type; so must a variable in an effect, while in a
  // condition a variable of a wider type is accepted (the atom is false for objects outside
  // the predicate's type: an effect never makes it true), a variable of an unrelated type not.
  Atom ReadAtom(const SExpr& expr, const Scope& scope, Use use) const {
    const bool equality_allowed = use == Use::kCondition;
    const SExpr& head = expr.items[0];
    if (head.is_list) Fail(head, "expected a predicate name, found " + Brief(head));
    Atom atom;
    atom.predicate = head.atom;
    atom.line = expr.line;
    atom.column = expr.column;
    const PredicateDecl* decl = nullptr;
    if (head.atom == "=") {
      if (!equality_allowed)
        Fail(head, "equality '=' can only be tested, in a precondition or goal");
      if (expr.items.size() != 3) {
        Fail(head, "'=' takes 2 arguments, given " + std::to_string(expr.items.size() - 1));
      }
    } else {
      if (Contains(kUnsupportedHeads, head.atom) || head.atom == "and" || head.atom == "or" ||
          head.atom == "not" || head.atom == "imply") {
        Fail(head, "unsupported construct '" + head.atom + "' here (an atom is expected)");
      }
      for (const PredicateDecl& d : *predicates_) {
        if (d.name == head.atom) decl = &d;
      }
      if (decl == nullptr) Fail(head, "undeclared predicate '" + head.atom + "'");
      if (expr.items.size() - 1 != decl->params.size()) {
        Fail(head, "predicate '" + decl->name + "' takes " + std::to_string(decl->params.size()) +
                       " argument(s) (declared at line " + std::to_string(decl->line) +
                       "), given " + std::to_string(expr.items.size() - 1));
      }
    }
    for (std::size_t k = 1; k < expr.items.size(); ++k) {
      const SExpr& arg = expr.items[k];
      if (arg.is_list) Fail(arg, "expected an object or ?variable, found " + Brief(arg));
      std::string type;
      if (!arg.atom.empty() && arg.atom[0] == '?') {
        if (!IsVariable(arg.atom)) Fail(arg, "'" + arg.atom + "' is not a valid variable");
        if (scope.params != nullptr) {
          for (const TypedName& p : *scope.params) {
            if (p.name == arg.atom) type = p.type;
          }
        }
        if (type.empty()) Fail(arg, "unbound variable '" + arg.atom + "' in " + scope.where);
      } else {
        RequireName(arg, "object name");
        auto it = scope.objects.find(arg.atom);
        if (it == scope.objects.end()) {
          Fail(arg, "undeclared object '" + arg.atom + "' in " + scope.where);
        }
        type = it->second;
      }
      if (decl != nullptr) {
        const std::string& wanted = decl->params[k - 1].type;
        const bool variable = arg.atom[0] == '?';
        const bool compatible = types_->IsA(type, wanted) ||
                                (variable && use == Use::kCondition && types_->IsA(wanted, type));
        if (!compatible) {
          Fail(arg, "argument " + std::to_string(k) + " of '" + decl->name + "' must be of type '" +
                        wanted + "', but '" + arg.atom + "' is of type '" + type + "'");
        }
      }
      atom.args.push_back(arg.atom);
    }
    return atom;
  }

  // A precondition or goal in disjunctive normal form; `negated` pushes a `not` inwards.
  std::vector<Conjunction> Formula(const SExpr& expr, bool negated, const Scope& scope) const {
    if (!expr.is_list) Fail(expr, "expected a formula (...), found '" + expr.atom + "'");
    if (expr.items.empty()) {
      return negated ? std::vector<Conjunction>{} : std::vector<Conjunction>{{}};
    }
    const SExpr& head = expr.items[0];
    const std::string op = head.is_list ? std::string() : head.atom;
    if (op == "and" || op == "or") {
      std::vector<std::vector<Conjunction>> parts;
      for (std::size_t k = 1; k < expr.items.size(); ++k) {
        parts.push_back(Formula(expr.items[k], negated, scope));
      }
      return (op == "and") != negated ? Product(parts, expr) : Union(parts);
    }
    if (op == "not") {
      if (expr.items.size() != 2)
        Fail(head, "'not' takes 1 formula, given " + std::to_string(expr.items.size() - 1));
      return Formula(expr.items[1], !negated, scope);
    }
    if (op == "imply") {
      if (expr.items.size() != 3)
        Fail(head, "'imply' takes 2 formulas, given " + std::to_string(expr.items.size() - 1));
      // (imply a b) is (or (not a) b).
      std::vector<std::vector<Conjunction>> parts = {Formula(expr.items[1], !negated, scope),
                                                     Formula(expr.items[2], negated, scope)};
      return negated ? Product(parts, expr) : Union(parts);
    }
    if (Contains(kUnsupportedHeads, op)) {
      Fail(head, "unsupported construct '" + op +
                     "': ctamp reads STRIPS with typing, negative preconditions, equality and "
                     "disjunctive preconditions (docs/formats/pddl.md)");
    }
    return {{Literal{.atom = ReadAtom(expr, scope, Use::kCondition), .negated = negated}}};
  }

  std::vector<Conjunction> Product(const std::vector<std::vector<Conjunction>>& parts,
                                   const SExpr& at) const {
    std::vector<Conjunction> out = {{}};
    for (const std::vector<Conjunction>& part : parts) {
      std::vector<Conjunction> next;
      for (const Conjunction& a : out) {
        for (const Conjunction& b : part) {
          Conjunction c = a;
          for (const Literal& l : b) AppendUnique(l, &c);
          AppendUnique(std::move(c), &next);
          if (next.size() > kMaxDisjuncts) {
            Fail(at, "this formula has more than " + std::to_string(kMaxDisjuncts) +
                         " disjuncts in disjunctive normal form");
          }
        }
      }
      out = std::move(next);
    }
    return out;
  }

  std::vector<Conjunction> Union(const std::vector<std::vector<Conjunction>>& parts) const {
    std::vector<Conjunction> out;
    for (const std::vector<Conjunction>& part : parts) {
      for (const Conjunction& c : part) AppendUnique(c, &out);
    }
    return out;
  }

  void Effect(const SExpr& expr, const Scope& scope, Conjunction* effect) const {
    if (!expr.is_list) Fail(expr, "expected an effect (...), found '" + expr.atom + "'");
    if (expr.items.empty()) return;
    const SExpr& head = expr.items[0];
    const std::string op = head.is_list ? std::string() : head.atom;
    if (op == "and") {
      for (std::size_t k = 1; k < expr.items.size(); ++k) Effect(expr.items[k], scope, effect);
      return;
    }
    if (op == "not") {
      if (expr.items.size() != 2 || !expr.items[1].is_list || expr.items[1].items.empty()) {
        Fail(head, "'not' in an effect takes 1 atom");
      }
      AppendUnique(Literal{.atom = ReadAtom(expr.items[1], scope, Use::kEffect), .negated = true},
                   effect);
      return;
    }
    if (op == "or" || op == "imply") Fail(head, "'" + op + "' cannot be an effect");
    if (Contains(kUnsupportedHeads, op)) {
      Fail(head, "unsupported construct '" + op +
                     "' in an effect: effects are conjunctions of "
                     "literals (docs/formats/pddl.md)");
    }
    AppendUnique(Literal{.atom = ReadAtom(expr, scope, Use::kEffect)}, effect);
  }

  ActionSchema Action(const SExpr& section,
                      const std::map<std::string, std::string>& constants) const {
    const std::vector<SExpr>& items = section.items;
    if (items.size() < 2) Fail(section, "expected (:action NAME :parameters (...) ...)");
    RequireName(items[1], "action name");
    ActionSchema action;
    action.name = items[1].atom;
    action.line = section.line;
    Scope scope{
        .params = &action.params, .objects = constants, .where = "action '" + action.name + "'"};
    std::set<std::string> seen;
    for (std::size_t k = 2; k < items.size(); k += 2) {
      const SExpr& key = items[k];
      if (key.is_list || key.atom.empty() || key.atom[0] != ':') {
        Fail(key, "expected :parameters, :precondition or :effect, found " + Brief(key));
      }
      if (key.atom != ":parameters" && key.atom != ":precondition" && key.atom != ":effect") {
        Fail(key, "unsupported construct '" + key.atom +
                      "' in an action (expected :parameters, "
                      ":precondition or :effect)");
      }
      if (!seen.insert(key.atom).second) Fail(key, "'" + key.atom + "' given twice");
      if (k + 1 == items.size()) Fail(key, "'" + key.atom + "' with nothing after it");
      const SExpr& value = items[k + 1];
      if (key.atom == ":parameters") {
        if (seen.size() > 1) Fail(key, ":parameters must come before :precondition and :effect");
        if (!value.is_list)
          Fail(value, "expected a parameter list (...), found '" + value.atom + "'");
        action.params = Parameters(value.items, 0, *types_);
      } else if (key.atom == ":precondition") {
        action.precondition = Formula(value, false, scope);
      } else {
        Effect(value, scope, &action.effect);
      }
    }
    return action;
  }

  static std::string Brief(const SExpr& expr) {
    std::string s = ToString(expr);
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return "'" + s + "'";
  }

  SExpr At(const TypedName& n) const { return SExpr{.line = n.line, .column = n.column}; }

  const std::filesystem::path& file_;
  const std::vector<PredicateDecl>* predicates_ = nullptr;
  const TypeHierarchy* types_ = nullptr;
};

std::string ReadText(const std::filesystem::path& file, std::string_view kind) {
  RequireInputFile(file, kind);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "", "cannot read the " + std::string(kind) + " file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    throw InputError(file.string(), 0, "",
                     "error while reading the " + std::string(kind) + " file");
  }
  return buffer.str();
}

// ---- Writing.

// `a b - t c - u` for a typed list; a trailing run of `object` names needs no type.
std::string WriteTypedList(const std::vector<TypedName>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) out += ' ';
    out += names[k].name;
    const bool run_ends = k + 1 == names.size() || names[k + 1].type != names[k].type;
    if (run_ends && !(k + 1 == names.size() && names[k].type == "object")) {
      out += " - " + names[k].type;
    }
  }
  return out;
}

std::string WriteAtom(const Atom& atom) {
  std::string out = "(" + atom.predicate;
  for (const std::string& a : atom.args) out += " " + a;
  return out + ")";
}

std::string WriteLiteral(const Literal& literal) {
  return literal.negated ? "(not " + WriteAtom(literal.atom) + ")" : WriteAtom(literal.atom);
}

std::string WriteConjunction(const Conjunction& conjunction) {
  std::string out = "(and";
  for (const Literal& l : conjunction) out += " " + WriteLiteral(l);
  return out + ")";
}

// A DNF formula; `indent` starts each disjunct of a disjunction on its own line.
std::string WriteDnf(const std::vector<Conjunction>& dnf, const std::string& indent) {
  if (dnf.size() == 1) return WriteConjunction(dnf[0]);
  std::string out = "(or";
  for (const Conjunction& c : dnf) out += "\n" + indent + "  " + WriteConjunction(c);
  return out + ")";
}

}  // namespace

TypeHierarchy::TypeHierarchy(const Domain& domain) {
  for (const TypedName& t : domain.types) parent_[t.name] = t.type;
}

bool TypeHierarchy::Declared(std::string_view type) const {
  return type == "object" || parent_.find(type) != parent_.end();
}

bool TypeHierarchy::IsA(std::string_view type, std::string_view ancestor) const {
  for (std::size_t steps = 0; steps <= parent_.size() + 1; ++steps) {
    if (type == ancestor) return true;
    auto it = parent_.find(type);
    if (it == parent_.end()) return false;
    type = it->second;
  }
  return false;
}

Domain ParseDomain(std::string_view text, const std::filesystem::path& file) {
  Reader reader(file);
  Domain domain;
  domain.file = file;
  int line = 0;
  const std::vector<SExpr> sections = reader.Define(text, "domain", &domain.name, &line);
  const std::string_view allowed = " :requirements :types :constants :predicates :action ";
  // Sections are read in dependency order whatever their order in the file.
  std::map<std::string, const SExpr*> once;
  std::vector<const SExpr*> actions;
  for (const SExpr& s : sections) {
    const std::string keyword = reader.SectionKeyword(s, allowed);
    if (keyword == ":action") {
      actions.push_back(&s);
    } else if (!once.emplace(keyword, &s).second) {
      reader.Fail(s, "section '" + keyword + "' given twice");
    }
  }
  if (once.count(":requirements"))
    domain.requirements = reader.Requirements(*once[":requirements"]);
  if (once.count(":types")) domain.types = reader.Types(*once[":types"]);
  const TypeHierarchy types(domain);
  std::map<std::string, std::string> constants;
  if (once.count(":constants")) {
    domain.constants = reader.Objects(*once[":constants"], types, "constant", &constants);
  }
  if (once.count(":predicates")) domain.predicates = reader.Predicates(*once[":predicates"], types);
  reader.predicates_ = &domain.predicates;
  reader.types_ = &types;
  for (const SExpr* s : actions) {
    ActionSchema action = reader.Action(*s, constants);
    for (const ActionSchema& a : domain.actions) {
      if (a.name == action.name) {
        reader.Fail(s->items[1], "action '" + a.name + "' declared twice (first at line " +
                                     std::to_string(a.line) + ")");
      }
    }
    domain.actions.push_back(std::move(action));
  }
  return domain;
}

Problem ParseProblem(std::string_view text, const std::filesystem::path& file,
                     const Domain& domain) {
  Reader reader(file);
  Problem problem;
  problem.file = file;
  int line = 0;
  const std::vector<SExpr> sections = reader.Define(text, "problem", &problem.name, &line);
  const std::string_view allowed = " :domain :requirements :objects :init :goal ";
  std::map<std::string, const SExpr*> once;
  for (const SExpr& s : sections) {
    const std::string keyword = reader.SectionKeyword(s, allowed);
    if (!once.emplace(keyword, &s).second) reader.Fail(s, "section '" + keyword + "' given twice");
  }
  if (!once.count(":domain")) {
    throw InputError(file.string(), line, "column 1", "the problem names no (:domain NAME)");
  }
  const SExpr& d = *once[":domain"];
  if (d.items.size() != 2) reader.Fail(d, "expected (:domain NAME)");
  reader.RequireName(d.items[1], "domain name");
  problem.domain = d.items[1].atom;
  if (problem.domain != domain.name) {
    reader.Fail(d.items[1], "problem for domain '" + problem.domain + "', but the domain read (" +
                                domain.file.string() + ") is '" + domain.name + "'");
  }
  if (once.count(":requirements")) (void)reader.Requirements(*once[":requirements"]);
  const TypeHierarchy types(domain);
  Scope scope{.where = "the problem"};
  for (const TypedName& c : domain.constants) scope.objects[c.name] = c.type;
  if (once.count(":objects")) {
    // An object may repeat a constant of the domain with the same type (some generators do).
    std::map<std::string, std::string> known;
    problem.objects = reader.Objects(*once[":objects"], types, "object", &known);
    for (const TypedName& o : problem.objects) {
      auto it = scope.objects.find(o.name);
      if (it != scope.objects.end() && it->second != o.type) {
        throw InputError(file.string(), o.line, "column " + std::to_string(o.column),
                         "object '" + o.name + "' is a constant of the domain of type '" +
                             it->second + "', not '" + o.type + "'");
      }
      scope.objects[o.name] = o.type;
    }
  }
  reader.predicates_ = &domain.predicates;
  reader.types_ = &types;
  if (once.count(":init")) {
    const SExpr& init = *once[":init"];
    for (std::size_t k = 1; k < init.items.size(); ++k) {
      const SExpr& a = init.items[k];
      if (!a.is_list || a.items.empty())
        reader.Fail(a, "expected a ground atom (...), found " + Reader::Brief(a));
      if (!a.items[0].is_list && a.items[0].atom == "not") {
        reader.Fail(a, "'not' in :init: list the true atoms only, the others are false");
      }
      if (!a.items[0].is_list && a.items[0].atom == "=") {
        reader.Fail(a.items[0], "unsupported construct '=' in :init (numeric fluents)");
      }
      Scope init_scope = scope;
      init_scope.where = ":init";
      Atom atom = reader.ReadAtom(a, init_scope, Use::kInit);
      const bool repeated = std::any_of(
          problem.init.begin(), problem.init.end(),
          [&](const Atom& x) { return x.predicate == atom.predicate && x.args == atom.args; });
      if (!repeated) problem.init.push_back(std::move(atom));
    }
  }
  if (!once.count(":goal"))
    throw InputError(file.string(), line, "column 1", "the problem has no (:goal ...)");
  const SExpr& goal = *once[":goal"];
  if (goal.items.size() != 2) reader.Fail(goal, "expected (:goal FORMULA)");
  scope.where = "the goal";
  problem.goal = reader.Formula(goal.items[1], false, scope);
  return problem;
}

Domain LoadDomain(const std::filesystem::path& file) {
  return ParseDomain(ReadText(file, "PDDL domain"), file);
}

Problem LoadProblem(const std::filesystem::path& file, const Domain& domain) {
  return ParseProblem(ReadText(file, "PDDL problem"), file, domain);
}

std::string WriteDomain(const Domain& domain) {
  std::string out = "(define (domain " + domain.name + ")\n";
  if (!domain.requirements.empty())
    out += "  (:requirements " + JoinNames(domain.requirements) + ")\n";
  if (!domain.types.empty()) out += "  (:types " + WriteTypedList(domain.types) + ")\n";
  if (!domain.constants.empty()) out += "  (:constants " + WriteTypedList(domain.constants) + ")\n";
  out += "  (:predicates";
  for (const PredicateDecl& p : domain.predicates) {
    out += "\n    (" + p.name + (p.params.empty() ? "" : " " + WriteTypedList(p.params)) + ")";
  }
  out += ")\n";
  for (const ActionSchema& a : domain.actions) {
    out += "\n  (:action " + a.name + "\n    :parameters (" + WriteTypedList(a.params) + ")";
    const bool trivial = a.precondition.size() == 1 && a.precondition[0].empty();
    if (!trivial) out += "\n    :precondition " + WriteDnf(a.precondition, "    ");
    out += "\n    :effect " + WriteConjunction(a.effect) + ")\n";
  }
  return out + ")\n";
}

std::string WriteProblem(const Problem& problem) {
  std::string out = "(define (problem " + problem.name + ")\n  (:domain " + problem.domain + ")\n";
  if (!problem.objects.empty()) out += "  (:objects " + WriteTypedList(problem.objects) + ")\n";
  out += "  (:init";
  for (const Atom& a : problem.init) out += "\n    " + WriteAtom(a);
  out += ")\n  (:goal " + WriteDnf(problem.goal, "  ") + "))\n";
  return out;
}

std::string PlanText(const GroundAction& action) {
  std::string out = "(" + action.name;
  for (const std::string& a : action.args) out += " " + a;
  return out + ")";
}

std::vector<PlanStep> ParsePlan(std::string_view text, const std::filesystem::path& file) {
  std::vector<PlanStep> plan;
  int last_line = 0;
  for (const SExpr& step : ReadSExprs(text, file)) {
    auto fail = [&](const SExpr& at, const std::string& what) {
      throw InputError(file.string(), at.line, "column " + std::to_string(at.column), what);
    };
    if (!step.is_list)
      fail(step, "expected a plan step (action arg...), found '" + step.atom + "'");
    if (step.line == last_line) fail(step, "a second plan step on this line: one step per line");
    if (step.items.empty()) fail(step, "empty plan step '()'");
    PlanStep s;
    s.line = step.line;
    for (std::size_t k = 0; k < step.items.size(); ++k) {
      const SExpr& item = step.items[k];
      if (item.is_list || !IsName(item.atom)) {
        fail(item, std::string("expected ") + (k == 0 ? "an action" : "an object") +
                       " name, found " + Reader::Brief(item));
      }
      if (item.line != step.line) fail(item, "a plan step must be on one line");
      (k == 0 ? s.name : s.args.emplace_back()) = item.atom;
    }
    last_line = step.line;
    plan.push_back(std::move(s));
  }
  return plan;
}

std::vector<PlanStep> LoadPlan(const std::filesystem::path& file) {
  return ParsePlan(ReadText(file, "plan"), file);
}

}  // namespace ctamp::pddl
