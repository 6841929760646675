#include "ctamp/viz/replay.h"

#include <gtest/gtest.h>

#include "ctamp/common/error.h"
#include "ctamp/viz/test_solution.h"

namespace ctamp {
namespace {

using testing::TestSolution;

TEST(ReplayTest, FramesStartAtTheInitialStateAndAreSortedInTime) {
  const TestSolution t;
  const ReplayResult r = ReplaySolution(t.Json(), "s.json", t.robot, t.scene);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.outcome, "solved");
  EXPECT_EQ(r.steps[0].kind, "pick");
  EXPECT_EQ(r.steps[1].object, "cup1");
  ASSERT_GT(r.frames.size(), 4u);
  EXPECT_EQ(r.frames.front().step, -1);
  EXPECT_EQ(r.frames.front().t, 0);
  EXPECT_TRUE(r.frames.front().world.q[0].isApprox(t.result.initial.q[0]));
  for (std::size_t i = 1; i < r.frames.size(); ++i) {
    EXPECT_GE(r.frames[i].t, r.frames[i - 1].t);
    EXPECT_GE(r.frames[i].step, r.frames[i - 1].step);
  }
  EXPECT_DOUBLE_EQ(r.duration_s, r.frames.back().t);
  EXPECT_TRUE(r.frames.back().world.q[0].isApprox(t.q_place));
}

TEST(ReplayTest, ConsecutiveFramesAreAtMostOneJointStepApart) {
  const TestSolution t;
  const ReplayOptions options{.max_joint_step = 0.02, .joint_speed = 2.0, .pause_s = 0.5};
  const ReplayResult r = ReplaySolution(t.Json(), "s.json", t.robot, t.scene, options);
  const double path_length =
      (t.q_pick - t.result.initial.q[0]).norm() + (t.q_place - t.q_pick).norm();
  for (std::size_t i = 1; i < r.frames.size(); ++i) {
    EXPECT_LE((r.frames[i].world.q[0] - r.frames[i - 1].world.q[0]).norm(), 0.02 + 1e-12);
  }
  EXPECT_GE(r.frames.size(), static_cast<std::size_t>(path_length / 0.02));
  // Motion at joint_speed plus a pause at the start and after each of the two actions.
  EXPECT_NEAR(r.duration_s, path_length / 2.0 + 3 * 0.5, 1e-9);
}

TEST(ReplayTest, HeldObjectFollowsTheHandAndStaysWherePlaced) {
  const TestSolution t;
  const ReplayResult r = ReplaySolution(t.Json(), "s.json", t.robot, t.scene);
  const int cup1 = t.scene.FindObjectIndex("cup1");
  const Eigen::Isometry3d X_WO_initial = t.result.initial.X_WO[cup1];
  int held_frames = 0;
  for (const ReplayFrame& f : r.frames) {
    if (f.step == 0) {
      // Moving to the grasp: not held yet, until the last frame of the step.
      if (f.world.held[0] < 0) EXPECT_TRUE(f.world.X_WO[cup1].isApprox(X_WO_initial));
    }
    if (f.world.held[0] == cup1) {
      ++held_frames;
      // Where the hand carries it: at the grasp pose when the arm is at q_pick.
      const Eigen::Isometry3d X_WO = t.robot.TcpPose(Arm::kLeft, f.world.q[0]) * f.world.X_TO[0];
      if (f.world.q[0].isApprox(t.q_pick)) EXPECT_TRUE(X_WO.isApprox(X_WO_initial, 1e-9));
    }
  }
  EXPECT_GT(held_frames, 2);
  const WorldState& last = r.frames.back().world;
  EXPECT_EQ(last.held[0], -1);
  EXPECT_TRUE(last.X_WO[cup1].isApprox(t.result.steps[1].after.X_WO[cup1], 1e-6));
  EXPECT_FALSE(last.X_WO[cup1].isApprox(X_WO_initial, 1e-3));
}

TEST(ReplayTest, RejectedSolutionGivesTheInitialFrameAndTheCulprit) {
  const TestSolution t;
  const ReplayResult r = ReplaySolution(t.RejectedJson(2), "s.json", t.robot, t.scene);
  EXPECT_EQ(r.outcome, "rejected");
  EXPECT_EQ(r.culprit_action, 2);
  EXPECT_TRUE(r.steps.empty());
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.duration_s, 0);
}

TEST(ReplayTest, RejectsDocumentsThatAreNotSolutionsOfThisRobotAndScene) {
  const TestSolution t;
  const auto fails = [&](nlohmann::json doc, const std::string& field) {
    try {
      (void)ReplaySolution(doc, "s.json", t.robot, t.scene);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "s.json");
      EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
    }
  };
  nlohmann::json doc = t.Json();
  doc["format"] = "something";
  fails(doc, "format");
  doc = t.Json();
  doc["joint_names"]["left"][3] = "elbow";
  fails(doc, "joint_names.left");
  doc = t.Json();
  doc["steps"][1]["path"][0].erase(6);
  fails(doc, "steps[1].path[0]");
  doc = t.Json();
  doc["steps"][0]["q"][2] = "x";
  fails(doc, "steps[0].q[2]");
  doc = t.Json();
  doc["steps"][0]["object"] = "mug";
  fails(doc, "steps[0].object");
  doc = t.Json();
  doc["initial"]["objects"].erase("cup2");
  fails(doc, "initial.objects");
  doc = t.Json();
  doc["steps"][0]["arm"] = "middle";
  fails(doc, "steps[0].arm");
  EXPECT_THROW((void)ReplaySolution(t.Json(), "s.json", t.robot, t.scene, {.max_joint_step = 0}),
               InputError);
  EXPECT_THROW((void)ReplaySolution(t.Json(), "s.json", t.robot, t.scene, {.pause_s = -1}),
               InputError);
}

}  // namespace
}  // namespace ctamp
