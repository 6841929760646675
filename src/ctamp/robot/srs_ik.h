#pragma once

// Analytic inverse kinematics of SRS 7-DoF arms (spherical shoulder, revolute elbow, spherical
// wrist) with joint limits, after Shimizu et al., "Analytical inverse kinematic computation for
// 7-DOF redundant manipulators with joint limits and its application to redundancy resolution",
// IEEE T-RO 24(5), 2008. The self-motion is parametrised by the arm angle psi, the rotation of
// the elbow about the shoulder-wrist line. For a fixed elbow sign every shoulder and wrist joint
// is atan2/acos of functions A sin(psi) + B cos(psi) + C, so each joint limit maps to at most
// a few psi intervals; the existence test is exact (no psi sampling). See
// docs/INTERPRETATIONS.md "Analytic IK" and docs/formats/robot_profile.md "SRS detection".

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// The canonical SRS form of one arm chain. In the canonical frame C (origin at the shoulder
/// centre S, z from S to the wrist centre W at q = 0, y along joint 2's axis at q = 0) the
/// chain is R(q) = Rz(q1) Ry(q2) Rz(q3) Ry(q4) Rz(q5) Ry(q6) Rz(q7), the elbow is d_se along
/// z after the shoulder and the wrist d_ew after the elbow, with q_canonical = sign .* q.
struct SrsGeometry {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< C in the world
  double d_se = 0;                                         ///< shoulder to elbow, metres
  double d_ew = 0;                                         ///< elbow to wrist, metres
  std::array<double, kArmDofs> sign{1, 1, 1, 1, 1, 1, 1};  ///< URDF axis vs canonical axis
  /// The TCP T in the canonical wrist frame (at W, rotated by R(q)).
  Eigen::Isometry3d X_7T = Eigen::Isometry3d::Identity();
};

/// Detects the SRS structure from the joint axes at q = 0 (not from a flag): axes 1-2-3 meet
/// in one point S and 5-6-7 in one point W; axes 1, 3, 5, 7 lie on the line SW; axes 2, 4, 6
/// are parallel, perpendicular to SW and cross it (4 strictly between S and W).
/// @param tolerance  metres and radians (as sines) allowed for numerical noise in the URDF.
/// @returns nullopt when the chain is not SRS in this sense.
std::optional<SrsGeometry> DetectSrsGeometry(const RobotModel& robot, Arm a,
                                             double tolerance = 1e-7);

/// One arc of feasible arm angles for one branch: all psi in [lo, hi] (lo in [-pi, pi),
/// hi >= lo, possibly beyond pi when the arc wraps) give solutions within the joint limits.
struct ArmAngleInterval {
  int elbow = 1;     ///< sign of the canonical elbow angle q4
  int shoulder = 1;  ///< sign of the canonical q2
  int wrist = 1;     ///< sign of the canonical q6
  double lo = 0;
  double hi = 0;
};

/// One solution on the sampled arm-angle grid.
struct ArmAngleSolution {
  double psi = 0;
  int elbow = 1, shoulder = 1, wrist = 1;
  JointVector q = JointVector::Zero();  ///< URDF joint angles, within limits
};

/// The exact analytic IK of one SRS arm. `robot` must outlive it.
class AnalyticSrsIk final : public IkSolver {
 public:
  AnalyticSrsIk(const RobotModel& robot, Arm a, const SrsGeometry& geometry);

  /// Exact: true iff some psi and branch give joint angles within the limits (up to arcs of
  /// measure zero, i.e. tangential contact with a limit). Rejects on the wrist distance first.
  bool HasSolution(const Eigen::Isometry3d& X_WT) const override;
  /// A solution within limits close to q_near (a local minimum of |q - q_near| over the arm
  /// angle, usually the global one). Both elbow signs share one arm-angle family (the elbow
  /// twin q3 + pi, -q4, q5 - pi), so each evaluation yields all eight branch combinations: a
  /// 10-point grid started at the psi whose shoulder rotation is nearest q_near's, extra
  /// samples where a middle joint passes near its singularity, then the best basins refined
  /// by cubic interpolation on the exact slope of the cost (dropped once Newton's estimate
  /// shows they cannot beat the best), or, for a minimum on a joint limit, placed on the exact
  /// limit crossing. Exact whenever q_near is itself a solution; thin arcs between grid points
  /// can be missed for *closeness* (never for existence: when the samples find nothing, the
  /// arcs of the exact analysis are sampled, so it succeeds whenever HasSolution does).
  std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                          const JointVector& q_near) const override;
  /// Solutions on a 24-point arm-angle grid of every branch (SampledSolutions), distinct
  /// from `closest` and one another, nearest first.
  std::vector<JointVector> AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                const JointVector& q_near,
                                                const JointVector& closest,
                                                int count) const override;
  bool IsAnalytic() const override { return true; }

  /// The feasible arm-angle arcs of every branch, merged per branch, sorted by branch then lo.
  std::vector<ArmAngleInterval> FeasibleIntervals(const Eigen::Isometry3d& X_WT) const;
  /// All solutions within limits at psi = -pi + 2 pi k / samples, k = 0..samples-1, for every
  /// branch (at most 8 per psi).
  std::vector<ArmAngleSolution> SampledSolutions(const Eigen::Isometry3d& X_WT, int samples) const;

  const SrsGeometry& geometry() const { return g_; }

 private:
  struct Branch;
  // Sets up the elbow branch with canonical elbow sign `elbow` for the canonical wrist target.
  bool MakeBranch(const Eigen::Matrix3d& R07, const Eigen::Vector3d& p_CW, int elbow,
                  Branch* b) const;
  // Bit mask of feasible (shoulder, wrist) signs at psi: bits 0/1 shoulder +/-, bits 2/3
  // wrist +/-.
  int Feasibility(const Branch& b, double psi) const;
  // Feasibility bits (plus 1, minus 2) of one z-y-z group (j1 = 0 shoulder, 4 wrist) with
  // rotation R.
  int GroupBits(const Eigen::Matrix3d& R, int j1) const;
  // Sorted critical arm angles of a branch (limit crossings and singular points) of the
  // groups in the mask (1 shoulder, 2 wrist); at most 14 per group.
  int CriticalAngles(const Branch& b, double* out, int groups = 3) const;
  // Canonical wrist target; false when the wrist is out of reach for both elbow signs.
  bool WristTarget(const Eigen::Isometry3d& X_WT, Eigen::Matrix3d* R07,
                   Eigen::Vector3d* p_CW) const;
  // URDF joint angles at psi of the eight combinations 4 * (elbow twin) + 2 * (shoulder < 0) +
  // (wrist < 0), wrapped into the limits nearest q_near: 0-3 on the branch, 4-7 their elbow
  // twins (q3 + pi, -q4, q5 - pi: the same pose on the other elbow sign). Returns the bit mask
  // of the combinations within the limits.
  int SolutionsAt(const Branch& b, double psi, const JointVector& q_near,
                  std::array<JointVector, 8>* q) const;
  // The search's evaluation at the arm angle with sine s and cosine c: per combination (index
  // as SolutionsAt) the cost |q - q_near|^2 of the shoulder and wrist joints and its
  // derivative by psi, without
  // forming the joint vectors, and their angles. Returns the bit mask of the combinations
  // within the limits. With only >= 0, just that combination (the refinement's, which follows
  // one): the other entries are left unset and their bits clear.
  struct EvalAngles;
  int CostsAt(const Branch& b, double s, double c, const JointVector& q_near, double* cost,
              double* slope, EvalAngles* angles, int only) const;
  // URDF angles q[v] of one group (0 shoulder, 1 wrist) at the arm angle with sine s and
  // cosine c, for the variants v = 2 * twin + k of sign k (0 +, 1 -) and the elbow twin
  // (joint 3 or 5 turned by pi), wrapped near q_near; with cost and slope, also the cost
  // |q[v] - q_near|^2 of the group's joints and its derivative by psi (zero at a singular
  // point). Returns the bit mask of the variants within the limits; with only >= 0, of that
  // variant alone (the others are not computed).
  int GroupAt(const Branch& b, int grp, double s, double c, const JointVector& q_near,
              double (*q)[3], double* cost, double* slope, int only = -1) const;
  // GroupAt of both groups at once, with cost and slope: the shoulder in one lane of SSE2's
  // double pairs and the wrist in the other. valid[group] as GroupAt's result; the angles as
  // w[t][h][group], joint t's angle h (GroupAt's wrapped[t][h]). With only_s >= 0, just the
  // shoulder's variant only_s and the wrist's only_w. False, with nothing set, where a group
  // is singular (GroupAt's special case) or a joint's limits are not narrow: then GroupAt
  // does it.
  bool GroupPairAt(const Branch& b, double s, double c, const JointVector& q_near,
                   double (*w)[2][2], double (*cost)[4], double (*slope)[4], int* valid, int only_s,
                   int only_w) const;

  // The limits of the outer (z) joints of a z-y-z group, tested on the vector whose atan2 is
  // the angle, and of its middle (y) joint acos(z), tested on z: no inverse trigonometry in
  // the existence test, which runs them a few dozen times per pose.
  struct OuterLimit {
    bool all = true;                 // the limits span a full turn
    double cm = 1, sm = 0, ch = -1;  // cos, sin of the limits' middle; cos of half their width
  };
  struct MiddleLimit {
    bool exact = true;           // false: the feasible part of [0, pi] is not one interval
    double z_lo = -1, z_hi = 1;  // acos(z) is within the limits iff z_lo <= z <= z_hi
  };

  const RobotModel& robot_;
  Arm arm_;
  SrsGeometry g_;
  std::array<double, kArmDofs> lo_, hi_;                            // canonical limits
  std::array<double, kArmDofs> cos_lo_, sin_lo_, cos_hi_, sin_hi_;  // of lo_, hi_ (CriticalAngles)
  // URDF limits less and plus WrapNear's slack; narrow_: they span less than a turn less it.
  std::array<double, kArmDofs> lo_slack_, hi_slack_;
  std::array<bool, kArmDofs> narrow_;
  // GroupPairAt's per-joint constants: for joint t of a group, the shoulder's (t) and the
  // wrist's (4 + t) side by side; pair_narrow_: all six joints are narrow_, and their slack
  // limits contain 0.
  struct PairLimits {
    double lower[2], upper[2], lo_slack[2], hi_slack[2], sign[2];
  };
  std::array<PairLimits, 3> pair_;
  bool pair_narrow_ = false;
  std::array<OuterLimit, kArmDofs> outer_;  // of joints 1, 3, 5, 7 (indices 0, 2, 4, 6)
  std::array<std::array<MiddleLimit, 2>, kArmDofs> middle_;  // of joints 2, 6: +acos, -acos
  double d2_min_ = 0, d2_max_ = 0;  // squared wrist distance range over the q4 limits
};

}  // namespace ctamp
