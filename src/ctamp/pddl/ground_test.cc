#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "ctamp/pddl/pddl.h"

namespace ctamp::pddl {
namespace {

using ::testing::ElementsAre;

const std::filesystem::path kPddl = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "pddl";

using State = std::vector<int>;  // the true atoms, sorted

bool Has(const State& s, int atom) { return std::binary_search(s.begin(), s.end(), atom); }

bool Applicable(const GroundAction& a, const State& s) {
  return std::all_of(a.pre.begin(), a.pre.end(), [&](int x) { return Has(s, x); }) &&
         std::none_of(a.pre_neg.begin(), a.pre_neg.end(), [&](int x) { return Has(s, x); });
}

State Apply(const GroundAction& a, const State& s) {
  State next;
  for (int x : s) {
    if (!std::binary_search(a.del.begin(), a.del.end(), x)) next.push_back(x);
  }
  next.insert(next.end(), a.add.begin(), a.add.end());
  std::sort(next.begin(), next.end());
  next.erase(std::unique(next.begin(), next.end()), next.end());
  return next;
}

bool Satisfies(const GroundTask& task, const State& s) {
  return std::any_of(task.goal.begin(), task.goal.end(), [&](const GroundGoal& g) {
    return std::all_of(g.pos.begin(), g.pos.end(), [&](int x) { return Has(s, x); }) &&
           std::none_of(g.neg.begin(), g.neg.end(), [&](int x) { return Has(s, x); });
  });
}

// Breadth-first search over the ground task: the length of a shortest plan, -1 when none.
// An independent check of the grounding's semantics (and of the task planner's optimum).
int ShortestPlanLength(const GroundTask& task) {
  std::map<State, int> depth = {{task.init, 0}};
  std::deque<State> queue = {task.init};
  while (!queue.empty()) {
    const State s = queue.front();
    queue.pop_front();
    if (Satisfies(task, s)) return depth[s];
    for (const GroundAction& a : task.actions) {
      if (!Applicable(a, s)) continue;
      State next = Apply(a, s);
      if (depth.emplace(next, depth[s] + 1).second) queue.push_back(std::move(next));
    }
  }
  return -1;
}

const GroundAction* Find(const GroundTask& task, const std::string& plan_text) {
  for (const GroundAction& a : task.actions) {
    if (PlanText(a) == plan_text) return &a;
  }
  return nullptr;
}

std::vector<std::string> Atoms(const GroundTask& task, const std::vector<int>& indices) {
  std::vector<std::string> out;
  for (int i : indices) out.push_back(task.atoms[i]);
  return out;
}

GroundTask GroundFiles(const std::string& domain, const std::string& problem,
                       GroundSummary* summary = nullptr) {
  const Domain d = LoadDomain(kPddl / domain);
  return Ground(d, LoadProblem(kPddl / problem, d), summary);
}

GroundTask GroundText(const std::string& domain, const std::string& problem,
                      GroundSummary* summary = nullptr) {
  const Domain d = ParseDomain(domain, "d.pddl");
  return Ground(d, ParseProblem(problem, "p.pddl", d), summary);
}

TEST(GroundTest, SussmanAnomalyGroundsEveryBindingAndNeedsSixSteps) {
  GroundSummary summary;
  const GroundTask task =
      GroundFiles("blocksworld_domain.pddl", "blocksworld_sussman.pddl", &summary);
  // pick-up and put-down per block, stack and unstack per ordered pair (the textbook domain
  // has no inequality, so 'stack a a' is a ground action too): 2 * 3 + 2 * 9.
  EXPECT_EQ(task.actions.size(), 24u);
  EXPECT_EQ(summary.static_predicates, 0);
  EXPECT_EQ(summary.unreachable_actions, 0);
  EXPECT_EQ(task.atoms.size(), 19u);  // on 9, ontable 3, clear 3, holding 3, handempty
  EXPECT_THAT(Atoms(task, task.init), ElementsAre("(clear b)", "(clear c)", "(handempty)",
                                                  "(on c a)", "(ontable a)", "(ontable b)"));
  ASSERT_EQ(task.goal.size(), 1u);
  EXPECT_THAT(Atoms(task, task.goal[0].pos), ElementsAre("(on a b)", "(on b c)"));
  EXPECT_TRUE(task.goal[0].neg.empty());

  const GroundAction* unstack = Find(task, "(unstack c a)");
  ASSERT_NE(unstack, nullptr);
  EXPECT_THAT(Atoms(task, unstack->pre), ElementsAre("(clear c)", "(handempty)", "(on c a)"));
  EXPECT_THAT(Atoms(task, unstack->add), ElementsAre("(clear a)", "(holding c)"));
  EXPECT_THAT(Atoms(task, unstack->del), ElementsAre("(clear c)", "(handempty)", "(on c a)"));

  State s = task.init;
  for (const char* step : {"(unstack c a)", "(put-down c)", "(pick-up b)", "(stack b c)",
                           "(pick-up a)", "(stack a b)"}) {
    const GroundAction* a = Find(task, step);
    ASSERT_NE(a, nullptr) << step;
    ASSERT_TRUE(Applicable(*a, s)) << step;
    s = Apply(*a, s);
  }
  EXPECT_TRUE(Satisfies(task, s));
  EXPECT_FALSE(Applicable(*Find(task, "(pick-up a)"), task.init));  // c is on a
  EXPECT_EQ(ShortestPlanLength(task), 6);
}

TEST(GroundTest, ActionsAreOrderedBySchemaThenArguments) {
  const GroundTask task = GroundFiles("blocksworld_domain.pddl", "blocksworld_sussman.pddl");
  std::vector<std::string> first;
  for (int i = 0; i < 7; ++i) first.push_back(PlanText(task.actions[i]));
  EXPECT_THAT(first, ElementsAre("(pick-up a)", "(pick-up b)", "(pick-up c)", "(put-down a)",
                                 "(put-down b)", "(put-down c)", "(stack a a)"));
  EXPECT_EQ(PlanText(task.actions.back()), "(unstack c c)");
}

TEST(GroundTest, TowerReversalAndDisjunctiveGoalHaveTheirOptimalLengths) {
  EXPECT_EQ(ShortestPlanLength(GroundFiles("blocksworld_domain.pddl", "blocksworld_reverse4.pddl")),
            8);
  const GroundTask either = GroundFiles("blocksworld_domain.pddl", "blocksworld_either_tower.pddl");
  ASSERT_EQ(either.goal.size(), 2u);
  EXPECT_THAT(Atoms(either, either.goal[0].pos), ElementsAre("(on a b)", "(ontable b)"));
  EXPECT_THAT(Atoms(either, either.goal[1].pos), ElementsAre("(on b a)"));
  EXPECT_THAT(Atoms(either, either.goal[1].neg), ElementsAre("(ontable b)"));
  EXPECT_EQ(ShortestPlanLength(either), 4);
}

TEST(GroundTest, StaticFactsEqualityAndDisjunctsDecideTheRoomsActions) {
  GroundSummary summary;
  const GroundTask task = GroundFiles("rooms_domain.pddl", "rooms_tour.pddl", &summary);
  EXPECT_EQ(summary.static_predicates, 1);  // door
  std::vector<std::string> names;
  for (const GroundAction& a : task.actions) names.push_back(PlanText(a));
  // move: the (= ?to hall) disjunct gives kitchen->hall and study->hall; the (lit ?to) one the
  // moves into rooms (into the hall, (lit hall) can never hold: dropped); equality removes
  // attic->attic. light: one per door into a room, attic's door onto itself included.
  EXPECT_THAT(names,
              ElementsAre("(move hall kitchen)", "(move hall study)", "(move kitchen hall)",
                          "(move study hall)", "(move study attic)", "(move attic study)",
                          "(light hall kitchen)", "(light hall study)", "(light study attic)",
                          "(light attic study)", "(light attic attic)"));
  EXPECT_EQ(summary.unreachable_actions, 2);
  for (const std::string& atom : task.atoms) EXPECT_EQ(atom.find("(door"), std::string::npos);
  EXPECT_EQ(task.atoms.size(), 11u);  // at 4, lit 3, visited 4
  EXPECT_THAT(Atoms(task, Find(task, "(move hall kitchen)")->pre),
              ElementsAre("(at hall)", "(lit kitchen)"));
  EXPECT_THAT(Atoms(task, Find(task, "(move kitchen hall)")->pre), ElementsAre("(at kitchen)"));
  EXPECT_THAT(Atoms(task, Find(task, "(light hall study)")->pre_neg), ElementsAre("(lit study)"));
  ASSERT_EQ(task.goal.size(), 2u);
  EXPECT_THAT(Atoms(task, task.goal[1].pos),
              ElementsAre("(at kitchen)", "(lit kitchen)", "(visited attic)"));
  // light study, go there, light the attic, go there, back through the study to the hall.
  EXPECT_EQ(ShortestPlanLength(task), 6);
}

const char* const kSmallDomain =
    "(define (domain small) (:requirements :negative-preconditions :equality)"
    " (:constants a b c)"
    " (:predicates (p ?x) (q ?x) (done ?x) (never ?x) (flag))"
    " (:action mark :parameters (?x) :precondition (or (= ?x a) (q ?x) (and (q ?x) (flag)))"
    "   :effect (done ?x))"
    " (:action unmarked :parameters (?x) :precondition (and (not (q ?x)) (not (= ?x c)))"
    "   :effect (and (flag) (not (flag)) (not (never ?x))))"
    " (:action impossible :parameters (?x) :precondition (and (flag) (not (flag)))"
    "   :effect (done ?x))"
    " (:action blocked :parameters (?x) :precondition (never ?x) :effect (done ?x)))";

TEST(GroundTest, DuplicatesAndContradictionsAreDropped) {
  GroundSummary summary;
  const GroundTask task = GroundText(
      kSmallDomain, "(define (problem p) (:domain small) (:init (q a) (q b)) (:goal (done c)))",
      &summary);
  EXPECT_EQ(summary.static_predicates, 2);  // p and q; flag and never change
  std::vector<std::string> names;
  for (const GroundAction& a : task.actions) names.push_back(PlanText(a));
  // mark a: the (= ?x a) and (q a) disjuncts give the same ground action, kept once; mark c has
  // no true disjunct. The (flag) disjunct is unreachable here: unmarked needs (not (q ?x)) and
  // ?x != c, which no object meets, so nothing adds flag. impossible contradicts itself;
  // blocked needs (never ?x), which nothing adds.
  EXPECT_THAT(names, ElementsAre("(mark a)", "(mark b)"));
  EXPECT_TRUE(task.actions[0].pre.empty());
  EXPECT_TRUE(task.actions[1].pre.empty());
  EXPECT_EQ(summary.unreachable_actions, 2 + 3);  // mark a/b with (flag); blocked a/b/c
  EXPECT_TRUE(task.goal.empty());  // (done c) can never hold: the goal is unsatisfiable
  EXPECT_EQ(ShortestPlanLength(task), -1);
}

TEST(GroundTest, UnreachableAtomsLeaveTheTaskAndAddsWinOverDeletes) {
  GroundSummary summary;
  const GroundTask task = GroundText(
      kSmallDomain,
      "(define (problem p) (:domain small) (:init (q a))"
      " (:goal (or (done c) (and (done a) (flag) (not (never b))) (and (done a) (not (done a))))))",
      &summary);
  std::vector<std::string> names;
  for (const GroundAction& a : task.actions) names.push_back(PlanText(a));
  // unmarked b: (not (q b)) holds and b != c; it makes the (flag) disjunct of mark a reachable.
  EXPECT_THAT(names, ElementsAre("(mark a)", "(mark a)", "(unmarked b)"));
  EXPECT_TRUE(task.actions[0].pre.empty());
  EXPECT_THAT(Atoms(task, task.actions[1].pre), ElementsAre("(flag)"));
  const GroundAction* unmarked = Find(task, "(unmarked b)");
  // Its effect adds and deletes (flag): deletes come first, so flag holds after it; (never b)
  // is never true, so deleting it is nothing.
  EXPECT_THAT(Atoms(task, unmarked->add), ElementsAre("(flag)"));
  EXPECT_TRUE(unmarked->del.empty());
  EXPECT_THAT(task.atoms, ElementsAre("(done a)", "(flag)"));
  // Goals: (done c) is unreachable, so its disjunct goes; (not (never b)) always holds; the
  // third disjunct contradicts itself.
  ASSERT_EQ(task.goal.size(), 1u);
  EXPECT_THAT(Atoms(task, task.goal[0].pos), ElementsAre("(done a)", "(flag)"));
  EXPECT_TRUE(task.goal[0].neg.empty());
  EXPECT_EQ(ShortestPlanLength(task), 2);  // unmarked b, then mark a
}

TEST(GroundTest, StaticAndEqualityGoalsAreDecidedAtGroundingTime) {
  const char* const domain =
      "(define (domain g) (:constants a b) (:predicates (s ?x) (f ?x))"
      " (:action set :parameters (?x) :precondition (s ?x) :effect (f ?x)))";
  const GroundTask yes = GroundText(
      domain, "(define (problem p) (:domain g) (:init (s a)) (:goal (and (s a) (not (= a b)))))");
  ASSERT_EQ(yes.goal.size(), 1u);  // true: one empty disjunct
  EXPECT_TRUE(yes.goal[0].pos.empty());
  EXPECT_EQ(ShortestPlanLength(yes), 0);
  const GroundTask no = GroundText(
      domain, "(define (problem p) (:domain g) (:init (s a)) (:goal (or (s b) (= a b))))");
  EXPECT_TRUE(no.goal.empty());
  const GroundTask f = GroundText(
      domain, "(define (problem p) (:domain g) (:init (s a) (s b)) (:goal (and (f a) (f b))))");
  EXPECT_EQ(f.actions.size(), 2u);
  EXPECT_EQ(ShortestPlanLength(f), 2);
}

TEST(GroundTest, ActionsWithoutParametersGroundOnce) {
  const GroundTask task = GroundText(
      "(define (domain z) (:constants a) (:predicates (on) (s ?x))"
      " (:action switch :parameters () :precondition (and (not (on)) (s a)) :effect (on))"
      " (:action never :parameters () :precondition (not (s a)) :effect (on)))",
      "(define (problem p) (:domain z) (:init (s a)) (:goal (on)))");
  ASSERT_EQ(task.actions.size(), 1u);  // never: its static precondition is false
  EXPECT_EQ(PlanText(task.actions[0]), "(switch)");
  EXPECT_THAT(Atoms(task, task.actions[0].pre_neg), ElementsAre("(on)"));
  EXPECT_EQ(ShortestPlanLength(task), 1);
}

// A pick-and-place domain in the untyped STRIPS style, where unary static predicates stand for
// types: with every parameter ranging over all 30 objects, the cross product is 30^5 per
// schema; the grounder's work must follow the static facts instead.
std::string GeneratedDomain() {
  return "(define (domain pickplace) (:requirements :strips)\n"
         " (:predicates (arm ?a) (grasp ?g) (orient ?o) (cup ?x) (place ?l) (allows ?g ?o)\n"
         "   (reaches ?a ?l) (empty ?a) (free ?l) (at ?x ?l ?o) (holding ?a ?x ?g ?o))\n"
         " (:action pick :parameters (?a ?g ?o ?x ?l)\n"
         "   :precondition (and (arm ?a) (grasp ?g) (orient ?o) (cup ?x) (place ?l)\n"
         "     (allows ?g ?o) (reaches ?a ?l) (empty ?a) (at ?x ?l ?o))\n"
         "   :effect (and (holding ?a ?x ?g ?o) (not (empty ?a)) (not (at ?x ?l ?o)) (free ?l)))\n"
         " (:action place :parameters (?a ?g ?o ?x ?l)\n"
         "   :precondition (and (arm ?a) (grasp ?g) (orient ?o) (cup ?x) (place ?l)\n"
         "     (allows ?g ?o) (reaches ?a ?l) (holding ?a ?x ?g ?o) (free ?l))\n"
         "   :effect (and (not (holding ?a ?x ?g ?o)) (empty ?a) (at ?x ?l ?o) (not (free "
         "?l)))))\n";
}

// 2 arms, 3 grasps, 6 orientations, 8 cups, 11 places: 30 objects. Grasps allow 7
// (grasp, orientation) pairs; the left arm reaches places 1-6, the right 5-11 (13 pairs); cups
// 1-8 stand on places 1-8 in orientation o1, places 9-11 are free.
std::string GeneratedProblem() {
  std::string objects, init = " (arm left) (arm right)";
  for (const char* g : {"top", "side", "bottom"}) init += std::string(" (grasp ") + g + ")";
  for (int i = 1; i <= 6; ++i) init += " (orient o" + std::to_string(i) + ")";
  init += " (allows top o1) (allows top o2) (allows bottom o1)";
  for (int i = 3; i <= 6; ++i) init += " (allows side o" + std::to_string(i) + ")";
  for (int l = 1; l <= 11; ++l) {
    const std::string place = "l" + std::to_string(l);
    init += " (place " + place + ")";
    if (l <= 6) init += " (reaches left " + place + ")";
    if (l >= 5) init += " (reaches right " + place + ")";
    if (l <= 8) {
      init += " (cup c" + std::to_string(l) + ") (at c" + std::to_string(l) + " " + place + " o1)";
    } else {
      init += " (free " + place + ")";
    }
    objects += " " + place;
  }
  for (int i = 1; i <= 8; ++i) objects += " c" + std::to_string(i);
  for (int i = 1; i <= 6; ++i) objects += " o" + std::to_string(i);
  return "(define (problem thirty) (:domain pickplace)\n (:objects left right top side bottom" +
         objects + ")\n (:init (empty left) (empty right)" + init +
         ")\n (:goal (and (at c1 l11 o1) (at c8 l1 o1))))\n";
}

TEST(GroundTest, ThirtyObjectsGroundByFollowingStaticFactsNotTheCrossProduct) {
  GroundSummary summary;
  const GroundTask task = GroundText(GeneratedDomain(), GeneratedProblem(), &summary);
  EXPECT_EQ(summary.static_predicates, 7);
  // Pick and place each: 13 (arm, place) pairs x 8 cups x the 2 grasps that allow o1 (cups
  // never turn: the 5 other (grasp, orientation) pairs are unreachable).
  EXPECT_EQ(task.actions.size(), 2u * 13 * 8 * 2);
  EXPECT_EQ(summary.unreachable_actions, 2 * 13 * 8 * 5);
  // at: 8 cups x 11 places in o1; holding: 2 arms x 8 cups x 2 grasps; empty 2; free 11.
  EXPECT_EQ(task.atoms.size(), 88u + 32 + 2 + 11);
  // The cross product is 2 x 30^5 = 48.6 million bindings. Bound one parameter at a time, each
  // static literal checked as soon as it can be, a schema visits 30 arms (2 pass), 2 x 30
  // places (13 pass reaches), 13 x 30 grasps (39 pass), 39 x 30 orientations (91 pass
  // allows), 91 x 30 cups (728 pass): 4380.
  EXPECT_EQ(summary.bindings_visited, 2 * (30 + 2 * 30 + 13 * 30 + 39 * 30 + 91 * 30));
  const GroundAction* pick = Find(task, "(pick left top o1 c1 l1)");
  ASSERT_NE(pick, nullptr);
  EXPECT_THAT(Atoms(task, pick->pre), ElementsAre("(at c1 l1 o1)", "(empty left)"));
  EXPECT_EQ(Find(task, "(pick right top o1 c1 l1)"), nullptr);  // the right arm misses l1
  EXPECT_EQ(Find(task, "(pick left side o1 c1 l1)"), nullptr);  // side grasps forbid o1
}

// The state space read straight from the schemas, without grounding: in each state, every
// binding of every schema's parameters to objects of their types, each precondition disjunct
// evaluated on the state (static atoms included) and equality. States are sets of atom texts.
class LiftedSpace {
 public:
  LiftedSpace(const Domain& d, const Problem& p) : d_(d) {
    for (const TypedName& t : d.types) parent_[t.name] = t.type;
    objects_ = d.constants;
    objects_.insert(objects_.end(), p.objects.begin(), p.objects.end());
    for (const Atom& a : p.init) init_.insert(Text(a, {}));
    goal_ = p.goal;
  }

  // Breadth-first: the number of reachable states and the length of a shortest plan (-1: none).
  std::pair<int, int> Explore() const {
    std::map<std::set<std::string>, int> depth = {{init_, 0}};
    std::deque<std::set<std::string>> queue = {init_};
    int shortest = -1;
    while (!queue.empty()) {
      const std::set<std::string> s = queue.front();
      queue.pop_front();
      if (shortest < 0 && Holds(goal_, s, {})) shortest = depth[s];
      for (const ActionSchema& a : d_.actions) {
        std::map<std::string, std::string> binding;
        Bindings(a, 0, &binding, [&] {
          if (!Holds(a.precondition, s, binding)) return;
          std::set<std::string> next = s;
          for (const Literal& l : a.effect) {
            if (l.negated) next.erase(Text(l.atom, binding));
          }
          for (const Literal& l : a.effect) {
            if (!l.negated) next.insert(Text(l.atom, binding));
          }
          if (depth.emplace(next, depth[s] + 1).second) queue.push_back(next);
        });
      }
    }
    return {static_cast<int>(depth.size()), shortest};
  }

 private:
  static std::string Text(const Atom& a, const std::map<std::string, std::string>& binding) {
    std::string out = "(" + a.predicate;
    for (const std::string& x : a.args) out += " " + (binding.count(x) ? binding.at(x) : x);
    return out + ")";
  }

  bool Holds(const std::vector<Conjunction>& dnf, const std::set<std::string>& s,
             const std::map<std::string, std::string>& binding) const {
    return std::any_of(dnf.begin(), dnf.end(), [&](const Conjunction& c) {
      return std::all_of(c.begin(), c.end(), [&](const Literal& l) {
        bool value;
        if (l.atom.predicate == "=") {
          auto arg = [&](const std::string& x) { return binding.count(x) ? binding.at(x) : x; };
          value = arg(l.atom.args[0]) == arg(l.atom.args[1]);
        } else {
          value = s.count(Text(l.atom, binding)) > 0;
        }
        return value != l.negated;
      });
    });
  }

  bool IsA(std::string type, const std::string& ancestor) const {
    while (true) {
      if (type == ancestor) return true;
      if (!parent_.count(type)) return false;
      type = parent_.at(type);
    }
  }

  template <class F>
  void Bindings(const ActionSchema& a, std::size_t i, std::map<std::string, std::string>* binding,
                const F& f) const {
    if (i == a.params.size()) {
      f();
      return;
    }
    for (const TypedName& o : objects_) {
      if (!IsA(o.type, a.params[i].type)) continue;
      (*binding)[a.params[i].name] = o.name;
      Bindings(a, i + 1, binding, f);
    }
  }

  const Domain& d_;
  std::map<std::string, std::string> parent_;
  std::vector<TypedName> objects_;
  std::set<std::string> init_;
  std::vector<Conjunction> goal_;
};

// The number of states reachable in the ground task, and a shortest plan's length.
std::pair<int, int> ExploreGround(const GroundTask& task) {
  std::map<State, int> depth = {{task.init, 0}};
  std::deque<State> queue = {task.init};
  int shortest = -1;
  while (!queue.empty()) {
    const State s = queue.front();
    queue.pop_front();
    if (shortest < 0 && Satisfies(task, s)) shortest = depth[s];
    for (const GroundAction& a : task.actions) {
      if (!Applicable(a, s)) continue;
      State next = Apply(a, s);
      if (depth.emplace(next, depth[s] + 1).second) queue.push_back(std::move(next));
    }
  }
  return {static_cast<int>(depth.size()), shortest};
}

TEST(GroundTest, GroundingKeepsTheStateSpaceOfRandomRoomProblems) {
  const Domain d = LoadDomain(kPddl / "rooms_domain.pddl");
  std::mt19937 rng(7);
  const std::vector<std::string> places = {"hall", "r1", "r2", "r3", "r4"};
  int solvable = 0, unsolvable = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::string init = " (at " + places[std::uniform_int_distribution<int>(0, 4)(rng)] + ")";
    for (const std::string& a : places) {
      for (const std::string& b : places) {
        if (std::bernoulli_distribution(0.35)(rng)) init += " (door " + a + " " + b + ")";
      }
      if (a != "hall" && std::bernoulli_distribution(0.2)(rng)) init += " (lit " + a + ")";
    }
    const std::string room = places[std::uniform_int_distribution<int>(1, 4)(rng)];
    const std::string other = places[std::uniform_int_distribution<int>(1, 4)(rng)];
    const std::string goal = "(or (and (visited " + room + ") (not (lit " + other +
                             "))) (and (at hall) (lit " + room + ") (lit " + other + ")))";
    const Problem p = ParseProblem(
        "(define (problem r) (:domain rooms) (:objects r1 r2 r3 r4 -"
        " room) (:init" +
            init + ") (:goal " + goal + "))",
        "r.pddl", d);
    const std::pair<int, int> lifted = LiftedSpace(d, p).Explore();
    const std::pair<int, int> ground = ExploreGround(Ground(d, p));
    ASSERT_EQ(ground, lifted) << init << " goal " << goal;
    (lifted.second >= 0 ? solvable : unsolvable) += 1;
  }
  EXPECT_GT(solvable, 10);
  EXPECT_GT(unsolvable, 3);
}

}  // namespace
}  // namespace ctamp::pddl
