#pragma once

// Numeric inverse kinematics for any 7-revolute-joint chain: damped least squares with joint
// limits, from q_near first and then from deterministic restarts.

#include <Eigen/Geometry>
#include <optional>

#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// Settings of NumericIk.
struct NumericIkOptions {
  /// Iterations per start.
  int max_iterations = 200;
  /// Starts after q_near: the mid-range configuration, then uniform random configurations
  /// from a fixed-seed generator (the same for every call: deterministic).
  int restarts = 24;
  /// Stop after this many distinct successful starts and return the closest to q_near.
  int max_solutions = 3;
  /// Convergence: position error (metres) and rotation error (radians).
  double position_tolerance = 1e-10;
  double rotation_tolerance = 1e-10;
  /// Damping lambda of (J J^T + lambda^2 I)^-1.
  double damping = 1e-3;
  /// Largest joint step per iteration, radians.
  double max_step = 0.4;
  /// Seed of the restart generator.
  unsigned seed = 0x5eed;

  /// @throws InputError for non-positive counts or tolerances.
  void Validate() const;
};

/// DLS IK for one arm. Not exact: HasSolution may miss solutions that exist.
class NumericIk final : public IkSolver {
 public:
  NumericIk(const RobotModel& robot, Arm a, NumericIkOptions options = {});

  bool HasSolution(const Eigen::Isometry3d& X_WT) const override;
  std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                          const JointVector& q_near) const override;
  /// The distinct solutions the restarts converge to.
  std::vector<JointVector> AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                const JointVector& q_near,
                                                const JointVector& closest,
                                                int count) const override;
  bool IsAnalytic() const override { return false; }

  /// One DLS descent from q_start (clamped into the limits); the converged configuration or
  /// nullopt.
  std::optional<JointVector> Descend(const Eigen::Isometry3d& X_WT,
                                     const JointVector& q_start) const;

 private:
  std::optional<JointVector> Solve(const Eigen::Isometry3d& X_WT, const JointVector& q_near,
                                   int max_solutions) const;

  const RobotModel& robot_;
  Arm arm_;
  NumericIkOptions options_;
  JointVector lo_, hi_;
  std::vector<JointVector> starts_;  // the restarts, fixed at construction
};

}  // namespace ctamp
