#pragma once

// `ctamp robot info --json` (docs/cli/robot.md; poses as PoseToJson): the robot's name, identity
// and files, and per arm its links, IK kind, reach, base pose, TCP offset, hand box, SRS geometry
// and joint limits. The command line and the service's `robot_info` both write it with this
// function.

#include <nlohmann/json.hpp>

#include "ctamp/collision/self_collision.h"
#include "ctamp/problem/problem.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// What robot info says of the collision model: shape counts and the sampled self-collision
/// pairs (LoadOrSampleSelfCollisionPairs; empty for a robot of primitives or with an SRDF).
struct RobotCollisionSummary {
  int shapes = 0;
  int meshes = 0;
  SelfCollisionPairs sampled;
};
RobotCollisionSummary SummarizeRobotCollision(const RobotModel& robot);

/// The robot info document of `robot`, loaded from `files` (as ResolveRobotFiles gives them).
nlohmann::json RobotInfoToJson(const RobotModel& robot, const RobotFiles& files);

}  // namespace ctamp
