// The task planner on hand-built STRIPS tasks with a scripted geometric checker: optimal plan
// lengths against breadth-first search, and the loop's bookkeeping (prefix pruning, no-goods,
// outcomes).

#include "ctamp/task/planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "ctamp/common/error.h"

namespace ctamp::task {
namespace {

// A task builder: named atoms and actions.
class TaskBuilder {
 public:
  int Atom(const std::string& name) {
    const auto it = std::find(task_.atoms.begin(), task_.atoms.end(), name);
    if (it != task_.atoms.end()) return static_cast<int>(it - task_.atoms.begin());
    task_.atoms.push_back(name);
    return static_cast<int>(task_.atoms.size()) - 1;
  }
  int Action(const std::string& name, std::vector<std::string> pre, std::vector<std::string> add,
             std::vector<std::string> del, std::vector<std::string> pre_neg = {}) {
    pddl::GroundAction a;
    a.name = name;
    for (const auto& p : pre) a.pre.push_back(Atom(p));
    for (const auto& p : pre_neg) a.pre_neg.push_back(Atom(p));
    for (const auto& p : add) a.add.push_back(Atom(p));
    for (const auto& p : del) a.del.push_back(Atom(p));
    task_.actions.push_back(a);
    return static_cast<int>(task_.actions.size()) - 1;
  }
  void Init(const std::vector<std::string>& atoms) {
    for (const auto& a : atoms) task_.init.push_back(Atom(a));
    std::sort(task_.init.begin(), task_.init.end());
  }
  void Goal(const std::vector<std::string>& pos, const std::vector<std::string>& neg = {}) {
    pddl::GroundGoal g;
    for (const auto& p : pos) g.pos.push_back(Atom(p));
    for (const auto& p : neg) g.neg.push_back(Atom(p));
    task_.goal.push_back(g);
  }
  const pddl::GroundTask& task() const { return task_; }

 private:
  pddl::GroundTask task_;
};

// Plain breadth-first search: the optimal plan length, -1 when none within max_length.
int BfsLength(const pddl::GroundTask& task, int max_length) {
  using S = std::set<int>;
  const auto goal = [&](const S& s) {
    for (const auto& g : task.goal) {
      bool ok = true;
      for (int p : g.pos) ok = ok && s.contains(p);
      for (int p : g.neg) ok = ok && !s.contains(p);
      if (ok) return true;
    }
    return false;
  };
  std::map<S, int> seen;
  std::deque<S> queue;
  const S init(task.init.begin(), task.init.end());
  seen[init] = 0;
  queue.push_back(init);
  while (!queue.empty()) {
    const S s = queue.front();
    queue.pop_front();
    const int d = seen[s];
    if (goal(s)) return d;
    if (d == max_length) continue;
    for (const auto& a : task.actions) {
      bool ok = true;
      for (int p : a.pre) ok = ok && s.contains(p);
      for (int p : a.pre_neg) ok = ok && !s.contains(p);
      if (!ok) continue;
      S next = s;
      for (int p : a.del) next.erase(p);
      for (int p : a.add) next.insert(p);
      if (!seen.contains(next)) {
        seen[next] = d + 1;
        queue.push_back(next);
      }
    }
  }
  return -1;
}

// Does `plan` reach the goal from the initial state? (Every step applicable.)
bool Valid(const pddl::GroundTask& task, const std::vector<int>& plan) {
  std::set<int> s(task.init.begin(), task.init.end());
  for (int i : plan) {
    const auto& a = task.actions[i];
    for (int p : a.pre) {
      if (!s.contains(p)) return false;
    }
    for (int p : a.pre_neg) {
      if (s.contains(p)) return false;
    }
    for (int p : a.del) s.erase(p);
    for (int p : a.add) s.insert(p);
  }
  for (const auto& g : task.goal) {
    bool ok = true;
    for (int p : g.pos) ok = ok && s.contains(p);
    for (int p : g.neg) ok = ok && !s.contains(p);
    if (ok) return true;
  }
  return false;
}

// A random STRIPS task over `atoms` atoms.
pddl::GroundTask RandomTask(std::mt19937& rng, int atoms, int actions) {
  TaskBuilder b;
  for (int i = 0; i < atoms; ++i) b.Atom("p" + std::to_string(i));
  std::uniform_int_distribution<int> atom(0, atoms - 1);
  std::bernoulli_distribution coin(0.5);
  for (int i = 0; i < actions; ++i) {
    std::vector<std::string> pre, add, del, neg;
    const auto name = [&] { return "p" + std::to_string(atom(rng)); };
    pre.push_back(name());
    if (coin(rng)) pre.push_back(name());
    if (coin(rng) && coin(rng)) neg.push_back(name());
    add.push_back(name());
    if (coin(rng)) add.push_back(name());
    if (coin(rng)) del.push_back(name());
    b.Action("a" + std::to_string(i), pre, add, del, neg);
  }
  b.Init({"p0"});
  b.Goal({"p" + std::to_string(atoms - 1), "p" + std::to_string(atoms - 2)});
  return b.task();
}

// Checker scripted by action names: any prefix containing `bad` is inconsistent, a plan is
// solved only when its actions' names, in order, are `feasible`.
class ScriptedChecker : public GeometricChecker {
 public:
  explicit ScriptedChecker(const pddl::GroundTask& task) : task_(task) {}
  std::set<std::string> symbolic;
  std::set<std::string> bad;
  std::vector<std::vector<std::string>> feasible;
  PlanVerdict otherwise = PlanVerdict::kRejected;
  std::atomic<bool>* interrupt_on_plan = nullptr;
  /// Seconds the search of a plan (by its geometric actions' names) needs: with a smaller
  /// limit (> 0) it stops with kOutOfTime.
  std::map<std::vector<std::string>, double> needs;
  std::vector<std::vector<std::string>> prefixes_seen;
  std::vector<std::vector<std::string>> plans_seen;
  std::vector<double> limits_seen;
  int rejected_prefix = 0;  ///< RejectedPrefix of the last plan
  /// Remember every verdict and answer KnownPrefix from that memory.
  bool remember = false;
  std::map<std::vector<std::string>, PrefixVerdict> memory;

  bool IsGeometric(int action) const override {
    return !symbolic.contains(task_.actions[action].name);
  }
  PrefixVerdict CheckPrefix(std::span<const int> prefix, bool* filtered) override {
    *filtered = true;
    prefixes_seen.push_back(Names(prefix));
    PrefixVerdict verdict = PrefixVerdict::kConsistent;
    for (int a : prefix) {
      if (bad.contains(task_.actions[a].name)) verdict = PrefixVerdict::kInconsistent;
    }
    if (remember) memory[Names(prefix)] = verdict;
    return verdict;
  }
  int RejectedPrefix() const override { return rejected_prefix; }
  std::optional<PrefixVerdict> KnownPrefix(std::span<const int> prefix) override {
    const auto it = memory.find(Names(prefix));
    if (it == memory.end()) return std::nullopt;
    return it->second;
  }
  PlanVerdict CheckPlan(std::span<const int> plan, double limit) override {
    plans_seen.push_back(Names(plan));
    // As a search whose initial filtering finds the culprit: the first bad action.
    rejected_prefix = 0;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      if (bad.contains(task_.actions[plan[i]].name)) {
        rejected_prefix = static_cast<int>(i) + 1;
        return PlanVerdict::kRejected;
      }
    }
    limits_seen.push_back(limit);
    if (interrupt_on_plan != nullptr) *interrupt_on_plan = true;
    std::vector<std::string> geometric;
    for (int a : plan) {
      if (IsGeometric(a)) geometric.push_back(task_.actions[a].name);
    }
    if (const auto it = needs.find(geometric);
        it != needs.end() && limit > 0 && limit < it->second) {
      return PlanVerdict::kOutOfTime;
    }
    for (const auto& f : feasible) {
      if (f == geometric) return PlanVerdict::kSolved;
    }
    return otherwise;
  }
  std::vector<std::string> Names(std::span<const int> actions) const {
    std::vector<std::string> names;
    for (int a : actions) names.push_back(task_.actions[a].name);
    return names;
  }

 private:
  const pddl::GroundTask& task_;
};

TEST(PlannerTest, FindsBreadthFirstOptimalLengthsOnRandomTasks) {
  std::mt19937 rng(7);
  int solved = 0;
  int long_plans = 0;
  const std::vector<PlanOptions> variants = {
      {.max_length = 7},
      {.max_length = 7, .partial_order_reduction = false},
      {.max_length = 7, .hmax_pruning = false},
      {.max_length = 7, .dead_end_memory = false},
  };
  for (int t = 0; t < 150; ++t) {
    const pddl::GroundTask task = RandomTask(rng, 7, 9);
    const int optimal = BfsLength(task, 7);
    for (const PlanOptions& options : variants) {
      const PlanResult r = Plan(task, nullptr, options);
      if (optimal < 0) {
        EXPECT_EQ(r.summary.status, PlanStatus::kInfeasible) << "task " << t;
        continue;
      }
      ASSERT_EQ(r.summary.status, PlanStatus::kSolved) << "task " << t;
      EXPECT_EQ(static_cast<int>(r.plan.size()), optimal) << "task " << t;
      EXPECT_TRUE(Valid(task, r.plan)) << "task " << t;
    }
    if (optimal >= 0) ++solved;
    if (optimal >= 3) ++long_plans;
  }
  // The property was exercised: solvable and unsolvable tasks, and plans of some length.
  EXPECT_GT(solved, 20);
  EXPECT_LT(solved, 140);
  EXPECT_GT(long_plans, 5);
}

// A chain s0 -> s1 -> ... -> sn with the goal sn.
pddl::GroundTask Chain(int n) {
  TaskBuilder b;
  for (int i = 0; i < n; ++i) {
    b.Action("step" + std::to_string(i), {"s" + std::to_string(i)}, {"s" + std::to_string(i + 1)},
             {"s" + std::to_string(i)});
  }
  b.Init({"s0"});
  b.Goal({"s" + std::to_string(n)});
  return b.task();
}

TEST(PlannerTest, ProvesThatNoPlanFitsTheBound) {
  const pddl::GroundTask task = Chain(5);
  EXPECT_EQ(InitialHmax(task), 5);
  const PlanResult pruned = Plan(task, nullptr, {.max_length = 4});
  EXPECT_EQ(pruned.summary.status, PlanStatus::kInfeasible);
  EXPECT_EQ(pruned.summary.searched_length, 4);
  EXPECT_EQ(pruned.summary.nodes_expanded, 0);  // h^max alone proves it
  const PlanResult searched = Plan(task, nullptr, {.max_length = 4, .hmax_pruning = false});
  EXPECT_EQ(searched.summary.status, PlanStatus::kInfeasible);
  EXPECT_EQ(searched.summary.layers.size(), 5u);
  EXPECT_GT(searched.summary.nodes_expanded, 0);
  EXPECT_EQ(Plan(task, nullptr, {.max_length = 5}).plan.size(), 5u);
}

TEST(PlannerTest, NeverExtendsAnInconsistentPrefix) {
  // Two ways: bad then finish (2 actions), or good1, good2, good3 (3 actions).
  TaskBuilder b;
  b.Action("bad", {"start"}, {"half"}, {"start"});
  b.Action("finish", {"half"}, {"goal"}, {});
  b.Action("good1", {"start"}, {"g1"}, {});
  b.Action("good2", {"g1"}, {"g2"}, {});
  b.Action("good3", {"g2"}, {"goal"}, {});
  b.Init({"start"});
  b.Goal({"goal"});
  ScriptedChecker checker(b.task());
  checker.bad = {"bad"};
  checker.feasible = {{"good1", "good2", "good3"}};
  const PlanResult r = Plan(b.task(), &checker, {.max_length = 5});
  ASSERT_EQ(r.summary.status, PlanStatus::kSolved);
  EXPECT_EQ(checker.Names(r.plan), (std::vector<std::string>{"good1", "good2", "good3"}));
  EXPECT_GE(r.summary.prefixes_pruned, 1);
  for (const auto& p : checker.prefixes_seen) {
    const auto it = std::find(p.begin(), p.end(), "bad");
    EXPECT_TRUE(it == p.end() || it + 1 == p.end()) << "a prefix extends bad";
  }
  for (const auto& p : checker.plans_seen) {
    EXPECT_EQ(std::find(p.begin(), p.end(), "bad"), p.end()) << "a plan with bad was searched";
  }
}

// `dead` leads to a state where the goal looks one action away (h^max ignores the negative
// precondition of `stuck`) but is not: no candidate below it. `bad`, inconsistent, has three
// candidates below it; `good1`, `good2` is the executable plan.
pddl::GroundTask DeadBadGood() {
  TaskBuilder b;
  b.Action("dead", {"start"}, {"d1", "x"}, {"start"});
  b.Action("stuck", {"d1"}, {"goal"}, {}, {"x"});
  b.Action("bad", {"start"}, {"half"}, {"start"});
  for (const std::string f : {"f1", "f2", "f3"}) b.Action(f, {"half"}, {"goal"}, {"half"});
  b.Action("good1", {"start"}, {"g1"}, {"start"});
  b.Action("good2", {"g1"}, {"goal"}, {"g1"});
  b.Init({"start"});
  b.Goal({"goal"});
  return b.task();
}

TEST(PlannerTest, AdaptivePrefixFilterFiltersOnlyThePrefixesOfCandidates) {
  const pddl::GroundTask task = DeadBadGood();
  using Names = std::vector<std::vector<std::string>>;
  ScriptedChecker adaptive(task);
  adaptive.bad = {"bad"};
  adaptive.feasible = {{"good1", "good2"}};
  const PlanResult r = Plan(task, &adaptive, {.max_length = 2});
  ASSERT_EQ(r.summary.status, PlanStatus::kSolved);
  // Not `dead` (no candidate below it); `bad` once, at its first candidate, whose subtree is
  // then left: (bad, f2) and (bad, f3) are never met.
  EXPECT_EQ(adaptive.prefixes_seen, (Names{{"bad"}, {"good1"}, {"good1", "good2"}}));
  EXPECT_EQ(adaptive.plans_seen, (Names{{"good1", "good2"}}));
  EXPECT_EQ(r.summary.candidates, 2);
  EXPECT_EQ(r.summary.prefixes_pruned, 1);

  ScriptedChecker eager(task);
  eager.bad = {"bad"};
  eager.feasible = {{"good1", "good2"}};
  const PlanResult e = Plan(task, &eager, {.max_length = 2, .adaptive_prefix_filter = false});
  ASSERT_EQ(e.summary.status, PlanStatus::kSolved);
  EXPECT_EQ(eager.prefixes_seen, (Names{{"dead"}, {"bad"}, {"good1"}, {"good1", "good2"}}));
  EXPECT_EQ(e.summary.candidates, 1);
}

TEST(PlannerTest, PrefixFilterBySearchCutsBelowTheCulpritOfARejectedPlan) {
  const pddl::GroundTask task = DeadBadGood();
  using Names = std::vector<std::vector<std::string>>;
  ScriptedChecker checker(task);
  checker.bad = {"bad"};
  checker.feasible = {{"good1", "good2"}};
  const PlanResult r = Plan(task, &checker, {.max_length = 2, .prefix_filter_by_search = true});
  ASSERT_EQ(r.summary.status, PlanStatus::kSolved);
  // No prefix filtered apart from the search: (bad, f1) is refuted by its culprit `bad`, and
  // (bad, f2), (bad, f3) are never met.
  EXPECT_TRUE(checker.prefixes_seen.empty());
  EXPECT_EQ(checker.plans_seen, (Names{{"bad", "f1"}, {"good1", "good2"}}));
  EXPECT_EQ(r.summary.candidates, 2);
  EXPECT_EQ(r.summary.prefixes_pruned, 1);
  EXPECT_EQ(r.summary.plans_rejected, 0);
}

TEST(PlannerTest, EveryPrefixFilteringFindsTheSamePlansOnRandomTasks) {
  // Any plan without a0 or a1 is executable: eager, adaptive and by-search filtering prune
  // only plans with them, so they find the same first plan (or prove the same infeasibility).
  std::mt19937 rng(11);
  const std::vector<PlanOptions> variants = {
      {.max_length = 6, .adaptive_prefix_filter = false},
      {.max_length = 6},
      {.max_length = 6, .prefix_filter_by_search = true},
      {.max_length = 6, .prefix_filter = false},
  };
  int pruned = 0;
  for (int t = 0; t < 60; ++t) {
    const pddl::GroundTask task = RandomTask(rng, 7, 9);
    std::vector<PlanResult> results;
    for (const PlanOptions& options : variants) {
      ScriptedChecker checker(task);
      checker.bad = {"a0", "a1"};
      checker.otherwise = PlanVerdict::kSolved;
      checker.remember = true;
      results.push_back(Plan(task, &checker, options));
    }
    for (std::size_t v = 1; v < results.size(); ++v) {
      EXPECT_EQ(results[v].summary.status, results[0].summary.status) << "task " << t;
      EXPECT_EQ(results[v].plan, results[0].plan) << "task " << t << ", variant " << v;
    }
    pruned += results[1].summary.prefixes_pruned;
  }
  EXPECT_GT(pruned, 0);  // the property was exercised
}

TEST(PlannerTest, AdaptivePrefixFilterCutsAPrefixKnownInconsistentWhenItIsBuilt) {
  // As DeadBadGood, with the executable plan one action longer and a geometric `tick` after
  // the goal, so that the layer of three actions has candidates below `bad` again.
  TaskBuilder b;
  b.Action("bad", {"start"}, {"half"}, {"start"});
  b.Action("f1", {"half"}, {"goal"}, {"half"});
  b.Action("tick", {"goal"}, {"ticked"}, {});
  b.Action("good1", {"start"}, {"g1"}, {"start"});
  b.Action("good2", {"g1"}, {"g2"}, {"g1"});
  b.Action("good3", {"g2"}, {"goal"}, {"g2"});
  b.Init({"start"});
  b.Goal({"goal"});
  ScriptedChecker checker(b.task());
  checker.bad = {"bad"};
  checker.remember = true;
  checker.feasible = {{"good1", "good2", "good3"}};
  const PlanResult r = Plan(b.task(), &checker, {.max_length = 3});
  ASSERT_EQ(r.summary.status, PlanStatus::kSolved);
  // Filtered in the layer of two actions only; in the next one the memory cuts it.
  EXPECT_EQ(std::count(checker.prefixes_seen.begin(), checker.prefixes_seen.end(),
                       std::vector<std::string>{"bad"}),
            1);
  EXPECT_EQ(r.summary.prefixes_pruned, 2);
  for (const auto& p : checker.plans_seen) {
    EXPECT_EQ(std::find(p.begin(), p.end(), "bad"), p.end()) << "a plan with bad was searched";
  }
}

TEST(PlannerTest, RefutedPlanIsANoGoodForEveryExtension) {
  // `a` reaches the goal; `noop` (symbolic) and `b` (geometric) keep it.
  TaskBuilder b;
  b.Action("a", {"start"}, {"goal"}, {"start"});
  b.Action("noop", {"goal"}, {"tick"}, {});
  b.Action("b", {"goal"}, {"tock"}, {});
  b.Init({"start"});
  b.Goal({"goal"});
  ScriptedChecker checker(b.task());
  checker.symbolic = {"noop"};
  const PlanResult r = Plan(b.task(), &checker, {.max_length = 3});
  EXPECT_EQ(r.summary.status, PlanStatus::kInfeasible);
  ASSERT_EQ(checker.plans_seen.size(), 1u);
  EXPECT_EQ(checker.plans_seen[0], std::vector<std::string>{"a"});
  EXPECT_EQ(r.summary.plans_rejected, 1);
  EXPECT_GE(r.summary.plans_known, 2);  // [a, noop] and [a, b] in the next layer
  for (const auto& p : checker.prefixes_seen) {
    EXPECT_NE(p.back(), "noop") << "a prefix ending in a symbolic action was filtered";
    EXPECT_EQ(p.size(), 1u) << "an extension of the refuted plan was filtered";
  }
}

TEST(PlannerTest, CanonicalOrderSkipsPermutationsOfIndependentActions) {
  TaskBuilder b;
  for (const std::string x : {"x", "y", "z", "w"}) b.Action(x, {"start"}, {"got_" + x}, {});
  b.Init({"start"});
  b.Goal({"got_x", "got_y", "got_z", "got_w"});
  ScriptedChecker with(b.task());
  with.otherwise = PlanVerdict::kRejected;
  const PlanResult reduced = Plan(b.task(), &with, {.max_length = 4});
  ScriptedChecker without(b.task());
  const PlanResult full =
      Plan(b.task(), &without, {.max_length = 4, .partial_order_reduction = false});
  EXPECT_EQ(reduced.summary.status, PlanStatus::kInfeasible);
  EXPECT_EQ(full.summary.status, PlanStatus::kInfeasible);
  // One order of the four actions instead of 4! = 24.
  EXPECT_EQ(with.plans_seen.size(), 1u);
  EXPECT_EQ(without.plans_seen.size(), 24u);
  EXPECT_GT(reduced.summary.pruned_order, 0);
  EXPECT_LT(reduced.summary.nodes_expanded, full.summary.nodes_expanded);
}

TEST(PlannerTest, ReportsUndecidedWhenASearchStopsAtALimit) {
  const pddl::GroundTask task = Chain(2);
  ScriptedChecker checker(task);
  checker.otherwise = PlanVerdict::kUndecided;
  const PlanResult r = Plan(task, &checker, {.max_length = 3});
  EXPECT_EQ(r.summary.status, PlanStatus::kUndecided);
  EXPECT_EQ(r.summary.plans_undecided, 1);
}

TEST(PlannerTest, StopsOnTheInterruptFlag) {
  const pddl::GroundTask task = Chain(2);
  ScriptedChecker checker(task);
  std::atomic<bool> flag{false};
  checker.interrupt_on_plan = &flag;
  PlanOptions options{.max_length = 6};
  options.interrupt = &flag;
  const PlanResult r = Plan(task, &checker, options);
  EXPECT_EQ(r.summary.status, PlanStatus::kInterrupted);
  EXPECT_EQ(checker.plans_seen.size(), 1u);
}

// A hard plan of two actions (its search needs 100 s) and an easy one of three: the hard one's
// search is stopped by its budget and deferred, so the easy one is found without waiting.
TEST(PlannerTest, DefersAPlanItsBudgetStopsSoThatTheOthersAreSearched) {
  TaskBuilder b;
  b.Action("hard1", {"start"}, {"h"}, {"start"});
  b.Action("hard2", {"h"}, {"goal"}, {});
  b.Action("easy1", {"start"}, {"e1"}, {"start"});
  b.Action("easy2", {"e1"}, {"e2"}, {});
  b.Action("easy3", {"e2"}, {"goal"}, {});
  b.Init({"start"});
  b.Goal({"goal"});
  ScriptedChecker checker(b.task());
  checker.needs[{"hard1", "hard2"}] = 100;
  checker.feasible = {{"easy1", "easy2", "easy3"}};
  const PlanResult r = Plan(b.task(), &checker, {.max_length = 3, .plan_budget_s = 0.05});
  ASSERT_EQ(r.summary.status, PlanStatus::kSolved);
  EXPECT_EQ(checker.Names(r.plan), (std::vector<std::string>{"easy1", "easy2", "easy3"}));
  EXPECT_EQ(r.summary.plans_deferred, 1 + r.summary.plan_retries);
  // The hard plan never got more than a small budget, nor an unlimited search.
  for (double limit : checker.limits_seen) {
    EXPECT_GT(limit, 0);
    EXPECT_LT(limit, 100);
  }
  // The hard plan is not decided: a plan of 2 actions may still exist.
  EXPECT_EQ(r.summary.searched_length, 1);
}

// A plan through a goal state extends a shorter candidate: nothing below the goal state is
// searched, and the deferred shorter plan, once decided, is the answer.
TEST(PlannerTest, SearchesNothingBelowAGoalState) {
  TaskBuilder b;
  b.Action("reach", {"start"}, {"goal"}, {"start"});
  b.Action("extra", {"goal"}, {"done"}, {});
  b.Init({"start"});
  b.Goal({"goal"});
  ScriptedChecker checker(b.task());
  checker.needs[{"reach"}] = 0.15;
  checker.feasible = {{"reach"}, {"reach", "extra"}};
  const PlanResult r = Plan(b.task(), &checker, {.max_length = 2, .plan_budget_s = 0.05});
  ASSERT_EQ(r.summary.status, PlanStatus::kSolved) << r.summary.message;
  EXPECT_EQ(checker.Names(r.plan), (std::vector<std::string>{"reach"}));
  EXPECT_GT(r.summary.pruned_goal, 0);
  for (const auto& plan : checker.plans_seen) {
    EXPECT_EQ(plan, (std::vector<std::string>{"reach"}));
  }
  // Without a checker the first layer's plan is the answer; nothing is pruned that way.
  const PlanResult symbolic = Plan(b.task(), nullptr, {.max_length = 2});
  EXPECT_EQ(symbolic.plan.size(), 1u);
  EXPECT_EQ(symbolic.summary.pruned_goal, 0);
}

// After the last layer the deferred plans are searched with doubled budgets until decided:
// refuted, the outcome is infeasible (complete), not undecided.
TEST(PlannerTest, RetriesDeferredPlansWithDoubledBudgetsUntilDecided) {
  const pddl::GroundTask task = Chain(2);
  ScriptedChecker checker(task);
  checker.needs[{"step0", "step1"}] = 0.7;
  const PlanResult r = Plan(task, &checker, {.max_length = 2, .plan_budget_s = 0.1});
  EXPECT_EQ(r.summary.status, PlanStatus::kInfeasible) << r.summary.message;
  EXPECT_EQ(r.summary.searched_length, 2);
  EXPECT_EQ(r.summary.plans_searched, 1);
  EXPECT_EQ(r.summary.plans_rejected, 1);
  EXPECT_EQ(r.summary.plans_deferred, 3);
  EXPECT_EQ(r.summary.plan_retries, 3);
  ASSERT_EQ(checker.limits_seen.size(), 4u);
  EXPECT_DOUBLE_EQ(checker.limits_seen[0], 0.1);
  EXPECT_DOUBLE_EQ(checker.limits_seen[1], 0.2);
  EXPECT_DOUBLE_EQ(checker.limits_seen[2], 0.4);
  EXPECT_DOUBLE_EQ(checker.limits_seen[3], 0.8);
}

// plan_time_limit_s caps the budgets: a search it stops is undecided for good, not retried.
TEST(PlannerTest, APlanStoppedByThePlanTimeLimitIsUndecidedNotDeferred) {
  const pddl::GroundTask task = Chain(2);
  ScriptedChecker checker(task);
  checker.needs[{"step0", "step1"}] = 10;
  const PlanResult r =
      Plan(task, &checker, {.max_length = 2, .plan_time_limit_s = 0.3, .plan_budget_s = 0.1});
  EXPECT_EQ(r.summary.status, PlanStatus::kUndecided);
  EXPECT_EQ(r.summary.plans_undecided, 1);
  ASSERT_EQ(checker.limits_seen.size(), 3u);  // 0.1, 0.2, then the cap 0.3
  EXPECT_DOUBLE_EQ(checker.limits_seen[2], 0.3);
}

// A checker that forbids swapping two independent actions: both orders are visited.
class OrderedChecker : public ScriptedChecker {
 public:
  using ScriptedChecker::ScriptedChecker;
  bool Commute(int, int) const override { return false; }
};

TEST(PlannerTest, VisitsBothOrdersOfActionsThatDoNotCommuteGeometrically) {
  TaskBuilder b;
  for (const std::string x : {"x", "y"}) b.Action(x, {"start"}, {"got_" + x}, {});
  b.Init({"start"});
  b.Goal({"got_x", "got_y"});
  ScriptedChecker commuting(b.task());
  EXPECT_EQ(Plan(b.task(), &commuting, {.max_length = 2}).summary.status, PlanStatus::kInfeasible);
  EXPECT_EQ(commuting.plans_seen.size(), 1u);
  OrderedChecker ordered(b.task());
  ordered.feasible = {{"y", "x"}};
  const PlanResult r = Plan(b.task(), &ordered, {.max_length = 2});
  ASSERT_EQ(r.summary.status, PlanStatus::kSolved);
  EXPECT_EQ(ordered.Names(r.plan), (std::vector<std::string>{"y", "x"}));
}

// A checker whose every search takes longer than the loop's whole budget.
class SlowChecker : public ScriptedChecker {
 public:
  using ScriptedChecker::ScriptedChecker;
  PlanVerdict CheckPlan(std::span<const int> plan, double limit) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    return ScriptedChecker::CheckPlan(plan, limit);
  }
};

TEST(PlannerTest, EndsWithTimeoutWhenTheTimeLimitRunsOut) {
  TaskBuilder b;
  for (const std::string x : {"x", "y", "z"}) b.Action(x, {"start"}, {"goal"}, {});
  b.Init({"start"});
  b.Goal({"goal"});
  SlowChecker checker(b.task());
  const PlanResult r = Plan(b.task(), &checker, {.max_length = 2, .time_limit_s = 0.01});
  EXPECT_EQ(r.summary.status, PlanStatus::kTimeout);
  EXPECT_EQ(checker.plans_seen.size(), 1u);
}

// Classical planning without geometry: textbook Blocksworld (tests/data/pddl/) at the optimal
// lengths the files state, and the plan is valid.
TEST(PlannerTest, SolvesBlocksworldWithOptimalLength) {
  const std::filesystem::path dir = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "pddl";
  const pddl::Domain domain = pddl::LoadDomain(dir / "blocksworld_domain.pddl");
  for (const auto& [file, length] :
       std::vector<std::pair<std::string, int>>{{"blocksworld_sussman.pddl", 6},
                                                {"blocksworld_either_tower.pddl", 4},
                                                {"blocksworld_reverse4.pddl", 8}}) {
    const pddl::GroundTask task = pddl::Ground(domain, pddl::LoadProblem(dir / file, domain));
    EXPECT_EQ(BfsLength(task, length), length) << file;
    const PlanResult r = Plan(task, nullptr, {.max_length = 10});
    ASSERT_EQ(r.summary.status, PlanStatus::kSolved) << file;
    EXPECT_EQ(static_cast<int>(r.plan.size()), length) << file;
    EXPECT_TRUE(Valid(task, r.plan)) << file;
    const PlanResult short_bound = Plan(task, nullptr, {.max_length = length - 1});
    EXPECT_EQ(short_bound.summary.status, PlanStatus::kInfeasible) << file;
  }
}

TEST(PlannerTest, ValidateRefusesImpossibleOptions) {
  EXPECT_THROW(PlanOptions{.max_length = -1}.Validate(), InputError);
  EXPECT_THROW(PlanOptions{.time_limit_s = -1}.Validate(), InputError);
  EXPECT_THROW(PlanOptions{.plan_budget_s = -1}.Validate(), InputError);
  PlanOptions eager_by_search;
  eager_by_search.adaptive_prefix_filter = false;
  eager_by_search.prefix_filter_by_search = true;
  EXPECT_THROW(eager_by_search.Validate(), InputError);
  PlanOptions unfiltered_by_search;
  unfiltered_by_search.prefix_filter = false;
  unfiltered_by_search.prefix_filter_by_search = true;
  EXPECT_THROW(unfiltered_by_search.Validate(), InputError);
  EXPECT_NO_THROW(PlanOptions{}.Validate());
}

}  // namespace
}  // namespace ctamp::task
