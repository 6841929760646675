#pragma once

// Test data for the viewer tests: a two-step solution (pick and place cup1 with the left arm)
// in the shipped pick_place scene, written by SolutionToJson like `ctamp solve --out` does.

#include <nlohmann/json.hpp>
#include <string>

#include "ctamp/collision/fcl_world.h"
#include "ctamp/io/solution.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"
#include "ctamp/search/search.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp::testing {

struct TestSolution {
  RobotModel robot = RobotModel::LoadDefault();
  Scene scene = LoadScene(std::string(CTAMP_DATA_DIR) + "/scenes/pick_place.yaml");
  Sequence sequence;
  SearchOptions options;
  SearchResult result;
  JointVector q_pick = JointVector::Zero();
  JointVector q_place = JointVector::Zero();

  TestSolution() {
    sequence = ParseSequence("pick  left_hand top Oz1 cup1\nplace left_hand top rack Oz1 cup1\n",
                             "two.txt", scene);
    result.summary.outcome = SearchOutcome::kSolved;
    result.initial = InitialWorldState(scene);
    const JointVector q0 = result.initial.q[0];
    q_pick << 0.3, 0.5, -0.2, -1.2, 0.1, 0.4, 0.2;
    q_place << 0.8, 0.3, 0.1, -1.0, -0.2, 0.3, -0.1;
    const int cup1 = scene.FindObjectIndex("cup1");

    PlanStep pick;
    pick.action = 0;
    pick.arm = Arm::kLeft;
    pick.X_WT = robot.TcpPose(Arm::kLeft, q_pick);
    pick.q = q_pick;
    pick.path = {q0, 0.5 * (q0 + q_pick), q_pick};
    pick.after = result.initial;
    pick.after.q[0] = q_pick;
    pick.after.held[0] = cup1;
    pick.after.X_TO[0] = pick.X_WT.inverse() * result.initial.X_WO[cup1];

    PlanStep place;
    place.action = 1;
    place.arm = Arm::kLeft;
    place.X_WT = robot.TcpPose(Arm::kLeft, q_place);
    place.q = q_place;
    place.path = {q_pick, q_place};
    place.after = pick.after;
    place.after.q[0] = q_place;
    place.after.held[0] = -1;
    place.after.X_WO[cup1] = place.X_WT * pick.after.X_TO[0];
    result.steps = {pick, place};
  }

  nlohmann::json Json() const {
    const SolutionContext context{
        .robot = &robot, .scene = &scene, .sequence = &sequence, .options = &options};
    return SolutionToJson(context, result);
  }

  /// The document of a rejection by the initial filtering with culprit `action` (1-based).
  nlohmann::json RejectedJson(int action) const {
    SearchResult rejected;
    rejected.summary.outcome = SearchOutcome::kRejected;
    rejected.summary.message = "initial filtering: no consistent domain";
    rejected.summary.culprit_action = action;
    rejected.initial = result.initial;
    const SolutionContext context{
        .robot = &robot, .scene = &scene, .sequence = &sequence, .options = &options};
    return SolutionToJson(context, rejected);
  }
};

}  // namespace ctamp::testing
