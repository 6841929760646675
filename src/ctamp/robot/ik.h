#pragma once

// Inverse kinematics of one arm for a TCP pose in the world frame. A small backend interface
// (docs/ARCHITECTURE.md) so that the search runs on scripted fakes in tests.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// IK for one arm. Implementations: AnalyticSrsIk (exact, for SRS chains), AnalyticUrIk (exact,
/// all branches, for UR-like 6-DoF chains), SemiAnalyticIk (a spherical shoulder with offsets
/// further out, e.g. Panda) and NumericIk (any other chain).
class IkSolver {
 public:
  virtual ~IkSolver() = default;

  /// True when some configuration within the joint limits puts the TCP at X_WT.
  /// Exact for the analytic solver; the numeric solver may miss solutions.
  virtual bool HasSolution(const Eigen::Isometry3d& X_WT) const = 0;

  /// The solution within limits closest to q_near (Euclidean in joint space), or nullopt
  /// when there is none.
  virtual std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                                  const JointVector& q_near) const = 0;

  /// Up to `count` further solutions within limits, spread over the self-motion (each at
  /// least kDistinctSolutions from `closest` and from one another, in joint space), nearest to
  /// q_near first. The search tries them when SolveClosest's solution collides
  /// (SearchOptions::ik_alternatives). The default has none, as a solver that knows only one.
  virtual std::vector<JointVector> AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                        const JointVector& q_near,
                                                        const JointVector& closest,
                                                        int count) const;

  /// True for the exact analytic solver.
  virtual bool IsAnalytic() const = 0;

  /// The solver's name in reports and JSON: "analytic_srs", "analytic_ur", "semi_analytic",
  /// "numeric" (or "reference", kinmap check's slow reference).
  virtual std::string_view Name() const { return IsAnalytic() ? "analytic_srs" : "numeric"; }
};

/// Joint-space distance (radians, Euclidean) below which two IK solutions count as one.
inline constexpr double kDistinctSolutions = 0.3;

/// Keeps, in order, the candidates at least kDistinctSolutions from `closest` and from every
/// candidate kept before, sorted by distance to q_near, at most `count`.
std::vector<JointVector> PickDistinctSolutions(std::vector<JointVector> candidates,
                                               const JointVector& q_near,
                                               const JointVector& closest, int count);

/// The IK for arm `a` of `robot`, chosen from the chain's geometry (detected from the joint
/// axes and origins, not from a flag): analytic when it is SRS (7 joints) or UR-like (6 joints;
/// ur_ik.h), semi-analytic when it has a spherical shoulder and joints 5 and 6 meet
/// (DetectSemiAnalyticGeometry), numeric otherwise. `robot` must outlive it.
std::unique_ptr<IkSolver> MakeIkSolver(const RobotModel& robot, Arm a);

}  // namespace ctamp
