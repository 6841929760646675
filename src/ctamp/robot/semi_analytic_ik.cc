#include "ctamp/robot/semi_analytic_ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Angles within this of a joint limit count as within it (and are clamped onto it): the
// rounding of the closed-form angles, far below any tolerance the search uses.
constexpr double kLimitSlack = 1e-9;
// Relative slack of the acos and square-root arguments: poses exactly at the rim of a
// subproblem's range (a stretched arm) keep their solution despite rounding.
constexpr double kRimSlack = 1e-12;
// Below this (metres), a projected vector is a point on the axis: its angle is undetermined
// (a singular configuration), and the hint's angle is taken.
constexpr double kDegenerate = 1e-12;

// The rotation by theta about the line through p with direction w (unit).
Eigen::Isometry3d AboutLine(const Eigen::Vector3d& p, const Eigen::Vector3d& w, double theta) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(theta, w).toRotationMatrix();
  X.translation() = p - X.linear() * p;
  return X;
}

// Subproblem 1: the angle that turns u onto v about the unit axis w (both relative to a point
// of the axis); `hint` when u or v lies on the axis.
double Subproblem1(const Eigen::Vector3d& w, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                   double hint) {
  const Eigen::Vector3d up = u - w * w.dot(u);
  const Eigen::Vector3d vp = v - w * w.dot(v);
  if (up.squaredNorm() < kDegenerate * kDegenerate || vp.squaredNorm() < kDegenerate * kDegenerate)
    return hint;
  return std::atan2(w.dot(up.cross(vp)), up.dot(vp));
}

// Subproblem 2: the angles (t1, t2) with Rot(w1, t1) Rot(w2, t2) u = v for unit axes w1, w2
// through one point (u, v relative to it): up to two, for gamma = +-. Returns how many.
// `hint1` for t1 when the intermediate vector lies on w1.
int Subproblem2(const Eigen::Vector3d& w1, const Eigen::Vector3d& w2, const Eigen::Vector3d& u,
                const Eigen::Vector3d& v, double hint1, std::array<double, 2>* t1,
                std::array<double, 2>* t2) {
  const double c = w1.dot(w2);
  const double den = c * c - 1;
  const double alpha = (c * w2.dot(u) - w1.dot(v)) / den;
  const double beta = (c * w1.dot(v) - w2.dot(u)) / den;
  const Eigen::Vector3d n = w1.cross(w2);
  const double uu = u.squaredNorm();
  double g2 = (uu - alpha * alpha - beta * beta - 2 * alpha * beta * c) / n.squaredNorm();
  if (g2 < -kRimSlack * (uu + 1)) return 0;
  g2 = std::max(0.0, g2);
  const double g = std::sqrt(g2);
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d z = alpha * w1 + beta * w2 + (s == 0 ? g : -g) * n;
    (*t2)[s] = Subproblem1(w2, u, z, 0.0);
    (*t1)[s] = Subproblem1(w1, z, v, hint1);
  }
  return 2;
}

// theta + 2 pi k within [lo, hi] (kLimitSlack allowed, then clamped) nearest `near`; false when
// no k puts it within.
bool WrapInto(double theta, double lo, double hi, double near, double* out) {
  const double k_lo = std::ceil((lo - kLimitSlack - theta) / (2 * kPi));
  const double k_hi = std::floor((hi + kLimitSlack - theta) / (2 * kPi));
  if (k_lo > k_hi) return false;
  const double k = std::clamp(std::round((near - theta) / (2 * kPi)), k_lo, k_hi);
  *out = std::clamp(theta + 2 * kPi * k, lo, hi);
  return true;
}

// The range of cos(x) for x in [lo, hi].
std::pair<double, double> CosRange(double lo, double hi) {
  double cmin = std::min(std::cos(lo), std::cos(hi));
  double cmax = std::max(std::cos(lo), std::cos(hi));
  if (std::floor(hi / (2 * kPi)) >= std::ceil(lo / (2 * kPi))) cmax = 1;
  if (std::floor((hi - kPi) / (2 * kPi)) >= std::ceil((lo - kPi) / (2 * kPi))) cmin = -1;
  return {cmin, cmax};
}

// The point where the lines (p1, w1) and (p2, w2) meet, when they do within `tol` and are not
// parallel.
std::optional<Eigen::Vector3d> Meet(const Eigen::Vector3d& p1, const Eigen::Vector3d& w1,
                                    const Eigen::Vector3d& p2, const Eigen::Vector3d& w2,
                                    double tol) {
  const Eigen::Vector3d n = w1.cross(w2);
  if (n.norm() < 1e-6) return std::nullopt;
  const Eigen::Vector3d d = p2 - p1;
  if (std::abs(d.dot(n)) / n.norm() > tol) return std::nullopt;
  // p1 + s w1 closest to line 2: s = (d x w2) . n / |n|^2.
  const double s = d.cross(w2).dot(n) / n.squaredNorm();
  return p1 + s * w1;
}

double DistanceToLine(const Eigen::Vector3d& x, const Eigen::Vector3d& p,
                      const Eigen::Vector3d& w) {
  const Eigen::Vector3d d = x - p;
  return (d - w * w.dot(d)).norm();
}

}  // namespace

void SemiAnalyticIkOptions::Validate() const {
  if (sweep_samples < 2) {
    throw InputError("SemiAnalyticIkOptions", 0, "sweep_samples", "must be >= 2");
  }
  if (closest_samples < 2) {
    throw InputError("SemiAnalyticIkOptions", 0, "closest_samples", "must be >= 2");
  }
  if (refine_steps < 0) {
    throw InputError("SemiAnalyticIkOptions", 0, "refine_steps", "must be >= 0");
  }
  if (alternative_samples < 2) {
    throw InputError("SemiAnalyticIkOptions", 0, "alternative_samples", "must be >= 2");
  }
}

std::optional<SemiAnalyticGeometry> DetectSemiAnalyticGeometry(const RobotModel& robot, Arm a,
                                                               double tolerance) {
  SemiAnalyticGeometry g;
  robot.JointAxes(a, JointVector::Zero(), &g.p, &g.w);
  for (const Eigen::Vector3d& w : g.w) {
    if (std::abs(w.norm() - 1) > 1e-9) return std::nullopt;  // not a 7-joint chain
  }
  const std::optional<Eigen::Vector3d> S = Meet(g.p[0], g.w[0], g.p[1], g.w[1], tolerance);
  if (!S || DistanceToLine(*S, g.p[2], g.w[2]) > tolerance) return std::nullopt;
  if (g.w[1].cross(g.w[2]).norm() < 1e-6) return std::nullopt;
  const std::optional<Eigen::Vector3d> W = Meet(g.p[4], g.w[4], g.p[5], g.w[5], tolerance);
  if (!W) return std::nullopt;
  // The elbow must change |SW|: neither point on axis 4.
  if (DistanceToLine(*S, g.p[3], g.w[3]) < 1e-6 || DistanceToLine(*W, g.p[3], g.w[3]) < 1e-6)
    return std::nullopt;
  g.S = *S;
  g.W = *W;
  g.X_WT0 = robot.TcpPose(a, JointVector::Zero());
  return g;
}

// The per-pose part of an evaluation: A = X_WT X_WT0^-1 = E_1 ... E_7.
struct SemiAnalyticIk::Target {
  Eigen::Isometry3d A;
};

SemiAnalyticIk::SemiAnalyticIk(const RobotModel& robot, Arm a, const SemiAnalyticGeometry& geometry,
                               SemiAnalyticIkOptions options)
    : g_(geometry), options_(options) {
  options_.Validate();
  lo_ = robot.arm(a).LowerLimits();
  hi_ = robot.arm(a).UpperLimits();
  // |E_4(t) W - S|^2 = along^2 + |u'|^2 + |v'|^2 - 2 |u'| |v'| cos(theta0 - t), u' and v' the
  // parts of W - p4 and S - p4 normal to axis 4, theta0 the angle from u' to v'.
  const Eigen::Vector3d& w4 = g_.w[3];
  const Eigen::Vector3d u = g_.W - g_.p[3], v = g_.S - g_.p[3];
  u4_ = u - w4 * w4.dot(u);
  v4_ = v - w4 * w4.dot(v);
  along4_ = w4.dot(g_.W - g_.S);
  theta0_4_ = std::atan2(w4.dot(u4_.cross(v4_)), u4_.dot(v4_));
  u4v4_ = u4_.norm() * v4_.norm();
  const auto [cmin, cmax] = CosRange(theta0_4_ - hi_[3], theta0_4_ - lo_[3]);
  const double base = along4_ * along4_ + u4_.squaredNorm() + v4_.squaredNorm();
  d2_min_ = base - 2 * u4v4_ * cmax;
  d2_max_ = base - 2 * u4v4_ * cmin;
  n3_ = g_.w[2].unitOrthogonal();
  c3_ = g_.w[2];
  C7_ = g_.p[6] + g_.w[6] * g_.w[6].dot(g_.W - g_.p[6]);
  r7_ = (g_.W - C7_).norm();
  const int n = options_.sweep_samples;
  hint_.store(n / 2, std::memory_order_relaxed);
}

std::pair<double, double> SemiAnalyticIk::ShoulderWristRange() const {
  return {std::sqrt(std::max(0.0, d2_min_)), std::sqrt(std::max(0.0, d2_max_))};
}

bool SemiAnalyticIk::ProvablyUnreachable(const Eigen::Isometry3d& X_WT) const {
  // At joint-7 angle q7, W sits at C + r (cos(-q7) e1 + sin(-q7) e2) (world), C = A C7, e1 from
  // C to A W, e2 = a x e1 about axis a = A w7, so |S W|^2 = |S - C|^2 + r^2 - 2 r rho
  // cos(-q7 - psi), rho and psi the length and angle of S - C's part in the circle's plane.
  const Eigen::Isometry3d A = MakeTarget(X_WT).A;
  const Eigen::Vector3d C = A * C7_;
  const Eigen::Vector3d d = g_.S - C;
  const double base = d.squaredNorm() + r7_ * r7_;
  double lo = base, hi = base;
  if (r7_ > kDegenerate) {
    const Eigen::Vector3d a = A.linear() * g_.w[6];
    const Eigen::Vector3d e1 = (A * g_.W - C) / r7_;
    const Eigen::Vector3d e2 = a.cross(e1);
    const double x = d.dot(e1), y = d.dot(e2);
    const double rho = std::hypot(x, y), psi = std::atan2(y, x);
    const auto [cmin, cmax] = CosRange(-hi_[6] - psi, -lo_[6] - psi);
    lo = base - 2 * r7_ * rho * cmax;
    hi = base - 2 * r7_ * rho * cmin;
  }
  const double slack = 1e-9 * (d2_max_ + 1);
  return hi < d2_min_ - slack || lo > d2_max_ + slack;
}

SemiAnalyticIk::Target SemiAnalyticIk::MakeTarget(const Eigen::Isometry3d& X_WT) const {
  return Target{X_WT * g_.X_WT0.inverse(Eigen::Isometry)};
}

double SemiAnalyticIk::Sample(int k, int n) const {
  return lo_[6] + (hi_[6] - lo_[6]) * static_cast<double>(k) / (n - 1);
}

int SemiAnalyticIk::Evaluate(const Target& t, double q7, const JointVector& q_near, int only,
                             std::array<JointVector, 8>* q) const {
  // G = E_1 ... E_6 = A E_7(q7)^-1; W is fixed by E_5 and E_6, S by E_1 to E_3.
  const Eigen::Isometry3d G = t.A * AboutLine(g_.p[6], g_.w[6], -q7);
  const Eigen::Vector3d Wt = G * g_.W;
  const double d2 = (Wt - g_.S).squaredNorm();
  const double slack = kRimSlack * (d2_max_ + 1);
  if (d2 < d2_min_ - slack || d2 > d2_max_ + slack) return 0;
  // Subproblem 3, the elbow: |E_4(q4) W - S| = |Wt - S|.
  const double cos_phi =
      (u4_.squaredNorm() + v4_.squaredNorm() - (d2 - along4_ * along4_)) / (2 * u4v4_);
  if (std::abs(cos_phi) > 1 + kRimSlack) return 0;
  const double phi = std::acos(std::clamp(cos_phi, -1.0, 1.0));
  const Eigen::Vector3d p_S = G.inverse(Eigen::Isometry) * g_.S;  // E_6^-1 E_5^-1 E_4^-1 S
  int mask = 0;
  JointVector sol;
  sol[6] = q7;
  for (int elbow = 0; elbow < 2; ++elbow) {
    if (only >= 0 && (only >> 2) != elbow) continue;
    if (!WrapInto(theta0_4_ + (elbow == 0 ? phi : -phi), lo_[3], hi_[3], q_near[3], &sol[3]))
      continue;
    const Eigen::Isometry3d E4inv = AboutLine(g_.p[3], g_.w[3], -sol[3]);
    // Subproblem 2, joints 5-6: E_5 E_6 (G^-1 S) = E_4^-1 S, about W.
    std::array<double, 2> t5, t6;
    if (Subproblem2(g_.w[4], g_.w[5], p_S - g_.W, E4inv * g_.S - g_.W, q_near[4], &t5, &t6) == 0)
      continue;
    for (int wrist = 0; wrist < 2; ++wrist) {
      if (only >= 0 && ((only >> 1) & 1) != wrist) continue;
      if (!WrapInto(t5[wrist], lo_[4], hi_[4], q_near[4], &sol[4]) ||
          !WrapInto(t6[wrist], lo_[5], hi_[5], q_near[5], &sol[5]))
        continue;
      // E_1 E_2 E_3 = H = G E_6^-1 E_5^-1 E_4^-1, a rotation about S: its rotation part R_H.
      const Eigen::Matrix3d R_H =
          G.linear() * Eigen::AngleAxisd(-sol[5], g_.w[5]).toRotationMatrix() *
          Eigen::AngleAxisd(-sol[4], g_.w[4]).toRotationMatrix() * E4inv.linear();
      // Subproblem 2, joints 1-2: R_1 R_2 w_3 = R_H w_3 (R_3 fixes w_3).
      std::array<double, 2> t1, t2;
      if (Subproblem2(g_.w[0], g_.w[1], c3_, R_H * c3_, q_near[0], &t1, &t2) == 0) continue;
      for (int shoulder = 0; shoulder < 2; ++shoulder) {
        const int b = 4 * elbow + 2 * wrist + shoulder;
        if (only >= 0 && only != b) continue;
        if (!WrapInto(t1[shoulder], lo_[0], hi_[0], q_near[0], &sol[0]) ||
            !WrapInto(t2[shoulder], lo_[1], hi_[1], q_near[1], &sol[1]))
          continue;
        // Subproblem 1, joint 3: R_3 = R_2^-1 R_1^-1 R_H, read off on a normal of axis 3.
        const Eigen::Vector3d n =
            Eigen::AngleAxisd(-sol[1], g_.w[1]).toRotationMatrix() *
            (Eigen::AngleAxisd(-sol[0], g_.w[0]).toRotationMatrix() * (R_H * n3_));
        if (!WrapInto(Subproblem1(g_.w[2], n3_, n, q_near[2]), lo_[2], hi_[2], q_near[2], &sol[2]))
          continue;
        (*q)[b] = sol;
        mask |= 1 << b;
      }
    }
  }
  return mask;
}

int SemiAnalyticIk::SolutionsAt(const Eigen::Isometry3d& X_WT, double q7, const JointVector& q_near,
                                std::array<JointVector, 8>* q) const {
  return Evaluate(MakeTarget(X_WT), q7, q_near, -1, q);
}

bool SemiAnalyticIk::HasSolution(const Eigen::Isometry3d& X_WT) const {
  if (ProvablyUnreachable(X_WT)) return false;
  const Target t = MakeTarget(X_WT);
  const int n = options_.sweep_samples;
  const int k0 = std::clamp(hint_.load(std::memory_order_relaxed), 0, n - 1);
  const JointVector mid = 0.5 * (lo_ + hi_);
  std::array<JointVector, 8> q;
  // Outwards from the last success: the same samples in another order.
  for (int d = 0; d < n; ++d) {
    for (int k : {k0 + d, k0 - d}) {
      if (k < 0 || k >= n || (d == 0 && k != k0 + d)) continue;
      if (Evaluate(t, Sample(k, n), mid, -1, &q) != 0) {
        hint_.store(k, std::memory_order_relaxed);
        return true;
      }
    }
  }
  return false;
}

void SemiAnalyticIk::Refine(const Target& t, int b, double a, double c, const JointVector& q_near,
                            JointVector* best, double* best_cost) const {
  const double centre = (*best)[6];
  std::array<JointVector, 8> q;
  // Infeasible angles cost more than any solution and more the further from the grid point,
  // which is feasible: the search stays in the basin.
  const auto cost = [&](double x) {
    if ((Evaluate(t, x, q_near, b, &q) >> b & 1) == 0) return 1e6 + std::abs(x - centre);
    const double f = (q[b] - q_near).squaredNorm();
    if (f < *best_cost) {
      *best_cost = f;
      *best = q[b];
    }
    return f;
  };
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = c - kInvPhi * (c - a), x2 = a + kInvPhi * (c - a);
  double f1 = cost(x1), f2 = cost(x2);
  for (int i = 0; i < options_.refine_steps; ++i) {
    if (f1 < f2) {
      c = x2;
      x2 = x1;
      f2 = f1;
      x1 = c - kInvPhi * (c - a);
      f1 = cost(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kInvPhi * (c - a);
      f2 = cost(x2);
    }
  }
}

std::optional<JointVector> SemiAnalyticIk::SolveClosest(const Eigen::Isometry3d& X_WT,
                                                        const JointVector& q_near) const {
  if (ProvablyUnreachable(X_WT)) return std::nullopt;
  const Target t = MakeTarget(X_WT);
  // The two best (joint-7 angle, branch) points, by |q - q_near|^2.
  struct Point {
    double cost = kInf;
    int branch = -1;
    JointVector q;
  };
  std::array<Point, 2> top;
  std::array<JointVector, 8> q;
  // The second point must lie in another basin: another branch, or two grid steps away (a
  // neighbour of the best point on its branch refines to the same minimum).
  double separation = 0;
  const auto visit = [&](double q7) {
    const int mask = Evaluate(t, q7, q_near, -1, &q);
    for (int b = 0; b < 8; ++b) {
      if ((mask >> b & 1) == 0) continue;
      const double f = (q[b] - q_near).squaredNorm();
      if (f >= top[1].cost) continue;
      const auto same_basin = [&](const Point& p) {
        return p.branch == b && std::abs(p.q[6] - q7) < separation;
      };
      if (f < top[0].cost) {
        if (!same_basin(top[0])) top[1] = top[0];
        top[0] = {f, b, q[b]};
      } else if (!same_basin(top[0])) {
        top[1] = {f, b, q[b]};
      }
    }
  };
  int n = options_.closest_samples;
  separation = 2.5 * (hi_[6] - lo_[6]) / (n - 1);
  visit(std::clamp(q_near[6], lo_[6], hi_[6]));
  // q_near is a solution (to rounding): nothing is closer.
  if (top[0].cost < 1e-20) return top[0].q;
  for (int k = 0; k < n; ++k) visit(Sample(k, n));
  if (top[0].branch < 0) {
    n = options_.sweep_samples;
    separation = 2.5 * (hi_[6] - lo_[6]) / (n - 1);
    for (int k = 0; k < n; ++k) visit(Sample(k, n));
    if (top[0].branch < 0) return std::nullopt;
  }
  const double h = (hi_[6] - lo_[6]) / (n - 1);
  JointVector best = top[0].q;
  double best_cost = top[0].cost;
  for (const Point& p : top) {
    if (p.branch < 0) continue;
    JointVector local = p.q;
    double local_cost = p.cost;
    Refine(t, p.branch, std::max(lo_[6], p.q[6] - h), std::min(hi_[6], p.q[6] + h), q_near, &local,
           &local_cost);
    if (local_cost < best_cost) {
      best_cost = local_cost;
      best = local;
    }
  }
  return best;
}

std::vector<JointVector> SemiAnalyticIk::AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                              const JointVector& q_near,
                                                              const JointVector& closest,
                                                              int count) const {
  const Target t = MakeTarget(X_WT);
  std::vector<JointVector> found;
  std::array<JointVector, 8> q;
  const int n = options_.alternative_samples;
  for (int k = 0; k < n; ++k) {
    const int mask = Evaluate(t, Sample(k, n), q_near, -1, &q);
    for (int b = 0; b < 8; ++b) {
      if (mask >> b & 1) found.push_back(q[b]);
    }
  }
  return PickDistinctSolutions(std::move(found), q_near, closest, count);
}

}  // namespace ctamp
