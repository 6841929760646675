#pragma once

// The collision backend interface (docs/ARCHITECTURE.md): one method to implement, so that search
// tests can use a scripted fake. The FCL implementation is FclCollisionWorld in fcl_world.h.

#include <array>
#include <string>
#include <vector>

#include "ctamp/collision/world_state.h"

namespace ctamp {

/// What moves the bodies of the colliding pairs of a state: the search's conflict analysis
/// (backjumping, docs/search.md) asks which earlier choices put them where they are.
struct CollisionMovers {
  /// False when the implementation cannot tell: the caller must then assume every body.
  bool known = false;
  /// By Index(arm): a link or the hand of this arm is in a colliding pair.
  std::array<bool, 2> arms{false, false};
  /// By Index(arm): a link of this arm other than its hand is in a colliding pair. Only those
  /// move when the arm reaches the same TCP pose with another arm angle or branch: the hand
  /// and what it holds stay where the TCP puts them.
  std::array<bool, 2> arm_links{false, false};
  /// The movable objects in colliding pairs (scene indices, sorted, each once), held or not.
  /// Fixed bodies and the torso are in none of these: nothing moves them.
  std::vector<int> objects;
};

/// What a movable object alone meets where a state puts it (CollisionChecker::ObjectCollides).
struct ObjectCollision {
  /// False when the implementation cannot tell: then nothing is claimed.
  bool known = false;
  /// The object overlaps a fixed body or another movable object that it may not touch.
  bool collides = false;
  /// With `collides`: the other movable object of the colliding pair found, -1 for a fixed
  /// body (fixed bodies are tested first).
  int other = -1;
};

/// Decides whether a world state is in collision.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  /// True when any two bodies that may not touch overlap: robot links with each other (the
  /// two arms, an arm with the torso beyond adjacent links), robot links with fixed bodies and
  /// movable objects, held objects with everything but the hand holding them, and movable
  /// objects with each other except an object and the one it stands on.
  virtual bool InCollision(const WorldState& state) const = 0;

  /// The same question when only `arm` (with what it holds) has moved since a collision-free
  /// state: implementations may check just the bodies moving with that arm (motion planning
  /// validity checks). The default checks everything.
  virtual bool ArmInCollision(const WorldState& state, Arm arm) const {
    (void)arm;
    return InCollision(state);
  }

  /// For reports (search traces): the colliding bodies in words, e.g. "bottle / glass"; empty
  /// when the implementation cannot tell. Slower than InCollision.
  virtual std::string DescribeCollisions(const WorldState& state) const {
    (void)state;
    return {};
  }

  /// For the search's early test of a placement: movable object `object` where `state` puts
  /// it, against the fixed bodies and the other movable objects only (never the robot), with
  /// the rules of InCollision. A colliding pair it finds is one InCollision finds too. The
  /// default cannot tell (`known` false).
  virtual ObjectCollision ObjectCollides(const WorldState& state, int object) const {
    (void)state;
    (void)object;
    return {};
  }

  /// For the search's conflict analysis: what moves the bodies that collide in `state`.
  /// Slower than InCollision. The default cannot tell (`known` false).
  virtual CollisionMovers CollidingMovers(const WorldState& state) const {
    (void)state;
    return {};
  }
};

}  // namespace ctamp
