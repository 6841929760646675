#pragma once

// The interface the constraint filter uses to get the linear kinematic constraints C_K of
// §V-E: h_min and h_max of a kinematic map over a box of TCP positions. KinematicMaps
// (kinematic_maps.h) implements it; tests use fakes.

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "ctamp/geometry/box.h"
#include "ctamp/geometry/orientation.h"
#include "ctamp/robot/arm.h"

namespace ctamp {

/// f_min(r) = n_lo . r + m_lo  <=  gamma  <=  f_max(r) = n_hi . r + m_hi, valid for TCP
/// positions r in the box it was computed for. `feasible` false means no reachable cell of
/// the map lies in the box: no IK solution exists there at the map's resolution.
struct LinearBounds {
  bool feasible = false;
  Eigen::Vector3d n_lo = Eigen::Vector3d::Zero();
  double m_lo = 0;
  Eigen::Vector3d n_hi = Eigen::Vector3d::Zero();
  double m_hi = 0;
};

/// Name of the map pair (TCP template frame, reference axis) of grasp g on an object in
/// orientation o: "top/Oz1", "side/Ox2", ... The pour rotation (§VII-C.2) is "pour".
std::string MapPairName(GraspType g, Orientation o);
inline constexpr std::string_view kPourPairName = "pour";

/// Linear outer approximations of the kinematic maps.
class KinematicBounds {
 public:
  virtual ~KinematicBounds() = default;
  /// h_min and h_max of §V-E for arm `arm`, map pair `pair` (see MapPairName) and the box
  /// of TCP positions `box`. Conservative: every reachable (cell centre in box, gamma) of the
  /// map satisfies the returned bounds.
  /// @throws InputError when the pair is not in the maps.
  virtual LinearBounds Linearize(Arm arm, std::string_view pair, const Box3& box) const = 0;
};

}  // namespace ctamp
