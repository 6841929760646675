#pragma once

// PDDL, the planning ecosystem's lingua franca (§II-A's operators written as files): a reader
// and writer for the STRIPS fragment that classical and TAMP benchmark problems use (typing,
// negative preconditions, equality, goals as a disjunction of conjunctions), grounding to a
// propositional task, and the plan files planners write (`(pick left_hand top oz1 cup1)` per
// line, as Fast Downward does). Pure text and symbols: nothing here knows about geometry.
//
// Names are case-insensitive in PDDL: the reader lower-cases every name it stores.

#include <filesystem>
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
/// accepts `and`, `or` and `not` nested in any way and normalises; an empty disjunction is false,
/// an empty conjunction true.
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
  std::vector<Conjunction> precondition;  ///< DNF; {{}} when the action has none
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

/// Parses a domain. @throws InputError(file, line, "column C: ...", what) for a syntax error
/// (an unclosed parenthesis names where it opened), an unsupported requirement or construct,
/// an undeclared type or predicate, a predicate used with the wrong number of arguments, or an
/// unbound variable.
Domain ParseDomain(std::string_view text, const std::filesystem::path& file);

/// Parses a problem against its domain. @throws InputError as ParseDomain, and for a problem of
/// another domain, an undeclared object, or an argument of the wrong type.
Problem ParseProblem(std::string_view text, const std::filesystem::path& file,
                     const Domain& domain);

/// Reads and parses a file. @throws InputError as above, or when the file cannot be read.
Domain LoadDomain(const std::filesystem::path& file);
Problem LoadProblem(const std::filesystem::path& file, const Domain& domain);

/// The PDDL text of a domain or problem; ParseDomain(WriteDomain(d)) gives d back (up to
/// lines and columns).
std::string WriteDomain(const Domain& domain);
std::string WriteProblem(const Problem& problem);

/// A ground action: a schema with its parameters bound to objects.
struct GroundAction {
  std::string name;               ///< the schema's name
  std::vector<std::string> args;  ///< the objects bound to its parameters, in order
  std::vector<int> pre;           ///< atoms (indices into GroundTask::atoms) that must hold
  std::vector<int> pre_neg;       ///< atoms that must not hold
  std::vector<int> add;
  std::vector<int> del;
};

/// "(name arg1 arg2 ...)", the plan-file form of a ground action.
std::string PlanText(const GroundAction& action);

/// A goal disjunct over ground atoms.
struct GroundGoal {
  std::vector<int> pos;
  std::vector<int> neg;
};

/// A propositional STRIPS task. Atoms are strings "(predicate arg...)" so that messages and
/// plans read as the files do.
struct GroundTask {
  std::vector<std::string> atoms;
  std::vector<int> init;         ///< the atoms true initially, sorted
  std::vector<GroundGoal> goal;  ///< disjunction; empty: unsatisfiable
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
