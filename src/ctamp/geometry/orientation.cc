#include "ctamp/geometry/orientation.h"

#include <numbers>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

struct OrientationRow {
  Orientation orientation;
  std::string_view name;
};
constexpr OrientationRow kOrientationNames[] = {
    {Orientation::kOx1, "Ox1"}, {Orientation::kOx2, "Ox2"}, {Orientation::kOy1, "Oy1"},
    {Orientation::kOy2, "Oy2"}, {Orientation::kOz1, "Oz1"}, {Orientation::kOz2, "Oz2"}};

}  // namespace

std::string_view ToString(Orientation o) {
  for (const auto& row : kOrientationNames) {
    if (row.orientation == o) return row.name;
  }
  CTAMP_DEMAND(false);
}

std::optional<Orientation> ParseOrientation(std::string_view text) {
  for (const auto& row : kOrientationNames) {
    if (row.name == text) return row.orientation;
  }
  return std::nullopt;
}

Eigen::Matrix3d Rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Eigen::Matrix3d ObjectTemplateFrame(Orientation o) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  switch (o) {
    case Orientation::kOz1:
      return Eigen::Matrix3d::Identity();
    case Orientation::kOz2:
      return Rotation(x, kPi);
    case Orientation::kOx1:
      return Rotation(y, kPi / 2);
    case Orientation::kOx2:
      return Rotation(y, -kPi / 2);
    case Orientation::kOy1:
      return Rotation(x, -kPi / 2);
    case Orientation::kOy2:
      return Rotation(x, kPi / 2);
  }
  CTAMP_DEMAND(false);
}

Eigen::Vector3d ReferenceAxis(Orientation o) {
  return ObjectTemplateFrame(o).col(2).array().round().matrix();
}

std::string_view ToString(GraspType g) {
  switch (g) {
    case GraspType::kTop:
      return "top";
    case GraspType::kSide:
      return "side";
    case GraspType::kBottom:
      return "bottom";
  }
  CTAMP_DEMAND(false);
}

std::optional<GraspType> ParseGraspType(std::string_view text) {
  for (GraspType g : kAllGraspTypes) {
    if (ToString(g) == text) return g;
  }
  return std::nullopt;
}

Eigen::Matrix3d GraspRotation(GraspType g) {
  Eigen::Matrix3d G;
  switch (g) {
    case GraspType::kTop:
      G << 1, 0, 0,  //
          0, -1, 0,  //
          0, 0, -1;
      return G;
    case GraspType::kSide:
      // Columns x_T = z_O, y_T = -y_O, z_T = x_O.
      G << 0, 0, 1,  //
          0, -1, 0,  //
          1, 0, 0;
      return G;
    case GraspType::kBottom:
      return Eigen::Matrix3d::Identity();
  }
  CTAMP_DEMAND(false);
}

Eigen::Matrix3d TcpTemplateFrame(GraspType g, Orientation o) {
  return ObjectTemplateFrame(o) * GraspRotation(g);
}

}  // namespace ctamp
