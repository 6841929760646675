#include "ctamp/kinmap/map_pair.h"

#include <string>

#include "ctamp/geometry/orientation.h"
#include "ctamp/kinmap/kinematic_bounds.h"

namespace ctamp {

std::string MapPairName(GraspType g, Orientation o) {
  std::string name(ToString(g));
  name += '/';
  name += ToString(o);
  return name;
}

Eigen::Matrix3d MapPair::RotationAt(double gamma) const { return Rotation(axis, gamma) * R_p; }

std::vector<MapPair> AllMapPairs() {
  std::vector<MapPair> pairs;
  for (GraspType g : kAllGraspTypes) {
    for (Orientation o : kAllOrientations) {
      pairs.push_back(
          {.name = MapPairName(g, o), .R_p = TcpTemplateFrame(g, o), .axis = ReferenceAxis(o)});
    }
  }
  pairs.push_back({.name = std::string(kPourPairName),
                   .R_p = TcpTemplateFrame(GraspType::kSide, Orientation::kOz1),
                   .axis = Eigen::Vector3d::UnitX()});
  return pairs;
}

std::optional<MapPair> FindMapPair(std::string_view name) {
  for (MapPair& pair : AllMapPairs()) {
    if (pair.name == name) return std::move(pair);
  }
  return std::nullopt;
}

}  // namespace ctamp
