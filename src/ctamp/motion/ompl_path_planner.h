#pragma once

// PathPlanner on OMPL 1.5: RRTConnect (default) or RRT in the moving arm's 7-D joint space,
// with validity through a CollisionChecker. Paper §VIII-B; docs/motion.md.

#include <cstdint>
#include <string_view>

#include "ctamp/collision/collision_checker.h"
#include "ctamp/motion/path_planner.h"

namespace ctamp {

/// Which OMPL planner runs when the straight line is blocked.
enum class PlannerAlgorithm {
  kRrtConnect,  ///< ompl::geometric::RRTConnect (bidirectional; the default)
  kRrt,         ///< ompl::geometric::RRT (unidirectional with goal bias; the paper's baseline)
};

/// "rrt_connect" or "rrt".
std::string_view ToString(PlannerAlgorithm algorithm);

/// Options of OmplPathPlanner. Aggregate with defaults; checked by Validate().
struct OmplPlannerOptions {
  /// The planner used when the straight segment is not valid.
  PlannerAlgorithm algorithm = PlannerAlgorithm::kRrtConnect;
  /// Collision-checking step along motions as a fraction of the joint space's maximum extent
  /// (OMPL's setStateValidityCheckingResolution), in (0, 1]. 0.005 as MoveIt, not OMPL's 0.01,
  /// which is coarse for arms.
  double validity_resolution = 0.005;
  /// The planner's maximum motion length (OMPL's range) in radians; 0 lets OMPL choose
  /// (0.2 of the space's maximum extent). Must be >= 0.
  double range = 0;
  /// RRT only: probability of sampling the goal, in [0, 1].
  double goal_bias = 0.05;
  /// Check the straight joint-space segment first and return it when valid.
  bool try_straight_line = true;
  /// Stop (status kTimeout) after this many validity checks; 0 for no limit. Unlike a time
  /// limit this budget does not depend on the machine, so results stay reproducible.
  std::int64_t max_validity_checks = 0;

  /// @throws InputError (file "OmplPlannerOptions") naming the field out of range.
  void Validate() const;
};

/// RRTConnect / RRT from OMPL. Validity: the start state is checked whole with
/// CollisionChecker::InCollision; the goal and every configuration along the path with
/// ArmInCollision (only the bodies moving with the arm), at options.validity_resolution.
///
/// History-independent randomness: each call seeds its own
/// state sampler and planner from PathSeed(request.seed, arm, q_start, q_goal), so the same
/// request always gives the same path, whatever was planned before or concurrently, as long
/// as it finishes within its time budget (a time-out depends on the machine's speed; use
/// max_validity_checks for a reproducible budget).
///
/// Thread safety: PlanPath may be called from several threads at once. Each call builds its
/// own OMPL state space, space information, planner and problem definition; the only shared
/// OMPL state is its log level (switched off once) and its mutex-protected generator of
/// default seeds. OMPL objects draw their default seeds from it when constructed, but the
/// sampler's and the planner's generators are reseeded from PathSeed at once; the one
/// generator left unseeded (GNAT's pivot choice) only shapes the nearest-neighbour index,
/// whose queries are exact, so it does not change the result. The CollisionChecker must
/// allow concurrent const InCollision calls.
class OmplPathPlanner final : public PathPlanner {
 public:
  /// @param checker must outlive the planner.
  /// @throws InputError when options.Validate() does.
  explicit OmplPathPlanner(const CollisionChecker& checker, OmplPlannerOptions options = {});

  PathResult PlanPath(const PathRequest& request) const override;

  const OmplPlannerOptions& options() const { return options_; }

 private:
  const CollisionChecker& checker_;
  OmplPlannerOptions options_;
};

/// Switches OMPL's console output off (ompl::msg::LOG_NONE) the first time it is called;
/// later calls do nothing, so a program may re-enable OMPL logs afterwards. Thread-safe.
/// OmplPathPlanner and SmoothPath call it.
void QuietOmplLogs();

}  // namespace ctamp
