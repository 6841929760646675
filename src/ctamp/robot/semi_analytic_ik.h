#pragma once

// Semi-analytic inverse kinematics of 7-DoF arms with a spherical shoulder and offsets further
// out (Franka Emika Panda kinematics and its relatives): joint 7 is swept, and for each of its
// angles the other six joints follow in closed form (up to 8 branches) from the Paden-Kahan
// subproblems of the product-of-exponentials form (Murray, Li and Sastry, "A Mathematical
// Introduction to Robotic Manipulation", 1994, §3.3): the elbow from the shoulder-wrist
// distance (subproblem 3), joints 5-6 by subproblem 2, joints 1-2 by subproblem 2 and joint 3 by
// subproblem 1. The same parametrisation as He and Liu's analytic Panda IK ("Analytical Inverse
// Kinematics for Franka Emika Panda - a Geometrical Solver for 7-DOF Manipulators with
// Unconventional Design", ICCMA 2021), derived here for any chain of that structure, detected
// from the joint axes (docs/formats/robot_profile.md "Which IK an arm gets").
//
// Written by hand because no maintained C++ library in Debian offers the subproblems (IK-Geo,
// which does, is neither packaged nor a stable C++ API); Eigen does the linear algebra.

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <optional>
#include <vector>

#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// The product-of-exponentials form of one arm chain and its two special points, all in the
/// world frame at q = 0: X_WT(q) = E_1(q_1) ... E_7(q_7) X_WT0, E_i(θ) the rotation by θ about
/// the line through p[i] with direction w[i].
struct SemiAnalyticGeometry {
  std::array<Eigen::Vector3d, kArmDofs> p;                  ///< a point of each joint axis
  std::array<Eigen::Vector3d, kArmDofs> w;                  ///< each joint axis, unit
  Eigen::Isometry3d X_WT0 = Eigen::Isometry3d::Identity();  ///< the TCP at q = 0
  Eigen::Vector3d S = Eigen::Vector3d::Zero();  ///< where axes 1, 2 and 3 meet (the shoulder)
  Eigen::Vector3d W = Eigen::Vector3d::Zero();  ///< where axes 5 and 6 meet
};

/// Detects the structure from the joint axes at q = 0 (not from a flag): axes 1, 2, 3 meet in
/// one point S with 1 ∦ 2 and 2 ∦ 3; axes 5 and 6 meet in one point W with 5 ∦ 6; neither S nor
/// W lies on axis 4. Joint 7 may be anywhere. SRS arms have this structure too (MakeIkSolver
/// gives them the exact solver first).
/// @param tolerance  metres (and sines of angles) allowed for numerical noise in the URDF.
/// @returns nullopt when the chain lacks the structure.
std::optional<SemiAnalyticGeometry> DetectSemiAnalyticGeometry(const RobotModel& robot, Arm a,
                                                               double tolerance = 1e-7);

/// Settings of SemiAnalyticIk.
struct SemiAnalyticIkOptions {
  /// Joint-7 angles the existence test tries, evenly spaced over joint 7's limits (ends
  /// included); HasSolution is exact up to feasible joint-7 arcs narrower than their spacing.
  int sweep_samples = 96;
  /// Joint-7 angles of the closest-solution search's first grid (besides q_near's own).
  int closest_samples = 16;
  /// Golden-section steps that refine the best grid points.
  int refine_steps = 16;
  /// Joint-7 angles of AlternativeSolutions's grid.
  int alternative_samples = 24;
  /// @throws InputError for a count below 2 (sweep, closest, alternatives) or below 0.
  void Validate() const;
};

/// The semi-analytic IK of one arm (see the file comment). Not exact: a pose whose feasible
/// joint-7 arcs all fall between the sweep's samples is reported unreachable; `ctamp robot
/// check` and `ctamp kinmap check --reference` measure how often that happens. Copies keep no
/// state but a hint: HasSolution starts its sweep at the joint-7 angle of its last success
/// (the neighbouring cell's or angle's during a map build), which changes the order of the
/// samples tried and never the answer. `robot` must outlive it.
class SemiAnalyticIk final : public IkSolver {
 public:
  /// @throws InputError when the options are invalid.
  SemiAnalyticIk(const RobotModel& robot, Arm a, const SemiAnalyticGeometry& geometry,
                 SemiAnalyticIkOptions options = {});

  bool HasSolution(const Eigen::Isometry3d& X_WT) const override;
  /// The solution nearest q_near on a joint-7 grid (q_near's own angle first: exact whenever
  /// q_near is a solution), the best points of two basins (another branch, or 2.5 grid steps
  /// apart) refined by golden-section search along their branch;
  /// when the grid finds none, the sweep's samples, so that it succeeds whenever HasSolution
  /// does.
  std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                          const JointVector& q_near) const override;
  /// Solutions on an alternative_samples grid of joint 7, every branch, distinct from
  /// `closest` and one another, nearest first.
  std::vector<JointVector> AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                const JointVector& q_near,
                                                const JointVector& closest,
                                                int count) const override;
  /// False: the existence test samples joint 7.
  bool IsAnalytic() const override { return false; }
  std::string_view Name() const override { return "semi_analytic"; }

  /// The solutions within limits with joint 7 at q7 (itself within joint 7's limits): up to 8,
  /// branch b = 4 * elbow + 2 * (joints 5-6) + (joints 1-2) in q[b] and bit b of the result,
  /// each angle wrapped into its limits nearest q_near.
  int SolutionsAt(const Eigen::Isometry3d& X_WT, double q7, const JointVector& q_near,
                  std::array<JointVector, 8>* q) const;

  /// True when no joint-7 angle within its limits puts |S W| within ShoulderWristRange: a
  /// proof that X_WT has no solution (exact, no sampling). HasSolution and SolveClosest test it
  /// first.
  bool ProvablyUnreachable(const Eigen::Isometry3d& X_WT) const;

  const SemiAnalyticGeometry& geometry() const { return g_; }
  /// The range of |S W| (metres) over joint 4's limits: a necessary condition for IK, since
  /// joints 1-3 turn about S and 5-6 about W.
  std::pair<double, double> ShoulderWristRange() const;

 private:
  struct Target;
  Target MakeTarget(const Eigen::Isometry3d& X_WT) const;
  // SolutionsAt for a prepared target; with only >= 0 just that branch.
  int Evaluate(const Target& t, double q7, const JointVector& q_near, int only,
               std::array<JointVector, 8>* q) const;
  // The joint-7 angle of sample k of n over joint 7's limits.
  double Sample(int k, int n) const;
  // Golden-section search of branch b's |q - q_near|^2 over [a, c] around the grid point q7
  // with solution *best (cost *best_cost); improves both.
  void Refine(const Target& t, int b, double a, double c, const JointVector& q_near,
              JointVector* best, double* best_cost) const;

  SemiAnalyticGeometry g_;
  SemiAnalyticIkOptions options_;
  JointVector lo_, hi_;
  // Subproblem 3 of the elbow: W relative to axis 4 and S relative to axis 4, projected.
  Eigen::Vector3d u4_, v4_;
  double along4_ = 0, theta0_4_ = 0, u4v4_ = 0;
  double d2_min_ = 0, d2_max_ = 0;    // |SW|^2 over joint 4's limits
  Eigen::Vector3d c3_, n3_;           // axis 3's direction; a unit normal of axis 3
  Eigen::Vector3d C7_;                // the foot of W on axis 7 at q = 0
  double r7_ = 0;                     // |W C7|
  mutable std::atomic<int> hint_{0};  // sweep sample of the last success
};

}  // namespace ctamp
