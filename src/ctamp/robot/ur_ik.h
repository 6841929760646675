#pragma once

// Analytic inverse kinematics of UR-like 6-DoF arms: joints 2, 3 and 4 parallel, axes 5 and 6
// intersecting (the Universal Robots family and its many copies). In the product of
// exponentials form T(q) = e1(q1) ... e6(q6) M (every joint a rotation about its axis at
// q = 0, in the world), each joint is the solution of a planar subproblem (after Hawkins,
// "Analytic inverse kinematics for the Universal Robots UR-5/UR-10 arms", 2013, written here
// without DH frames, so that any URDF with this geometry qualifies):
//  1. the point P where axes 5 and 6 meet is fixed by joints 5 and 6, and its component
//     along joint 2's axis is unchanged by joints 2-4: one equation A cos q1 + B sin q1 = C;
//  2. the component of joint 6's axis along joint 2's axis depends on q5 alone: q5;
//  3. the rotation left is R(axis 2, q2 + q3 + q4) R5 R6: q6, then the sum q2 + q3 + q4;
//  4. the point on axis 4 then lies at a known distance from axis 2: q3 (law of cosines),
//     q2 (one rotation), q4 from the sum.
// Two choices each in 1, 2 and 4: up to 8 branches. See docs/formats/robot_profile.md
// "IK solvers".

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// The UR-like form of one 6-DoF arm chain, at q = 0 in the world frame.
struct UrGeometry {
  std::array<Eigen::Vector3d, 6> axis;   ///< unit axes of joints 1-6
  std::array<Eigen::Vector3d, 6> point;  ///< a point on each axis (the joint origin)
  /// +1 or -1: axes 3 and 4 along or against axis 2.
  double sign3 = 1, sign4 = 1;
  /// Where axes 5 and 6 meet.
  Eigen::Vector3d p_W56 = Eigen::Vector3d::Zero();
  /// The TCP pose at q = 0 (M of the product of exponentials).
  Eigen::Isometry3d X_WT0 = Eigen::Isometry3d::Identity();
};

/// Detects the UR-like structure from the joint axes at q = 0 (not from a flag): a 6-joint
/// chain whose axes 2, 3, 4 are parallel, axis 1 is not parallel to them, axes 5 and 6
/// intersect, axis 5 is not parallel to axis 2 nor axis 6 to axis 5, axis 3 is apart from
/// axis 2 and axis 4 apart from axis 3 (two links of non-zero length in the plane).
/// @param tolerance  metres and radians (as sines) allowed for numerical noise in the URDF.
/// @returns nullopt when the chain is not UR-like in this sense.
std::optional<UrGeometry> DetectUrGeometry(const RobotModel& robot, Arm a, double tolerance = 1e-7);

/// The exact analytic IK of one UR-like arm, all branches. `robot` must outlive it.
class AnalyticUrIk final : public IkSolver {
 public:
  AnalyticUrIk(const RobotModel& robot, Arm a, const UrGeometry& geometry);

  /// Exact: true iff some branch has every joint within its limits (moved by whole turns).
  bool HasSolution(const Eigen::Isometry3d& X_WT) const override;
  /// The branch nearest q_near, each joint moved by whole turns to the representative within
  /// its limits nearest q_near's.
  std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                          const JointVector& q_near) const override;
  /// The other branches (PickDistinctSolutions of Branches).
  std::vector<JointVector> AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                const JointVector& q_near,
                                                const JointVector& closest,
                                                int count) const override;
  bool IsAnalytic() const override { return true; }
  std::string_view Name() const override { return "analytic_ur"; }

  /// Every branch within the joint limits (at most 8), each joint moved by whole turns nearest
  /// q_near, sorted by distance to q_near. At a wrist singularity (axes 4 and 6 aligned) only
  /// q4 + q6 is determined; q6 is then taken from q_near.
  std::vector<JointVector> Branches(const Eigen::Isometry3d& X_WT, const JointVector& q_near) const;

 private:
  // The branches before joint limits: at most 8 angle sets in (-pi, pi], checked by FK.
  int RawBranches(const Eigen::Isometry3d& X_WT, double q6_free,
                  std::array<JointVector, 8>* out) const;

  const RobotModel& robot_;
  Arm arm_;
  UrGeometry g_;
};

}  // namespace ctamp
