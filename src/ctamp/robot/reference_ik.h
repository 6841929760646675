#pragma once

// A slow reference IK to measure the others against (`ctamp kinmap check`): for SRS and UR-like
// arms the exact analytic IK; for the others a union of two searches, each of which answers
// "reachable" only with a solution verified by forward kinematics: the numeric IK with many
// restarts (independent of the semi-analytic solver's closed forms) and, where the chain has the
// structure, the semi-analytic IK with a dense joint-7 sweep. Its "no solution" is not a proof.

#include <memory>

#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// Settings of MakeReferenceIk.
struct ReferenceIkOptions {
  /// Restarts of the numeric search (NumericIkOptions::restarts), seeded apart from the
  /// default solver's.
  int restarts = 200;
  /// Joint-7 samples of the semi-analytic sweep (SemiAnalyticIkOptions::sweep_samples).
  int sweep_samples = 4096;
  /// @throws InputError for restarts < 0 or sweep_samples < 2.
  void Validate() const;
};

/// The reference IK of arm `a` (see the file comment). `robot` must outlive it.
/// @throws InputError when the options are invalid.
std::unique_ptr<IkSolver> MakeReferenceIk(const RobotModel& robot, Arm a,
                                          const ReferenceIkOptions& options = {});

}  // namespace ctamp
