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

LoopOptions Options(int max_length) {
  LoopOptions options;
  options.plan.max_length = max_length;
  options.plan.time_limit_s = 300;
  options.solve.search.seed = 1;
  return options;
}

TEST(LoopTest, RegraspsWhenTheTrayIsOutOfTheLeftArmsReach) {
  const Problem p = LoadProblem("regrasp_tray");
  LoopOptions options = Options(4);
  // One candidate's exhaustive search takes long on the coarse maps; it becomes undecided.
  options.plan.plan_time_limit_s = 5;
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

TEST(LoopTest, ProvesAnUnreachableGoalInfeasibleByPrefixFilteringAlone) {
  const Problem p = LoadProblem("unreachable");
  const LoopResult r = RunPlanningLoop(p.task, p.scene, e2e::SharedSetup(), Options(6));
  EXPECT_EQ(r.plan.summary.status, PlanStatus::kInfeasible);
  EXPECT_EQ(r.plan.summary.searched_length, 6);
  EXPECT_EQ(r.plan.summary.plans_searched, 0);
  EXPECT_GT(r.plan.summary.prefixes_pruned, 0);
  // Every pick of cup1 was filtered once; the later layers answer from memory.
  EXPECT_LE(r.plan.summary.prefixes_filtered, 6);
}

TEST(LoopTest, ComponentTextKeepsOnlyTheLastActionsObjects) {
  const Problem p = LoadProblem("stack_three");
  const ReasonerChecker checker(p.task, p.scene, e2e::SharedSetup(), SolveOptions{});
  const auto find = [&](const std::string& text) {
    for (std::size_t i = 0; i < p.task.actions.size(); ++i) {
      if (pddl::PlanText(p.task.actions[i]) == text) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no action " << text;
    return 0;
  };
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
