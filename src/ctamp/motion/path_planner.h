#pragma once

// The path-planning backend interface (docs/ARCHITECTURE.md): one method, so that search tests can
// run on the scripted FakePathPlanner (fake_path_planner.h) without OMPL. The OMPL implementation
// is OmplPathPlanner in ompl_path_planner.h. Paper §VIII-B: a path is planned in the moving arm's
// joint space towards every explored configuration; smoothing comes only once a whole plan is
// found (smoothing.h).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/collision/collision_checker.h"
#include "ctamp/collision/world_state.h"
#include "ctamp/robot/arm.h"

namespace ctamp {

/// A joint-space path: waypoints from the start to the goal configuration, joined by straight
/// segments in joint space.
using JointPath = std::vector<JointVector>;

/// The outcome of one path-planning call. Expected outcomes, not errors (tier 3 of
/// docs/ARCHITECTURE.md).
enum class PathStatus {
  kSolved,        ///< waypoints hold a valid path from start to goal
  kStartInvalid,  ///< the start is in collision or outside the joint limits
  kGoalInvalid,   ///< the goal is in collision or outside the joint limits
  kTimeout,       ///< no path within the time budget, the deadline or the validity-check
                  ///< budget, or the request's interrupt flag was set
};

/// "solved", "start_invalid", "goal_invalid", "timeout".
std::string_view ToString(PathStatus status);

/// One path-planning problem: move `arm` from `q_start` to `q_goal` while everything else
/// stays as in `world`.
struct PathRequest {
  using Clock = std::chrono::steady_clock;

  /// The moving arm.
  Arm arm = Arm::kLeft;
  /// Start and goal configurations of the moving arm.
  JointVector q_start = JointVector::Zero();
  JointVector q_goal = JointVector::Zero();
  /// The rest of the world: the other arm, the objects, what each hand holds. The moving
  /// arm's entry world.q[Index(arm)] is ignored and replaced by each configuration checked.
  WorldState world;
  /// Joint limits of the moving arm (ArmChain::LowerLimits()/UpperLimits()); lower <= upper.
  JointVector lower = JointVector::Constant(-3.14159265358979);
  JointVector upper = JointVector::Constant(3.14159265358979);
  /// Time budget of this call in seconds, > 0; +infinity leaves only the deadline.
  double time_limit_s = 1.0;
  /// An absolute deadline handed down by the caller (the search's remaining budget, as OMPL's
  /// PlannerTerminationCondition); the call stops at the earlier of the two.
  Clock::time_point deadline = Clock::time_point::max();
  /// Optional stop flag (InterruptFlag() in common/interrupt.h), polled with the deadline:
  /// once set, the call stops as at its deadline (status kTimeout).
  const std::atomic<bool>* interrupt = nullptr;
  /// The run's seed. The planner derives this call's randomness from it and from the two
  /// configurations (PathSeed), never from earlier calls (docs/INTERPRETATIONS.md, history
  /// independence).
  std::uint64_t seed = 0;
};

/// The answer to a PathRequest.
struct [[nodiscard]] PathResult {
  PathStatus status = PathStatus::kTimeout;
  /// From q_start to q_goal inclusive when solved (a raw, unsmoothed path); empty otherwise.
  JointPath waypoints;
  /// True when the straight joint-space segment was valid and no planner ran.
  bool straight_line = false;
  /// Wall-clock time of the call, seconds.
  double planning_time_s = 0;
  /// Number of configurations checked for collision (calls of CollisionChecker::InCollision
  /// for the start, ArmInCollision for the goal and every other configuration), including
  /// the straight line.
  std::int64_t validity_checks = 0;
  /// Why the call failed, in words; empty when solved.
  std::string message;

  bool solved() const { return status == PathStatus::kSolved; }
  /// One line: status, waypoint count, time and checks.
  std::string BriefReport() const;
};

/// Plans joint-space paths for one arm. Implementations must allow concurrent PlanPath calls
/// from several threads on different requests.
class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  /// Plans a collision-free path for request.arm from q_start to q_goal.
  /// @throws InputError when the request holds NaN or infinite joint values or limits,
  ///         lower > upper, or a time limit that is not positive (NaN included).
  virtual PathResult PlanPath(const PathRequest& request) const = 0;
};

/// Throws InputError (file "PathRequest") when `request` breaks the contract above.
void ValidatePathRequest(const PathRequest& request);

/// The seed of one path-planning call: a hash of the run seed, the arm and the bit patterns of
/// both configurations (order matters). Equal inputs give equal seeds on every platform.
std::uint64_t PathSeed(std::uint64_t run_seed, Arm arm, const JointVector& q_from,
                       const JointVector& q_to);

/// Decides whether one configuration of a moving arm is valid (collision-free).
using JointValidityFn = std::function<bool(const JointVector&)>;

/// The validity function of `arm` moving in `world`: true when
/// `checker.ArmInCollision(state, arm)` is false for `world` with the arm's configuration
/// replaced by the argument. Like ArmInCollision it assumes that the rest of `world` is
/// collision free (check one configuration with InCollision first; OmplPathPlanner does so
/// with the start). The function owns a copy of `world` and refers to `checker`, which must
/// outlive it. One function object must not be called from two threads at once; copies of it
/// are independent.
JointValidityFn MakeArmValidity(const CollisionChecker& checker, const WorldState& world, Arm arm);

/// Sum of the Euclidean joint-space lengths of the segments of `path` (0 for < 2 waypoints).
double PathLength(const JointPath& path);

}  // namespace ctamp
