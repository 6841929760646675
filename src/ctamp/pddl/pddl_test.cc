#include "ctamp/pddl/pddl.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "ctamp/common/error.h"
#include "ctamp/pddl/sexpr.h"

namespace ctamp::pddl {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::filesystem::path kPddl = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "pddl";
const std::filesystem::path kBad = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "bad" / "pddl";

// Structural equality up to positions and file names: what a round trip must keep.
bool Same(const TypedName& a, const TypedName& b) { return a.name == b.name && a.type == b.type; }
bool Same(const Atom& a, const Atom& b) { return a.predicate == b.predicate && a.args == b.args; }
bool Same(const Literal& a, const Literal& b) {
  return a.negated == b.negated && Same(a.atom, b.atom);
}
bool Same(const PredicateDecl& a, const PredicateDecl& b);
bool Same(const ActionSchema& a, const ActionSchema& b);
template <class T>
bool Same(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!Same(a[i], b[i])) return false;
  }
  return true;
}
bool Same(const PredicateDecl& a, const PredicateDecl& b) {
  return a.name == b.name && Same(a.params, b.params);
}
bool Same(const ActionSchema& a, const ActionSchema& b) {
  return a.name == b.name && Same(a.params, b.params) && Same(a.precondition, b.precondition) &&
         Same(a.effect, b.effect);
}
bool Same(const Domain& a, const Domain& b) {
  return a.name == b.name && a.requirements == b.requirements && Same(a.types, b.types) &&
         Same(a.constants, b.constants) && Same(a.predicates, b.predicates) &&
         Same(a.actions, b.actions);
}
bool Same(const Problem& a, const Problem& b) {
  return a.name == b.name && a.domain == b.domain && Same(a.objects, b.objects) &&
         Same(a.init, b.init) && Same(a.goal, b.goal);
}

std::string Text(const Literal& l) {
  std::string out = (l.negated ? "-" : "") + l.atom.predicate;
  for (const std::string& a : l.atom.args) out += " " + a;
  return out;
}

// A DNF as "p ?x & -q | r" for compact assertions.
std::string Text(const std::vector<Conjunction>& dnf) {
  std::string out;
  for (std::size_t i = 0; i < dnf.size(); ++i) {
    if (i > 0) out += " | ";
    for (std::size_t j = 0; j < dnf[i].size(); ++j) out += (j > 0 ? " & " : "") + Text(dnf[i][j]);
  }
  return out;
}

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string DomainError(const std::string& text) {
  return ErrorOf([&] { (void)ParseDomain(text, "d.pddl"); });
}

// A domain around `body` (predicates p/1, q/1, r/2, s/0 over typed objects).
std::string WithPredicates(const std::string& body) {
  return "(define (domain t)\n"
         "  (:types thing - object box - thing)\n"
         "  (:constants home - thing)\n"
         "  (:predicates (p ?x - thing) (q ?x - box) (r ?x ?y - thing) (s))\n" +
         body + ")\n";
}

TEST(PddlTest, ReadsTheTextbookBlocksworld) {
  const Domain d = LoadDomain(kPddl / "blocksworld_domain.pddl");
  EXPECT_EQ(d.name, "blocksworld");
  EXPECT_THAT(d.requirements, ElementsAre(":strips", ":typing"));
  ASSERT_EQ(d.types.size(), 1u);
  EXPECT_EQ(d.types[0].name, "block");
  EXPECT_EQ(d.types[0].type, "object");
  ASSERT_EQ(d.predicates.size(), 5u);
  EXPECT_EQ(d.predicates[0].name, "on");
  EXPECT_EQ(d.predicates[0].params[1].type, "block");
  EXPECT_TRUE(d.predicates[3].params.empty());
  ASSERT_EQ(d.actions.size(), 4u);
  const ActionSchema& unstack = d.actions[3];
  EXPECT_EQ(unstack.name, "unstack");
  EXPECT_EQ(unstack.line, 29);
  ASSERT_EQ(unstack.params.size(), 2u);
  EXPECT_EQ(unstack.params[1].name, "?y");
  EXPECT_EQ(unstack.params[1].line, 30);
  EXPECT_EQ(unstack.params[1].column, 29);
  EXPECT_EQ(Text(unstack.precondition), "on ?x ?y & clear ?x & handempty");
  EXPECT_EQ(Text({unstack.effect}), "holding ?x & clear ?y & -clear ?x & -handempty & -on ?x ?y");
  EXPECT_EQ(Text(d.actions[1].precondition), "holding ?x");  // a bare atom, no 'and'
}

TEST(PddlTest, ReadsAProblemAgainstItsDomain) {
  const Domain d = LoadDomain(kPddl / "blocksworld_domain.pddl");
  const Problem p = LoadProblem(kPddl / "blocksworld_sussman.pddl", d);
  EXPECT_EQ(p.name, "sussman");
  EXPECT_EQ(p.domain, "blocksworld");
  ASSERT_EQ(p.objects.size(), 3u);
  EXPECT_EQ(p.objects[2].name, "c");
  EXPECT_EQ(p.objects[2].type, "block");
  ASSERT_EQ(p.init.size(), 6u);
  EXPECT_EQ(p.init[1].predicate, "on");
  EXPECT_THAT(p.init[1].args, ElementsAre("c", "a"));
  EXPECT_EQ(Text(p.goal), "on a b & on b c");
}

TEST(PddlTest, NamesAreCaseInsensitive) {
  const Domain d = LoadDomain(kPddl / "blocksworld_domain.pddl");
  const Problem p = LoadProblem(kPddl / "blocksworld_reverse4.pddl", d);
  EXPECT_EQ(p.domain, "blocksworld");
  EXPECT_EQ(p.objects[0].name, "a");
  EXPECT_EQ(p.init[0].predicate, "clear");
  const Domain upper = ParseDomain(
      "(DEFINE (DOMAIN X) (:PREDICATES (P ?A)) (:ACTION GO :PARAMETERS"
      " (?A) :PRECONDITION (NOT (P ?A)) :EFFECT (P ?A)))",
      "u.pddl");
  EXPECT_EQ(upper.name, "x");
  EXPECT_EQ(upper.actions[0].name, "go");
  EXPECT_EQ(Text(upper.actions[0].precondition), "-p ?a");
}

TEST(PddlTest, TypesFormAHierarchyDeclaredInAnyOrder) {
  const Domain d = ParseDomain(
      "(define (domain t) (:types cup - vessel vessel tray - object glass - vessel)"
      " (:predicates (in ?v - vessel)) (:constants c1 - cup g1 - glass))",
      "t.pddl");
  ASSERT_EQ(d.types.size(), 4u);
  EXPECT_EQ(d.types[0].name, "cup");
  EXPECT_EQ(d.types[0].type, "vessel");
  EXPECT_EQ(d.types[1].type, "object");
  EXPECT_EQ(d.types[3].name, "glass");
  EXPECT_EQ(d.constants[1].type, "glass");
  EXPECT_THAT(DomainError("(define (domain t) (:types a - b b - a))"),
              HasSubstr("type 'a' is its own ancestor"));
  EXPECT_THAT(DomainError("(define (domain t) (:types a - b))"),
              StartsWith("d.pddl:1: column 28: undeclared type 'b' (parent of 'a')"));
  EXPECT_THAT(DomainError("(define (domain t) (:types a (either b c)))"),
              HasSubstr("expected a type name, found '(either b c)'"));
  EXPECT_THAT(DomainError("(define (domain t) (:types a - (either b c)))"),
              HasSubstr("unsupported construct 'either'"));
}

TEST(PddlTest, TypeHierarchyAnswersSubtypeQuestions) {
  const Domain d = LoadDomain(kPddl / "rooms_domain.pddl");
  const TypeHierarchy types(d);
  EXPECT_TRUE(types.IsA("room", "place"));
  EXPECT_TRUE(types.IsA("room", "object"));
  EXPECT_TRUE(types.IsA("place", "place"));
  EXPECT_FALSE(types.IsA("place", "room"));
  EXPECT_FALSE(types.IsA("room", "corridor"));
  EXPECT_TRUE(types.Declared("object"));
  EXPECT_TRUE(types.Declared("corridor"));
  EXPECT_FALSE(types.Declared("kitchen"));
  Domain cyclic;  // only code can make one; the reader refuses it
  cyclic.types = {TypedName{.name = "a", .type = "b"}, TypedName{.name = "b", .type = "a"}};
  EXPECT_FALSE(TypeHierarchy(cyclic).IsA("a", "object"));
  EXPECT_TRUE(TypeHierarchy(cyclic).IsA("a", "b"));
}

TEST(PddlTest, PreconditionsAreNormalisedToDisjunctiveNormalForm) {
  const Domain d = ParseDomain(
      WithPredicates("  (:action a :parameters (?x - box ?y - thing)\n"
                     "    :precondition (and (p ?x) (or (q ?x) (not (r ?x ?y)))\n"
                     "                       (not (or (s) (= ?x ?y))) (imply (p ?y) (q ?x)))\n"
                     "    :effect (s))\n"),
      "d.pddl");
  EXPECT_EQ(Text(d.actions[0].precondition),
            "p ?x & q ?x & -s & -= ?x ?y & -p ?y | "
            "p ?x & q ?x & -s & -= ?x ?y | "
            "p ?x & -r ?x ?y & -s & -= ?x ?y & -p ?y | "
            "p ?x & -r ?x ?y & -s & -= ?x ?y & q ?x");
  // not over and is a disjunction; a double negation cancels; repeated literals are kept once.
  const Domain e =
      ParseDomain(WithPredicates("  (:action a :parameters (?x - thing)\n"
                                 "    :precondition (not (and (p ?x) (not (not (s))) (p ?x)))\n"
                                 "    :effect (and (s) (s) (not (p ?x))))\n"),
                  "d.pddl");
  EXPECT_EQ(Text(e.actions[0].precondition), "-p ?x | -s");
  EXPECT_EQ(Text({e.actions[0].effect}), "s & -p ?x");
}

// A random formula over the propositions p0..p4 with and, or, not, imply, nested up to
// `depth`.
std::string RandomFormula(std::mt19937* rng, int depth) {
  const int kind = depth == 0 ? 0 : std::uniform_int_distribution<int>(0, 4)(*rng);
  if (kind == 0) return "(p" + std::to_string(std::uniform_int_distribution<int>(0, 4)(*rng)) + ")";
  if (kind == 1) return "(not " + RandomFormula(rng, depth - 1) + ")";
  if (kind == 2)
    return "(imply " + RandomFormula(rng, depth - 1) + " " + RandomFormula(rng, depth - 1) + ")";
  std::string out = kind == 3 ? "(and" : "(or";
  const int n = std::uniform_int_distribution<int>(0, 3)(*rng);
  for (int i = 0; i < n; ++i) out += " " + RandomFormula(rng, depth - 1);
  return out + ")";
}

// The formula's truth under `value` (bit i: p_i), read straight from the text.
bool Evaluate(const SExpr& f, unsigned value) {
  const std::string& op = f.items[0].atom;
  if (op == "not") return !Evaluate(f.items[1], value);
  if (op == "imply") return !Evaluate(f.items[1], value) || Evaluate(f.items[2], value);
  if (op == "and" || op == "or") {
    bool all = true, any = false;
    for (std::size_t i = 1; i < f.items.size(); ++i) {
      const bool v = Evaluate(f.items[i], value);
      all = all && v;
      any = any || v;
    }
    return op == "and" ? all : any;
  }
  return (value >> (op[1] - '0')) & 1u;
}

bool Evaluate(const std::vector<Conjunction>& dnf, unsigned value) {
  return std::any_of(dnf.begin(), dnf.end(), [&](const Conjunction& c) {
    return std::all_of(c.begin(), c.end(), [&](const Literal& l) {
      return (((value >> (l.atom.predicate[1] - '0')) & 1u) != 0) != l.negated;
    });
  });
}

TEST(PddlTest, NormalFormIsEquivalentToTheFormulaOnRandomFormulas) {
  std::mt19937 rng(16);
  int tautologies = 0, contradictions = 0, contingent = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::string formula = RandomFormula(&rng, 4);
    const Domain d = ParseDomain(
        "(define (domain r) (:predicates (p0) (p1) (p2) (p3) (p4))"
        " (:action a :parameters () :precondition " +
            formula + " :effect ()))",
        "r.pddl");
    const std::vector<Conjunction>& dnf = d.actions[0].precondition;
    const SExpr text = ReadSExprs(formula, "f")[0];
    int true_count = 0;
    for (unsigned value = 0; value < 32; ++value) {
      const bool expected = Evaluate(text, value);
      ASSERT_EQ(Evaluate(dnf, value), expected) << formula << " under " << value;
      true_count += expected;
    }
    tautologies += true_count == 32;
    contradictions += true_count == 0;
    contingent += true_count > 0 && true_count < 32;
    // And the normal form survives writing.
    ASSERT_TRUE(Same(ParseDomain(WriteDomain(d), "w.pddl"), d)) << formula;
  }
  // The property was exercised on all three kinds of formula.
  EXPECT_GT(tautologies, 10);
  EXPECT_GT(contradictions, 5);
  EXPECT_GT(contingent, 100);
}

TEST(PddlTest, EmptyAndTrivialFormulas) {
  const Domain d = ParseDomain(
      WithPredicates("  (:action none :parameters ())\n"
                     "  (:action empty :parameters () :precondition () :effect ())\n"
                     "  (:action never :parameters () :precondition (or) :effect (and))\n"),
      "d.pddl");
  ASSERT_EQ(d.actions.size(), 3u);
  EXPECT_EQ(d.actions[0].precondition.size(), 1u);  // {{}}: always applicable
  EXPECT_TRUE(d.actions[0].precondition[0].empty());
  EXPECT_TRUE(d.actions[0].effect.empty());
  EXPECT_EQ(d.actions[1].precondition.size(), 1u);
  EXPECT_TRUE(d.actions[2].precondition.empty());  // an empty disjunction is false
}

TEST(PddlTest, ConditionsAcceptVariablesOfAWiderTypeEffectsDoNot) {
  // ?t is a thing, q takes a box (a kind of thing): (q ?t) is false for things that are not
  // boxes, which a precondition may test, but an effect could make an ill-typed atom true.
  EXPECT_NO_THROW(ParseDomain(WithPredicates("  (:action a :parameters (?t - thing)"
                                             " :precondition (q ?t) :effect (s))\n"),
                              "d.pddl"));
  EXPECT_THAT(DomainError(WithPredicates("  (:action a :parameters (?t - thing)"
                                         " :precondition (s) :effect (q ?t))\n")),
              HasSubstr("argument 1 of 'q' must be of type 'box', but '?t' is of type 'thing'"));
  EXPECT_THAT(DomainError(WithPredicates("  (:action a :parameters ()"
                                         " :precondition (q home) :effect (s))\n")),
              HasSubstr("argument 1 of 'q' must be of type 'box', but 'home' is of type 'thing'"));
}

TEST(PddlTest, ConstantsAreObjectsOfEveryProblem) {
  const Domain d = LoadDomain(kPddl / "rooms_domain.pddl");
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].name, "hall");
  EXPECT_EQ(d.constants[0].type, "corridor");
  const Problem p = LoadProblem(kPddl / "rooms_tour.pddl", d);
  EXPECT_EQ(p.init[0].predicate, "at");
  EXPECT_THAT(p.init[0].args, ElementsAre("hall"));
  EXPECT_EQ(Text(p.goal), "visited attic & at hall | visited attic & at kitchen & lit kitchen");
  // Repeating a constant among the objects with its own type is accepted, with another not.
  EXPECT_NO_THROW(
      ParseProblem("(define (problem x) (:domain rooms) (:objects hall - corridor)"
                   " (:goal (at hall)))",
                   "p.pddl", d));
  EXPECT_THAT(ErrorOf([&] {
                (void)ParseProblem(
                    "(define (problem x) (:domain rooms) (:objects hall - room)"
                    " (:goal (at hall)))",
                    "p.pddl", d);
              }),
              HasSubstr("p.pddl:1: column 47: object 'hall' is a constant of the domain of type"
                        " 'corridor', not 'room'"));
}

TEST(PddlTest, EveryShippedFileSurvivesARoundTrip) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> sets = {
      {"blocksworld_domain.pddl",
       {"blocksworld_sussman.pddl", "blocksworld_reverse4.pddl", "blocksworld_either_tower.pddl"}},
      {"rooms_domain.pddl", {"rooms_tour.pddl"}}};
  for (const auto& [domain_file, problems] : sets) {
    SCOPED_TRACE(domain_file);
    const Domain d = LoadDomain(kPddl / domain_file);
    const std::string text = WriteDomain(d);
    const Domain again = ParseDomain(text, "written.pddl");
    EXPECT_TRUE(Same(d, again)) << text;
    EXPECT_EQ(WriteDomain(again), text);
    for (const std::string& problem_file : problems) {
      SCOPED_TRACE(problem_file);
      const Problem p = LoadProblem(kPddl / problem_file, d);
      const std::string ptext = WriteProblem(p);
      const Problem pagain = ParseProblem(ptext, "written.pddl", again);
      EXPECT_TRUE(Same(p, pagain)) << ptext;
      EXPECT_EQ(WriteProblem(pagain), ptext);
    }
  }
}

TEST(PddlTest, RoundTripKeepsDisjunctionsFalsehoodAndMixedTypedLists) {
  const Domain d = ParseDomain(
      WithPredicates("  (:action a :parameters (?u ?x - box ?y - thing ?z)\n"
                     "    :precondition (or (and (p ?x) (not (= ?x ?y))) (s) (r ?u ?z))\n"
                     "    :effect (and (not (s)) (r ?x ?y)))\n"
                     "  (:action never :parameters () :precondition (or) :effect ())\n"),
      "d.pddl");
  EXPECT_EQ(d.actions[0].params[0].type, "box");
  EXPECT_EQ(d.actions[0].params[3].type, "object");
  const std::string text = WriteDomain(d);
  EXPECT_THAT(text, HasSubstr(":parameters (?u ?x - box ?y - thing ?z)"));
  EXPECT_THAT(text, HasSubstr(":precondition (or)"));
  EXPECT_TRUE(Same(ParseDomain(text, "w.pddl"), d)) << text;

  // Objects typed `object` before typed ones need their type written out.
  Domain code;
  code.name = "made";
  code.types = {TypedName{.name = "block"}};
  code.constants = {TypedName{.name = "u"}, TypedName{.name = "v", .type = "block"}};
  const std::string made = WriteDomain(code);
  EXPECT_THAT(made, HasSubstr("(:constants u - object v - block)"));
  EXPECT_TRUE(Same(ParseDomain(made, "w.pddl"), code)) << made;
  // An action made in code is always applicable until given a precondition.
  code.predicates = {PredicateDecl{.name = "ready"}};
  code.actions.emplace_back().name = "go";
  EXPECT_EQ(code.actions[0].precondition.size(), 1u);
  EXPECT_TRUE(Same(ParseDomain(WriteDomain(code), "w.pddl"), code)) << WriteDomain(code);
}

struct BadCase {
  std::string file;
  std::string domain;  // for a problem: the domain file under tests/data/pddl; "plan" for a plan
  std::string expected;
};

// tests/data/bad/pddl/: every case's whole message, with line and column.
TEST(PddlTest, BadFilesGiveTheirLineColumnAndCause) {
  const std::vector<BadCase> cases = {
      {"unclosed_action.pddl", "",
       ":2: column 1: '(' opened here is never closed (the file ends at line 9); perhaps the '(' "
       "at line 7, column 19 lacks its ')': line 8 starts left of it"},
      {"unexpected_close.pddl", "", ":4: column 43: unexpected ')': it closes nothing"},
      {"unknown_requirement.pddl", "",
       ":2: column 34: unsupported requirement ':conditional-effects' (supported: :strips "
       ":typing :negative-preconditions :equality :disjunctive-preconditions)"},
      {"forall_precondition.pddl", "",
       ":6: column 20: unsupported construct 'forall': ctamp reads STRIPS with typing, negative "
       "preconditions, equality and disjunctive preconditions (docs/formats/pddl.md)"},
      {"when_effect.pddl", "",
       ":6: column 38: unsupported construct 'when' in an effect: effects are conjunctions of "
       "literals (docs/formats/pddl.md)"},
      {"functions_section.pddl", "",
       ":4: column 4: unsupported construct ':functions': ctamp reads STRIPS with typing, "
       "negative preconditions, equality and disjunctive preconditions (docs/formats/pddl.md)"},
      {"undeclared_type.pddl", "", ":4: column 31: undeclared type 'blok' of '?y'"},
      {"undeclared_predicate.pddl", "", ":5: column 36: undeclared predicate 'ontable'"},
      {"wrong_arity.pddl", "",
       ":6: column 14: predicate 'on' takes 2 argument(s) (declared at line 2), given 1"},
      {"unbound_variable.pddl", "", ":6: column 20: unbound variable '?y' in action 'stack'"},
      {"undeclared_object.pddl", "blocksworld_domain.pddl",
       ":6: column 30: undeclared object 'd' in the goal"},
      {"wrong_argument_type.pddl", "rooms_domain.pddl",
       ":5: column 45: argument 1 of 'lit' must be of type 'room', but 'hall' is of type "
       "'corridor'"},
      {"other_domain.pddl", "blocksworld_domain.pddl",
       ":3: column 12: problem for domain 'rooms', but the domain read (" +
           (kPddl / "blocksworld_domain.pddl").string() + ") is 'blocksworld'"},
      {"plan_with_timestamps.txt", "plan",
       ":2: column 1: expected a plan step (action arg...), found '0.000:'"},
      {"plan_nested_step.txt", "plan", ":2: column 11: expected an object name, found '(c)'"},
  };
  for (const BadCase& c : cases) {
    const std::filesystem::path file = kBad / c.file;
    const std::string message = ErrorOf([&] {
      if (c.domain.empty()) {
        (void)LoadDomain(file);
      } else if (c.domain == "plan") {
        (void)LoadPlan(file);
      } else {
        (void)LoadProblem(file, LoadDomain(kPddl / c.domain));
      }
    });
    EXPECT_EQ(message, file.string() + c.expected);
  }
  // Every file of the folder is a case above.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kBad)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, static_cast<int>(cases.size()));
}

TEST(PddlTest, DomainErrorsNameTheConstruct) {
  EXPECT_EQ(DomainError(""), "d.pddl:1: column 1: no (define (domain NAME) ...) in the file");
  EXPECT_EQ(DomainError("(define (problem p))"),
            "d.pddl:1: column 9: expected (domain NAME) after 'define', found '(problem p)'");
  EXPECT_EQ(DomainError("(define (domain d))\n(extra)"),
            "d.pddl:2: column 1: text after the end of (define ...)");
  EXPECT_EQ(DomainError("(define (domain d) (:predicates (p)) (:predicates (q)))"),
            "d.pddl:1: column 38: section ':predicates' given twice");
  EXPECT_THAT(DomainError("(define (domain d) (:predicates (p) (p ?x)))"),
              HasSubstr("column 38: predicate 'p' declared twice (first at line 1)"));
  EXPECT_THAT(DomainError("(define (domain d) (:predicates (not ?x)))"),
              HasSubstr("column 34: 'not' is a reserved word, not a predicate name"));
  EXPECT_THAT(DomainError("(define (domain d) (:derived (p) (q)))"),
              HasSubstr("column 21: unsupported construct ':derived'"));
  EXPECT_THAT(DomainError("(define (domain d) (:action a :parameters () :duration 3))"),
              HasSubstr("unsupported construct ':duration' in an action"));
  EXPECT_THAT(DomainError("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x ?x)"
                          " :effect (p ?x)))"),
              HasSubstr("column 68: parameter '?x' given twice"));
  EXPECT_THAT(DomainError(WithPredicates("  (:action a :parameters (?x) :precondition (exists (?y)"
                                         " (p ?y)) :effect (s))\n")),
              HasSubstr("unsupported construct 'exists'"));
  EXPECT_THAT(
      DomainError(WithPredicates("  (:action a :parameters () :effect (increase (c) 1))\n")),
      HasSubstr("unsupported construct 'increase' in an effect"));
  EXPECT_THAT(DomainError(WithPredicates("  (:action a :parameters () :effect (or (s) (s)))\n")),
              HasSubstr("'or' cannot be an effect"));
  EXPECT_THAT(DomainError(WithPredicates("  (:action a :parameters (?x) :effect (= ?x ?x))\n")),
              HasSubstr("equality '=' can only be tested, in a precondition or goal"));
  EXPECT_THAT(DomainError(WithPredicates("  (:action a :parameters (?x) :precondition (= ?x)"
                                         " :effect (s))\n")),
              HasSubstr("'=' takes 2 arguments, given 1"));
  EXPECT_THAT(DomainError(WithPredicates("  (:action a :parameters (?x) :precondition (p nowhere)"
                                         " :effect (s))\n")),
              HasSubstr("undeclared object 'nowhere' in action 'a'"));
  EXPECT_THAT(DomainError("(define (domain d) (:predicates (p x)))"),
              HasSubstr("column 36: expected a variable ?name, found 'x'"));
  EXPECT_THAT(
      DomainError("(define (domain d) (:constants 1a))"),
      HasSubstr("'1a' is not a valid constant (a letter, then letters, digits, '-' or '_')"));
  EXPECT_THAT(DomainError("(define (domain d) (:constants a - ))"),
              HasSubstr("column 34: '-' with no type after it"));
}

TEST(PddlTest, HugeNormalFormsAreRejected) {
  // 13 binary disjunctions of distinct atoms in a conjunction: 8192 disjuncts, over the limit.
  std::string body = "  (:constants";
  for (int i = 0; i < 13; ++i) body += " c" + std::to_string(i) + " d" + std::to_string(i);
  body += ")\n  (:predicates (p ?x))\n  (:action a :parameters () :precondition (and";
  for (int i = 0; i < 13; ++i) {
    body += " (or (p c" + std::to_string(i) + ") (p d" + std::to_string(i) + "))";
  }
  body += ") :effect ()))";
  EXPECT_THAT(DomainError("(define (domain d)\n" + body),
              HasSubstr("this formula has more than 4096 disjuncts in disjunctive normal form"));
}

TEST(PddlTest, ProblemErrorsNameTheConstruct) {
  const Domain d = LoadDomain(kPddl / "blocksworld_domain.pddl");
  auto error = [&](const std::string& text) {
    return ErrorOf([&] { (void)ParseProblem(text, "p.pddl", d); });
  };
  EXPECT_EQ(error("(define (problem p) (:objects a - block) (:goal (clear a)))"),
            "p.pddl:1: column 1: the problem names no (:domain NAME)");
  EXPECT_EQ(error("(define (problem p) (:domain blocksworld) (:objects a - block))"),
            "p.pddl:1: column 1: the problem has no (:goal ...)");
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a - cube) (:goal (s)))"),
              HasSubstr("column 53: undeclared type 'cube' of 'a'"));
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a - block)"
                    " (:init (not (clear a))) (:goal (clear a)))"),
              HasSubstr("'not' in :init: list the true atoms only"));
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a - block)"
                    " (:init (clear ?x)) (:goal (clear a)))"),
              HasSubstr("unbound variable '?x' in :init"));
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a - block)"
                    " (:init (= (cost) 1)) (:goal (clear a)))"),
              HasSubstr("unsupported construct '=' in :init (numeric fluents)"));
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a - block)"
                    " (:goal (clear a)) (:metric minimize (total-cost)))"),
              HasSubstr("unsupported construct ':metric'"));
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a a - block)"
                    " (:goal (clear a)))"),
              HasSubstr("column 55: 'a' declared twice"));
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a - block)"
                    " (:goal (forall (?x - block) (clear ?x))))"),
              HasSubstr("unsupported construct 'forall'"));
  EXPECT_THAT(error("(define (problem p) (:domain blocksworld) (:objects a - block)"
                    " (:goal (clear ?x)))"),
              HasSubstr("unbound variable '?x' in the goal"));
}

TEST(PddlTest, InitRepeatsAreKeptOnceAndGoalsNormalised) {
  const Domain d = LoadDomain(kPddl / "blocksworld_domain.pddl");
  const Problem p = ParseProblem(
      "(define (problem p) (:domain blocksworld) (:objects a b - block)"
      " (:init (clear a) (CLEAR A) (handempty))"
      " (:goal (not (and (clear a) (or (on a b) (handempty))))))",
      "p.pddl", d);
  EXPECT_EQ(p.init.size(), 2u);
  EXPECT_EQ(Text(p.goal), "-clear a | -on a b & -handempty");
  const Problem e = LoadProblem(kPddl / "blocksworld_either_tower.pddl", d);
  EXPECT_EQ(Text(e.goal), "on a b & ontable b | on b a & -ontable b");
}

TEST(PddlTest, LoadingAMissingFileIsAnInputError) {
  EXPECT_THAT(ErrorOf([] { (void)LoadDomain(kPddl / "no_such.pddl"); }),
              HasSubstr("cannot open the PDDL domain file: no such file"));
  EXPECT_THAT(ErrorOf([] { (void)LoadPlan(kPddl); }), HasSubstr("is a directory, not a plan file"));
}

TEST(PddlTest, ReadsFastDownwardPlans) {
  const std::vector<PlanStep> plan = ParsePlan(
      "(unstack c a)\n(PUT-DOWN C)\n\n(pick-up b) ; a comment\n(stack b c)\n(noop)\n"
      "; cost = 5 (unit cost)\n",
      "sas_plan");
  ASSERT_EQ(plan.size(), 5u);
  EXPECT_EQ(plan[0].name, "unstack");
  EXPECT_THAT(plan[0].args, ElementsAre("c", "a"));
  EXPECT_EQ(plan[1].name, "put-down");
  EXPECT_THAT(plan[1].args, ElementsAre("c"));
  EXPECT_EQ(plan[2].line, 4);
  EXPECT_TRUE(plan[4].args.empty());
  EXPECT_TRUE(ParsePlan("; cost = 0 (unit cost)\n", "sas_plan").empty());
}

TEST(PddlTest, PlanErrorsGiveLineAndColumn) {
  auto error = [](const std::string& text) {
    return ErrorOf([&] { (void)ParsePlan(text, "sas_plan"); });
  };
  EXPECT_EQ(error("(a b) (c d)\n"),
            "sas_plan:1: column 7: a second plan step on this line: one step per line");
  EXPECT_EQ(error("(a b\n c)\n"), "sas_plan:2: column 2: a plan step must be on one line");
  EXPECT_EQ(error("(a)\n()\n"), "sas_plan:2: column 1: empty plan step '()'");
  EXPECT_EQ(error("(a)\n(b ?x)\n"), "sas_plan:2: column 4: expected an object name, found '?x'");
  EXPECT_EQ(error("(a\n"),
            "sas_plan:1: column 1: '(' opened here is never closed (the file ends at line 2)");
}

TEST(PddlTest, PlanTextIsThePlanFileForm) {
  GroundAction a;
  a.name = "pick";
  a.args = {"left_hand", "top", "oz1", "cup1"};
  EXPECT_EQ(PlanText(a), "(pick left_hand top oz1 cup1)");
  const std::vector<PlanStep> back = ParsePlan(PlanText(a), "p");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "pick");
  EXPECT_EQ(back[0].args, a.args);
  a.args.clear();
  EXPECT_EQ(PlanText(a), "(pick)");
}

}  // namespace
}  // namespace ctamp::pddl
