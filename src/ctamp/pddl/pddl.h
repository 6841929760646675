#pragma once

// PDDL, the planning ecosystem's lingua franca (§II-A's operators written as files): a reader
// and writer for the STRIPS fragment that classical and TAMP benchmark problems use (typing,
// negative preconditions, equality, goals as a disjunction of conjunctions), grounding to a
// propositional task, and the plan files planners write (`(pick left_hand top oz1 cup1)` per
// line, as Fast Downward does). Pure text and symbols: nothing here knows about geometry.
//
// Names are case-insensitive in PDDL: the reader lower-cases every name it stores.

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ctamp::pddl {

/// A name with its type (`object` when the file gives none) and where it was written.
struct TypedName {
  std::string name;
  std::string type = "object";
  int line = 0;  ///< 1-based; 0 for names made in code
  int column = 0;
};

/// An atom `(predicate arg...)`. Arguments starting with '?' are variables. The predicate `=`
/// is equality.
struct Atom {
  std::string predicate;
  std::vector<std::string> args;
  int line = 0;
  int column = 0;
};

/// An atom or its negation.
struct Literal {
  Atom atom;
  bool negated = false;
};

/// A conjunction of literals. Preconditions and goals are disjunctions of them (DNF): the reader
/// accepts `and`, `or`, `not` and `imply` nested in any way and normalises; an empty disjunction
/// is false, an empty conjunction true.
using Conjunction = std::vector<Literal>;

/// `(:predicates (name ?p - type ...))`.
struct PredicateDecl {
  std::string name;
  std::vector<TypedName> params;
  int line = 0;
};

/// `(:action name :parameters (...) :precondition ... :effect ...)`; the effect is a conjunction
/// of literals (negated ones are deletes).
struct ActionSchema {
  std::string name;
  std::vector<TypedName> params;
  std::vector<Conjunction> precondition{Conjunction{}};  ///< DNF; {{}} (true) when it has none
  Conjunction effect;
  int line = 0;
};

/// A parsed `(define (domain ...))`.
struct Domain {
  std::filesystem::path file;
  std::string name;
  std::vector<std::string> requirements;  ///< as written, e.g. ":strips", ":typing"
  std::vector<TypedName> types;           ///< each type with its parent type ("object" at top)
  std::vector<TypedName> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<ActionSchema> actions;
};

/// A parsed `(define (problem ...))`, checked against its domain.
struct Problem {
  std::filesystem::path file;
  std::string name;
  std::string domain;
  std::vector<TypedName> objects;
  std::vector<Atom> init;         ///< ground atoms
  std::vector<Conjunction> goal;  ///< DNF over ground literals
};

/// A domain's type hierarchy, built once for type tests (the reader and the grounder use it).
class TypeHierarchy {
 public:
  explicit TypeHierarchy(const Domain& domain);
  /// Whether `type` is `object` or declared in the domain's `:types`.
  bool Declared(std::string_view type) const;
  /// Whether `type` is `ancestor` or below it. Terminates on a cyclic hierarchy made in code.
  bool IsA(std::string_view type, std::string_view ancestor) const;

 private:
  std::map<std::string, std::string, std::less<>> parent_;
};

/// Parses a domain (docs/formats/pddl.md). Sections may come in any order. An object or
/// constant argument must be of the predicate's parameter type, and so must a variable in an
/// effect; in a precondition a variable may be of a wider type (the atom is then false for the
/// objects outside the predicate's type). Preconditions are normalised to DNF, repeated literals
/// and disjuncts kept once. @throws InputError(file, line, "column C", what) for a syntax error
/// (an unclosed parenthesis names where it opened, an unexpected ')'), an unsupported
/// requirement (the message lists the supported ones) or construct (`forall`, `when`,
/// `:functions`...: named), an undeclared type, predicate or constant, a predicate used with the
/// wrong number of arguments, an argument of the wrong type, an unbound variable, a name
/// declared twice, or a precondition of more than 4096 disjuncts.
Domain ParseDomain(std::string_view text, const std::filesystem::path& file);

/// Parses a problem against its domain: objects may repeat a domain constant with its type;
/// repeated init atoms are kept once; the goal is normalised to DNF over ground literals.
/// @throws InputError as ParseDomain, and for a problem of another domain, a missing `:domain`
/// or `:goal`, an undeclared object, an argument of the wrong type, a variable, or a `not` or
/// `=` in `:init`.
Problem ParseProblem(std::string_view text, const std::filesystem::path& file,
                     const Domain& domain);

/// Reads and parses a file. @throws InputError as above, or when the file cannot be read.
Domain LoadDomain(const std::filesystem::path& file);
Problem LoadProblem(const std::filesystem::path& file, const Domain& domain);

/// The PDDL text of a domain or problem; ParseDomain(WriteDomain(d)) gives d back (up to
/// lines, columns and file). Names are written as stored: a domain made in code round-trips
/// when its names are lower-case PDDL names (the reader lower-cases).
std::string WriteDomain(const Domain& domain);
std::string WriteProblem(const Problem& problem);

/// A ground action: a schema with its parameters bound to objects.
struct GroundAction {
  std::string name;               ///< the schema's name
  std::vector<std::string> args;  ///< the objects bound to its parameters, in order
  std::vector<int> pre;           ///< atoms (indices into GroundTask::atoms) that must hold, sorted
  std::vector<int> pre_neg;       ///< atoms that must not hold, sorted
  std::vector<int> add;           ///< sorted
  std::vector<int> del;           ///< sorted, none of them in `add`
};

/// "(name arg1 arg2 ...)", the plan-file form of a ground action.
std::string PlanText(const GroundAction& action);

/// A goal disjunct over ground atoms.
struct GroundGoal {
  std::vector<int> pos;
  std::vector<int> neg;
};

/// A propositional STRIPS task. Atoms are strings "(predicate arg...)" so that messages and
/// plans read as the files do. Only atoms that can change and can hold are here (static atoms
/// were decided while grounding, see Ground). An action applies in a state holding every `pre`
/// and no `pre_neg` atom; it removes `del`, then adds `add` (the two are disjoint).
struct GroundTask {
  std::vector<std::string> atoms;  ///< sorted, so indices do not depend on the action order
  std::vector<int> init;           ///< the atoms true initially, sorted
  std::vector<GroundGoal> goal;    ///< disjunction; empty: unsatisfiable; {{}}: already true
  std::vector<GroundAction> actions;
};

/// What grounding did: counts for tests and reports.
struct GroundSummary {
  int static_predicates = 0;       ///< predicates no action changes, evaluated while grounding
  long long bindings_visited = 0;  ///< partial bindings tried, one per (parameter, object) step
  int unreachable_actions = 0;     ///< ground actions dropped by the reachability check
};

/// Grounds a problem: every action schema instantiated with every type-correct binding whose
/// static preconditions (predicates no action changes) and equalities hold in the initial
/// state; each precondition disjunct becomes its own ground action. Bindings are built parameter
/// by parameter, each static literal checked as soon as its parameters are bound, so that the
/// work follows the static facts rather than the cross product of the parameters' objects.
/// Static atoms are decided here and are not in GroundTask::atoms. Ground actions whose
/// preconditions cannot all become true, even ignoring deletes, are dropped, and so are the atoms
/// that can never hold (a negative precondition or goal on one is true, a positive one drops the
/// action or goal disjunct). Duplicates are removed. Actions are ordered by schema, then by their
/// arguments in declaration order (the domain's constants, then the problem's objects).
GroundTask Ground(const Domain& domain, const Problem& problem, GroundSummary* summary = nullptr);

/// One step of a plan file.
struct PlanStep {
  std::string name;
  std::vector<std::string> args;
  int line = 0;
};

/// Parses a plan in planner output form: one `(name arg...)` per line, `;` comments (Fast
/// Downward's trailing `; cost = ...` among them), blank lines; names lower-cased.
/// @throws InputError naming the file and line of a malformed step.
std::vector<PlanStep> ParsePlan(std::string_view text, const std::filesystem::path& file);

/// Reads and parses a plan file. @throws InputError as ParsePlan, or when unreadable.
std::vector<PlanStep> LoadPlan(const std::filesystem::path& file);

}  // namespace ctamp::pddl
