#include "ctamp/geometry/hybrid_pose.h"

#include <cmath>
#include <numbers>

#include "ctamp/geometry/orientation.h"

namespace ctamp {

Eigen::Isometry3d HybridPose::ToTransform() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rotation(axis, angle) * template_frame;
  X.translation() = p;
  return X;
}

double WrapAngle(double angle) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  double a = std::fmod(angle, kTwoPi);
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

std::optional<HybridPose> ToHybridPose(const Eigen::Isometry3d& X,
                                       const Eigen::Matrix3d& template_frame,
                                       const Eigen::Vector3d& axis, double tolerance) {
  // Rot(u, gamma) = X.R * O^T must be a pure rotation about u.
  const Eigen::Matrix3d R = X.linear() * template_frame.transpose();
  const Eigen::Vector3d u = axis.normalized();
  // Angle from the rotation of any unit vector orthogonal to u.
  const Eigen::Vector3d a = u.unitOrthogonal();
  const Eigen::Vector3d b = u.cross(a);
  const Eigen::Vector3d Ra = R * a;
  const double gamma = std::atan2(Ra.dot(b), Ra.dot(a));
  if ((Rotation(u, gamma) - R).cwiseAbs().maxCoeff() > tolerance) return std::nullopt;
  HybridPose pose{
      .template_frame = template_frame, .axis = u, .angle = WrapAngle(gamma), .p = X.translation()};
  return pose;
}

}  // namespace ctamp
