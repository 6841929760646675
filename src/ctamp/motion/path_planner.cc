#include "ctamp/motion/path_planner.h"

#include <fmt/format.h>

#include <bit>
#include <cmath>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

// SplitMix64's finaliser (Steele et al. 2014): a cheap bijective mixer with full avalanche,
// so that nearby configurations get unrelated seeds. std::hash<double> is unspecified and may
// differ between standard libraries; this does not.
std::uint64_t Mix(std::uint64_t h, std::uint64_t v) {
  std::uint64_t z = h + 0x9e3779b97f4a7c15ULL + v;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void DemandFinite(const JointVector& q, const char* field) {
  for (int i = 0; i < kArmDofs; ++i) {
    if (!std::isfinite(q[i])) {
      throw InputError("PathRequest", 0, fmt::format("{}[{}]", field, i),
                       fmt::format("must be finite, got {}", q[i]));
    }
  }
}

}  // namespace

std::string_view ToString(PathStatus status) {
  switch (status) {
    case PathStatus::kSolved:
      return "solved";
    case PathStatus::kStartInvalid:
      return "start_invalid";
    case PathStatus::kGoalInvalid:
      return "goal_invalid";
    case PathStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

std::string PathResult::BriefReport() const {
  std::string line = fmt::format(
      "path {}: {} waypoints{}, {:.3f} ms, {} validity checks", ToString(status), waypoints.size(),
      straight_line ? " (straight line)" : "", planning_time_s * 1e3, validity_checks);
  if (!message.empty()) line += " — " + message;
  return line;
}

void ValidatePathRequest(const PathRequest& request) {
  DemandFinite(request.q_start, "q_start");
  DemandFinite(request.q_goal, "q_goal");
  DemandFinite(request.lower, "lower");
  DemandFinite(request.upper, "upper");
  for (int i = 0; i < kArmDofs; ++i) {
    if (request.lower[i] > request.upper[i]) {
      throw InputError(
          "PathRequest", 0, fmt::format("lower[{}]", i),
          fmt::format("lower limit {} exceeds upper limit {}", request.lower[i], request.upper[i]));
    }
  }
  if (!(request.time_limit_s > 0)) {
    throw InputError("PathRequest", 0, "time_limit_s",
                     fmt::format("must be positive, got {}", request.time_limit_s));
  }
}

std::uint64_t PathSeed(std::uint64_t run_seed, Arm arm, const JointVector& q_from,
                       const JointVector& q_to) {
  // Adding 0.0 maps -0.0 to +0.0, so that equal angles hash equally.
  std::uint64_t h = Mix(run_seed, static_cast<std::uint64_t>(Index(arm)));
  for (int i = 0; i < kArmDofs; ++i) h = Mix(h, std::bit_cast<std::uint64_t>(q_from[i] + 0.0));
  for (int i = 0; i < kArmDofs; ++i) h = Mix(h, std::bit_cast<std::uint64_t>(q_to[i] + 0.0));
  return h;
}

JointValidityFn MakeArmValidity(const CollisionChecker& checker, const WorldState& world, Arm arm) {
  return [&checker, world = WorldState(world), arm](const JointVector& q) mutable {
    world.q[Index(arm)] = q;
    return !checker.ArmInCollision(world, arm);
  };
}

double PathLength(const JointPath& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

}  // namespace ctamp
