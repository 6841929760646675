#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "ctamp/robot/arm.h"

namespace ctamp {

/// Everything that moves, at one instant: both arm configurations, the pose of every movable
/// object of the scene (indexed like Scene::objects) and which object each hand holds.
/// A held object's pose is X_WT * X_TO of its hand and its entry in X_WO is ignored.
struct WorldState {
  std::array<JointVector, 2> q{JointVector::Zero(), JointVector::Zero()};  // by Index(arm)
  std::vector<Eigen::Isometry3d> X_WO;
  std::array<int, 2> held{-1, -1};  ///< object index per arm, -1 for an empty hand
  std::array<Eigen::Isometry3d, 2> X_TO{Eigen::Isometry3d::Identity(),
                                        Eigen::Isometry3d::Identity()};  ///< grasp, TCP frame
  /// Per arm, an object the hand may touch although it does not hold it: the object it is
  /// about to grasp (-1 for none).
  std::array<int, 2> touching{-1, -1};
  /// Per arm, the object the hand has just released, which it may still touch while it moves
  /// away (-1 for none).
  std::array<int, 2> released{-1, -1};
  /// Per movable object, the object it stands on (stacked cups nest and may overlap it), or
  /// -1 when it stands on a fixed body or is held. Empty means -1 for all.
  std::vector<int> stands_on;
};

}  // namespace ctamp
