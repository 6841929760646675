#include "ctamp/motion/ompl_space.h"

#include <ompl/base/StateSampler.h>

namespace ctamp {
namespace {

namespace ob = ompl::base;

// OMPL's uniform sampler for real vector spaces, with its protected generator reseeded.
class SeededRealVectorSampler final : public ob::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ob::StateSpace* space, std::uint32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// The first `dofs` joints from the state, the others from `fixed`.
JointVector ReadState(const ob::State* state, int dofs, const JointVector& fixed) {
  const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  JointVector q = fixed;
  for (int i = 0; i < dofs; ++i) q[i] = values[i];
  return q;
}

}  // namespace

int PlannedDofs(const JointVector& lower, const JointVector& upper) {
  int n = kArmDofs;
  while (n > 1 && lower[n - 1] == upper[n - 1]) --n;
  return n;
}

OmplArmSpace::OmplArmSpace(const JointVector& lower, const JointVector& upper,
                           std::uint32_t sampler_seed, double validity_resolution)
    : dofs(PlannedDofs(lower, upper)),
      fixed(lower),
      space(std::make_shared<ob::RealVectorStateSpace>(dofs)) {
  ob::RealVectorBounds bounds(dofs);
  for (int i = 0; i < dofs; ++i) {
    bounds.setLow(i, lower[i]);
    bounds.setHigh(i, upper[i]);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededRealVectorSampler>(s, sampler_seed);
  });
  si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityCheckingResolution(validity_resolution);
}

ArmValidityChecker::ArmValidityChecker(const OmplArmSpace& arm_space, const JointVector& lower,
                                       const JointVector& upper, JointValidityFn is_valid)
    : ob::StateValidityChecker(arm_space.si.get()),
      dofs_(arm_space.dofs),
      fixed_(arm_space.fixed),
      lower_(lower),
      upper_(upper),
      is_valid_(std::move(is_valid)) {}

bool ArmValidityChecker::isValid(const ob::State* state) const {
  const JointVector q = ReadState(state, dofs_, fixed_);
  if ((q.array() < lower_.array()).any() || (q.array() > upper_.array()).any()) return false;
  ++checks_;
  return is_valid_(q);
}

void OmplArmSpace::ToOmpl(const JointVector& q, ob::State* state) const {
  double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < dofs; ++i) values[i] = q[i];
}

JointVector OmplArmSpace::FromOmpl(const ob::State* state) const {
  return ReadState(state, dofs, fixed);
}

std::uint32_t SubSeed(std::uint64_t seed, std::uint64_t stream) {
  // SplitMix64 finaliser of (seed, stream); the upper half has the best avalanche.
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z >> 32);
}

}  // namespace ctamp
