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

/// A 7-D RealVectorStateSpace bounded by the joint limits whose state sampler is seeded with
/// `sampler_seed` (OMPL's default sampler draws its seed from a process-wide stream), and its
/// SpaceInformation with the given validity resolution. No validity checker yet, not set up.
struct OmplArmSpace {
  OmplArmSpace(const JointVector& lower, const JointVector& upper, std::uint32_t sampler_seed,
               double validity_resolution);
  std::shared_ptr<ompl::base::RealVectorStateSpace> space;
  ompl::base::SpaceInformationPtr si;
};

/// An OMPL StateValidityChecker over a JointValidityFn that counts its collision checks.
/// States outside [lower, upper] are invalid without a check.
class ArmValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  ArmValidityChecker(ompl::base::SpaceInformation* si, const JointVector& lower,
                     const JointVector& upper, JointValidityFn is_valid);
  bool isValid(const ompl::base::State* state) const override;
  /// Calls of the validity function so far.
  std::int64_t checks() const { return checks_; }

 private:
  JointVector lower_;
  JointVector upper_;
  mutable JointValidityFn is_valid_;
  mutable std::int64_t checks_ = 0;
};

/// Copies q into a RealVectorStateSpace state of dimension 7.
void ToOmpl(const JointVector& q, ompl::base::State* state);
/// Reads a RealVectorStateSpace state of dimension 7.
JointVector FromOmpl(const ompl::base::State* state);

/// A 32-bit seed for OMPL's generators (std::mt19937) derived from a 64-bit seed and a
/// stream number, so that the sampler, the planner and the simplifier get unrelated streams.
std::uint32_t SubSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace ctamp
