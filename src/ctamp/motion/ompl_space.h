#pragma once

// Internal to the motion module (not part of ctamp's API): the OMPL joint space of one arm,
// shared by OmplPathPlanner and SmoothPath.

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cstdint>
#include <memory>

#include "ctamp/motion/path_planner.h"

namespace ctamp {

/// The joints planned for limits [lower, upper]: all up to the last whose lower < upper (at
/// least 1). Trailing joints with lower == upper cannot move: a 6-DoF arm's unused 7th entry
/// (robot/arm.h), which is then neither sampled nor interpolated nor part of distances.
int PlannedDofs(const JointVector& lower, const JointVector& upper);

/// A PlannedDofs-dimensional RealVectorStateSpace bounded by the joint limits whose state
/// sampler is seeded with `sampler_seed` (OMPL's default sampler draws its seed from a
/// process-wide stream), and its SpaceInformation with the given validity resolution. No
/// validity checker yet, not set up.
struct OmplArmSpace {
  OmplArmSpace(const JointVector& lower, const JointVector& upper, std::uint32_t sampler_seed,
               double validity_resolution);
  /// Copies q's planned joints into a state of `space`.
  void ToOmpl(const JointVector& q, ompl::base::State* state) const;
  /// Reads a state of `space`; the joints not planned are at their (fixed) lower limits.
  JointVector FromOmpl(const ompl::base::State* state) const;

  int dofs = kArmDofs;  ///< PlannedDofs(lower, upper)
  JointVector fixed;    ///< lower: the values of the joints not planned
  std::shared_ptr<ompl::base::RealVectorStateSpace> space;
  ompl::base::SpaceInformationPtr si;
};

/// An OMPL StateValidityChecker over a JointValidityFn that counts its collision checks.
/// States outside [lower, upper] are invalid without a check.
class ArmValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  ArmValidityChecker(const OmplArmSpace& arm_space, const JointVector& lower,
                     const JointVector& upper, JointValidityFn is_valid);
  bool isValid(const ompl::base::State* state) const override;
  /// Calls of the validity function so far.
  std::int64_t checks() const { return checks_; }

 private:
  int dofs_;           // OmplArmSpace::dofs
  JointVector fixed_;  // OmplArmSpace::fixed (not the space itself: it owns this checker)
  JointVector lower_;
  JointVector upper_;
  mutable JointValidityFn is_valid_;
  mutable std::int64_t checks_ = 0;
};

/// A 32-bit seed for OMPL's generators (std::mt19937) derived from a 64-bit seed and a
/// stream number, so that the sampler, the planner and the simplifier get unrelated streams.
std::uint32_t SubSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace ctamp
