#pragma once

// A fake CollisionChecker for tests and benchmarks of the motion module: obstacles are
// axis-aligned boxes in the joint space of one arm, so free space and passages are known
// exactly without FCL or a robot model.

#include <atomic>
#include <cstdint>
#include <vector>

#include "ctamp/collision/collision_checker.h"

namespace ctamp {

/// An axis-aligned box [lo, hi] in a 7-D joint space.
struct JointBox {
  JointVector lo = JointVector::Zero();
  JointVector hi = JointVector::Zero();
  /// True when q lies in the closed box.
  bool Contains(const JointVector& q) const {
    return (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
  }
};

/// The boxes grown by `margin` on every side. Planning against boxes grown by half the
/// validity step (OmplPlannerOptions::validity_resolution times the space's maximum extent)
/// guarantees that whole segments, not only their checked points, miss the original boxes:
/// every point of a checked segment lies within half a step of a checked point.
inline std::vector<JointBox> Inflate(std::vector<JointBox> boxes, double margin) {
  for (JointBox& box : boxes) {
    box.lo.array() -= margin;
    box.hi.array() += margin;
  }
  return boxes;
}

/// In collision when the configuration of `arm` lies in any of the boxes; ignores everything
/// else in the WorldState. Counts its calls. Thread-safe.
class JointBoxChecker final : public CollisionChecker {
 public:
  explicit JointBoxChecker(Arm arm, std::vector<JointBox> boxes = {})
      : arm_(arm), boxes_(std::move(boxes)) {}

  bool InCollision(const WorldState& state) const override {
    calls_.fetch_add(1, std::memory_order_relaxed);
    return InCollision(state.q[Index(arm_)]);
  }
  /// The same decision for a bare configuration of the arm (does not count).
  bool InCollision(const JointVector& q) const {
    for (const JointBox& box : boxes_) {
      if (box.Contains(q)) return true;
    }
    return false;
  }

  const std::vector<JointBox>& boxes() const { return boxes_; }
  /// Number of InCollision(WorldState) calls so far.
  std::int64_t calls() const { return calls_.load(std::memory_order_relaxed); }

 private:
  Arm arm_;
  std::vector<JointBox> boxes_;
  mutable std::atomic<std::int64_t> calls_{0};
};

}  // namespace ctamp
