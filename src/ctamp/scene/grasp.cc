#include "ctamp/scene/grasp.h"

#include <stdexcept>
#include <string>

namespace ctamp {

Eigen::Isometry3d GraspTransform(const MovableObject& object, GraspType g, double theta) {
  const std::optional<GraspParams>& params = object.grasp(g);
  if (!params) {
    throw std::invalid_argument("GraspTransform: object '" + object.name + "' does not allow a " +
                                std::string(ToString(g)) + " grasp");
  }
  Eigen::Vector3d t_g = Eigen::Vector3d::Zero();
  switch (g) {
    case GraspType::kTop:
      t_g = {0, 0, params->delta};
      break;
    case GraspType::kSide:
      t_g = {-params->epsilon, 0, params->delta};
      break;
    case GraspType::kBottom:
      t_g = {0, 0, -params->delta};
      break;
  }
  const Eigen::Matrix3d R_z = Rotation(Eigen::Vector3d::UnitZ(), theta);
  Eigen::Isometry3d X_OT = Eigen::Isometry3d::Identity();
  X_OT.linear() = R_z * GraspRotation(g);
  X_OT.translation() = R_z * t_g;
  return X_OT;
}

}  // namespace ctamp
