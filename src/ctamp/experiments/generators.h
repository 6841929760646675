#pragma once

// The randomised instances of the six experiments of §VIII-B: the shipped scene of each task
// with its objects' initial poses drawn at random on the table (seeded), and for the rejection
// experiments (4, 5, 6) one object drawn where the arm that must grasp it cannot reach it.
// Reach regions are stated in generators.cc and docs/RESULTS.md.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ctamp/scene/scene.h"

namespace ctamp {

/// The experiments of §VIII-B, numbered as in the paper.
enum class ExperimentKind {
  kPickPlace = 1,        ///< Exp. 1: three cups to the rack with the left arm (Fig. 16)
  kStacking = 2,         ///< Exp. 2: stacking three cups (Fig. 17)
  kFillGlass = 3,        ///< Exp. 3: filling a glass, six actions of §VII-C.2 (Fig. 18)
  kRejectPickPlace = 4,  ///< Exp. 4: as 1, one cup out of the left arm's reach (Fig. 19)
  kRejectStacking = 5,   ///< Exp. 5: as 2, one cup out of the left arm's reach (Fig. 20)
  kRejectFillGlass = 6,  ///< Exp. 6: as 3, the bottle out of the right arm's reach (Fig. 21)
};
inline constexpr std::array<ExperimentKind, 6> kAllExperiments{
    ExperimentKind::kPickPlace,      ExperimentKind::kStacking,
    ExperimentKind::kFillGlass,      ExperimentKind::kRejectPickPlace,
    ExperimentKind::kRejectStacking, ExperimentKind::kRejectFillGlass};

/// "pick-place", "stacking", "fill-glass", "reject-pick-place", ...
std::string_view ToString(ExperimentKind kind);
/// The inverse of ToString; nullopt for any other text.
std::optional<ExperimentKind> ParseExperimentKind(std::string_view text);
/// Whether the instances are built to be infeasible (experiments 4, 5, 6).
bool IsRejection(ExperimentKind kind);
/// The shipped scene and sequence the experiment uses: "pick_place", "stacking", "fill_glass".
std::string_view TaskName(ExperimentKind kind);

/// One randomised instance: the scene and what was biased.
struct ExperimentInstance {
  Scene scene;
  /// For rejection experiments the object placed out of reach ("cup2"); empty otherwise.
  std::string unreachable_object;
};

/// Draws the instance of `kind` for `seed` from the task's shipped scene `base` (loaded from
/// data/scenes/<TaskName>.yaml). The same seed gives the same instance, bit for bit (a
/// mt19937_64 stream turned into doubles by hand, not by the library's distributions, whose
/// output is implementation-defined).
/// @throws InputError when `base` lacks an object the task needs.
ExperimentInstance GenerateInstance(ExperimentKind kind, const Scene& base, std::uint64_t seed);

/// Horizontal distance from an arm's shoulder (the default robot's, world frame) beyond which
/// a cup's top grasp (pick-place) or a side grasp (stacking's cups, fill-glass's bottle) is out
/// of reach: the wrist cannot get there with upper arm + forearm = 0.79 m. Used by the
/// rejection generators; exposed for the tests.
inline constexpr double kTopGraspUnreachable = 0.75;
inline constexpr double kSideGraspUnreachable = 0.90;
/// Stacking cups are drawn at most this far (horizontally) from the left shoulder.
inline constexpr double kStackingMaxReach = 0.60;
/// The default robot's shoulder centres (x, y) in the world: left at +y, right at -y.
inline constexpr std::array<double, 2> kLeftShoulderXy{0.35, 0.256};
inline constexpr std::array<double, 2> kRightShoulderXy{0.35, -0.256};

}  // namespace ctamp
