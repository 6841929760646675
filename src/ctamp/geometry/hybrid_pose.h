#pragma once

// The hybrid pose representation of §IV-A, Fig. 4: a body's orientation is a template frame
// rotated by one angle about one reference axis, its position a world translation.

#include <Eigen/Geometry>
#include <optional>

namespace ctamp {

/// (p, O_p, u_k, gamma): the pose Rot(u_k, gamma) * O_p, translated by p. All in the world.
struct HybridPose {
  /// O_p (or R_p for a TCP): an orthonormal template frame.
  Eigen::Matrix3d template_frame = Eigen::Matrix3d::Identity();
  /// u_k: the unit reference axis, in the world frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// gamma: the angle about u_k, radians, not wrapped (maps may hold values beyond ±π).
  double angle = 0.0;
  /// p: the translation in the world frame.
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  /// The rigid transform X_W<body>.
  Eigen::Isometry3d ToTransform() const;
};

/// Expresses a rigid transform in the hybrid representation with a given template frame and
/// axis. Returns nullopt when X's rotation is not Rot(axis, gamma) * template_frame for any
/// gamma (within `tolerance` on the rotation matrix's entries). The angle is in (-π, π].
std::optional<HybridPose> ToHybridPose(const Eigen::Isometry3d& X,
                                       const Eigen::Matrix3d& template_frame,
                                       const Eigen::Vector3d& axis, double tolerance = 1e-9);

/// Wraps an angle into (-π, π].
double WrapAngle(double angle);

}  // namespace ctamp
