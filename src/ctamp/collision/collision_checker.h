#pragma once

// The collision backend interface (docs/ARCHITECTURE.md): one method to implement, so that search
// tests can use a scripted fake. The FCL implementation is FclCollisionWorld in fcl_world.h.

#include <string>

#include "ctamp/collision/world_state.h"

namespace ctamp {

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
};

}  // namespace ctamp
