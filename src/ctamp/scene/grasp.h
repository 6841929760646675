#pragma once

// The nominal TCP frame of a grasp on an object (§V-A, Fig. 6), in the object frame.

#include <Eigen/Geometry>

#include "ctamp/geometry/orientation.h"
#include "ctamp/scene/scene.h"

namespace ctamp {

/// X_OT: the TCP frame T for grasp type `g` at grasp angle `theta` in the frame O of `object`.
/// Rotation Rot_z(theta) * G(g) (geometry/orientation.h) and position Rot_z(theta) * t_g with
/// t_top = (0, 0, delta), t_side = (-epsilon, 0, delta), t_bottom = (0, 0, -delta), where
/// delta and epsilon are the object's grasp parameters for `g`. The world TCP pose of a grasp
/// is X_WT = X_WO * X_OT.
/// @throws std::invalid_argument when the object does not allow grasp `g` (a caller's bug:
///         sequences are checked against the scene when parsed).
Eigen::Isometry3d GraspTransform(const MovableObject& object, GraspType g, double theta);

}  // namespace ctamp
