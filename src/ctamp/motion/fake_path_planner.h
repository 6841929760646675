#pragma once

// A scripted PathPlanner for the search's tests (docs/ARCHITECTURE.md: every backend has a fake): a
// rule decides the outcome of each request; solved requests get the straight segment.

#include <functional>
#include <mutex>
#include <utility>
#include <vector>

#include "ctamp/motion/path_planner.h"

namespace ctamp {

/// PathPlanner whose outcome per request is given by a rule. Records every request.
/// Thread-safe.
class FakePathPlanner final : public PathPlanner {
 public:
  /// Decides the status of a request. Must be thread-safe when the fake is used from several
  /// threads.
  using Rule = std::function<PathStatus(const PathRequest&)>;

  /// The rule that solves every request.
  static Rule SolveAll() {
    return [](const PathRequest&) { return PathStatus::kSolved; };
  }
  /// A rule that answers `status` for every request whose goal lies within `tolerance`
  /// (max-norm, radians) of one of `goals`, and solves all others.
  static Rule FailTowards(std::vector<JointVector> goals, PathStatus status = PathStatus::kTimeout,
                          double tolerance = 1e-9) {
    return [goals = std::move(goals), status, tolerance](const PathRequest& request) {
      for (const JointVector& g : goals) {
        if ((request.q_goal - g).lpNorm<Eigen::Infinity>() <= tolerance) return status;
      }
      return PathStatus::kSolved;
    };
  }

  explicit FakePathPlanner(Rule rule = SolveAll()) : rule_(std::move(rule)) {}

  /// Validates the request like OmplPathPlanner (throws InputError), then applies the rule.
  /// A solved result holds {q_start, q_goal} and straight_line true; every result counts two
  /// validity checks and zero time.
  PathResult PlanPath(const PathRequest& request) const override {
    ValidatePathRequest(request);
    PathResult result;
    result.status = rule_(request);
    result.validity_checks = 2;
    if (result.solved()) {
      result.waypoints = {request.q_start, request.q_goal};
      result.straight_line = true;
    } else {
      result.message = "scripted failure";
    }
    std::lock_guard<std::mutex> lock(mutex_);
    requests_.push_back(request);
    return result;
  }

  /// Every request so far, in call order.
  std::vector<PathRequest> requests() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }
  /// Number of PlanPath calls so far.
  std::size_t calls() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_.size();
  }

 private:
  Rule rule_;
  mutable std::mutex mutex_;
  mutable std::vector<PathRequest> requests_;
};

}  // namespace ctamp
