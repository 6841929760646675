#include "ctamp/motion/smoothing.h"

#include <fmt/format.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include <chrono>
#include <cmath>

#include "ctamp/common/error.h"
#include "ctamp/motion/ompl_path_planner.h"
#include "ctamp/motion/ompl_space.h"

namespace ctamp {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL's PathSimplifier keeps its generator in the protected member rng_, default-seeded
// from a process-wide stream; reseeding it makes the shortcuts reproducible.
class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

}  // namespace

void SmoothingOptions::Validate() const {
  const auto fail = [](const char* field, const std::string& what) {
    throw InputError("SmoothingOptions", 0, field, what);
  };
  if (max_rounds < 1) fail("max_rounds", fmt::format("must be >= 1, got {}", max_rounds));
  if (max_steps < 0) fail("max_steps", fmt::format("must be >= 0, got {}", max_steps));
  if (max_empty_steps < 0) {
    fail("max_empty_steps", fmt::format("must be >= 0, got {}", max_empty_steps));
  }
  if (!(range_ratio > 0 && range_ratio <= 1)) {
    fail("range_ratio", fmt::format("must lie in (0, 1], got {}", range_ratio));
  }
  if (!(snap_to_vertex >= 0 && snap_to_vertex < 1)) {
    fail("snap_to_vertex", fmt::format("must lie in [0, 1), got {}", snap_to_vertex));
  }
  if (!(validity_resolution > 0 && validity_resolution <= 1)) {
    fail("validity_resolution", fmt::format("must lie in (0, 1], got {}", validity_resolution));
  }
}

std::string SmoothingSummary::BriefReport() const {
  return fmt::format(
      "smoothing: length {:.4f} -> {:.4f} rad, {} waypoints, {} rounds, {} "
      "validity checks, {:.3f} ms",
      length_before, length_after, waypoints.size(), rounds, validity_checks, time_s * 1e3);
}

SmoothingSummary SmoothPath(const JointPath& path, const JointValidityFn& is_valid,
                            const JointVector& lower, const JointVector& upper,
                            const SmoothingOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  options.Validate();
  if (path.empty()) throw InputError("SmoothPath", 0, "path", "must hold at least one waypoint");
  for (int j = 0; j < kArmDofs; ++j) {
    if (!std::isfinite(lower[j]) || !std::isfinite(upper[j]) || lower[j] > upper[j]) {
      throw InputError("SmoothPath", 0, fmt::format("limits[{}]", j),
                       fmt::format("need finite lower <= upper, got [{}, {}]", lower[j], upper[j]));
    }
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    for (int j = 0; j < kArmDofs; ++j) {
      if (!(path[i][j] >= lower[j] && path[i][j] <= upper[j])) {
        throw InputError(
            "SmoothPath", 0, fmt::format("path[{}][{}]", i, j),
            fmt::format("{} is not within the limits [{}, {}]", path[i][j], lower[j], upper[j]));
      }
    }
  }
  QuietOmplLogs();

  SmoothingSummary summary;
  summary.length_before = PathLength(path);
  OmplArmSpace arm_space(lower, upper, SubSeed(options.seed, 3), options.validity_resolution);
  auto validity = std::make_shared<ArmValidityChecker>(arm_space, lower, upper, is_valid);
  arm_space.si->setStateValidityChecker(validity);
  arm_space.si->setup();

  og::PathGeometric omplpath(arm_space.si);
  {
    ob::State* state = arm_space.si->allocState();
    for (const JointVector& q : path) {
      arm_space.ToOmpl(q, state);
      omplpath.append(state);
    }
    arm_space.si->freeState(state);
  }
  SeededSimplifier simplifier(arm_space.si, SubSeed(options.seed, 4));
  const auto steps = static_cast<unsigned>(options.max_steps);
  const auto empty_steps = static_cast<unsigned>(options.max_empty_steps);
  while (summary.rounds < options.max_rounds && omplpath.getStateCount() > 2) {
    ++summary.rounds;
    bool changed = simplifier.reduceVertices(omplpath, steps, empty_steps, options.range_ratio);
    changed |= simplifier.shortcutPath(omplpath, steps, empty_steps, options.range_ratio,
                                       options.snap_to_vertex);
    changed |= simplifier.collapseCloseVertices(omplpath, steps, empty_steps);
    if (!changed) break;
  }

  summary.waypoints.reserve(omplpath.getStateCount());
  for (std::size_t i = 0; i < omplpath.getStateCount(); ++i) {
    summary.waypoints.push_back(arm_space.FromOmpl(omplpath.getState(i)));
  }
  summary.waypoints.front() = path.front();
  summary.waypoints.back() = path.back();
  summary.length_after = PathLength(summary.waypoints);
  summary.validity_checks = validity->checks();
  summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

JointPath InterpolatePath(const JointPath& path, double max_spacing) {
  if (!(max_spacing > 0) || std::isinf(max_spacing)) {
    throw InputError("InterpolatePath", 0, "max_spacing",
                     fmt::format("must be positive and finite, got {}", max_spacing));
  }
  // Written by hand: OMPL's PathGeometric::interpolate takes a total waypoint count, not a
  // spacing, and would need a SpaceInformation for plain linear interpolation.
  JointPath out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const JointVector& a = path[i - 1];
    const JointVector& b = path[i];
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / max_spacing)));
    for (int k = 1; k < pieces; ++k) out.push_back(a + (b - a) * (double(k) / pieces));
    out.push_back(b);
  }
  return out;
}

}  // namespace ctamp
