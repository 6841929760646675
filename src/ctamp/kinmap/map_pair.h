#pragma once

// The (TCP template frame, reference axis) pairs of §V-E for which kinematic maps are built:
// the three grasp types on an object in each of the six coarse orientations, and the pour
// rotation (§VII-C.2, Fig. 13).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ctamp {

/// One map pair. The TCP orientation at angle gamma is Rotation(axis, gamma) * R_p.
struct MapPair {
  std::string name;                                   ///< MapPairName(g, o), or kPourPairName
  Eigen::Matrix3d R_p = Eigen::Matrix3d::Identity();  ///< TCP template frame, world
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    ///< unit reference axis, world

  /// Rotation(axis, gamma) * R_p.
  Eigen::Matrix3d RotationAt(double gamma) const;
};

/// Every pair the action grammar can produce, in a fixed order: for each grasp type
/// (top, side, bottom) the six orientations (Ox1 ... Oz2), then "pour". The pour pair is
/// TcpTemplateFrame(side, Oz1) (hand horizontal, pointing forward along +x, holding an upright
/// bottle) rotated about the world +x axis; a pour ends at gamma = +π/2.
std::vector<MapPair> AllMapPairs();

/// The pair of that name among AllMapPairs(), nullopt when there is none.
std::optional<MapPair> FindMapPair(std::string_view name);

}  // namespace ctamp
