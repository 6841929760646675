#include "ctamp/robot/ik.h"

#include <algorithm>

#include "ctamp/robot/numeric_ik.h"
#include "ctamp/robot/semi_analytic_ik.h"
#include "ctamp/robot/srs_ik.h"
#include "ctamp/robot/ur_ik.h"

namespace ctamp {

std::vector<JointVector> IkSolver::AlternativeSolutions(const Eigen::Isometry3d&,
                                                        const JointVector&, const JointVector&,
                                                        int) const {
  return {};
}

std::vector<JointVector> PickDistinctSolutions(std::vector<JointVector> candidates,
                                               const JointVector& q_near,
                                               const JointVector& closest, int count) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const JointVector& a, const JointVector& b) {
                     return (a - q_near).squaredNorm() < (b - q_near).squaredNorm();
                   });
  std::vector<JointVector> out;
  const double min2 = kDistinctSolutions * kDistinctSolutions;
  for (const JointVector& q : candidates) {
    if (static_cast<int>(out.size()) >= count) break;
    bool distinct = (q - closest).squaredNorm() >= min2;
    for (std::size_t i = 0; i < out.size() && distinct; ++i) {
      distinct = (q - out[i]).squaredNorm() >= min2;
    }
    if (distinct) out.push_back(q);
  }
  return out;
}

std::unique_ptr<IkSolver> MakeIkSolver(const RobotModel& robot, Arm a) {
  if (const std::optional<SrsGeometry> g = DetectSrsGeometry(robot, a)) {
    return std::make_unique<AnalyticSrsIk>(robot, a, *g);
  }
  if (const std::optional<SemiAnalyticGeometry> g = DetectSemiAnalyticGeometry(robot, a)) {
    return std::make_unique<SemiAnalyticIk>(robot, a, *g);
  }
  if (const std::optional<UrGeometry> g = DetectUrGeometry(robot, a)) {
    return std::make_unique<AnalyticUrIk>(robot, a, *g);
  }
  return std::make_unique<NumericIk>(robot, a);
}

}  // namespace ctamp
