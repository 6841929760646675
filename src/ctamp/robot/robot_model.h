#pragma once

// The robot: a URDF (loaded with urdfdom) plus a robot profile YAML naming the two arm chains
// (6 or 7 revolute joints each), their TCP offsets and hand shapes. Immutable once loaded (the
// "model" of the model/data split); forward kinematics are const member functions writing into
// caller storage.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/robot/arm.h"
#include "ctamp/robot/mesh.h"

namespace ctamp {

/// A collision shape attached to a link: a primitive or a triangle mesh.
struct CollisionShape {
  enum class Type { kBox, kCylinder, kSphere, kCapsule, kMesh };
  Type type = Type::kBox;
  /// Box: full extents (x, y, z). Cylinder and capsule: (radius, length, 0) along the shape's
  /// z axis. Sphere: (radius, 0, 0). Mesh: the full extents of its vertices' bounding box in
  /// the shape frame. Metres.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Mesh: the triangles (scaled, in the shape frame), shared by every copy of the shape (the
  /// model is immutable); null for primitives.
  std::shared_ptr<const TriangleMesh> mesh;
  /// Mesh: the resolved file it was read from, for reports and the viewer.
  std::filesystem::path mesh_file;
  /// The shape's frame S in its link frame L.
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
};

/// One link of the kinematic tree.
struct RobotLink {
  std::string name;
  /// Index of the parent link in RobotModel::links(), -1 for the root.
  int parent = -1;
  /// The joint frame J in the parent link frame P at zero joint angle (URDF <origin>).
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  /// Revolute joints rotate the child about `axis` (in J); fixed joints have `movable` false.
  bool movable = false;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// For a movable joint on an arm chain: which arm and which of its joints; -1 otherwise
  /// (other movable joints, e.g. fingers, are held at 0).
  int arm = -1;
  int arm_joint = -1;
  std::vector<CollisionShape> shapes;
};

/// One revolute joint of an arm chain.
struct ArmJoint {
  std::string name;  ///< the URDF joint name
  double lower = 0;  ///< radians
  double upper = 0;  ///< radians
};

/// One arm (6 or 7 revolute joints) as the profile names it.
struct ArmChain {
  Arm arm = Arm::kLeft;
  std::string base_link;  ///< the chain's first (fixed) link
  std::string tip_link;   ///< the flange link, after the last joint
  /// The number of revolute joints, 6 or 7 (kMinArmDofs..kArmDofs).
  int dofs = kArmDofs;
  /// The joints in chain order; joints[dofs..] are unused: no name, limits [0, 0] (arm.h).
  std::array<ArmJoint, kArmDofs> joints;
  /// The TCP frame T in the tip (flange) frame F: the profile's TCP offset.
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  /// Indices into RobotModel::links() of the links moved by this arm, from base to tip.
  std::vector<int> links;
  /// A box around the hand, in the TCP frame, for collisions and for the viewer: the
  /// profile's hand shape. Its name is "<arm>_hand".
  CollisionShape hand;
  /// An upper bound on the distance from the shoulder (the first joint's origin) to the TCP.
  double reach = 0;

  /// The arm's joints: joints[0..dofs).
  std::span<const ArmJoint> ActiveJoints() const { return {joints.data(), std::size_t(dofs)}; }
  JointVector LowerLimits() const;
  JointVector UpperLimits() const;
  /// True when every joint angle lies within its limits (with `slack` radians).
  bool WithinLimits(const JointVector& q, double slack = 0.0) const;
  /// A configuration drawn uniformly within the limits: one uniform [0, 1) draw per joint,
  /// in chain order (for tests, benchmarks and `ctamp robot check`).
  JointVector RandomWithinLimits(std::mt19937* rng) const;
};

/// How a robot's files are read beyond the URDF and the profile.
struct RobotLoadOptions {
  /// Where `package://` mesh URIs are looked up (`--package-path`, ROS_PACKAGE_PATH).
  MeshPathOptions mesh_paths;
  /// An SRDF (MoveIt's semantic robot description) whose `<disable_collisions link1 link2/>`
  /// pairs are never checked against each other; empty: none.
  std::filesystem::path srdf;
};

/// Two links whose shapes are never checked against each other, and why ("srdf: Adjacent",
/// "adjacent", "always", "never", ...). link1 < link2.
struct DisabledLinkPair {
  std::string link1;
  std::string link2;
  std::string reason;

  bool operator==(const DisabledLinkPair&) const = default;
};

/// A loaded robot. Cheap to copy is not a goal; share it by const reference.
class RobotModel {
 public:
  /// Loads a URDF and its robot profile.
  /// @throws InputError naming the file, the line or key and the field when either file is
  ///         malformed or inconsistent (missing link, an arm chain that is not 6 or 7
  ///         revolute joints, NaN, a negative size, an unknown key), naming the link and the file
  ///         for a collision mesh that is missing or unreadable, and the SRDF's line for a
  ///         malformed SRDF or one naming an unknown link.
  static RobotModel Load(const std::filesystem::path& urdf, const std::filesystem::path& profile,
                         const RobotLoadOptions& options = {});

  /// Builds the robot from the texts of a URDF and of its profile, as Load does after reading
  /// them; the URDF's path is used in messages and to resolve relative mesh paths.
  /// @throws InputError as Load.
  static RobotModel Parse(const std::string& urdf_text, const std::filesystem::path& urdf,
                          const std::string& profile_text, const std::filesystem::path& profile,
                          const RobotLoadOptions& options = {});

  /// The shipped default robot: data/robots/justin_torso.urdf and its profile.
  static RobotModel LoadDefault();

  const std::string& name() const { return name_; }
  /// A hash of the URDF, profile, collision-mesh and SRDF contents: the robot's identity for
  /// map files and cached self-collision pairs.
  const std::string& identity() const { return identity_; }
  /// Link pairs never checked against each other beyond the collision world's own rules: the
  /// SRDF's (RobotLoadOptions::srdf, reason "srdf: ...") and those added by WithDisabledPairs;
  /// sorted by link names.
  const std::vector<DisabledLinkPair>& disabled_link_pairs() const { return disabled_pairs_; }
  /// True when the SRDF gave the disabled pairs.
  bool has_srdf() const { return has_srdf_; }

  /// This robot with `pairs` added to disabled_link_pairs (e.g. the sampled self-collision
  /// pairs, collision/self_collision.h); the identity is unchanged (the pairs follow from it).
  /// @throws InputError when a pair names a link the robot does not have.
  RobotModel WithDisabledPairs(const std::vector<DisabledLinkPair>& pairs) &&;
  const std::vector<RobotLink>& links() const { return links_; }
  const ArmChain& arm(Arm a) const { return arms_[Index(a)]; }

  /// Forward kinematics of one arm: the flange pose X_WF in the world.
  Eigen::Isometry3d FlangePose(Arm a, const JointVector& q) const;
  /// Forward kinematics of one arm: the TCP pose X_WT = X_WF * X_FT.
  Eigen::Isometry3d TcpPose(Arm a, const JointVector& q) const;
  /// The pose of the arm's base link in the world (fixed).
  const Eigen::Isometry3d& ArmBasePose(Arm a) const { return X_WB_[Index(a)]; }
  /// World poses of every link for the given arm configurations, indexed like links().
  void LinkPoses(const JointVector& q_left, const JointVector& q_right,
                 std::vector<Eigen::Isometry3d>* X_WL) const;
  /// The TCP pose X_WT and the geometric Jacobian: rows 0-2 the linear velocity of the TCP
  /// point, rows 3-5 the angular velocity, both in the world frame; one column per joint, the
  /// columns from the arm's dofs on zero.
  Eigen::Isometry3d TcpPoseAndJacobian(Arm a, const JointVector& q,
                                       Eigen::Matrix<double, 6, kArmDofs>* J_W) const;
  /// The world pose of joint i's frame (its URDF origin, before its own rotation) and its unit
  /// axis in the world, at configuration q. For IK geometry checks. Entries from the arm's dofs
  /// on hold the flange origin and a zero axis.
  void JointAxes(Arm a, const JointVector& q, std::array<Eigen::Vector3d, kArmDofs>* p_WJ,
                 std::array<Eigen::Vector3d, kArmDofs>* axis_W) const;

 private:
  /// The hot-path form of one arm's chain, fixed joints merged: T = X_prev_J[0] * R_0(q_0) *
  /// X_prev_J[1] * ... * R_{n-1}(q_{n-1}) * X_7F is the flange pose, n = dofs.
  struct ArmFk {
    int dofs = kArmDofs;
    std::array<Eigen::Isometry3d, kArmDofs> X_prev_J;
    std::array<Eigen::Vector3d, kArmDofs> axis;
    Eigen::Isometry3d X_7F = Eigen::Isometry3d::Identity();
  };
  friend class RobotModelLoader;

  std::string name_;
  std::string identity_;
  std::vector<DisabledLinkPair> disabled_pairs_;
  bool has_srdf_ = false;
  std::vector<RobotLink> links_;
  std::array<ArmChain, 2> arms_;
  std::array<Eigen::Isometry3d, 2> X_WB_;
  std::array<ArmFk, 2> fk_;
};

}  // namespace ctamp
