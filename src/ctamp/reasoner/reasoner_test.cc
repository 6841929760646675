// End-to-end solves of the paper's three tasks on the default robot with coarse maps (built
// once, a few seconds), re-checking every solution independently of the search.

#include "ctamp/reasoner/reasoner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/motion/smoothing.h"
#include "ctamp/reasoner/test_tasks.h"

namespace ctamp {
namespace {

using e2e::LoadTask;
using e2e::SharedSetup;
using e2e::Task;

SolveOptions Options(Algorithm algorithm) {
  SolveOptions options;
  options.search.algorithm = algorithm;
  options.search.time_limit_s = 120;
  options.search.seed = 3;
  return options;
}

// Every waypoint of every path within the joint limits and collision free in the world it was
// planned in: replays the solution with an independent collision world.
void ExpectValidPlan(const Task& task, const SearchResult& result) {
  const RobotModel& robot = SharedSetup().robot;
  const FclCollisionWorld world(robot, task.scene);
  ASSERT_EQ(result.steps.size(), task.sequence.actions.size());
  WorldState before = result.initial;
  for (const PlanStep& step : result.steps) {
    const ArmChain& chain = robot.arm(step.arm);
    ASSERT_GE(step.path.size(), 2u);
    EXPECT_TRUE(step.path.front().isApprox(before.q[Index(step.arm)], 1e-9));
    EXPECT_TRUE(step.path.back().isApprox(step.q, 1e-9));
    for (const JointVector& q : InterpolatePath(step.path, 0.02)) {
      EXPECT_TRUE(chain.WithinLimits(q, 1e-9)) << "action " << step.action + 1;
    }
    // The goal configuration reaches the step's TCP pose (move_away's too: where home puts
    // the TCP, not the identity).
    EXPECT_TRUE(robot.TcpPose(step.arm, step.q).isApprox(step.X_WT, 1e-6))
        << "action " << step.action + 1;
    // The configuration reached is collision free once the action is done.
    EXPECT_FALSE(world.InCollision(step.after)) << "action " << step.action + 1;
    before = step.after;
  }
}

class TaskTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TaskTest, DfsAndSafBothSolveWithValidPlans) {
  const Task task = LoadTask(GetParam());
  const SolveReport dfs =
      SolveSequence(SharedSetup(), task.scene, task.sequence, Options(Algorithm::kDfs));
  const SolveReport saf =
      SolveSequence(SharedSetup(), task.scene, task.sequence, Options(Algorithm::kSaf));
  ASSERT_EQ(dfs.result.summary.outcome, SearchOutcome::kSolved) << dfs.result.summary.BriefReport();
  ASSERT_EQ(saf.result.summary.outcome, SearchOutcome::kSolved) << saf.result.summary.BriefReport();
  ExpectValidPlan(task, dfs.result);
  ExpectValidPlan(task, saf.result);
  // SAF's tree is a subtree of DFS's (history-independent randomness, docs/INTERPRETATIONS.md).
  EXPECT_LE(saf.result.summary.configs, dfs.result.summary.configs);
  EXPECT_GT(saf.num_variables, 0);
}

INSTANTIATE_TEST_SUITE_P(PaperTasks, TaskTest,
                         ::testing::Values("pick_place", "stacking", "fill_glass"));

TEST(ReasonerTest, StackedCupsEndUpOnEachOther) {
  const Task task = LoadTask("stacking");
  const SolveReport saf =
      SolveSequence(SharedSetup(), task.scene, task.sequence, Options(Algorithm::kSaf));
  ASSERT_EQ(saf.result.summary.outcome, SearchOutcome::kSolved);
  const WorldState& end = saf.result.steps.back().after;
  const int cup1 = task.scene.FindObjectIndex("cup1");
  const int cup2 = task.scene.FindObjectIndex("cup2");
  const int cup3 = task.scene.FindObjectIndex("cup3");
  const double h = task.scene.objects[cup1].stack_height;
  EXPECT_TRUE(end.X_WO[cup2].translation().isApprox(
      end.X_WO[cup1].translation() + Eigen::Vector3d(0, 0, h), 1e-9));
  EXPECT_TRUE(end.X_WO[cup3].translation().isApprox(
      end.X_WO[cup2].translation() + Eigen::Vector3d(0, 0, task.scene.objects[cup2].stack_height),
      1e-9));
  // Same orientation (§V-D, equation (3)).
  EXPECT_TRUE(end.X_WO[cup3].linear().isApprox(end.X_WO[cup1].linear(), 1e-9));
}

TEST(ReasonerTest, SafRejectsAnUnreachableCupWithoutSearchAndNamesTheCulprit) {
  Task task = LoadTask("pick_place");
  // cup2 far beyond the left arm's reach, at the far right end of the table.
  OverrideObjectPose(&task.scene, "cup2", Eigen::Vector4d(1.10, -0.7, 0.80, 0.0));
  const SolveReport saf =
      SolveSequence(SharedSetup(), task.scene, task.sequence, Options(Algorithm::kSaf));
  EXPECT_EQ(saf.result.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(saf.result.summary.configs, 0);
  EXPECT_EQ(saf.result.summary.culprit_action, 3);  // pick left_hand top Oz1 cup2
}

TEST(ReasonerTest, SafBlamesTheFinalGoalsWhenEveryPrefixOfActionsIsConsistent) {
  Task task = LoadTask("stacking");
  // The cups are stacked with equal orientations, so cup3 cannot end at another angle than cup1.
  std::ifstream in(task.sequence.file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  task.sequence =
      ParseSequence(text + "final cup1 0\nfinal cup3 1.0\n", task.sequence.file, task.scene);
  const SolveReport saf =
      SolveSequence(SharedSetup(), task.scene, task.sequence, Options(Algorithm::kSaf));
  EXPECT_EQ(saf.result.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(saf.result.summary.configs, 0);
  EXPECT_EQ(saf.result.summary.culprit_action, 0);
  EXPECT_TRUE(saf.result.summary.culprit_finals);
  // cup1's goal alone is met; cup3's, after it, contradicts it.
  EXPECT_EQ(saf.result.summary.culprit_final_line, task.sequence.finals[1].line);
}

// Of two `final` goals only one can be met: the culprit names that one, whichever line it is on.
TEST(ReasonerTest, TheCulpritIsTheOneFinalGoalThatCannotBeMet) {
  Task task = LoadTask("stacking");
  std::ifstream in(task.sequence.file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // cup3 is stacked on cup2, which is stacked on cup1: all three end at one angle. A goal on
  // a cup the sequence never moves that its initial angle misses cannot be met.
  for (const char* order :
       {"final cup1 0.5\nfinal extra 2.0\n", "final extra 2.0\nfinal cup1 0.5\n"}) {
    SCOPED_TRACE(order);
    Scene scene = task.scene;
    MovableObject extra = scene.objects[2];
    extra.name = "extra";
    scene.objects.push_back(extra);
    OverrideObjectPose(&scene, "extra", Eigen::Vector4d(0.9, -0.5, 0.8, 0.0));
    const Sequence sequence = ParseSequence(text + order, task.sequence.file, scene);
    const Culprit culprit =
        FindCulprit(scene, sequence, SharedSetup().maps, NetworkOptions{}, FilterOptions{});
    EXPECT_EQ(culprit.action, 0);
    EXPECT_TRUE(culprit.finals);
    const FinalOrientation& bad =
        sequence.finals[0].object == "extra" ? sequence.finals[0] : sequence.finals[1];
    EXPECT_EQ(culprit.final_line, bad.line);
  }
}

// The initial state must be collision free: objects with each other and with the fixed bodies,
// the robot at its initial configuration with itself and the scene.
TEST(ReasonerTest, RefusesAnInitialStateInCollisionNamingThePair) {
  const RobotModel& robot = SharedSetup().robot;
  const Task task = LoadTask("pick_place");
  EXPECT_NO_THROW(RequireCollisionFreeInitialState(robot, task.scene));
  const auto message = [&](const Scene& scene) -> std::string {
    try {
      RequireCollisionFreeInitialState(robot, scene);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), scene.file.string());
      return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
  };
  Scene overlap = task.scene;  // cup2 2 cm from cup1, both of radius 4 cm
  OverrideObjectPose(&overlap, "cup2", Eigen::Vector4d(0.60, 0.12, 0.80, 0.0));
  EXPECT_NE(message(overlap).find("cup1/cup2"), std::string::npos) << message(overlap);
  Scene in_tray = task.scene;  // cup3 on the table, inside the tray's box
  OverrideObjectPose(&in_tray, "cup3", Eigen::Vector4d(0.70, -0.45, 0.80, 0.0));
  EXPECT_NE(message(in_tray).find("cup3/tray"), std::string::npos) << message(in_tray);
  Scene folded = task.scene;  // the left arm turned down through the table
  folded.initial_q[Index(Arm::kLeft)] << 1.5, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0;
  const std::string arm = message(folded);
  EXPECT_NE(arm.find("left_arm_link6/table"), std::string::npos) << arm;
  // SolveSequence checks before searching, with both algorithms.
  for (Algorithm algorithm : {Algorithm::kDfs, Algorithm::kSaf}) {
    EXPECT_THROW(SolveSequence(SharedSetup(), overlap, task.sequence, Options(algorithm)),
                 InputError);
  }
}

TEST(ReasonerTest, SameInputsAndSeedGiveTheSameSolution) {
  const Task task = LoadTask("stacking");
  const SolveReport a =
      SolveSequence(SharedSetup(), task.scene, task.sequence, Options(Algorithm::kSaf));
  const SolveReport b =
      SolveSequence(SharedSetup(), task.scene, task.sequence, Options(Algorithm::kSaf));
  ASSERT_EQ(a.result.steps.size(), b.result.steps.size());
  for (std::size_t i = 0; i < a.result.steps.size(); ++i) {
    EXPECT_EQ(a.result.steps[i].instance, b.result.steps[i].instance);
    EXPECT_EQ(a.result.steps[i].path, b.result.steps[i].path);
  }
}

}  // namespace
}  // namespace ctamp
