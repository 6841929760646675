#include "ctamp/motion/ompl_path_planner.h"

#include <fmt/format.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/motion/ompl_space.h"

namespace ctamp {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

// OMPL's RRT and RRTConnect keep their generator in the protected member rng_, default-seeded
// from a process-wide stream; this subclass reseeds it so that the planner's choices depend
// only on the seed it is given.
template <class Planner>
class SeededPlanner : public Planner {
 public:
  SeededPlanner(const ob::SpaceInformationPtr& si, std::uint32_t seed) : Planner(si) {
    this->rng_.setLocalSeed(seed);
  }
};

ob::PlannerPtr MakePlanner(const OmplPlannerOptions& options, const ob::SpaceInformationPtr& si,
                           std::uint32_t seed) {
  switch (options.algorithm) {
    case PlannerAlgorithm::kRrt: {
      auto rrt = std::make_shared<SeededPlanner<og::RRT>>(si, seed);
      rrt->setGoalBias(options.goal_bias);
      if (options.range > 0) rrt->setRange(options.range);
      return rrt;
    }
    case PlannerAlgorithm::kRrtConnect: {
      auto rrt = std::make_shared<SeededPlanner<og::RRTConnect>>(si, seed);
      if (options.range > 0) rrt->setRange(options.range);
      return rrt;
    }
  }
  CTAMP_DEMAND_MSG(false, "unknown PlannerAlgorithm");
}

PathResult Finish(PathResult result, Clock::time_point t0, const ArmValidityChecker& validity,
                  std::int64_t full_checks) {
  result.planning_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  result.validity_checks = full_checks + validity.checks();
  return result;
}

}  // namespace

std::string_view ToString(PlannerAlgorithm algorithm) {
  switch (algorithm) {
    case PlannerAlgorithm::kRrtConnect:
      return "rrt_connect";
    case PlannerAlgorithm::kRrt:
      return "rrt";
  }
  return "unknown";
}

void OmplPlannerOptions::Validate() const {
  const auto fail = [](const char* field, const std::string& what) {
    throw InputError("OmplPlannerOptions", 0, field, what);
  };
  if (!(validity_resolution > 0 && validity_resolution <= 1)) {
    fail("validity_resolution", fmt::format("must lie in (0, 1], got {}", validity_resolution));
  }
  if (!(range >= 0) || std::isinf(range)) {
    fail("range", fmt::format("must be finite and >= 0, got {}", range));
  }
  if (!(goal_bias >= 0 && goal_bias <= 1)) {
    fail("goal_bias", fmt::format("must lie in [0, 1], got {}", goal_bias));
  }
  if (max_validity_checks < 0) {
    fail("max_validity_checks", fmt::format("must be >= 0, got {}", max_validity_checks));
  }
  if (algorithm != PlannerAlgorithm::kRrt && algorithm != PlannerAlgorithm::kRrtConnect) {
    fail("algorithm", "unknown planner");
  }
}

void QuietOmplLogs() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

OmplPathPlanner::OmplPathPlanner(const CollisionChecker& checker, OmplPlannerOptions options)
    : checker_(checker), options_(options) {
  options_.Validate();
  QuietOmplLogs();
}

PathResult OmplPathPlanner::PlanPath(const PathRequest& request) const {
  const Clock::time_point t0 = Clock::now();
  ValidatePathRequest(request);
  const auto budget = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(std::min(request.time_limit_s, 1e6)));
  const Clock::time_point deadline = std::min(request.deadline, t0 + budget);

  const std::uint64_t seed = PathSeed(request.seed, request.arm, request.q_start, request.q_goal);
  OmplArmSpace arm_space(request.lower, request.upper, SubSeed(seed, 1),
                         options_.validity_resolution);
  auto validity =
      std::make_shared<ArmValidityChecker>(arm_space, request.lower, request.upper,
                                           MakeArmValidity(checker_, request.world, request.arm));
  arm_space.si->setStateValidityChecker(validity);
  arm_space.si->setup();

  PathResult result;
  ob::ScopedState<> start(arm_space.space);
  ob::ScopedState<> goal(arm_space.space);
  arm_space.ToOmpl(request.q_start, start.get());
  arm_space.ToOmpl(request.q_goal, goal.get());
  const auto within = [&](const JointVector& q) {
    return (q.array() >= request.lower.array()).all() && (q.array() <= request.upper.array()).all();
  };
  if (!within(request.q_start)) {
    result.status = PathStatus::kStartInvalid;
    result.message = "start outside the joint limits";
    return Finish(std::move(result), t0, *validity, 0);
  }
  // The whole start state is checked once; from then on only the moving arm's bodies.
  std::int64_t full_checks = 1;
  WorldState start_state = request.world;
  start_state.q[Index(request.arm)] = request.q_start;
  if (checker_.InCollision(start_state)) {
    result.status = PathStatus::kStartInvalid;
    result.message = "start in collision";
    return Finish(std::move(result), t0, *validity, full_checks);
  }
  if (!within(request.q_goal)) {
    result.status = PathStatus::kGoalInvalid;
    result.message = "goal outside the joint limits";
    return Finish(std::move(result), t0, *validity, full_checks);
  }
  if (!arm_space.si->isValid(goal.get())) {
    result.status = PathStatus::kGoalInvalid;
    result.message = "goal in collision";
    return Finish(std::move(result), t0, *validity, full_checks);
  }
  if (Clock::now() >= deadline || Interrupted(request.interrupt)) {
    result.status = PathStatus::kTimeout;
    result.message = Interrupted(request.interrupt) ? "interrupted before planning"
                                                    : "deadline passed before planning";
    return Finish(std::move(result), t0, *validity, full_checks);
  }
  if (options_.try_straight_line && arm_space.si->checkMotion(start.get(), goal.get())) {
    result.status = PathStatus::kSolved;
    result.straight_line = true;
    result.waypoints = {request.q_start, request.q_goal};
    return Finish(std::move(result), t0, *validity, full_checks);
  }

  auto problem = std::make_shared<ob::ProblemDefinition>(arm_space.si);
  problem->setStartAndGoalStates(start, goal);
  ob::PlannerPtr planner = MakePlanner(options_, arm_space.si, SubSeed(seed, 2));
  planner->setProblemDefinition(problem);
  planner->setup();
  const std::int64_t max_checks = options_.max_validity_checks;
  bool check_budget_hit = false;
  const ob::PlannerTerminationCondition ptc([&] {
    if (max_checks > 0 && validity->checks() >= max_checks) {
      check_budget_hit = true;
      return true;
    }
    return Interrupted(request.interrupt) || Clock::now() >= deadline;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status == ob::PlannerStatus::EXACT_SOLUTION && problem->hasExactSolution()) {
    const auto* path = problem->getSolutionPath()->as<og::PathGeometric>();
    result.status = PathStatus::kSolved;
    result.waypoints.reserve(path->getStateCount());
    for (std::size_t i = 0; i < path->getStateCount(); ++i) {
      result.waypoints.push_back(arm_space.FromOmpl(path->getState(i)));
    }
    // OMPL copies the goal state into the goal tree; keep the caller's exact values.
    result.waypoints.front() = request.q_start;
    result.waypoints.back() = request.q_goal;
  } else {
    result.status = PathStatus::kTimeout;
    result.message = check_budget_hit ? fmt::format("no path within {} validity checks", max_checks)
                     : Interrupted(request.interrupt)
                         ? std::string("interrupted")
                         : fmt::format("no path before the deadline ({})", status.asString());
  }
  return Finish(std::move(result), t0, *validity, full_checks);
}

}  // namespace ctamp
