#include "ctamp/robot/ur_ik.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
// Sine of the angle below which two axes count as parallel for "must not be parallel".
constexpr double kMinSine = 1e-3;
// Amplitude below which A cos x + B sin x = C is degenerate (a singular configuration: every x
// or none solves it); such targets have no isolated solution and are skipped.
constexpr double kMinAmplitude = 1e-12;
// |C| may exceed the amplitude by this relative margin (rounding at the workspace boundary).
constexpr double kBoundarySlack = 1e-9;
// Forward kinematics must reproduce the target within these, or the branch is dropped (a
// numerically lost branch near a singularity).
constexpr double kFkPositionTolerance = 1e-6;     // metres
constexpr double kFkOrientationTolerance = 1e-6;  // radians
// Slack on joint limits when moving an angle into them by whole turns.
constexpr double kWrapSlack = 1e-9;

Eigen::Matrix3d Rot(const Eigen::Vector3d& w, double angle) {
  return Eigen::AngleAxisd(angle, w).toRotationMatrix();
}

// The rotation by `angle` about the line through p along w, as a rigid transform.
Eigen::Isometry3d Screw(const Eigen::Vector3d& w, const Eigen::Vector3d& p, double angle) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rot(w, angle);
  X.translation() = p - X.linear() * p;
  return X;
}

// The solutions x in (-pi, pi] of A cos x + B sin x = C; returns their count (0-2).
int SolveCosSin(double A, double B, double C, std::array<double, 2>* x) {
  const double r = std::hypot(A, B);
  if (r < kMinAmplitude) return 0;
  double ratio = C / r;
  if (std::abs(ratio) > 1 + kBoundarySlack) return 0;
  ratio = std::clamp(ratio, -1.0, 1.0);
  const double phi = std::atan2(B, A);
  const double d = std::acos(ratio);
  (*x)[0] = std::remainder(phi + d, kTwoPi);
  (*x)[1] = std::remainder(phi - d, kTwoPi);
  return d > 0 ? 2 : 1;
}

// The component of v perpendicular to the unit vector w.
Eigen::Vector3d Perp(const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  return v - w.dot(v) * w;
}

// The angle about unit w that turns u onto v (both projected onto the plane normal to w);
// nullopt when u's projection vanishes (any angle does).
std::optional<double> PlanarAngle(const Eigen::Vector3d& w, const Eigen::Vector3d& u,
                                  const Eigen::Vector3d& v) {
  const Eigen::Vector3d a = Perp(u, w), b = Perp(v, w);
  if (a.norm() < 1e-9 || b.norm() < 1e-9) return std::nullopt;
  return std::atan2(w.dot(a.cross(b)), a.dot(b));
}

// Moves `angle` by whole turns into [lo, hi], nearest to `near`; false when impossible.
bool WrapNear(double angle, double lo, double hi, double near, double* out) {
  const double k_lo = std::ceil((lo - kWrapSlack - angle) / kTwoPi);
  const double k_hi = std::floor((hi + kWrapSlack - angle) / kTwoPi);
  if (k_lo > k_hi) return false;
  const double k = std::clamp(std::round((near - angle) / kTwoPi), k_lo, k_hi);
  *out = std::clamp(angle + kTwoPi * k, lo, hi);
  return true;
}

bool Parallel(const Eigen::Vector3d& u, const Eigen::Vector3d& v, double tolerance) {
  return u.cross(v).norm() <= tolerance;
}

}  // namespace

std::optional<UrGeometry> DetectUrGeometry(const RobotModel& robot, Arm a, double tolerance) {
  if (robot.arm(a).dofs != 6) return std::nullopt;
  std::array<Eigen::Vector3d, kArmDofs> p, w;
  robot.JointAxes(a, JointVector::Zero(), &p, &w);
  UrGeometry g;
  for (int i = 0; i < 6; ++i) {
    if (std::abs(w[i].norm() - 1) > tolerance) return std::nullopt;
    g.axis[i] = w[i];
    g.point[i] = p[i];
  }
  const auto& ax = g.axis;
  const auto& pt = g.point;
  if (!Parallel(ax[1], ax[2], tolerance) || !Parallel(ax[1], ax[3], tolerance)) {
    return std::nullopt;
  }
  if (Parallel(ax[0], ax[1], kMinSine) || Parallel(ax[4], ax[1], kMinSine) ||
      Parallel(ax[5], ax[4], kMinSine)) {
    return std::nullopt;
  }
  // Axes 5 and 6 meet: the common normal has zero length.
  const Eigen::Vector3d n = ax[4].cross(ax[5]);
  const Eigen::Vector3d d56 = pt[5] - pt[4];
  if (std::abs(d56.dot(n)) / n.norm() > tolerance) return std::nullopt;
  // p5 + s ax5 = p6 + t ax6: s from the component along ax6 x n.
  const double s = d56.cross(ax[5]).dot(n) / n.squaredNorm();
  g.p_W56 = pt[4] + s * ax[4];
  // Two links of non-zero length in the plane of joints 2-4.
  constexpr double kMinLink = 1e-6;  // metres
  if (Perp(pt[2] - pt[1], ax[1]).norm() < kMinLink ||
      Perp(pt[3] - pt[2], ax[1]).norm() < kMinLink) {
    return std::nullopt;
  }
  g.sign3 = ax[2].dot(ax[1]) > 0 ? 1 : -1;
  g.sign4 = ax[3].dot(ax[1]) > 0 ? 1 : -1;
  g.X_WT0 = robot.TcpPose(a, JointVector::Zero());
  return g;
}

AnalyticUrIk::AnalyticUrIk(const RobotModel& robot, Arm a, const UrGeometry& geometry)
    : robot_(robot), arm_(a), g_(geometry) {
  CTAMP_DEMAND(robot.arm(a).dofs == 6);
}

int AnalyticUrIk::RawBranches(const Eigen::Isometry3d& X_WT, double q6_free,
                              std::array<JointVector, 8>* out) const {
  const auto& w = g_.axis;
  const auto& p = g_.point;
  const Eigen::Vector3d& w2 = w[1];
  // G = e1 ... e6: the target in product-of-exponentials form.
  const Eigen::Isometry3d G = X_WT * g_.X_WT0.inverse();
  const Eigen::Matrix3d& R_G = G.linear();

  // 1. q1: w2 . e1^-1(G P56) = w2 . P56.
  const Eigen::Vector3d d = G * g_.p_W56 - p[0];
  const Eigen::Vector3d d_par = w[0].dot(d) * w[0];
  std::array<double, 2> q1s;
  const int n1 = SolveCosSin(w2.dot(d - d_par), -w2.dot(w[0].cross(d)),
                             w2.dot(g_.p_W56 - p[0]) - w2.dot(d_par), &q1s);
  const Eigen::Vector3d w6_par = w[4].dot(w[5]) * w[4];
  int count = 0;
  for (int i1 = 0; i1 < n1; ++i1) {
    const double q1 = q1s[i1];
    const Eigen::Matrix3d Q = Rot(w[0], q1).transpose() * R_G;  // = R(w2, q2+q3+q4) R5 R6
    // 2. q5: w2 . R5 w6 = w2 . Q w6.
    std::array<double, 2> q5s;
    const int n5 = SolveCosSin(w2.dot(w[5] - w6_par), w2.dot(w[4].cross(w[5])),
                               w2.dot(Q * w[5]) - w2.dot(w6_par), &q5s);
    for (int i5 = 0; i5 < n5; ++i5) {
      const double q5 = q5s[i5];
      const Eigen::Matrix3d R5 = Rot(w[4], q5);
      // 3. q6 turns Q^T w2 onto R5^T w2 about w6; then R(w2, theta) = Q R6^T R5^T.
      const double q6 =
          PlanarAngle(w[5], Q.transpose() * w2, R5.transpose() * w2).value_or(q6_free);
      const Eigen::Matrix3d R_theta = Q * Rot(w[5], q6).transpose() * R5.transpose();
      const Eigen::Vector3d x = w2.unitOrthogonal();
      const double theta = *PlanarAngle(w2, x, R_theta * x);
      // 4. e2 e3 e4 = e1^-1 G e6^-1 e5^-1, applied to the point on axis 4.
      const Eigen::Isometry3d H =
          Screw(w[0], p[0], -q1) * G * Screw(w[5], p[5], -q6) * Screw(w[4], p[4], -q5);
      const Eigen::Vector3d r = H * p[3];
      const Eigen::Vector3d a = Perp(p[3] - p[2], w2);
      const Eigen::Vector3d b = Perp(p[2] - p[1], w2);
      const double delta2 = Perp(r - p[1], w2).squaredNorm();
      std::array<double, 2> phis;  // phi = sign3 * q3, the rotation of link 3 about w2
      const int n3 = SolveCosSin(2 * b.dot(a), 2 * b.dot(w2.cross(a)),
                                 delta2 - a.squaredNorm() - b.squaredNorm(), &phis);
      for (int i3 = 0; i3 < n3; ++i3) {
        const double phi = phis[i3];
        const Eigen::Vector3d p4_after_3 = Rot(w2, phi) * (p[3] - p[2]) + p[2];
        const std::optional<double> q2 = PlanarAngle(w2, p4_after_3 - p[1], r - p[1]);
        if (!q2) continue;
        JointVector q = JointVector::Zero();
        q[0] = q1;
        q[1] = *q2;
        q[2] = g_.sign3 * phi;
        q[3] = std::remainder(g_.sign4 * (theta - *q2 - phi), kTwoPi);
        q[4] = q5;
        q[5] = std::remainder(q6, kTwoPi);
        const Eigen::Isometry3d X = robot_.TcpPose(arm_, q);
        if ((X.translation() - X_WT.translation()).norm() > kFkPositionTolerance ||
            Eigen::AngleAxisd(X.linear().transpose() * X_WT.linear()).angle() >
                kFkOrientationTolerance) {
          continue;
        }
        (*out)[count++] = q;
      }
    }
  }
  return count;
}

std::vector<JointVector> AnalyticUrIk::Branches(const Eigen::Isometry3d& X_WT,
                                                const JointVector& q_near) const {
  std::array<JointVector, 8> raw;
  const int n = RawBranches(X_WT, q_near[5], &raw);
  const ArmChain& chain = robot_.arm(arm_);
  std::vector<JointVector> out;
  for (int k = 0; k < n; ++k) {
    JointVector q = JointVector::Zero();
    bool ok = true;
    for (int i = 0; i < 6 && ok; ++i) {
      ok = WrapNear(raw[k][i], chain.joints[i].lower, chain.joints[i].upper, q_near[i], &q[i]);
    }
    if (ok) out.push_back(q);
  }
  std::stable_sort(out.begin(), out.end(), [&](const JointVector& a, const JointVector& b) {
    return (a - q_near).squaredNorm() < (b - q_near).squaredNorm();
  });
  return out;
}

bool AnalyticUrIk::HasSolution(const Eigen::Isometry3d& X_WT) const {
  const ArmChain& chain = robot_.arm(arm_);
  return !Branches(X_WT, 0.5 * (chain.LowerLimits() + chain.UpperLimits())).empty();
}

std::optional<JointVector> AnalyticUrIk::SolveClosest(const Eigen::Isometry3d& X_WT,
                                                      const JointVector& q_near) const {
  std::vector<JointVector> all = Branches(X_WT, q_near);
  if (all.empty()) return std::nullopt;
  return all.front();
}

std::vector<JointVector> AnalyticUrIk::AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                            const JointVector& q_near,
                                                            const JointVector& closest,
                                                            int count) const {
  return PickDistinctSolutions(Branches(X_WT, q_near), q_near, closest, count);
}

}  // namespace ctamp
