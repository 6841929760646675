#include "ctamp/robot/srs_ik.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kPi = M_PI;
constexpr double kTwoPi = 2.0 * M_PI;
// Slack on tangent roots and on the wrist-distance test (DESIGN.md pitfall 5).
constexpr double kRootSlack = 1e-12;

inline double Wrap(double a) {
  a = std::fmod(a + kPi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - kPi;  // [-pi, pi)
}

inline double Clamp1(double x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }

// True when some representative angle + 2 pi k lies in [lo, hi].
inline bool InLimits(double angle, double lo, double hi) {
  if (hi - lo >= kTwoPi) return true;
  double t = angle - lo;
  t -= kTwoPi * std::floor(t / kTwoPi);
  return t <= hi - lo;
}

// Roots in [-pi, pi) of a sin(psi) + b cos(psi) + c = 0 (at most two), appended to out.
inline int AddRoots(double a, double b, double c, double* out) {
  const double r = std::hypot(a, b);
  if (r < 1e-15) return 0;
  const double x = -c / r;
  if (x > 1.0 + kRootSlack || x < -1.0 - kRootSlack) return 0;
  const double phi = std::atan2(a, b);  // a sin + b cos = r cos(psi - phi)
  const double d = std::acos(Clamp1(x));
  out[0] = Wrap(phi + d);
  out[1] = Wrap(phi - d);
  return 2;
}

inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

inline Eigen::Matrix3d Rz(double q) {
  return Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
inline Eigen::Matrix3d Ry(double q) {
  return Eigen::AngleAxisd(q, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// The point on line (p0, w0) closest to line (p1, w1), and the distance between the lines.
// Lines must not be parallel.
Eigen::Vector3d ClosestOnFirst(const Eigen::Vector3d& p0, const Eigen::Vector3d& w0,
                               const Eigen::Vector3d& p1, const Eigen::Vector3d& w1,
                               double* distance) {
  const Eigen::Vector3d n = w0.cross(w1);
  const Eigen::Vector3d d = p1 - p0;
  *distance = std::abs(d.dot(n)) / n.norm();
  const double t0 = d.cross(w1).dot(n) / n.squaredNorm();
  return p0 + t0 * w0;
}

double DistanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& p0,
                      const Eigen::Vector3d& w0) {
  return (p - p0).cross(w0).norm();
}

// Euler z-y-z angles of R for branch sign s: q2 = s acos(R22).
inline void ZyzAngles(double r02, double r12, double r20, double r21, double r22, double s,
                      double* a1, double* a2, double* a3) {
  *a2 = s * std::acos(Clamp1(r22));
  *a1 = std::atan2(s * r12, s * r02);
  *a3 = std::atan2(s * r21, -s * r20);
}

// Moves `angle` by multiples of 2 pi into [lo, hi], nearest to `near`; false when impossible.
bool WrapNear(double angle, double lo, double hi, double near, double* out) {
  constexpr double kSlack = 1e-9;
  const double k_lo = std::ceil((lo - kSlack - angle) / kTwoPi);
  const double k_hi = std::floor((hi + kSlack - angle) / kTwoPi);
  if (k_lo > k_hi) return false;
  double k = std::round((near - angle) / kTwoPi);
  k = std::clamp(k, k_lo, k_hi);
  *out = std::clamp(angle + kTwoPi * k, lo, hi);
  return true;
}

}  // namespace

// One elbow branch for one target: the coefficients of R03(psi) = As sin + Bs cos + Cs and
// R47(psi) = Aw sin + Bw cos + Cw (Shimizu et al. 2008, eqs. (13)-(16) in our notation).
struct AnalyticSrsIk::Branch {
  int elbow = 1;
  double q4 = 0;  // canonical
  Eigen::Matrix3d As, Bs, Cs, Aw, Bw, Cw;
};

std::optional<SrsGeometry> DetectSrsGeometry(const RobotModel& robot, Arm a, double tolerance) {
  std::array<Eigen::Vector3d, kArmDofs> p, w;
  robot.JointAxes(a, JointVector::Zero(), &p, &w);
  const Eigen::Vector3d& w0 = w[0];
  for (int i : {2, 4, 6}) {
    if (w[i].cross(w0).norm() > tolerance) return std::nullopt;
    if (DistanceToLine(p[i], p[0], w0) > tolerance) return std::nullopt;
  }
  std::array<Eigen::Vector3d, 3> cross_points;  // S, E, W on the line
  for (int k = 0; k < 3; ++k) {
    const int i = 1 + 2 * k;
    if (std::abs(w[i].dot(w0)) > tolerance) return std::nullopt;
    if (w[i].cross(w[1]).norm() > tolerance) return std::nullopt;
    double distance = 0;
    cross_points[k] = ClosestOnFirst(p[0], w0, p[i], w[i], &distance);
    if (distance > tolerance) return std::nullopt;
  }
  const Eigen::Vector3d& S = cross_points[0];
  const Eigen::Vector3d& E = cross_points[1];
  const Eigen::Vector3d& W = cross_points[2];
  if ((W - S).norm() <= tolerance) return std::nullopt;
  SrsGeometry g;
  const Eigen::Vector3d z = (W - S).normalized();
  g.d_se = (E - S).dot(z);
  g.d_ew = (W - E).dot(z);
  if (g.d_se <= tolerance || g.d_ew <= tolerance) return std::nullopt;
  const Eigen::Vector3d y = (w[1] - w[1].dot(z) * z).normalized();
  g.X_WC.linear().col(0) = y.cross(z);
  g.X_WC.linear().col(1) = y;
  g.X_WC.linear().col(2) = z;
  g.X_WC.translation() = S;
  for (int i = 0; i < kArmDofs; ++i) {
    const double d = (i % 2 == 0) ? w[i].dot(z) : w[i].dot(y);
    g.sign[i] = d > 0 ? 1.0 : -1.0;
  }
  const Eigen::Isometry3d X_CT0 = g.X_WC.inverse() * robot.TcpPose(a, JointVector::Zero());
  g.X_7T = Eigen::Translation3d(0, 0, -(g.d_se + g.d_ew)) * X_CT0;
  return g;
}

AnalyticSrsIk::AnalyticSrsIk(const RobotModel& robot, Arm a, const SrsGeometry& geometry)
    : robot_(robot), arm_(a), g_(geometry) {
  const ArmChain& chain = robot.arm(a);
  for (int i = 0; i < kArmDofs; ++i) {
    if (g_.sign[i] > 0) {
      lo_[i] = chain.joints[i].lower;
      hi_[i] = chain.joints[i].upper;
    } else {
      lo_[i] = -chain.joints[i].upper;
      hi_[i] = -chain.joints[i].lower;
    }
  }
  // Range of cos(q4) over the elbow limits, hence of the squared wrist distance.
  double c_max = std::max(std::cos(lo_[3]), std::cos(hi_[3]));
  double c_min = std::min(std::cos(lo_[3]), std::cos(hi_[3]));
  if (InLimits(0.0, lo_[3], hi_[3])) c_max = 1.0;
  if (InLimits(kPi, lo_[3], hi_[3])) c_min = -1.0;
  const double base = g_.d_se * g_.d_se + g_.d_ew * g_.d_ew;
  const double k = 2.0 * g_.d_se * g_.d_ew;
  d2_min_ = base + k * c_min;
  d2_max_ = base + k * c_max;
}

bool AnalyticSrsIk::WristTarget(const Eigen::Isometry3d& X_WT, Eigen::Matrix3d* R07,
                                Eigen::Vector3d* p_CW) const {
  // X_C7 = X_CW * X_WT * X_T7.
  const Eigen::Matrix3d R_CW = g_.X_WC.linear().transpose();
  const Eigen::Matrix3d R_CT = R_CW * X_WT.linear();
  const Eigen::Matrix3d R_T7 = g_.X_7T.linear().transpose();
  const Eigen::Vector3d p_T7 = -(R_T7 * g_.X_7T.translation());
  *p_CW = R_CW * (X_WT.translation() - g_.X_WC.translation()) + R_CT * p_T7;
  const double d2 = p_CW->squaredNorm();
  if (d2 < d2_min_ * (1 - kRootSlack) || d2 > d2_max_ * (1 + kRootSlack)) return false;
  *R07 = R_CT * R_T7;
  return true;
}

bool AnalyticSrsIk::MakeBranch(const Eigen::Matrix3d& R07, const Eigen::Vector3d& p_CW,
                               int elbow, Branch* b) const {
  const double d = p_CW.norm();
  if (d < 1e-12) return false;
  const double c4 =
      (d * d - g_.d_se * g_.d_se - g_.d_ew * g_.d_ew) / (2.0 * g_.d_se * g_.d_ew);
  const double q4 = elbow * std::acos(Clamp1(c4));
  if (!InLimits(q4, lo_[3], hi_[3])) return false;
  b->elbow = elbow;
  b->q4 = q4;
  // Reference shoulder rotation R0 (q3 = 0) taking the elbow-bent arm vector v to W. Any
  // rotation doing so works (DESIGN.md pitfall 2): psi then only shifts by a constant, so the
  // vertical shoulder-wrist line, where atan2(0, 0) picks q1 = 0, needs no special case.
  const double alpha = std::atan2(g_.d_ew * std::sin(q4), g_.d_se + g_.d_ew * std::cos(q4));
  const double q1 = std::atan2(p_CW.y(), p_CW.x());
  const double q2 = std::acos(Clamp1(p_CW.z() / d)) - alpha;
  const Eigen::Matrix3d R0 = Rz(q1) * Ry(q2);
  const Eigen::Vector3d u = p_CW / d;
  const Eigen::Matrix3d ux = Skew(u);
  // Rot(u, psi) = u u^T + sin(psi) [u]x - cos(psi) [u]x^2.
  b->As = ux * R0;
  b->Bs = -ux * b->As;
  b->Cs = u * (u.transpose() * R0);
  const Eigen::Matrix3d R4t = Ry(q4).transpose();
  b->Aw = R4t * b->As.transpose() * R07;
  b->Bw = R4t * b->Bs.transpose() * R07;
  b->Cw = R4t * b->Cs.transpose() * R07;
  return true;
}

int AnalyticSrsIk::CriticalAngles(const Branch& b, double* out) const {
  int n = 0;
  const auto add_group = [&](const Eigen::Matrix3d& A, const Eigen::Matrix3d& B,
                             const Eigen::Matrix3d& C, int j1) {
    // j1, j1+1, j1+2: the z, y, z joints of the group (0 for the shoulder, 4 for the wrist).
    const int j2 = j1 + 1, j3 = j1 + 2;
    // Middle joint: acos(R22) crosses a limit where R22 = cos(limit); its singular points
    // (R22 = +-1, where the outer joints jump by pi, pitfall 1) are extrema of R22(psi).
    if (hi_[j2] - lo_[j2] < kTwoPi) {
      n += AddRoots(A(2, 2), B(2, 2), C(2, 2) - std::cos(lo_[j2]), out + n);
      if (std::cos(hi_[j2]) != std::cos(lo_[j2])) {
        n += AddRoots(A(2, 2), B(2, 2), C(2, 2) - std::cos(hi_[j2]), out + n);
      }
    }
    if (std::hypot(A(2, 2), B(2, 2)) > 1e-15) {
      const double phi = std::atan2(A(2, 2), B(2, 2));
      out[n++] = Wrap(phi);
      out[n++] = Wrap(phi + kPi);
    }
    // Outer joints: atan2(y, x) = theta where sin(theta) x - cos(theta) y = 0 (linear in sin,
    // cos; the root set also holds theta + pi, which is harmless: one more interval split).
    for (double theta : {lo_[j1], hi_[j1]}) {
      if (hi_[j1] - lo_[j1] >= kTwoPi) break;
      const double s = std::sin(theta), c = std::cos(theta);
      n += AddRoots(s * A(0, 2) - c * A(1, 2), s * B(0, 2) - c * B(1, 2),
                    s * C(0, 2) - c * C(1, 2), out + n);
    }
    for (double theta : {lo_[j3], hi_[j3]}) {
      if (hi_[j3] - lo_[j3] >= kTwoPi) break;
      const double s = std::sin(theta), c = std::cos(theta);
      n += AddRoots(-s * A(2, 0) - c * A(2, 1), -s * B(2, 0) - c * B(2, 1),
                    -s * C(2, 0) - c * C(2, 1), out + n);
    }
  };
  add_group(b.As, b.Bs, b.Cs, 0);
  add_group(b.Aw, b.Bw, b.Cw, 4);
  // Insertion sort: at most 28 values.
  for (int i = 1; i < n; ++i) {
    const double v = out[i];
    int j = i - 1;
    while (j >= 0 && out[j] > v) {
      out[j + 1] = out[j];
      --j;
    }
    out[j + 1] = v;
  }
  return n;
}

int AnalyticSrsIk::Feasibility(const Branch& b, double psi,
                               std::array<double, kArmDofs>* q_plus) const {
  const double s = std::sin(psi), c = std::cos(psi);
  int mask = 0;
  const auto group = [&](const Eigen::Matrix3d& A, const Eigen::Matrix3d& B,
                         const Eigen::Matrix3d& C, int j1, int bit) {
    const auto e = [&](int r, int k) { return A(r, k) * s + B(r, k) * c + C(r, k); };
    double a1, a2, a3;
    ZyzAngles(e(0, 2), e(1, 2), e(2, 0), e(2, 1), e(2, 2), 1.0, &a1, &a2, &a3);
    if (q_plus) {
      (*q_plus)[j1] = a1;
      (*q_plus)[j1 + 1] = a2;
      (*q_plus)[j1 + 2] = a3;
    }
    if (InLimits(a1, lo_[j1], hi_[j1]) && InLimits(a2, lo_[j1 + 1], hi_[j1 + 1]) &&
        InLimits(a3, lo_[j1 + 2], hi_[j1 + 2])) {
      mask |= bit;
    }
    // The other branch: (a1 + pi, -a2, a3 + pi) gives the same rotation.
    if (InLimits(a1 + kPi, lo_[j1], hi_[j1]) && InLimits(-a2, lo_[j1 + 1], hi_[j1 + 1]) &&
        InLimits(a3 + kPi, lo_[j1 + 2], hi_[j1 + 2])) {
      mask |= bit << 1;
    }
  };
  group(b.As, b.Bs, b.Cs, 0, 1);
  if ((mask & 3) == 0 && q_plus == nullptr) return 0;
  group(b.Aw, b.Bw, b.Cw, 4, 4);
  return mask;
}

bool AnalyticSrsIk::HasSolution(const Eigen::Isometry3d& X_WT) const {
  Eigen::Matrix3d R07;
  Eigen::Vector3d p_CW;
  if (!WristTarget(X_WT, &R07, &p_CW)) return false;
  Branch b;
  double crit[32];
  for (int elbow : {1, -1}) {
    if (!MakeBranch(R07, p_CW, elbow, &b)) continue;
    const int n = CriticalAngles(b, crit);
    const auto ok = [&](double psi) {
      const int m = Feasibility(b, psi, nullptr);
      return (m & 3) != 0 && (m & 12) != 0;
    };
    if (n == 0) {
      if (ok(0.0)) return true;
    } else {
      for (int i = 0; i + 1 < n; ++i) {
        if (crit[i + 1] > crit[i] && ok(0.5 * (crit[i] + crit[i + 1]))) return true;
      }
      if (ok(0.5 * (crit[n - 1] + crit[0] + kTwoPi))) return true;
    }
    if (b.q4 == 0.0) break;  // both elbow signs are the same configuration
  }
  return false;
}

bool AnalyticSrsIk::JointsAt(const Branch& b, double psi, int shoulder, int wrist,
                             const JointVector& q_near, JointVector* q) const {
  const double s = std::sin(psi), c = std::cos(psi);
  std::array<double, kArmDofs> qc;
  const auto group = [&](const Eigen::Matrix3d& A, const Eigen::Matrix3d& B,
                         const Eigen::Matrix3d& C, int j1, int sign) {
    const Eigen::Matrix3d R = A * s + B * c + C;
    ZyzAngles(R(0, 2), R(1, 2), R(2, 0), R(2, 1), R(2, 2), sign, &qc[j1], &qc[j1 + 1],
              &qc[j1 + 2]);
    // At the singular point (middle joint ~ 0) only the sum of the outer joints is defined;
    // keep the outer joint from atan2 and recover the other from the full rotation.
    if (std::abs(std::sin(qc[j1 + 1])) < 1e-9 && std::cos(qc[j1 + 1]) > 0) {
      qc[j1 + 2] = std::atan2(R(1, 0), R(0, 0)) - qc[j1];
    }
  };
  group(b.As, b.Bs, b.Cs, 0, shoulder);
  qc[3] = b.q4;
  group(b.Aw, b.Bw, b.Cw, 4, wrist);
  const ArmChain& chain = robot_.arm(arm_);
  for (int i = 0; i < kArmDofs; ++i) {
    if (!WrapNear(g_.sign[i] * qc[i], chain.joints[i].lower, chain.joints[i].upper, q_near[i],
                  &(*q)[i])) {
      return false;
    }
  }
  return true;
}

std::optional<JointVector> AnalyticSrsIk::SolveClosest(const Eigen::Isometry3d& X_WT,
                                                       const JointVector& q_near) const {
  Eigen::Matrix3d R07;
  Eigen::Vector3d p_CW;
  if (!WristTarget(X_WT, &R07, &p_CW)) return std::nullopt;
  // psi* maximises trace(R03_near^T R03(psi)): the arm angle whose shoulder rotation is
  // nearest to q_near's. A cheap, usually excellent seed.
  std::array<double, 3> qn;
  for (int i = 0; i < 3; ++i) qn[i] = g_.sign[i] * q_near[i];
  const Eigen::Matrix3d R03_near = Rz(qn[0]) * Ry(qn[1]) * Rz(qn[2]);

  std::array<Branch, 2> branches;
  struct Best {
    double cost = std::numeric_limits<double>::infinity();
    int branch = -1, shoulder = 1, wrist = 1;
    double psi = 0, lo = 0, hi = 0, step = 0;
  } best;
  JointVector q;
  constexpr int kGrid = 24;  // samples per full turn
  double crit[34];
  for (int bi = 0; bi < 2; ++bi) {
    Branch& b = branches[bi];
    if (!MakeBranch(R07, p_CW, bi == 0 ? 1 : -1, &b)) continue;
    if (bi == 1 && b.q4 == 0.0) break;
    int n = CriticalAngles(b, crit);
    if (n == 0) {
      crit[0] = -kPi;
      n = 1;
    }
    const double psi_star = std::atan2((R03_near.cwiseProduct(b.As)).sum(),
                                       (R03_near.cwiseProduct(b.Bs)).sum());
    for (int i = 0; i < n; ++i) {
      const double lo = crit[i];
      const double hi = (i + 1 < n) ? crit[i + 1] : crit[0] + kTwoPi;
      if (!(hi > lo)) continue;
      const int mask = Feasibility(b, 0.5 * (lo + hi), nullptr);
      if ((mask & 3) == 0 || (mask & 12) == 0) continue;
      const int m = std::max(1, static_cast<int>(std::ceil((hi - lo) / (kTwoPi / kGrid))));
      const double step = (hi - lo) / m;
      const auto consider = [&](double psi) {
        for (int si = 0; si < 2; ++si) {
          if (!(mask & (1 << si))) continue;
          for (int wi = 0; wi < 2; ++wi) {
            if (!(mask & (4 << wi))) continue;
            if (!JointsAt(b, psi, si == 0 ? 1 : -1, wi == 0 ? 1 : -1, q_near, &q)) continue;
            const double cost = (q - q_near).squaredNorm();
            if (cost < best.cost) {
              best = {cost, bi, si == 0 ? 1 : -1, wi == 0 ? 1 : -1, psi, lo, hi, step};
            }
          }
        }
      };
      for (int k = 0; k < m; ++k) consider(lo + (k + 0.5) * step);
      for (double ps : {psi_star, psi_star + kTwoPi}) {
        if (ps > lo && ps < hi) consider(ps);
      }
    }
  }
  if (best.branch < 0) return std::nullopt;

  // Golden-section refinement around the best sample, inside its feasible arc.
  const Branch& b = branches[best.branch];
  const auto cost_at = [&](double psi) {
    if (!JointsAt(b, psi, best.shoulder, best.wrist, q_near, &q)) {
      return std::numeric_limits<double>::infinity();
    }
    return (q - q_near).squaredNorm();
  };
  const double margin = 1e-9 * (best.hi - best.lo);
  double x0 = std::max(best.lo + margin, best.psi - best.step);
  double x3 = std::min(best.hi - margin, best.psi + best.step);
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = x3 - kInvPhi * (x3 - x0), x2 = x0 + kInvPhi * (x3 - x0);
  double f1 = cost_at(x1), f2 = cost_at(x2);
  for (int it = 0; it < 40 && x3 - x0 > 1e-10; ++it) {
    if (f1 < f2) {
      x3 = x2;
      x2 = x1;
      f2 = f1;
      x1 = x3 - kInvPhi * (x3 - x0);
      f1 = cost_at(x1);
    } else {
      x0 = x1;
      x1 = x2;
      f1 = f2;
      x2 = x0 + kInvPhi * (x3 - x0);
      f2 = cost_at(x2);
    }
  }
  const double psi = f1 < f2 ? x1 : x2;
  if (std::min(f1, f2) < best.cost) {
    if (JointsAt(b, psi, best.shoulder, best.wrist, q_near, &q)) return q;
  }
  if (JointsAt(b, best.psi, best.shoulder, best.wrist, q_near, &q)) return q;
  return std::nullopt;
}

std::vector<ArmAngleInterval> AnalyticSrsIk::FeasibleIntervals(
    const Eigen::Isometry3d& X_WT) const {
  std::vector<ArmAngleInterval> out;
  Eigen::Matrix3d R07;
  Eigen::Vector3d p_CW;
  if (!WristTarget(X_WT, &R07, &p_CW)) return out;
  Branch b;
  double crit[34];
  for (int elbow : {1, -1}) {
    if (!MakeBranch(R07, p_CW, elbow, &b)) continue;
    if (elbow == -1 && b.q4 == 0.0) break;
    int n = CriticalAngles(b, crit);
    if (n == 0) {
      crit[0] = -kPi;
      n = 1;
    }
    std::vector<int> masks(n);
    for (int i = 0; i < n; ++i) {
      const double hi = (i + 1 < n) ? crit[i + 1] : crit[0] + kTwoPi;
      masks[i] = hi > crit[i] ? Feasibility(b, 0.5 * (crit[i] + hi), nullptr) : 0;
    }
    for (int si = 0; si < 2; ++si) {
      for (int wi = 0; wi < 2; ++wi) {
        const int need = (1 << si) | (4 << wi);
        std::vector<ArmAngleInterval> runs;
        bool open = false;
        for (int i = 0; i < n; ++i) {
          const double hi = (i + 1 < n) ? crit[i + 1] : crit[0] + kTwoPi;
          if ((masks[i] & need) == need) {
            if (!open) runs.push_back({elbow, si == 0 ? 1 : -1, wi == 0 ? 1 : -1, crit[i], hi});
            runs.back().hi = hi;
            open = true;
          } else {
            open = false;
          }
        }
        if (runs.empty()) continue;
        if (runs.size() == 1 && runs[0].hi - runs[0].lo >= kTwoPi - 1e-15) {
          runs[0].lo = -kPi;
          runs[0].hi = kPi;
        } else if (runs.size() > 1 && (masks[0] & need) == need && open) {
          // The last run wraps into the first one.
          runs.back().hi = runs.front().hi + kTwoPi;
          runs.erase(runs.begin());
        }
        for (ArmAngleInterval& r : runs) {
          const double shift = Wrap(r.lo) - r.lo;
          r.lo += shift;
          r.hi += shift;
        }
        std::sort(runs.begin(), runs.end(),
                  [](const ArmAngleInterval& x, const ArmAngleInterval& y) { return x.lo < y.lo; });
        out.insert(out.end(), runs.begin(), runs.end());
      }
    }
  }
  return out;
}

std::vector<ArmAngleSolution> AnalyticSrsIk::SampledSolutions(const Eigen::Isometry3d& X_WT,
                                                              int samples) const {
  CTAMP_DEMAND(samples > 0);
  std::vector<ArmAngleSolution> out;
  Eigen::Matrix3d R07;
  Eigen::Vector3d p_CW;
  if (!WristTarget(X_WT, &R07, &p_CW)) return out;
  const ArmChain& chain = robot_.arm(arm_);
  const JointVector mid = 0.5 * (chain.LowerLimits() + chain.UpperLimits());
  Branch b;
  for (int elbow : {1, -1}) {
    if (!MakeBranch(R07, p_CW, elbow, &b)) continue;
    if (elbow == -1 && b.q4 == 0.0) break;
    for (int k = 0; k < samples; ++k) {
      const double psi = -kPi + kTwoPi * k / samples;
      const int mask = Feasibility(b, psi, nullptr);
      for (int si = 0; si < 2; ++si) {
        for (int wi = 0; wi < 2; ++wi) {
          if (!(mask & (1 << si)) || !(mask & (4 << wi))) continue;
          ArmAngleSolution s{psi, elbow, si == 0 ? 1 : -1, wi == 0 ? 1 : -1, JointVector::Zero()};
          if (JointsAt(b, psi, s.shoulder, s.wrist, mid, &s.q)) out.push_back(s);
        }
      }
    }
  }
  return out;
}

}  // namespace ctamp
