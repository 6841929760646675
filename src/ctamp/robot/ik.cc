#include "ctamp/robot/ik.h"

#include "ctamp/robot/numeric_ik.h"
#include "ctamp/robot/srs_ik.h"

namespace ctamp {

std::unique_ptr<IkSolver> MakeIkSolver(const RobotModel& robot, Arm a) {
  if (const std::optional<SrsGeometry> g = DetectSrsGeometry(robot, a)) {
    return std::make_unique<AnalyticSrsIk>(robot, a, *g);
  }
  return std::make_unique<NumericIk>(robot, a);
}

}  // namespace ctamp
