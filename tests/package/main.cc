// A program outside the project that uses the installed library through find_package(ctamp).
#include <iostream>

#include "ctamp/geometry/orientation.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

int main() {
  const ctamp::RobotModel robot = ctamp::RobotModel::LoadDefault();
  const auto ik = ctamp::MakeIkSolver(robot, ctamp::Arm::kLeft);
  const ctamp::JointVector q = ctamp::JointVector::Constant(0.3);
  const bool ok = ik->HasSolution(robot.TcpPose(ctamp::Arm::kLeft, q));
  std::cout << robot.name() << " " << ctamp::ToString(ctamp::Orientation::kOz1) << " ik "
            << (ok ? "ok" : "failed") << "\n";
  return ok ? 0 : 1;
}
