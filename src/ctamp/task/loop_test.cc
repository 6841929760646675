// The loop end to end on the shipped problems, with the default robot and coarse maps (built
// once per binary, a few seconds).

#include "ctamp/task/loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "ctamp/common/data_dir.h"
#include "ctamp/reasoner/test_tasks.h"
#include "ctamp/task/domain.h"
#include "ctamp/task/goal.h"

namespace ctamp::task {
namespace {

struct Problem {
  Scene scene;
  pddl::GroundTask task;
};

Problem LoadProblem(const std::string& name) {
  const std::filesystem::path file = DataDir() / "problems" / (name + ".yaml");
  Problem p{.scene = LoadScene(file), .task = {}};
  p.task = pddl::Ground(MakeDomain(), MakeProblem(p.scene, LoadGoal(file, p.scene)));
  return p;
}

// The index of the ground action written `text` in plan-file form.
int FindAction(const pddl::GroundTask& task, const std::string& text) {
  for (std::size_t i = 0; i < task.actions.size(); ++i) {
    if (pddl::PlanText(task.actions[i]) == text) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no action " << text;
  return 0;
}

LoopOptions Options(int max_length) {
  LoopOptions options;
  options.plan.max_length = max_length;
  options.plan.time_limit_s = 300;
  options.solve.search.seed = 1;
  return options;
}

TEST(LoopTest, RegraspsWhenTheTrayIsOutOfTheLeftArmsReach) {
  const Problem p = LoadProblem("regrasp_tray");
  const LoopOptions options = Options(4);
  const LoopResult r = RunPlanningLoop(p.task, p.scene, e2e::SharedSetup(), options);
  ASSERT_EQ(r.plan.summary.status, PlanStatus::kSolved) << r.plan.summary.message;
  ASSERT_EQ(r.plan_text.size(), 4u);
  ASSERT_TRUE(r.sequence.has_value());
  ASSERT_TRUE(r.solve.has_value());
  EXPECT_EQ(r.solve->result.summary.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(r.solve->result.steps.size(), r.sequence->actions.size());
  // The last action puts the cup upside down on the tray.
  const Action& last = r.sequence->actions.back();
  EXPECT_EQ(last.kind, ActionKind::kPlace);
  EXPECT_EQ(last.location, "tray");
  EXPECT_EQ(last.orientation, Orientation::kOz2);
  // Shorter symbolic plans do not exist; length-4 candidates were rejected on the way.
  EXPECT_GT(r.plan.summary.prefixes_filtered, 0);
  EXPECT_GT(r.plan.summary.prefixes_pruned, 0);
}

int IndexOf(const std::vector<std::string>& plan, const std::string& step) {
  const auto it = std::find(plan.begin(), plan.end(), step);
  return it == plan.end() ? -1 : static_cast<int>(it - plan.begin());
}

// §III-B's first variant: the left arm puts the cup down on the table and moves away, the
// right arm takes it to the tray. The four-action plans whose last place is the left arm's
// (out of reach) have exhaustive searches of hours: their budgets defer them.
TEST(LoopTest, MovesTheLeftArmAwayBeforeTheRightArmTakesTheCup) {
  const Problem p = LoadProblem("regrasp_upside_down");
  const LoopResult r = RunPlanningLoop(p.task, p.scene, e2e::SharedSetup(), Options(5));
  ASSERT_EQ(r.plan.summary.status, PlanStatus::kSolved) << r.plan.summary.message;
  ASSERT_EQ(r.plan_text.size(), 5u);
  const int away = IndexOf(r.plan_text, "(move_away left_hand)");
  const int pick = IndexOf(r.plan_text, "(pick right_hand bottom oz2 cup1 table)");
  ASSERT_GE(away, 0);
  ASSERT_GE(pick, 0);
  EXPECT_LT(away, pick);
  EXPECT_EQ(r.plan_text.back(), "(place right_hand bottom tray oz2 cup1)");
  EXPECT_GT(r.plan.summary.plans_deferred, 0);
}

// The shelf leaves room for one cup: cup1 is taken out from under it first.
TEST(LoopTest, TakesTheCupOutFromUnderTheShelfBeforeStacking) {
  const Problem p = LoadProblem("tower_shelf");
  const LoopResult r = RunPlanningLoop(p.task, p.scene, e2e::SharedSetup(), Options(4));
  ASSERT_EQ(r.plan.summary.status, PlanStatus::kSolved) << r.plan.summary.message;
  ASSERT_EQ(r.plan_text.size(), 4u);
  EXPECT_TRUE(r.plan_text[0].starts_with("(pick ") &&
              r.plan_text[0].find(" cup1 tray)") != std::string::npos)
      << r.plan_text[0];
  EXPECT_TRUE(r.plan_text.back().starts_with("(stack ") &&
              r.plan_text.back().find(" cup1 oz1 cup2)") != std::string::npos)
      << r.plan_text.back();
  // The plans that stack under the shelf are cut as prefixes (blocked placements); the
  // searches reject others, whose arms are in each other's way.
  EXPECT_GT(r.plan.summary.prefixes_pruned, 0);
  EXPECT_GT(r.plan.summary.plans_rejected, 0);
}

TEST(LoopTest, StacksThreeCupsInTheStackArea) {
  const Problem p = LoadProblem("stack_three");
  const LoopResult r = RunPlanningLoop(p.task, p.scene, e2e::SharedSetup(), Options(6));
  ASSERT_EQ(r.plan.summary.status, PlanStatus::kSolved) << r.plan.summary.message;
  ASSERT_EQ(r.plan_text.size(), 6u);
  EXPECT_TRUE(r.plan_text.back().starts_with("(stack ")) << r.plan_text.back();
  EXPECT_NE(r.plan_text.back().find(" cup2 oz1 cup3)"), std::string::npos) << r.plan_text.back();
  // Adaptive prefix filtering: only prefixes of the candidates met are filtered, at most six
  // each (filtering every prefix as it is built filters 1,308, with 15 candidates).
  EXPECT_GT(r.plan.summary.prefixes_filtered, 0);
  EXPECT_LE(r.plan.summary.prefixes_filtered, 6 * r.plan.summary.candidates);
}

// Five actions, not the six of data/sequences/fill_glass.txt: one arm carries the glass or the
// bottle to the middle of the table (a place), the bottle is poured, and the arm at rest is
// not in the pouring arm's way, so no move_away is needed (docs/planning.md).
TEST(LoopTest, FillsTheGlassAfterBringingGlassAndBottleTogether) {
  const Problem p = LoadProblem("fill_glass");
  const LoopResult r = RunPlanningLoop(p.task, p.scene, e2e::SharedSetup(), Options(6));
  ASSERT_EQ(r.plan.summary.status, PlanStatus::kSolved) << r.plan.summary.message;
  ASSERT_EQ(r.plan_text.size(), 5u);
  EXPECT_TRUE(r.plan_text[1].starts_with("(place ") || r.plan_text[2].starts_with("(place "))
      << r.plan_text[1] << r.plan_text[2];
  EXPECT_TRUE(r.plan_text[3].starts_with("(pour_prepare ")) << r.plan_text[3];
  EXPECT_TRUE(r.plan_text[4].starts_with("(pour ")) << r.plan_text[4];
  EXPECT_EQ(IndexOf(r.plan_text, "(move_away left_hand)"), -1);
  EXPECT_EQ(IndexOf(r.plan_text, "(move_away right_hand)"), -1);
  ASSERT_TRUE(r.solve.has_value());
  EXPECT_EQ(r.solve->result.summary.outcome, SearchOutcome::kSolved);
}

TEST(LoopTest, MoveAwayNeverCommutesWithTheOtherArmsActions) {
  const Problem p = LoadProblem("regrasp_upside_down");
  const ReasonerChecker checker(p.task, p.scene, e2e::SharedSetup(), SolveOptions{});
  const auto find = [&](const std::string& text) { return FindAction(p.task, text); };
  const int away = find("(move_away left_hand)");
  const int pick_right = find("(pick right_hand bottom oz2 cup1 table)");
  const int pick_left = find("(pick left_hand bottom oz2 cup1 table)");
  EXPECT_FALSE(checker.Commute(away, pick_right));
  EXPECT_FALSE(checker.Commute(pick_right, away));
  EXPECT_TRUE(checker.Commute(pick_left, pick_right));
}

TEST(LoopTest, ProvesAnUnreachableGoalInfeasibleByPrefixFilteringAlone) {
  const Problem p = LoadProblem("unreachable");
  const LoopResult r = RunPlanningLoop(p.task, p.scene, e2e::SharedSetup(), Options(6));
  EXPECT_EQ(r.plan.summary.status, PlanStatus::kInfeasible);
  EXPECT_EQ(r.plan.summary.searched_length, 6);
  EXPECT_EQ(r.plan.summary.plans_searched, 0);
  EXPECT_GT(r.plan.summary.prefixes_pruned, 0);
  EXPECT_GT(r.plan.summary.cpu_time_s, 0);
  // Every pick of cup1 was filtered once; the later layers answer from memory.
  EXPECT_LE(r.plan.summary.prefixes_filtered, 6);
}

TEST(LoopTest, KnownPrefixAnswersFromWhatCheckPrefixFiltered) {
  const Problem p = LoadProblem("unreachable");
  const SolveOptions options;
  ReasonerChecker checker(p.task, p.scene, e2e::SharedSetup(), options);
  const auto find = [&](const std::string& text) { return FindAction(p.task, text); };
  const std::vector<int> pick = {find("(pick left_hand top oz1 cup1 counter)")};
  const std::vector<int> away = {find("(move_away right_hand)")};
  EXPECT_EQ(checker.KnownPrefix(pick), std::nullopt);
  EXPECT_EQ(checker.KnownPrefix(away), PrefixVerdict::kConsistent);  // nothing to filter
  bool filtered = false;
  EXPECT_EQ(checker.CheckPrefix(pick, &filtered), PrefixVerdict::kInconsistent);
  EXPECT_TRUE(filtered);
  EXPECT_EQ(checker.KnownPrefix(pick), PrefixVerdict::kInconsistent);
  // The same component after another arm's action: the same verdict, from memory.
  const std::vector<int> after_away = {away[0], pick[0]};
  EXPECT_EQ(checker.KnownPrefix(after_away), PrefixVerdict::kInconsistent);
}

TEST(LoopTest, AStackUnderTheShelfIsABlockedPlacementWhileTheCupBelowStaysThere) {
  const Problem p = LoadProblem("tower_shelf");
  const SolveOptions options;
  ReasonerChecker checker(p.task, p.scene, e2e::SharedSetup(), options);
  const auto find = [&](const std::string& text) { return FindAction(p.task, text); };
  const int pick_cup2 = find("(pick left_hand top oz1 cup2 table)");
  const int stack = find("(stack left_hand top cup1 oz1 cup2)");
  // cup1 stands under the board, which leaves no room for cup2 on it: no filtering needed,
  // whatever happened to cup2 before.
  const std::vector<int> under = {pick_cup2, stack};
  EXPECT_EQ(checker.KnownPrefix(under), PrefixVerdict::kInconsistent);
  bool filtered = true;
  EXPECT_EQ(checker.CheckPrefix(under, &filtered), PrefixVerdict::kInconsistent);
  EXPECT_FALSE(filtered);
  const std::vector<int> via_table = {pick_cup2, find("(place left_hand top table oz1 cup2)"),
                                      pick_cup2, stack};
  EXPECT_EQ(checker.KnownPrefix(via_table), PrefixVerdict::kInconsistent);
  // Once cup1 has been taken out, where it stands is the search's choice: not blocked.
  const std::vector<int> moved = {find("(pick left_hand side oz1 cup1 tray)"),
                                  find("(place left_hand side table oz1 cup1)"), pick_cup2, stack};
  EXPECT_NE(checker.KnownPrefix(moved), PrefixVerdict::kInconsistent);
  EXPECT_EQ(checker.CheckPrefix(moved, &filtered), PrefixVerdict::kConsistent);
}

TEST(LoopTest, APlanRejectedByItsFilteringReportsItsCulpritPrefix) {
  const Problem p = LoadProblem("unreachable");
  const SolveOptions options;
  ReasonerChecker checker(p.task, p.scene, e2e::SharedSetup(), options, {},
                          /*explain_rejections=*/true);
  const auto find = [&](const std::string& text) { return FindAction(p.task, text); };
  const int pick = find("(pick left_hand top oz1 cup1 counter)");
  const std::vector<int> plan = {pick, find("(place left_hand top tray oz1 cup1)")};
  EXPECT_EQ(checker.CheckPlan(plan, 0), PlanVerdict::kRejected);
  EXPECT_EQ(checker.RejectedPrefix(), 1);  // the pick
  EXPECT_EQ(checker.KnownPrefix(std::vector<int>{pick}), PrefixVerdict::kInconsistent);
}

TEST(LoopTest, ComponentTextKeepsOnlyTheLastActionsObjects) {
  const Problem p = LoadProblem("stack_three");
  const ReasonerChecker checker(p.task, p.scene, e2e::SharedSetup(), SolveOptions{});
  const auto find = [&](const std::string& text) { return FindAction(p.task, text); };
  const int pick1 = find("(pick left_hand side oz1 cup1 table)");
  const int place1 = find("(place left_hand side stack_area oz1 cup1)");
  const int pick2 = find("(pick right_hand side oz1 cup2 table)");
  const int stack2 = find("(stack right_hand side cup1 oz1 cup2)");
  const int pick3 = find("(pick left_hand side oz1 cup3 table)");
  const std::vector<int> prefix = {pick1, place1, pick2, pick3};
  EXPECT_EQ(checker.ComponentText(prefix), "pick left_hand side Oz1 cup3\n");
  const std::vector<int> stacked = {pick1, place1, pick2, stack2};
  EXPECT_EQ(checker.ComponentText(stacked),
            "pick left_hand side Oz1 cup1\nplace left_hand side stack_area Oz1 cup1\n"
            "pick right_hand side Oz1 cup2\nstack right_hand side cup1 Oz1 cup2\n");
}

}  // namespace
}  // namespace ctamp::task
