#pragma once

// `ctamp robot info --json` (docs/cli/robot.md; poses as PoseToJson): the robot's name, identity
// and files, and per arm its links, IK kind, reach, base pose, TCP offset, hand box, SRS geometry
// and joint limits. The command line and the service's `robot_info` both write it with this
// function.

#include <nlohmann/json.hpp>

#include "ctamp/problem/problem.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// The robot info document of `robot`, loaded from `files` (as ResolveRobotFiles gives them).
nlohmann::json RobotInfoToJson(const RobotModel& robot, const RobotFiles& files);

}  // namespace ctamp
