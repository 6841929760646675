#include "ctamp/task/goal.h"

#include <gtest/gtest.h>

#include <string>

#include "ctamp/common/error.h"
#include "ctamp/scene/scene.h"

namespace ctamp::task {
namespace {

const char* kScene = R"(name: goals
bodies:
  table: {size: [0.7, 1.6, 0.05], position: [0.8, 0.0, 0.775]}
locations:
  table: {body: table, position: [0.8, 0.0], size: [0.62, 1.52]}
  tray: {body: table, position: [0.7, -0.45], size: [0.24, 0.34]}
objects:
  cup1:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps: {top: {delta: 0.08, epsilon: 0.01}}
    stackable: true
    stack_height: 0.07
    location: table
    orientation: Oz1
    pose: {x: 0.6, y: 0.2, yaw_deg: 0}
  cup2:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps: {top: {delta: 0.08, epsilon: 0.01}}
    stackable: true
    stack_height: 0.07
    location: table
    orientation: Oz1
    pose: {x: 0.6, y: 0.0, yaw_deg: 0}
  glass:
    kind: glass
    radius: 0.035
    height: 0.12
    grasps: {top: {delta: 0.1, epsilon: 0.01}}
    location: table
    orientation: Oz1
    pose: {x: 0.6, y: -0.2, yaw_deg: 0}
)";

const Scene& TestScene() {
  static const Scene scene = ParseScene(kScene, "goals.yaml");
  return scene;
}

Goal Parse(const std::string& goal) { return ParseGoal(goal, "goal.yaml", TestScene()); }

// The InputError of parsing `goal`, which must fail.
InputError ErrorOf(const std::string& goal) {
  try {
    Parse(goal);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << goal;
  return InputError("", 0, "", "");
}

TEST(GoalTest, ParsesEveryKindOfCondition) {
  const Goal g = Parse(
      "goal:\n"
      "  - {object: cup1, on: tray, orientation: Oz2}\n"
      "  - {object: cup2, on: cup1}\n"
      "  - {filled: glass}\n"
      "  - {away: left_hand}\n");
  ASSERT_EQ(g.atoms.size(), 4u);
  EXPECT_EQ(g.atoms[0].kind, GoalAtom::Kind::kOn);
  EXPECT_EQ(g.atoms[0].support, "tray");
  EXPECT_EQ(g.atoms[0].orientation, Orientation::kOz2);
  EXPECT_EQ(g.atoms[0].line, 2);
  EXPECT_FALSE(g.atoms[1].orientation.has_value());
  EXPECT_EQ(g.atoms[2].kind, GoalAtom::Kind::kFilled);
  EXPECT_EQ(g.atoms[3].kind, GoalAtom::Kind::kAway);
  EXPECT_EQ(g.atoms[3].arm, Arm::kLeft);
}

TEST(GoalTest, NamesFileLineAndFieldOfUnknownNames) {
  const InputError object = ErrorOf("goal:\n  - {object: cup9, on: tray}\n");
  EXPECT_EQ(object.file(), "goal.yaml");
  EXPECT_EQ(object.line(), 2);
  EXPECT_EQ(object.field(), "goal[0].object");
  EXPECT_NE(std::string(object.what()).find("cup1, cup2, glass"), std::string::npos);
  EXPECT_EQ(ErrorOf("goal:\n  - {object: cup1, on: shelf}\n").field(), "goal[0].on");
  EXPECT_EQ(ErrorOf("goal:\n  - {object: cup1, on: tray, orientation: up}\n").field(),
            "goal[0].orientation");
  EXPECT_EQ(ErrorOf("goal:\n  - {away: elbow}\n").field(), "goal[0].away");
  EXPECT_EQ(ErrorOf("goal:\n  - {object: cup1, in: tray}\n").field(), "goal[0].in");
  EXPECT_EQ(ErrorOf("goal:\n  - {filled: glass, on: tray}\n").field(), "goal[0].on");
  EXPECT_EQ(ErrorOf("name: x\n").field(), "goal");
  EXPECT_EQ(ErrorOf("goal: []\n").field(), "goal");
}

TEST(GoalTest, RefusesContradictions) {
  // Two resting places for one object.
  const InputError two =
      ErrorOf("goal:\n  - {object: cup1, on: tray}\n  - {object: cup1, on: table}\n");
  EXPECT_EQ(two.line(), 3);
  EXPECT_NE(std::string(two.what()).find("line 2"), std::string::npos);
  // On itself, on a non-stackable object, two objects on one, a cycle.
  EXPECT_EQ(ErrorOf("goal:\n  - {object: cup1, on: cup1}\n").field(), "on");
  EXPECT_NE(
      std::string(ErrorOf("goal:\n  - {object: cup1, on: glass}\n").what()).find("not stackable"),
      std::string::npos);
  EXPECT_NE(
      std::string(
          ErrorOf("goal:\n  - {object: cup2, on: cup1}\n  - {object: glass, on: cup1}\n").what())
          .find("already"),
      std::string::npos);
  EXPECT_NE(
      std::string(
          ErrorOf("goal:\n  - {object: cup2, on: cup1}\n  - {object: cup1, on: cup2}\n").what())
          .find("cycle"),
      std::string::npos);
  // Stacked orientations that differ, held and resting.
  EXPECT_EQ(ErrorOf("goal:\n  - {object: cup2, on: cup1, orientation: Oz1}\n"
                    "  - {object: cup1, on: tray, orientation: Oz2}\n")
                .field(),
            "orientation");
  EXPECT_EQ(ErrorOf("goal:\n  - {held: cup1}\n  - {object: cup1, on: tray}\n").field(), "held");
  EXPECT_EQ(ErrorOf("goal:\n  - {held: cup1}\n  - {object: cup2, on: cup1}\n").field(), "on");
}

}  // namespace
}  // namespace ctamp::task
