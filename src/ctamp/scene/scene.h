#pragma once

// A scene: fixed bodies (table, rack, tray) as boxes, locations with placement rectangles
// (§V-C), and movable objects (cups, glass, bottle) as cylinders with their grasp parameters
// (§V-A) and stackability (§V-D). Loaded from YAML (docs/formats/scene.md). Immutable.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/geometry/box.h"
#include "ctamp/geometry/orientation.h"
#include "ctamp/robot/arm.h"

namespace ctamp {

/// A fixed box-shaped body.
struct FixedBody {
  std::string name;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< the box centre
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< full extents, metres
};

/// A place where objects can be put down: a rectangle on a horizontal surface (§V-C).
struct Location {
  std::string name;
  /// The rectangle's frame: origin at its centre, on the surface, z up (yaw only).
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  /// Half the rectangle's extents along the frame's x and y, metres.
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();
  /// The fixed body the surface belongs to (allowed contact while standing), may be empty.
  std::string body;
};

/// Grasp parameters of one grasp type (§V-A, Fig. 6): in the object frame the TCP lies at
/// height `delta` (top: above the base; side: the grasp height; bottom: -delta below the base)
/// and within `epsilon` of the main axis (side grasps: the TCP's distance from the axis).
struct GraspParams {
  double delta = 0;
  double epsilon = 0;
};

/// Pouring parameters of a bottle (docs/INTERPRETATIONS.md "Pour", Fig. 13,
/// C_Pour1): before pouring, the
/// position of the TCP holding the bottle relative to the target's origin, p_WT - p_WG, lies in
/// `tcp_offset` (world axes).
struct PourParams {
  Box3 tcp_offset;
};

/// A movable rigid object, a cylinder whose frame origin is the centre of its base.
struct MovableObject {
  std::string name;
  std::string kind;  ///< free text: "cup", "glass", "bottle"
  double radius = 0;
  double height = 0;
  /// Grasp types this object allows, with their parameters; missing means not allowed.
  std::array<std::optional<GraspParams>, 3> grasps;  // indexed by GraspType
  /// Whether other objects may be stacked on top of this one.
  bool stackable = false;
  /// Height of the origin of an object stacked on this one above this one's origin.
  double stack_height = 0;
  /// Whether a stack needs equal orientations (cups with handles, §V-D equation (3)).
  bool stack_same_orientation = true;
  /// Initial state: where it stands, its coarse orientation and its pose.
  std::string initial_location;
  Orientation initial_orientation = Orientation::kOz1;
  /// X_WO = [Rot(u_k, gamma) * O_p | p] with u_k, O_p of initial_orientation (§IV-A).
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /// gamma of the initial pose: the angle about the orientation's reference axis ("yaw"), in
  /// (-π, π] (LoadScene and OverrideObjectPose wrap it; the network's angle domains are built
  /// about it).
  double initial_angle = 0;
  /// Present for objects that can pour into another (a bottle).
  std::optional<PourParams> pour;

  const std::optional<GraspParams>& grasp(GraspType g) const { return grasps[static_cast<int>(g)]; }
};

/// A loaded scene.
struct Scene {
  std::string name;
  std::filesystem::path file;  ///< the YAML it came from, for messages
  std::vector<FixedBody> bodies;
  std::vector<Location> locations;
  std::vector<MovableObject> objects;
  /// The arms' configuration in the initial state, by Index(arm) (YAML `initial_q`, zero
  /// when absent).
  std::array<JointVector, 2> initial_q{JointVector::Zero(), JointVector::Zero()};
  /// How many angles `initial_q` gave for each arm (6 or 7; 0 when absent) and the line, for
  /// the check against the robot's arms (InitialStateCollisions in reasoner/reasoner.h).
  std::array<int, 2> initial_q_size{0, 0};
  std::array<int, 2> initial_q_line{0, 0};

  /// nullptr when there is no such object / location / body.
  const MovableObject* FindObject(std::string_view name) const;
  const Location* FindLocation(std::string_view name) const;
  const FixedBody* FindBody(std::string_view name) const;
  /// Index into `objects`, -1 when there is no such object.
  int FindObjectIndex(std::string_view name) const;
};

/// Where an object may be put down on a location in a coarse orientation (§V-C): its origin in
/// the location frame L lies in [x_lo, x_hi] x [y_lo, y_hi] at height z_L. This is the
/// location's rectangle shrunk by the object's footprint (a disc of its radius when upright or
/// upside down, the rectangle around the lying cylinder otherwise), so that the whole
/// footprint lies on the rectangle. When the object does not fit, lo > hi on that axis (no
/// placement exists). The placement constraint C_P and the search's placement samples use this
/// same region.
struct PlacementRegion {
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  double z_L = 0;  ///< RestingHeight(object, orientation)
  /// The footprint's extents along L's x and y, metres.
  Eigen::Vector2d footprint = Eigen::Vector2d::Zero();

  bool Fits() const { return x_lo <= x_hi && y_lo <= y_hi; }
};
PlacementRegion PlacementRegionFor(const Location& location, const MovableObject& object,
                                   Orientation orientation);

/// Height of the origin of `object` above the surface it rests on in coarse orientation `o`:
/// 0 upright (Oz1), its height upside down (Oz2), its radius lying (Ox*, Oy*).
double RestingHeight(const MovableObject& object, Orientation o);

/// The pose of an object in the hybrid representation (§IV-A): position p, template frame and
/// reference axis of `o`, angle `gamma` about that axis.
Eigen::Isometry3d ObjectPose(const Eigen::Vector3d& p, Orientation o, double gamma);

/// Loads a scene file. Every angle (`yaw`, `yaw_deg`) is wrapped into (-π, π] as it is read,
/// so that a scene's angles, and the constraint network's domains built from them, do not
/// depend on which turn the file wrote.
/// @throws InputError naming the file, the line and the key for a malformed or inconsistent
///         scene (unknown key, missing field, NaN, a negative size, an unknown location,
///         duplicate names, an object that does not stand on its location).
Scene LoadScene(const std::filesystem::path& file);

/// Parses a scene from YAML text; `file` is used in messages only.
Scene ParseScene(const std::string& yaml, const std::filesystem::path& file);

/// Replaces an object's initial pose by (x, y, z, yaw) in the world, keeping its coarse
/// orientation and its location (the CLI's --object NAME=x,y,z,yaw); yaw is the angle about
/// the orientation's reference axis, as in the scene file, and is wrapped into (-π, π]. The
/// object must still stand on its location, as the scene file demands: (x, y) inside the
/// location's rectangle and z on its surface (plus RestingHeight; 1 mm tolerance).
/// @throws InputError ("--object", field the object's name) when the object is unknown, a value
///         is not finite, or the pose is off the object's location (naming the location).
void OverrideObjectPose(Scene* scene, std::string_view object, const Eigen::Vector4d& xyz_yaw);

}  // namespace ctamp
