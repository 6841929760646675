#pragma once

// The FCL implementation of CollisionChecker: robot links, hands, fixed bodies and movable
// objects of one scene, with the allowed-contact rules of a manipulation task.

#include <Eigen/Geometry>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/collision/collision_checker.h"
#include "ctamp/collision/world_state.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"

namespace ctamp {

/// Options of FclCollisionWorld.
struct FclWorldOptions {
  /// Resting contact: a movable object is shrunk by this much (radius, and each end of its
  /// height) when it is checked against the fixed bodies, so that an object standing on a
  /// surface, or lying 1 mm above it, does not collide with it. Metres, >= 0.
  double resting_tolerance = 1e-3;
  /// Two robot links are checked against each other only when at least this many movable
  /// joints separate them in the kinematic tree (1 would check adjacent links; links joined
  /// by fixed joints count as one body and are never checked). >= 1.
  int min_link_separation = 2;
  /// Like MoveIt's "default" collisions: robot shape pairs that overlap at the zero
  /// configuration of both arms (e.g. a shoulder sphere inside its mounting flange) are never
  /// checked.
  bool ignore_pairs_colliding_at_zero = true;
  /// How collision meshes are checked: as FCL BVH models of their triangles (exact), or as
  /// their convex hulls (Qhull; conservative, faster: docs/PERFORMANCE.md "Collision meshes").
  enum class Meshes { kBvh, kConvexHull };
  Meshes meshes = Meshes::kConvexHull;

  /// @throws InputError ("FclWorldOptions") for a negative or non-finite tolerance or a
  ///         separation below 1.
  void Validate() const;
};

/// A collision shape placed in the world, for the viewer and the search.
struct ShapePose {
  enum class Owner { kRobot, kHand, kFixedBody, kObject };
  /// The link name (with "#k" when the link has several shapes), "<arm>_hand", the fixed body
  /// or the object name.
  std::string name;
  Owner owner = Owner::kRobot;
  /// Type and size as CollisionShape documents them; shape.X_LS is the shape in its owner's
  /// frame (link, TCP, body centre, object frame).
  CollisionShape shape;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
};

/// Collision checking with FCL 0.7 (binary `collide`, never distance).
///
/// Bodies: every collision shape of every robot link (both arms and the torso; meshes as BVH
/// models or convex hulls, FclWorldOptions::meshes), each hand's box
/// (ArmChain::hand, in the TCP frame), the fixed bodies (in an FCL dynamic AABB tree, built
/// once) and the movable objects as cylinders; a held object moves with its hand
/// (WorldState::held, X_TO).
///
/// Allowed contacts (pairs never checked):
///  * robot links closer than FclWorldOptions::min_link_separation joints, pairs that
///    overlap at the zero configuration, the robot's disabled link pairs (SRDF, sampled);
///    fixed bodies with each other;
///  * the hand of an arm, and the links rigidly attached to its tip, with the object that arm
///    holds or is `touching`;
///  * an object with the object it stands on (WorldState::stands_on; also while the upper one
///    is still held, at the release of a stack);
///  * movable objects with fixed bodies within FclWorldOptions::resting_tolerance.
/// A held object may touch nothing else. The torso's collisions with the fixed bodies do not
/// depend on the state; they are computed once and reported by every full check.
///
/// Thread safety: every query is const and may run concurrently from several threads on one
/// world. The model (geometries, AABB tree of fixed bodies, pair lists) is immutable after
/// construction; the per-query data (link poses, FCL query objects with their own geometry
/// copies) lives in scratch buffers taken from a small mutex-guarded pool, one per concurrent
/// caller, so the hot path neither allocates nor shares mutable state.
class FclCollisionWorld : public CollisionChecker {
 public:
  /// Builds the world. `robot` and `scene` must outlive it.
  /// @throws InputError when `options` are invalid.
  FclCollisionWorld(const RobotModel& robot, const Scene& scene, FclWorldOptions options = {});
  /// The robot it was built for.
  const RobotModel& robot() const { return robot_; }
  ~FclCollisionWorld() override;
  FclCollisionWorld(const FclCollisionWorld&) = delete;
  FclCollisionWorld& operator=(const FclCollisionWorld&) = delete;

  /// CollisionChecker: true when any pair that may not touch overlaps. `state.X_WO` must have
  /// one pose per scene object.
  bool InCollision(const WorldState& state) const override;

  /// Only the bodies that move with `arm` (its links, its hand and the object it holds)
  /// against everything else, and only that arm's forward kinematics: the cheap check of a
  /// motion planner moving one arm. Assumes the rest of `state` is collision free.
  bool ArmInCollision(const WorldState& state, Arm arm) const override;

  /// Every colliding pair (names as in ShapePose), sorted, each pair once with the names in
  /// order. Slower than InCollision (no early exit); for reports.
  std::vector<std::pair<std::string, std::string>> CollidingPairs(const WorldState& state) const;
  /// The robot link pairs this world checks against each other, by link name (a hand counts
  /// as its arm's tip link), each ordered, sorted, unique.
  std::vector<std::pair<std::string, std::string>> CheckedRobotLinkPairs() const;
  /// Of CheckedRobotLinkPairs, those in collision in `state` (self-collisions only).
  std::vector<std::pair<std::string, std::string>> CollidingRobotLinkPairs(
      const WorldState& state) const;
  /// The colliding pairs as "a / b, c / d".
  std::string DescribeCollisions(const WorldState& state) const override;
  /// The object against the fixed bodies, then against the other movable objects (always
  /// `known`).
  ObjectCollision ObjectCollides(const WorldState& state, int object) const override;
  /// The arms and movable objects in the pairs CollidingPairs lists (always `known`).
  CollisionMovers CollidingMovers(const WorldState& state) const override;

  /// The world pose of every shape (robot links, hands, fixed bodies, objects) in `state`.
  std::vector<ShapePose> ShapePoses(const WorldState& state) const;

  /// Robot shape pairs left out by ignore_pairs_colliding_at_zero (names), for reports.
  const std::vector<std::pair<std::string, std::string>>& IgnoredRobotPairs() const {
    return ignored_robot_pairs_;
  }

  const FclWorldOptions& options() const { return options_; }

  struct Model;    // the immutable part (fcl_world.cc)
  struct Scratch;  // per-query buffers (fcl_world.cc)

 private:
  /// Borrows a scratch buffer from the pool; returns it on destruction.
  class Lease;
  std::unique_ptr<Scratch> Acquire() const;
  void Release(std::unique_ptr<Scratch> scratch) const;

  const RobotModel& robot_;
  const Scene& scene_;
  FclWorldOptions options_;
  std::unique_ptr<Model> model_;  // immutable once the constructor returns
  std::vector<std::pair<std::string, std::string>> ignored_robot_pairs_;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<Scratch>> pool_;
};

/// The scene's initial state: its initial arm configurations and object poses, empty hands.
WorldState InitialWorldState(const Scene& scene);

}  // namespace ctamp
