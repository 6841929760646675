#include "ctamp/robot/srs_ik.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kPi = M_PI;
constexpr double kTwoPi = 2.0 * M_PI;
// Slack on tangent roots and on the wrist-distance test (docs/INTERPRETATIONS.md "Analytic IK", 5).
constexpr double kRootSlack = 1e-12;

inline double Wrap(double a) {
  // Without fmod for the common arguments, with the same result: fmod(x, 2 pi) is x itself for
  // |x| < 2 pi.
  const double x = a + kPi;
  if (x >= 0 && x < kTwoPi) return x - kPi;
  if (x < 0 && x > -kTwoPi) return (x + kTwoPi) - kPi;
  a = std::fmod(x, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - kPi;  // [-pi, pi)
}

// Two doubles in one SSE2 register (GCC's vector extension; arithmetic and comparisons work
// lane by lane, a comparison giving a lane of all ones where true): the search's evaluation
// computes the shoulder group in one lane and the wrist group in the other (GroupPairAt).
using Pair = double __attribute__((vector_size(16)));
using PairMask = std::int64_t __attribute__((vector_size(16)));

inline Pair Load(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename Mask>
inline Pair Select(Mask m, Pair a, Pair b) {
  return m ? a : b;
}
// Bit 0 for lane 0, bit 1 for lane 1, set where the mask is.
template <typename Mask>
inline int Bits(Mask m) {
#if defined(__SSE2__)
  return _mm_movemask_pd((__m128d)m);
#else
  return (m[0] != 0) | ((m[1] != 0) << 1);
#endif
}
// a > b ? a : b and a < b ? a : b, lane by lane.
inline Pair Max(Pair a, Pair b) {
#if defined(__SSE2__)
  return (Pair)_mm_max_pd((__m128d)a, (__m128d)b);
#else
  return Select(a > b, a, b);
#endif
}
inline Pair Min(Pair a, Pair b) {
#if defined(__SSE2__)
  return (Pair)_mm_min_pd((__m128d)a, (__m128d)b);
#else
  return Select(a < b, a, b);
#endif
}
inline Pair Sqrt(Pair x) {
#if defined(__SSE2__)
  return (Pair)_mm_sqrt_pd((__m128d)x);
#else
  return Pair{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
constexpr PairMask kSignBits = {std::numeric_limits<std::int64_t>::min(),
                                std::numeric_limits<std::int64_t>::min()};
inline Pair Abs(Pair x) { return (Pair)((PairMask)x & ~kSignBits); }
inline Pair CopySign(Pair x, Pair y) {
  return (Pair)(((PairMask)x & ~kSignBits) | ((PairMask)y & kSignBits));
}
// Lane 0 of a, lane 1 of b; of lane bits (as Bits), bit 0 of a and bit 1 of b.
inline Pair Mix(Pair a, Pair b) {
#if defined(__SSE2__)
  return (Pair)_mm_move_sd((__m128d)b, (__m128d)a);
#else
  return Pair{a[0], b[1]};
#endif
}
inline int Mix(int a, int b) { return (a & 1) | (b & 2); }

// atan2 by the rational approximation of Cephes' atan (S. L. Moshier): within 5e-16 of
// std::atan2, and faster, in the evaluation that the search runs a few dozen times per call.
// The rational part, atan(t) for t in [-0.34, 0.66] after the reduction; T is double or Pair.
template <typename T>
inline T AtanRational(T t) {
  constexpr double P0 = -8.750608600031904122785e-1, P1 = -1.615753718733365076637e1,
                   P2 = -7.500855792314704667340e1, P3 = -1.228866684490136173410e2,
                   P4 = -6.485021904942025371773e1;
  constexpr double Q0 = 2.485846490142306297962e1, Q1 = 1.650270098316988542046e2,
                   Q2 = 4.328810604912902668951e2, Q3 = 4.853903996359136964868e2,
                   Q4 = 1.945506571482613964425e2;
  const T z = t * t;
  const T p = (((P0 * z + P1) * z + P2) * z + P3) * z + P4;
  const T q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
  return t + t * (z * p / q);
}

inline double FastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double big = std::max(ax, ay);
  if (!(big > 0)) return std::atan2(y, x);      // zeros (and NaN) as the library does
  double t = std::min(ax, ay) / big, base = 0;  // atan(t), t in [0, 1]
  if (t > 0.66) {                               // atan(t) = pi/4 + atan((t - 1) / (t + 1))
    t = (t - 1) / (t + 1);
    base = 0.25 * kPi;
  }
  double r = base + AtanRational(t);
  if (ay > ax) r = 0.5 * kPi - r;
  if (x < 0) r = kPi - r;
  return std::copysign(r, y);
}

// FastAtan2 on both lanes by the same operations, so with the same results, the branches as
// selections; y and x must not both be zero in a lane.
inline Pair FastAtan2(Pair y, Pair x) {
  const Pair ax = Abs(x), ay = Abs(y);
  const Pair big = Max(ay, ax), small = Min(ay, ax);  // std::max(ax, ay), std::min(ax, ay)
  Pair t = small / big;
  const auto reduce = t > 0.66;
  t = Select(reduce, (t - 1) / (t + 1), t);
  Pair r = Select(reduce, Pair{} + 0.25 * kPi, Pair{}) + AtanRational(t);
  r = Select(ay > ax, 0.5 * kPi - r, r);
  r = Select(x < 0, kPi - r, r);
  return CopySign(r, y);
}

// acos by Cephes' rational approximation of asin (S. L. Moshier): acos(x) = pi/2 - asin(x) for
// |x| <= 1/2, else 2 asin(sqrt((1 - |x|) / 2)) (subtracted from pi for x < 0), so that asin is
// only needed on [0, 1/2], where a + a z P(z) / Q(z), z = a^2, is within 1.2e-18 relatively.
// Within a few ulp of std::acos and about half its cost; for x in [-1, 1].
// The rational part, asin(a) for a in [0, 1/2]; T is double or Pair.
template <typename T>
inline T AsinRational(T a) {
  constexpr double P0 = -8.198089802484824371615e0, P1 = 1.956261983317594739197e1,
                   P2 = -1.626247967210700244449e1, P3 = 5.444622390564711410273e0,
                   P4 = -6.019598008014123785661e-1, P5 = 4.253011369004428248960e-3;
  constexpr double Q0 = -4.918853881490881290097e1, Q1 = 1.395105614657485689735e2,
                   Q2 = -1.471791292232726029859e2, Q3 = 7.049610280856842141659e1,
                   Q4 = -1.474091372988853791896e1;
  const T z = a * a;
  const T p = ((((P5 * z + P4) * z + P3) * z + P2) * z + P1) * z + P0;
  const T q = ((((z + Q4) * z + Q3) * z + Q2) * z + Q1) * z + Q0;
  return a + a * (z * p / q);
}

constexpr double kPio4 = 0.25 * kPi, kMoreBits = 6.123233995736765886130e-17;  // pi/2 - 2 kPio4

inline double FastAcos(double x) {
  const double ax = std::abs(x);
  const bool outer = ax > 0.5;
  const double a = outer ? std::sqrt(0.5 - 0.5 * ax) : ax;  // in [0, 1/2]
  const double asin_a = AsinRational(a);
  if (outer) return x > 0 ? 2.0 * asin_a : kPi - 2.0 * asin_a;
  return ((kPio4 - std::copysign(asin_a, x)) + kMoreBits) + kPio4;
}

// FastAcos on both lanes by the same operations (the square root of 0.5 - 0.5 |x| >= 1/4 is
// harmless where it is not used).
inline Pair FastAcos(Pair x) {
  const Pair ax = Abs(x);
  const auto outer = ax > 0.5;
  const Pair asin_a = AsinRational(Select(outer, Sqrt(0.5 - 0.5 * ax), ax));
  return Select(outer, Select(x > 0, 2.0 * asin_a, kPi - 2.0 * asin_a),
                ((kPio4 - CopySign(asin_a, x)) + kMoreBits) + kPio4);
}

// Which of joint t's two angles (0 or 1, as GroupAt's wrapped[t][h]) variant v = 2 * twin + k
// of a group (0 shoulder, 1 wrist) takes: angle k, except that the elbow twin turns joint 3
// (shoulder, t = 2) or joint 5 (wrist, t = 0) by pi, which is the other angle.
constexpr int VariantAngle(int group, int v, int t) {
  const int k = v % 2;
  return (t == (group == 0 ? 2 : 0) && v >= 2) ? 1 - k : k;
}

inline double Clamp1(double x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }
inline Pair Clamp1(Pair x) { return Min(Pair{} + 1.0, Max(Pair{} - 1.0, x)); }

// True when some representative angle + 2 pi k lies in [lo, hi].
inline bool InLimits(double angle, double lo, double hi) {
  if (hi - lo >= kTwoPi) return true;
  double t = angle - lo;
  t -= kTwoPi * std::floor(t / kTwoPi);
  return t <= hi - lo;
}

// Roots in [-pi, pi) of a sin(psi) + b cos(psi) + c = 0 (at most two), appended to out.
inline int AddRoots(double a, double b, double c, double* out) {
  // The coefficients are entries of rotation matrices (at most a few in size): no overflow
  // guard is needed for the norm, and the fast inverse functions are accurate to an ulp or so.
  const double r = std::sqrt(a * a + b * b);
  if (r < 1e-15) return 0;
  const double x = -c / r;
  if (x > 1.0 + kRootSlack || x < -1.0 - kRootSlack) return 0;
  const double phi = FastAtan2(a, b);  // a sin + b cos = r cos(psi - phi)
  const double d = FastAcos(Clamp1(x));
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

// Slack on joint limits when wrapping an angle into them (WrapNear, WrapNearNarrow).
constexpr double kWrapSlack = 1e-9;

// WrapNear for limits spanning less than a full turn less the slack (the common case), with
// the slack bounds lo_s = lo - kWrapSlack and hi_s = hi + kWrapSlack given: at most one
// representative lies in the limits. Whole turns by steps, not by ceil: the angles are
// atan2/acos plus at most 2 pi, so the loops run once or twice, and this is the evaluation's
// hot spot.
inline bool WrapNearNarrow(double angle, double lo, double hi, double lo_s, double hi_s,
                           double* out) {
  double a = angle;
  while (a > hi_s) a -= kTwoPi;
  while (a < lo_s) a += kTwoPi;
  if (a > hi_s) return false;
  *out = a < lo ? lo : (a > hi ? hi : a);
  return true;
}

// Moves `angle` by multiples of 2 pi into [lo, hi], nearest to `near`; false when impossible.
inline bool WrapNear(double angle, double lo, double hi, double near, double* out) {
  if (hi - lo < kTwoPi - 2 * kWrapSlack) {
    return WrapNearNarrow(angle, lo, hi, lo - kWrapSlack, hi + kWrapSlack, out);  // `near` is moot
  }
  const double k_lo = std::ceil((lo - kWrapSlack - angle) / kTwoPi);
  const double k_hi = std::floor((hi + kWrapSlack - angle) / kTwoPi);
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
  // The entries (0, 2), (1, 2), (2, 0), (2, 1), (2, 2) that decide the angles, for
  // GroupPairAt: per entry, A, B and C with the shoulder's and the wrist's side by side.
  double pair[5][3][2];
};

// The angles of CostsAt's combinations, as GroupPairAt (paired) or GroupAt gave them.
struct AnalyticSrsIk::EvalAngles {
  bool paired = false;
  double w[3][2][2];  // [joint][angle][group]
  double q[2][4][3];  // [group][variant][joint]
  // The shoulder (group 0) or wrist (1) joint t of variant v = 2 * twin + k.
  double At(int group, int v, int t) const {
    if (!paired) return q[group][v][t];
    return w[t][VariantAngle(group, v, t)][group];
  }
};

std::optional<SrsGeometry> DetectSrsGeometry(const RobotModel& robot, Arm a, double tolerance) {
  if (robot.arm(a).dofs != 7) return std::nullopt;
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
  for (int i = 0; i < kArmDofs; ++i) {
    const double lower = chain.joints[i].lower, upper = chain.joints[i].upper;
    narrow_[i] = upper - lower < kTwoPi - 2 * kWrapSlack;
    lo_slack_[i] = lower - kWrapSlack;
    hi_slack_[i] = upper + kWrapSlack;
    cos_lo_[i] = std::cos(lo_[i]);
    sin_lo_[i] = std::sin(lo_[i]);
    cos_hi_[i] = std::cos(hi_[i]);
    sin_hi_[i] = std::sin(hi_[i]);
    if (hi_[i] - lo_[i] < kTwoPi) {
      const double m = 0.5 * (lo_[i] + hi_[i]);
      outer_[i] = {false, std::cos(m), std::sin(m), std::cos(0.5 * (hi_[i] - lo_[i]))};
    }
    // The angles a in [0, pi] with +a (k = 0) or -a (k = 1) within the limits: the overlaps
    // of [0, pi] with the limits shifted by whole turns.
    for (int k = 0; k < 2; ++k) {
      const double lo = k == 0 ? lo_[i] : -hi_[i], hi = k == 0 ? hi_[i] : -lo_[i];
      MiddleLimit& limit = middle_[i][k];
      if (hi - lo >= kTwoPi) continue;
      int pieces = 0;
      double l = 0, h = 0;
      for (int turn = -3; turn <= 3; ++turn) {
        const double a = std::max(0.0, lo + kTwoPi * turn), b = std::min(kPi, hi + kTwoPi * turn);
        if (a > b) continue;
        l = pieces == 0 ? a : std::min(l, a);
        h = pieces == 0 ? b : std::max(h, b);
        ++pieces;
      }
      if (pieces == 0) {
        limit.z_lo = 2.0;  // never
        limit.z_hi = -2.0;
      } else if (pieces == 1) {
        limit.z_lo = std::cos(h);
        limit.z_hi = std::cos(l);
      } else {
        limit.exact = false;
      }
    }
  }
  for (int t = 0; t < 3; ++t) {
    for (int lane = 0; lane < 2; ++lane) {
      const int i = 4 * lane + t;
      pair_[t].lower[lane] = chain.joints[i].lower;
      pair_[t].upper[lane] = chain.joints[i].upper;
      pair_[t].lo_slack[lane] = lo_slack_[i];
      pair_[t].hi_slack[lane] = hi_slack_[i];
      pair_[t].sign[lane] = g_.sign[i];
    }
  }
  // GroupPairAt's single wrapping step: see there.
  pair_narrow_ = true;
  for (int i : {0, 1, 2, 4, 5, 6}) {
    pair_narrow_ = pair_narrow_ && narrow_[i] && lo_slack_[i] < 0 && hi_slack_[i] > 0;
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

bool AnalyticSrsIk::MakeBranch(const Eigen::Matrix3d& R07, const Eigen::Vector3d& p_CW, int elbow,
                               Branch* b) const {
  const double d = p_CW.norm();
  if (d < 1e-12) return false;
  const double c4 = (d * d - g_.d_se * g_.d_se - g_.d_ew * g_.d_ew) / (2.0 * g_.d_se * g_.d_ew);
  const double cos4 = Clamp1(c4);
  const double q4 = elbow * std::acos(cos4);
  if (!InLimits(q4, lo_[3], hi_[3])) return false;
  b->elbow = elbow;
  b->q4 = q4;
  // Reference shoulder rotation R0 = Rz(q1) Ry(q2) (q3 = 0) taking the elbow-bent arm vector
  // v = (d_ew sin q4, 0, d_se + d_ew cos q4) to W. Any rotation doing so works
  // (docs/INTERPRETATIONS.md "Analytic IK", 2): psi then only shifts by a constant, so the vertical
  // shoulder-wrist line, where q1 = 0 is picked, needs no special case. Its sines and cosines
  // follow from W and v without trigonometry: q1 is W's azimuth, and q2 = theta - alpha with theta
  // W's polar angle and alpha v's (|v| = d up to rounding).
  const double sin4 = elbow * std::sqrt(std::max(0.0, 1.0 - cos4 * cos4));
  const double vx = g_.d_ew * sin4, vz = g_.d_se + g_.d_ew * cos4;
  const double v = std::sqrt(vx * vx + vz * vz);
  const double rho = std::sqrt(p_CW.x() * p_CW.x() + p_CW.y() * p_CW.y());
  const double cos1 = rho > 0 ? p_CW.x() / rho : 1.0, sin1 = rho > 0 ? p_CW.y() / rho : 0.0;
  const double cos_t = p_CW.z() / d, sin_t = rho / d, cos_a = vz / v, sin_a = vx / v;
  const double cos2 = cos_t * cos_a + sin_t * sin_a, sin2 = sin_t * cos_a - cos_t * sin_a;
  Eigen::Matrix3d R0;
  R0 << cos1 * cos2, -sin1, cos1 * sin2, sin1 * cos2, cos1, sin1 * sin2, -sin2, 0, cos2;
  const Eigen::Vector3d u = p_CW / d;
  const Eigen::Matrix3d ux = Skew(u);
  // Rot(u, psi) = u u^T + sin(psi) [u]x - cos(psi) [u]x^2.
  b->As = ux * R0;
  b->Bs = -ux * b->As;
  b->Cs = u * (u.transpose() * R0);
  Eigen::Matrix3d R4t;  // Ry(q4)^T
  R4t << cos4, 0, -sin4, 0, 1, 0, sin4, 0, cos4;
  b->Aw = R4t * b->As.transpose() * R07;
  b->Bw = R4t * b->Bs.transpose() * R07;
  b->Cw = R4t * b->Cs.transpose() * R07;
  constexpr int kRow[5] = {0, 1, 2, 2, 2}, kCol[5] = {2, 2, 0, 1, 2};
  for (int k = 0; k < 5; ++k) {
    const int r = kRow[k], c = kCol[k];
    const double entries[3][2] = {
        {b->As(r, c), b->Aw(r, c)}, {b->Bs(r, c), b->Bw(r, c)}, {b->Cs(r, c), b->Cw(r, c)}};
    std::memcpy(b->pair[k], entries, sizeof entries);
  }
  return true;
}

int AnalyticSrsIk::CriticalAngles(const Branch& b, double* out, int groups) const {
  int n = 0;
  const auto add_group = [&](const Eigen::Matrix3d& A, const Eigen::Matrix3d& B,
                             const Eigen::Matrix3d& C, int j1) {
    // j1, j1+1, j1+2: the z, y, z joints of the group (0 for the shoulder, 4 for the wrist).
    const int j2 = j1 + 1, j3 = j1 + 2;
    // Middle joint: acos(R22) crosses a limit where R22 = cos(limit); its singular points
    // (R22 = +-1, where the outer joints jump by pi, pitfall 1) are extrema of R22(psi).
    if (hi_[j2] - lo_[j2] < kTwoPi) {
      n += AddRoots(A(2, 2), B(2, 2), C(2, 2) - cos_lo_[j2], out + n);
      if (cos_hi_[j2] != cos_lo_[j2]) {
        n += AddRoots(A(2, 2), B(2, 2), C(2, 2) - cos_hi_[j2], out + n);
      }
    }
    if (std::hypot(A(2, 2), B(2, 2)) > 1e-15) {
      const double phi = std::atan2(A(2, 2), B(2, 2));
      out[n++] = Wrap(phi);
      out[n++] = Wrap(phi + kPi);
    }
    // Outer joints: atan2(y, x) = theta where sin(theta) x - cos(theta) y = 0 (linear in sin,
    // cos; the root set also holds theta + pi, which is harmless: one more interval split).
    for (int end = 0; end < 2; ++end) {
      if (hi_[j1] - lo_[j1] >= kTwoPi) break;
      const double s = end == 0 ? sin_lo_[j1] : sin_hi_[j1],
                   c = end == 0 ? cos_lo_[j1] : cos_hi_[j1];
      n += AddRoots(s * A(0, 2) - c * A(1, 2), s * B(0, 2) - c * B(1, 2), s * C(0, 2) - c * C(1, 2),
                    out + n);
    }
    for (int end = 0; end < 2; ++end) {
      if (hi_[j3] - lo_[j3] >= kTwoPi) break;
      const double s = end == 0 ? sin_lo_[j3] : sin_hi_[j3],
                   c = end == 0 ? cos_lo_[j3] : cos_hi_[j3];
      n += AddRoots(-s * A(2, 0) - c * A(2, 1), -s * B(2, 0) - c * B(2, 1),
                    -s * C(2, 0) - c * C(2, 1), out + n);
    }
  };
  if (groups & 1) add_group(b.As, b.Bs, b.Cs, 0);
  if (groups & 2) add_group(b.Aw, b.Bw, b.Cw, 4);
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

namespace {

// Outer joints (a1, a3) of a z-y-z group at its singular point, where only a1 + a3 (middle
// joint 0) or a1 - a3 (middle joint pi) is defined: the pair within the limits nearest to
// (near1, near3). False when no pair is within the limits.
bool SingularOuter(double theta, bool sum, double lo1, double hi1, double lo3, double hi3,
                   double near1, double near3, double* a1, double* a3) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = -3; k <= 3; ++k) {
    const double c = theta + kTwoPi * k;
    // sum: a3 = c - a1 in [lo3, hi3]; difference: a3 = a1 - c in [lo3, hi3].
    const double l = std::max(lo1, sum ? c - hi3 : c + lo3);
    const double h = std::min(hi1, sum ? c - lo3 : c + hi3);
    if (l > h) continue;
    const double x = std::clamp(sum ? 0.5 * (near1 + c - near3) : 0.5 * (near1 + near3 + c), l, h);
    const double y = sum ? c - x : x - c;
    const double cost = (x - near1) * (x - near1) + (y - near3) * (y - near3);
    if (cost < best) {
      best = cost;
      *a1 = x;
      *a3 = y;
    }
  }
  return best < std::numeric_limits<double>::infinity();
}

// Joint angles (a1, a2, a3) of the z-y-z rotation R for branch sign s (a2 = s acos(R22)),
// within the canonical limits lo/hi (3 entries each, periodic); false when outside.
inline bool GroupAngles(const Eigen::Matrix3d& R, double s, const double* lo, const double* hi,
                        double near1, double near3, double* a) {
  a[1] = s * std::acos(Clamp1(R(2, 2)));
  if (!InLimits(a[1], lo[1], hi[1])) return false;
  // Below this, atan2 of the outer joints is dominated by rounding: treat as singular.
  constexpr double kSingular2 = 1e-14;
  if (R(0, 2) * R(0, 2) + R(1, 2) * R(1, 2) < kSingular2) {
    const bool sum = R(2, 2) > 0;
    const double theta = sum ? std::atan2(R(1, 0), R(0, 0)) : std::atan2(-R(1, 0), -R(0, 0));
    return SingularOuter(theta, sum, lo[0], hi[0], lo[2], hi[2], near1, near3, &a[0], &a[2]);
  }
  a[0] = std::atan2(s * R(1, 2), s * R(0, 2));
  a[2] = std::atan2(s * R(2, 1), -s * R(2, 0));
  return InLimits(a[0], lo[0], hi[0]) && InLimits(a[2], lo[2], hi[2]);
}

}  // namespace

int AnalyticSrsIk::GroupBits(const Eigen::Matrix3d& R, int j1) const {
  // Bits (plus, minus) of one z-y-z group; the - branch is (a1 + pi, -a2, a3 + pi), i.e. the
  // outer joints' vectors negated (the singular case needs the full treatment).
  const double x1 = R(0, 2), y1 = R(1, 2);
  const double r1 = x1 * x1 + y1 * y1;
  if (r1 < 1e-14) {
    double a[3];
    return (GroupAngles(R, 1.0, &lo_[j1], &hi_[j1], 0, 0, a) ? 1 : 0) |
           (GroupAngles(R, -1.0, &lo_[j1], &hi_[j1], 0, 0, a) ? 2 : 0);
  }
  const int j2 = j1 + 1, j3 = j1 + 2;
  const double z = R(2, 2);
  const auto middle_ok = [&](int k) {
    const MiddleLimit& m = middle_[j2][k];
    if (m.exact) return z >= m.z_lo && z <= m.z_hi;
    const double a2 = std::acos(Clamp1(z));
    return InLimits(k == 0 ? a2 : -a2, lo_[j2], hi_[j2]);
  };
  const bool p2 = middle_ok(0), m2 = middle_ok(1);
  if (!p2 && !m2) return 0;
  // atan2(y, x) is within [lo, hi] iff cos(angle - middle) >= cos(half width).
  const double x3 = -R(2, 0), y3 = R(2, 1);
  const double r3 = std::sqrt(x3 * x3 + y3 * y3);
  const double d1 = x1 * outer_[j1].cm + y1 * outer_[j1].sm, e1 = outer_[j1].ch * std::sqrt(r1);
  const double d3 = x3 * outer_[j3].cm + y3 * outer_[j3].sm, e3 = outer_[j3].ch * r3;
  int bits = 0;
  if (p2 && (outer_[j1].all || d1 >= e1) && (outer_[j3].all || d3 >= e3)) bits |= 1;
  if (m2 && (outer_[j1].all || -d1 >= e1) && (outer_[j3].all || -d3 >= e3)) bits |= 2;
  return bits;
}

int AnalyticSrsIk::Feasibility(const Branch& b, double psi) const {
  const double s = std::sin(psi), c = std::cos(psi);
  const int shoulder = GroupBits(b.As * s + b.Bs * c + b.Cs, 0);
  if (shoulder == 0) return 0;
  return shoulder | (GroupBits(b.Aw * s + b.Bw * c + b.Cw, 4) << 2);
}

namespace {

// Feasible arcs of one group as segments of [-pi, pi), sorted, from its sorted critical
// angles and a feasibility test at each arc's midpoint (wrapped arcs are split in two).
template <typename Test>
int FeasibleSegments(const double* crit, int n, Test&& feasible, double (*seg)[2]) {
  if (n == 0) {
    if (!feasible(0.0)) return 0;
    seg[0][0] = -kPi;
    seg[0][1] = kPi;
    return 1;
  }
  int m = 0;
  for (int i = 0; i + 1 < n; ++i) {
    if (crit[i + 1] > crit[i] && feasible(0.5 * (crit[i] + crit[i + 1]))) {
      if (m > 0 && seg[m - 1][1] == crit[i]) {
        seg[m - 1][1] = crit[i + 1];
      } else {
        seg[m][0] = crit[i];
        seg[m][1] = crit[i + 1];
        ++m;
      }
    }
  }
  // The wrapping arc [crit[n-1], crit[0] + 2 pi].
  const double lo = crit[n - 1], hi = crit[0] + kTwoPi;
  if (hi > lo && feasible(Wrap(0.5 * (lo + hi)))) {
    // Its two pieces: [lo, pi) at the end and [-pi, crit[0]) at the start.
    if (m > 0 && seg[m - 1][1] == lo) {
      seg[m - 1][1] = kPi;
    } else {
      seg[m][0] = lo;
      seg[m][1] = kPi;
      ++m;
    }
    if (crit[0] > -kPi) {
      for (int k = m; k > 0; --k) {
        seg[k][0] = seg[k - 1][0];
        seg[k][1] = seg[k - 1][1];
      }
      seg[0][0] = -kPi;
      seg[0][1] = crit[0];
      ++m;
    }
  }
  return m;
}

// True when the arc [lo, hi] (lo in [-pi, pi), hi < lo + 2 pi) overlaps one of the segments
// on an interval of positive length.
bool Overlaps(double lo, double hi, const double (*seg)[2], int n) {
  for (int k = 0; k < n; ++k) {
    if (std::min(hi, seg[k][1]) > std::max(lo, seg[k][0])) return true;
    if (hi > kPi && std::min(hi - kTwoPi, seg[k][1]) > std::max(-kPi, seg[k][0])) return true;
  }
  return false;
}

}  // namespace

bool AnalyticSrsIk::HasSolution(const Eigen::Isometry3d& X_WT) const {
  Eigen::Matrix3d R07;
  Eigen::Vector3d p_CW;
  if (!WristTarget(X_WT, &R07, &p_CW)) return false;
  Branch b;
  double crit[16];
  double shoulder[18][2];
  // Per psi the shoulder and wrist branches are independent (pitfall 4): the feasible set is
  // (shoulder arcs) ∩ (wrist arcs), each from its own critical angles.
  for (int elbow : {1, -1}) {
    if (!MakeBranch(R07, p_CW, elbow, &b)) continue;
    int n = CriticalAngles(b, crit, 1);
    const int ns = FeasibleSegments(
        crit, n,
        [&](double psi) {
          return GroupBits(b.As * std::sin(psi) + b.Bs * std::cos(psi) + b.Cs, 0) != 0;
        },
        shoulder);
    if (ns > 0) {
      // Wrist arcs one by one, stopping at the first that meets a shoulder arc.
      n = CriticalAngles(b, crit, 2);
      const auto wrist_ok = [&](double psi) {
        return GroupBits(b.Aw * std::sin(psi) + b.Bw * std::cos(psi) + b.Cw, 4) != 0;
      };
      if (n == 0) {
        if (wrist_ok(0.0)) return true;
      } else {
        for (int i = 0; i < n; ++i) {
          const double lo = crit[i], hi = i + 1 < n ? crit[i + 1] : crit[0] + kTwoPi;
          if (hi > lo && Overlaps(lo, hi, shoulder, ns) && wrist_ok(Wrap(0.5 * (lo + hi)))) {
            return true;
          }
        }
      }
    }
    if (b.q4 == 0.0) break;  // both elbow signs are the same configuration
  }
  return false;
}

// Inlined into its two callers, so that the group (a constant there) selects the matrices and
// joints at compile time.
[[gnu::always_inline]] inline int AnalyticSrsIk::GroupAt(const Branch& b, int grp, double s,
                                                         double c, const JointVector& q_near,
                                                         double (*q)[3], double* cost,
                                                         double* slope, int only) const {
  const ArmChain& chain = robot_.arm(arm_);
  const int j1 = grp == 0 ? 0 : 4;
  const Eigen::Matrix3d& A = grp == 0 ? b.As : b.Aw;
  const Eigen::Matrix3d& B = grp == 0 ? b.Bs : b.Bw;
  const Eigen::Matrix3d& C = grp == 0 ? b.Cs : b.Cw;
  // Only five entries of R(psi) = A sin + B cos + C decide the angles (two more in the
  // singular case, where the whole matrix is formed).
  const auto at = [&](int r, int k) { return A(r, k) * s + B(r, k) * c + C(r, k); };
  const double r02 = at(0, 2), r12 = at(1, 2), r20 = at(2, 0), r21 = at(2, 1), r22 = at(2, 2);
  const double sin2 = r02 * r02 + r12 * r12;
  if (sin2 < 1e-14) {  // singular: atan2 of the outer joints is dominated by rounding
    int valid = 0;
    for (int v = 0; v < 4; ++v) {  // the outer joints are not functions of psi: no derivative
      if (only >= 0 && v != only) continue;
      Eigen::Matrix3d R = A * s + B * c + C;
      if (v >= 2) {  // the elbow twin: R Rz(pi) for the shoulder, Rz(pi) R for the wrist
        if (grp == 0) {
          R.leftCols<2>() *= -1.0;
        } else {
          R.topRows<2>() *= -1.0;
        }
      }
      double a[3];
      if (!GroupAngles(R, v % 2 == 0 ? 1.0 : -1.0, &lo_[j1], &hi_[j1], g_.sign[j1] * q_near[j1],
                       g_.sign[j1 + 2] * q_near[j1 + 2], a)) {
        continue;
      }
      bool ok = true;
      for (int t = 0; t < 3 && ok; ++t) {
        const int i = j1 + t;
        ok = WrapNear(g_.sign[i] * a[t], chain.joints[i].lower, chain.joints[i].upper, q_near[i],
                      &q[v][t]);
      }
      if (!ok) continue;
      valid |= 1 << v;
      if (cost != nullptr) {
        cost[v] = slope[v] = 0.0;
        for (int t = 0; t < 3; ++t) {
          const double e = q[v][t] - q_near[j1 + t];
          cost[v] += e * e;
        }
      }
    }
    return valid;
  }
  // One set of atan2/acos serves every variant.
  const double plus[3] = {FastAtan2(r12, r02), FastAcos(Clamp1(r22)), FastAtan2(r21, -r20)};
  double rate[3] = {0, 0, 0};  // d/dpsi of the + angles, with R' = A cos - B sin
  if (cost != nullptr) {
    const auto diff = [&](int r, int k) { return A(r, k) * c - B(r, k) * s; };
    rate[0] = (r02 * diff(1, 2) - r12 * diff(0, 2)) / sin2;
    rate[1] = -diff(2, 2) / std::sqrt(sin2);
    rate[2] = (r21 * diff(2, 0) - r20 * diff(2, 1)) / (r20 * r20 + r21 * r21);
  }
  // Each joint takes one of two angles modulo 2 pi in the variants: the outer ones a or
  // a + pi, the middle one +-a2. The - sign is (a1 + pi, -a2, a3 + pi); the elbow twin turns
  // joint 3 (shoulder) or joint 5 (wrist) by pi. wrapped[t][h], ok[t][h]: joint t's angle h;
  // e2[t][h], de2[t][h]: its squared distance to q_near and the derivative by psi.
  // With `only`, just the angles of that variant. The loops are unrolled (GCC does not by
  // itself at -O3): with the indices constant the arrays stay in registers, about 6% of a call.
  // (Zeroed for the compiler, which cannot see that `only` reads only what it wrote.)
  double wrapped[3][2] = {}, e2[3][2] = {}, de2[3][2] = {};
  bool ok[3][2] = {};
#pragma GCC unroll 3
  for (int t = 0; t < 3; ++t) {
    const int i = j1 + t;
    const double rate2 = 2.0 * g_.sign[i] * rate[t];
    const int h_only = only < 0 ? -1 : VariantAngle(grp, only, t);
#pragma GCC unroll 2
    for (int h = 0; h < 2; ++h) {
      if (h_only >= 0 && h != h_only) continue;
      // 2 e sign rate, rounded once as before (the factors 2 and sign are exact).
      const double a = t == 1 ? (h == 0 ? plus[1] : -plus[1]) : plus[t] + h * kPi;
      ok[t][h] = narrow_[i]
                     ? WrapNearNarrow(g_.sign[i] * a, chain.joints[i].lower, chain.joints[i].upper,
                                      lo_slack_[i], hi_slack_[i], &wrapped[t][h])
                     : WrapNear(g_.sign[i] * a, chain.joints[i].lower, chain.joints[i].upper,
                                q_near[i], &wrapped[t][h]);
      const double e = wrapped[t][h] - q_near[i];
      e2[t][h] = e * e;
      de2[t][h] = e * (t == 1 && h == 1 ? -rate2 : rate2);
    }
  }
  int valid = 0;
#pragma GCC unroll 4
  for (int v = 0; v < 4; ++v) {
    if (only >= 0 && v != only) continue;
    bool within = true;
    double sum = 0, sum_slope = 0;
    for (int t = 0; t < 3; ++t) {
      const int h = VariantAngle(grp, v, t);
      within = within && ok[t][h];
      q[v][t] = wrapped[t][h];
      sum += e2[t][h];
      sum_slope += de2[t][h];
    }
    if (!within) continue;
    valid |= 1 << v;
    if (cost != nullptr) {
      cost[v] = sum;
      slope[v] = sum_slope;
    }
  }
  return valid;
}

bool AnalyticSrsIk::GroupPairAt(const Branch& b, double s, double c, const JointVector& q_near,
                                double (*w)[2][2], double (*cost)[4], double (*slope)[4],
                                int* valid, int only_s, int only_w) const {
  if (!pair_narrow_) return false;
  constexpr Pair kTurn = {kTwoPi, kTwoPi};
  // GroupAt's non-singular case, operation for operation (the same results), without its
  // branches: the entries of R(psi) = A sin + B cos + C and of R' = A cos - B sin.
  Pair r[5], d[5];
#pragma GCC unroll 5
  for (int k = 0; k < 5; ++k) {
    const Pair A = Load(b.pair[k][0]), B = Load(b.pair[k][1]), C = Load(b.pair[k][2]);
    r[k] = A * s + B * c + C;
    d[k] = A * c - B * s;
  }
  const Pair sin2 = r[0] * r[0] + r[1] * r[1], sin2_3 = r[2] * r[2] + r[3] * r[3];
  // GroupAt's singular case, and atan2(0, 0) (never seen), are GroupAt's.
  if (Bits(sin2 < 1e-14) != 0 || Bits(sin2_3 > 0) != 3) return false;
  const Pair plus[3] = {FastAtan2(r[1], r[0]), FastAcos(Clamp1(r[4])), FastAtan2(r[3], -r[2])};
  const Pair rate[3] = {(r[0] * d[1] - r[1] * d[0]) / sin2, -d[4] / Sqrt(sin2),
                        (r[3] * d[2] - r[2] * d[3]) / sin2_3};
  // WrapNearNarrow of joint t's angles, without a branch: the angles are atan2 or acos, plus
  // at most pi, times the sign, so within [-2 pi, 2 pi], and the slack limits contain 0
  // (pair_narrow_), so each of its loops runs at most once. The step subtracts 2 pi or -2 pi
  // where the mask is set and 0 (exactly a) elsewhere. `within`: the lane bits of the angles
  // within the limits.
  const auto wrap = [&](int t, Pair a, int* within) {
    const PairLimits& l = pair_[t];
    const Pair lo_s = Load(l.lo_slack), hi_s = Load(l.hi_slack);
    a -= (Pair)((a > hi_s) & (PairMask)kTurn);
    a -= (Pair)((a < lo_s) & (PairMask)-kTurn);
    *within = 3 & ~Bits(a > hi_s);
    return Max(Load(l.lower), Min(Load(l.upper), a));
  };
  if (only_s >= 0) {
    // The refinement's one combination: variant only_s of the shoulder and only_w of the
    // wrist, with joint t's angle h per lane as `pick` below has it, the rest as there.
    const int v[2] = {only_s, only_w};
    int bits = 3;
    Pair sum = {}, sum_slope = {};
#pragma GCC unroll 3
    for (int t = 0; t < 3; ++t) {
      const int h[2] = {VariantAngle(0, v[0], t), VariantAngle(1, v[1], t)};
      const Pair sign = Load(pair_[t].sign);
      const Pair flip = {h[0] == 0 ? 1.0 : -1.0, h[1] == 0 ? 1.0 : -1.0};  // exact negations
      int within = 0;
      const Pair wrapped = wrap(
          t, sign * (t == 1 ? plus[1] * flip : plus[t] + Pair{h[0] * kPi, h[1] * kPi}), &within);
      bits &= within;
      w[t][h[0]][0] = wrapped[0];
      w[t][h[1]][1] = wrapped[1];
      const Pair e = wrapped - Pair{q_near[t], q_near[4 + t]};
      const Pair rate2 = 2.0 * sign * rate[t];
      sum += e * e;
      sum_slope += e * (t == 1 ? rate2 * flip : rate2);
    }
    valid[0] = (bits & 1) << v[0];
    valid[1] = ((bits >> 1) & 1) << v[1];
    for (int lane = 0; lane < 2; ++lane) {
      cost[lane][v[lane]] = sum[lane];
      slope[lane][v[lane]] = sum_slope[lane];
    }
    return true;
  }
  Pair e2[3][2], de2[3][2];
  int ok[3][2];  // lane bits
#pragma GCC unroll 3
  for (int t = 0; t < 3; ++t) {
    const Pair sign = Load(pair_[t].sign);
    const Pair near = {q_near[t], q_near[4 + t]};
    const Pair rate2 = 2.0 * sign * rate[t];
#pragma GCC unroll 2
    for (int h = 0; h < 2; ++h) {
      const Pair wrapped =
          wrap(t, sign * (t == 1 ? (h == 0 ? plus[1] : -plus[1]) : plus[t] + h * kPi), &ok[t][h]);
      std::memcpy(w[t][h], &wrapped, sizeof w[t][h]);
      const Pair e = wrapped - near;
      e2[t][h] = e * e;
      de2[t][h] = e * (t == 1 && h == 1 ? -rate2 : rate2);
    }
  }
  valid[0] = valid[1] = 0;
#pragma GCC unroll 4
  for (int v = 0; v < 4; ++v) {
    const int k = v % 2;
    // Joint t's angle VariantAngle(group, v, t) in both lanes at once: the elbow twin (v >= 2)
    // takes the other angle of joint 3 (shoulder, t = 2) and of joint 5 (wrist, t = 0).
    const auto pick = [&](const auto& x, int t) {
      if (v < 2 || t == 1) return x[t][k];
      return t == 0 ? Mix(x[0][k], x[0][1 - k]) : Mix(x[2][1 - k], x[2][k]);
    };
    const int bits = pick(ok, 0) & pick(ok, 1) & pick(ok, 2);
    valid[0] |= (bits & 1) << v;
    valid[1] |= (bits >> 1) << v;
    const Pair sum = pick(e2, 0) + pick(e2, 1) + pick(e2, 2);
    Pair sum_slope = {};  // from zero as GroupAt (the sign of a zero slope)
    sum_slope += pick(de2, 0);
    sum_slope += pick(de2, 1);
    sum_slope += pick(de2, 2);
    for (int lane = 0; lane < 2; ++lane) {
      cost[lane][v] = sum[lane];
      slope[lane][v] = sum_slope[lane];
    }
  }
  return true;
}

int AnalyticSrsIk::SolutionsAt(const Branch& b, double psi, const JointVector& q_near,
                               std::array<JointVector, 8>* q) const {
  const double s = std::sin(psi), c = std::cos(psi);
  const ArmChain& chain = robot_.arm(arm_);
  double q4[2];
  bool q4_ok[2];
  for (int e = 0; e < 2; ++e) {
    q4_ok[e] = WrapNear(g_.sign[3] * (e == 0 ? b.q4 : -b.q4), chain.joints[3].lower,
                        chain.joints[3].upper, q_near[3], &q4[e]);
  }
  double qs[2][4][3];  // [group][variant][joint]
  int valid[2];
  for (int grp = 0; grp < 2; ++grp) {
    valid[grp] = GroupAt(b, grp, s, c, q_near, qs[grp], nullptr, nullptr);
    if (valid[grp] == 0) return 0;
  }
  int mask = 0;
  for (int combo = 0; combo < 8; ++combo) {
    const int e = combo / 4, si = 2 * e + (combo / 2) % 2, wi = 2 * e + combo % 2;
    if (!q4_ok[e] || !(valid[0] & (1 << si)) || !(valid[1] & (1 << wi))) continue;
    JointVector& v = (*q)[combo];
    for (int t = 0; t < 3; ++t) {
      v[t] = qs[0][si][t];
      v[4 + t] = qs[1][wi][t];
    }
    v[3] = q4[e];
    mask |= 1 << combo;
  }
  return mask;
}

// Inlined into its two callers in SolveClosest: the grid's (all combinations) and the
// refinement's (one).
[[gnu::always_inline]] inline int AnalyticSrsIk::CostsAt(const Branch& b, double s, double c,
                                                         const JointVector& q_near, double* cost,
                                                         double* slope, EvalAngles* angles,
                                                         int only) const {
  // Per group and variant: the cost of its three joints and its slope; the combinations add
  // up.
  double gc[2][4], gs[2][4];
  int valid[2];
  // With `only`, the one combination's variants (as below).
  const int only_s = only < 0 ? -1 : 2 * (only / 4) + (only / 2) % 2,
            only_w = only < 0 ? -1 : 2 * (only / 4) + only % 2;
  angles->paired = GroupPairAt(b, s, c, q_near, angles->w, gc, gs, valid, only_s, only_w);
  if (angles->paired) {
    if (valid[0] == 0 || valid[1] == 0) return 0;
  } else {
    valid[0] = GroupAt(b, 0, s, c, q_near, angles->q[0], gc[0], gs[0], only_s);
    if (valid[0] == 0) return 0;
    valid[1] = GroupAt(b, 1, s, c, q_near, angles->q[1], gc[1], gs[1], only_w);
    if (valid[1] == 0) return 0;
  }
  int mask = 0;
  for (int combo = 0; combo < 8; ++combo) {
    if (only >= 0 && combo != only) continue;
    const int e = combo / 4, si = 2 * e + (combo / 2) % 2, wi = 2 * e + combo % 2;
    if (!(valid[0] & (1 << si)) || !(valid[1] & (1 << wi))) continue;
    cost[combo] = gc[0][si] + gc[1][wi];
    slope[combo] = gs[0][si] + gs[1][wi];
    mask |= 1 << combo;
  }
  return mask;
}

namespace {

// One evaluation of the cost J(psi) = |q(psi) - q_near|^2 of one (branch, combination), with
// its slope J'(psi); infeasible arm angles have no cost.
struct CostPoint {
  double psi;
  bool feasible;
  double cost;  // infinite where infeasible
  double slope;
};

// The cubic Hermite interpolant of the cost between two feasible points a and b, in
// t = (psi - a.psi) / (b.psi - a.psi): p(t) = J(a) + m0 t + c2 t^2 + c3 t^3. It estimates the
// depth of a basin between grid samples (to rank the basins) and steps the refinement.
struct Hermite {
  double j0, m0, c2, c3;
  Hermite(const CostPoint& a, const CostPoint& b) {
    const double h = b.psi - a.psi, m1 = h * b.slope, d = b.cost - a.cost;
    j0 = a.cost;
    m0 = h * a.slope;
    c2 = 3.0 * d - 2.0 * m0 - m1;
    c3 = m0 + m1 - 2.0 * d;
  }
  double operator()(double t) const { return j0 + t * (m0 + t * (c2 + t * c3)); }
  // The local minimum of p in (0, 1), if any: the root of p' = m0 + 2 c2 t + 3 c3 t^2 where
  // p'' = 2 sqrt(c2^2 - 3 c3 m0) > 0, in the form that is stable for small c3.
  bool Minimum(double* t) const {
    const double disc = c2 * c2 - 3.0 * c3 * m0;
    if (disc < 0) return false;
    const double den = c2 + std::sqrt(disc);
    if (den > 0) {
      *t = -m0 / den;
    } else if (c3 != 0) {
      *t = (std::sqrt(disc) - c2) / (3.0 * c3);
    } else {
      return false;
    }
    return *t > 0 && *t < 1;
  }
};

}  // namespace

std::optional<JointVector> AnalyticSrsIk::SolveClosest(const Eigen::Isometry3d& X_WT,
                                                       const JointVector& q_near) const {
  // One arm-angle family serves both elbow signs: in canonical angles (q1, q2, q3 + pi, -q4,
  // q5 - pi, q6, q7) reaches the same pose as q (Rz(pi) Ry(-q4) Rz(-pi) = Ry(q4)), so every
  // evaluation gives the eight (elbow, shoulder, wrist) combinations from one set of
  // atan2/acos. The cost is smooth in psi on each feasible arc (away from the singular points
  // of a middle joint), and CostsAt gives its exact slope. A 10-point grid started at the psi
  // whose shoulder rotation is nearest q_near's finds the basins: a slope sign change between
  // neighbours (ranked by the depth of their cubic Hermite interpolant) or a descent into an
  // infeasible neighbour (a minimum on a limit). The most promising basins are solved by
  // safeguarded cubic interpolation on the bracket, dropped as soon as Newton's estimate
  // shows they cannot beat the best cost; a minimum on a limit is placed on the exact limit
  // crossing (a root of the interval analysis). Near a singular point of a middle joint the
  // grid is too coarse: extra samples at the scale of the singularity find the basins there.
  Eigen::Matrix3d R07;
  Eigen::Vector3d p_CW;
  if (!WristTarget(X_WT, &R07, &p_CW)) return std::nullopt;
  Branch b;
  if (!MakeBranch(R07, p_CW, 1, &b) && !MakeBranch(R07, p_CW, -1, &b)) return std::nullopt;
  const ArmChain& chain = robot_.arm(arm_);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The elbow angle and term of the branch (0) and of its twins (1): q4 does not depend on
  // psi.
  double elbow_q4[2] = {0, 0}, elbow_cost[2] = {kInf, kInf};
  for (int e = 0; e < 2; ++e) {
    if (e == 1 && b.q4 == 0.0) break;  // the twins are the branch itself at psi + pi
    if (WrapNear(g_.sign[3] * (e == 0 ? b.q4 : -b.q4), chain.joints[3].lower, chain.joints[3].upper,
                 q_near[3], &elbow_q4[e])) {
      elbow_cost[e] = (elbow_q4[e] - q_near[3]) * (elbow_q4[e] - q_near[3]);
    }
  }
  const Eigen::Matrix3d R03_near =
      Rz(g_.sign[0] * q_near[0]) * Ry(g_.sign[1] * q_near[1]) * Rz(g_.sign[2] * q_near[2]);

  double best_cost = kInf;
  JointVector best_q = q_near;
  double cost[8], slope[8];
  EvalAngles angles;
  // Keeps a combination of the last CostsAt (angles) with the cost `total` when it is the best.
  const auto keep = [&](int combo, double total) {
    if (!(total < best_cost)) return;
    best_cost = total;
    const int e = combo / 4, si = 2 * e + (combo / 2) % 2, wi = 2 * e + combo % 2;  // as CostsAt
    for (int t = 0; t < 3; ++t) {
      best_q[t] = angles.At(0, si, t);
      best_q[4 + t] = angles.At(1, wi, t);
    }
    best_q[3] = elbow_q4[e];
  };
  // The combinations whose elbow angle is within its limits.
  const int elbow_ok = (elbow_cost[0] < kInf ? 0x0f : 0) | (elbow_cost[1] < kInf ? 0xf0 : 0);
  // The cost point of a combination from the last CostsAt (mask, angles), keeping the best.
  const auto point = [&](int mask, int combo, double psi) {
    if (!(mask & elbow_ok & (1 << combo))) return CostPoint{psi, false, kInf, 0.0};
    const CostPoint p{psi, true, cost[combo] + elbow_cost[combo / 4], slope[combo]};
    keep(combo, p.cost);
    return p;
  };
  const auto eval = [&](int combo, double psi) {
    return point(CostsAt(b, std::sin(psi), std::cos(psi), q_near, cost, slope, &angles, combo),
                 combo, psi);
  };
  // The sorted critical angles (limit crossings; those of the twins are among them, as the
  // roots of an outer joint's limit come with the opposite angle), computed when first needed.
  double crit[32];
  int n_crit = -1;
  // True when the combination is within the limits at psi, by the exact test; the twins'
  // group rotations are R03 Rz(pi) and Rz(pi) R47.
  const auto within_limits = [&](int combo, double psi) {
    const double s = std::sin(psi), c = std::cos(psi);
    Eigen::Matrix3d Rs = b.As * s + b.Bs * c + b.Cs, Rw = b.Aw * s + b.Bw * c + b.Cw;
    if (combo >= 4) {
      Rs.leftCols<2>() *= -1.0;
      Rw.topRows<2>() *= -1.0;
    }
    return (GroupBits(Rs, 0) & (1 << ((combo / 2) % 2))) != 0 &&
           (GroupBits(Rw, 4) & (1 << (combo % 2))) != 0;
  };
  // The arm angle where a combination, feasible at `from`, first leaves its limits on the way
  // to `to`: the nearest critical angle beyond which the exact test fails.
  // Entry j of crit + 2 pi k, k = -1..2, in increasing order (crit spans less than a turn),
  // for the nearest one beyond a point; formed where the binary search looks.
  const auto shifted = [&](int j) { return crit[j % n_crit] + kTwoPi * (j / n_crit - 1); };
  // The first entry above `at` (strictly), or not below it (std::upper_bound, lower_bound).
  const auto first_beyond = [&](double at, bool strictly) {
    int lo = 0, hi = 4 * n_crit;
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      const double v = shifted(mid);
      if (strictly ? v > at : !(v < at)) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    return lo;
  };
  const auto limit_crossing = [&](int combo, double from, double to, double* out) {
    if (n_crit < 0) n_crit = CriticalAngles(b, crit);
    const double dir = to > from ? 1.0 : -1.0;
    double at = from;
    for (;;) {
      // The nearest shifted angle strictly beyond `at` and before `to`, else `to`.
      double next = to;
      if (dir > 0) {
        const int j = first_beyond(at, true);
        if (j < 4 * n_crit && shifted(j) < to) next = shifted(j);
      } else {
        const int j = first_beyond(at, false);
        if (j > 0 && shifted(j - 1) > to) next = shifted(j - 1);
      }
      if (next == to) return false;
      if (!within_limits(combo, next + 1e-9 * dir)) {
        *out = next;
        return true;
      }
      at = next;
    }
  };
  // Refines a basin of one combination between lo and hi (lo.psi < hi.psi).
  constexpr double kDecreaseMargin = 3.0;
  const auto refine = [&](int combo, CostPoint lo, CostPoint hi) {
    if (!lo.feasible || !hi.feasible) {
      // Descending into a limit: the cost on the limit, or an interior minimum before it.
      const bool up = lo.feasible;  // the feasible end descends towards the other
      double r = 0;
      if (!limit_crossing(combo, up ? lo.psi : hi.psi, up ? hi.psi : lo.psi, &r)) return;
      CostPoint m = eval(combo, r);
      if (!m.feasible) m = eval(combo, r + (up ? -1e-7 : 1e-7));  // rounding of the root
      if (!m.feasible || (up ? m.slope <= 0 : m.slope >= 0)) return;
      (up ? hi : lo) = m;  // the slope turned before the limit
    }
    // Interior: slope(lo) < 0 < slope(hi). Each step goes to the minimum of the cubic
    // interpolant (order about 2; bisection when it falls outside), until Newton's estimate
    // of the remaining decrease, slope^2 / (2 curvature), is negligible, or shows that the
    // basin cannot beat the best cost found (by a margin for the estimate's error).
    for (int it = 0; it < 12; ++it) {
      const double h = hi.psi - lo.psi;
      if (!(h > 1e-12)) return;
      double t = 0.5;
      if (!Hermite(lo, hi).Minimum(&t)) t = 0.5;
      const CostPoint m = eval(combo, lo.psi + t * h);
      if (!m.feasible || m.slope == 0.0) return;  // a gap in the arc, or the minimum
      (m.slope < 0 ? lo : hi) = m;
      const double curvature = (hi.slope - lo.slope) / (hi.psi - lo.psi);
      const double decrease = m.slope * m.slope / (2.0 * curvature);
      if (decrease < 1e-16 + 1e-10 * m.cost) return;
      if (m.cost - kDecreaseMargin * decrease > best_cost) return;
    }
  };
  // The most promising basins between neighbouring samples: a slope sign change (an interior
  // minimum, ranked by the interpolant's depth), or a descent into an infeasible neighbour (a
  // minimum on a limit). Basins between samples whose slopes have one sign, which the
  // interpolant could find, made no measurable difference on this grid.
  struct Candidate {
    double estimate;
    int combo;
    CostPoint lo, hi;
  };
  constexpr int kCandidates = 4;
  std::array<Candidate, kCandidates> candidates;
  int n_candidates = 0;
  const auto add = [&](const Candidate& c) {
    if (n_candidates == kCandidates && !(c.estimate < candidates.back().estimate)) return;
    int i = std::min(n_candidates, kCandidates - 1);
    for (; i > 0 && c.estimate < candidates[i - 1].estimate; --i) {
      candidates[i] = candidates[i - 1];
    }
    candidates[i] = c;
    n_candidates = std::min(n_candidates + 1, kCandidates);
  };
  // Evaluates the arm angles psi[0..n) (increasing; with `circular`, psi[n-1] neighbours
  // psi[0] + 2 pi), given with their sines and cosines, and collects the basins between
  // neighbours.
  const auto sample = [&](const double* psi, const double* sine, const double* cosine, int n,
                          bool circular) {
    // Per sample, bit masks over the combinations: feasible, descending, ascending. The basins
    // between neighbours follow from them without a branch per combination; the costs and
    // slopes (total, rate) are set for the feasible ones only.
    int feasible[12], down[12], up[12];
    double total[12][8], rate[12][8];
    for (int k = 0; k < n; ++k) {
      feasible[k] = CostsAt(b, sine[k], cosine[k], q_near, cost, slope, &angles, -1) & elbow_ok;
      down[k] = up[k] = 0;
#pragma GCC unroll 8
      for (int combo = 0; combo < 8; ++combo) {
        if (!(feasible[k] & (1 << combo))) continue;
        total[k][combo] = cost[combo] + elbow_cost[combo / 4];
        rate[k][combo] = slope[combo];
        down[k] |= (slope[combo] < 0) << combo;
        up[k] |= (slope[combo] > 0) << combo;
        keep(combo, total[k][combo]);
      }
    }
    const auto at = [&](int k, int combo) {
      if (!(feasible[k] & (1 << combo))) return CostPoint{psi[k], false, kInf, 0.0};
      return CostPoint{psi[k], true, total[k][combo], rate[k][combo]};
    };
    for (int k = 0; k + 1 < n || (circular && k < n); ++k) {
      const int l = k + 1 < n ? k + 1 : 0;
      // A slope sign change, or a descent into an infeasible neighbour.
      const int interior = down[k] & up[l];
      const int basins = interior | (down[k] & ~feasible[l]) | (~feasible[k] & up[l]);
      for (int rest = basins & 0xff; rest != 0; rest &= rest - 1) {
        const int combo = __builtin_ctz(rest);
        const CostPoint x = at(k, combo);
        CostPoint y = at(l, combo);
        if (l == 0) y.psi += kTwoPi;
        if (interior & (1 << combo)) {
          // The depth of the interpolant's minimum (the minimum of the samples if rounding
          // hides it).
          const Hermite p(x, y);
          double t = 0.5;
          add({p.Minimum(&t) ? p(t) : std::min(x.cost, y.cost), combo, x, y});
        } else {
          add({x.feasible ? x.cost : y.cost, combo, x, y});
        }
      }
    }
  };
  // Refines the best basins: those that may beat the best sample by more than a little.
  const auto refine_best = [&] {
    for (int i = 0; i < n_candidates; ++i) {
      if (candidates[i].estimate > 1.5 * best_cost + 1e-3) break;
      refine(candidates[i].combo, candidates[i].lo, candidates[i].hi);
    }
    n_candidates = 0;
  };

  // Samples per full turn, for all eight combinations at once: 10 are as close to the dense
  // reference as the former 12 per elbow sign; 8 miss clearly more minima.
  // The grid's sines and cosines by rotating (sin, cos) of psi_star by the grid step (its
  // cosine and sine are cos 36 deg = (1 + sqrt 5) / 4 and sin 36 deg): no sincos per sample;
  // the rounding error grows by about an ulp a step, which is harmless for 10 steps.
  constexpr int kGrid = 10;
  constexpr double kStepCos = 0.80901699437494742410, kStepSin = 0.58778525229247312917;
  const double y_star = R03_near.cwiseProduct(b.As).sum(),
               x_star = R03_near.cwiseProduct(b.Bs).sum(), r_star = std::hypot(x_star, y_star);
  const double psi_star = std::atan2(y_star, x_star);
  double psi[kGrid], sine[kGrid], cosine[kGrid];
  sine[0] = r_star > 0 ? y_star / r_star : 0.0;
  cosine[0] = r_star > 0 ? x_star / r_star : 1.0;
  for (int k = 0; k < kGrid; ++k) {
    psi[k] = psi_star + k * (kTwoPi / kGrid);
    if (k > 0) {
      sine[k] = sine[k - 1] * kStepCos + cosine[k - 1] * kStepSin;
      cosine[k] = cosine[k - 1] * kStepCos - sine[k - 1] * kStepSin;
    }
  }
  sample(psi, sine, cosine, kGrid, true);
  // Where a middle joint passes close to 0, its outer joints swing by up to pi over a psi
  // range of the order of its sine there: the grid cannot see that, so sample the
  // neighbourhood of each such extremum of R22(psi) = a sin + b cos + c (c +- hypot(a, b))
  // at that scale.
  for (int grp = 0; grp < 2; ++grp) {
    const Eigen::Matrix3d& A = grp == 0 ? b.As : b.Aw;
    const Eigen::Matrix3d& B = grp == 0 ? b.Bs : b.Bw;
    const Eigen::Matrix3d& C = grp == 0 ? b.Cs : b.Cw;
    const double amplitude = std::hypot(A(2, 2), B(2, 2));
    if (amplitude < 1e-15) continue;
    for (int side = 0; side < 2; ++side) {
      const double r22 = side == 0 ? C(2, 2) + amplitude : C(2, 2) - amplitude;
      const double middle_sine = std::sqrt(std::max(0.0, 1.0 - r22 * r22));
      if (middle_sine > 0.2) continue;
      // The extremum e (sin e = a / hypot, cos e = b / hypot, negated on the other side) and
      // e +- d for the offsets d, by the angle sums.
      const double e = std::atan2(A(2, 2), B(2, 2)) + side * kPi;
      const double sign = side == 0 ? 1.0 : -1.0;
      const double sin_e = sign * A(2, 2) / amplitude, cos_e = sign * B(2, 2) / amplitude;
      const double w = std::max(middle_sine, 1e-9);
      // Six samples: e itself added nothing the others do not find (4 of 1000 cases of the
      // closeness check moved by 1e-3 to 1e-2 rad, none by more).
      constexpr double kOffsets[] = {-3, -1, -0.3, 0.3, 1, 3};
      double near[6], near_sin[6], near_cos[6];
      for (int k = 0; k < 3; ++k) {
        const double d = kOffsets[5 - k] * w, sin_d = std::sin(d), cos_d = std::cos(d);
        near[k] = e - d;
        near_sin[k] = sin_e * cos_d - cos_e * sin_d;
        near_cos[k] = cos_e * cos_d + sin_e * sin_d;
        near[5 - k] = e + d;
        near_sin[5 - k] = sin_e * cos_d + cos_e * sin_d;
        near_cos[5 - k] = cos_e * cos_d - sin_e * sin_d;
      }
      sample(near, near_sin, near_cos, 6, false);
    }
  }
  refine_best();
  if (best_cost == kInf) {
    // The samples missed every feasible arc (they are thin): sample inside the arcs found by
    // the exact interval analysis, so that SolveClosest succeeds whenever HasSolution does.
    if (n_crit < 0) n_crit = CriticalAngles(b, crit);
    for (int i = 0; i < n_crit; ++i) {
      const double lo = crit[i], hi = (i + 1 < n_crit) ? crit[i + 1] : crit[0] + kTwoPi;
      if (!(hi > lo)) continue;
      double inside[5], inside_sin[5], inside_cos[5];
      for (int k = 0; k < 5; ++k) {
        inside[k] = lo + (hi - lo) * (0.02 + 0.24 * k);
        inside_sin[k] = std::sin(inside[k]);
        inside_cos[k] = std::cos(inside[k]);
      }
      sample(inside, inside_sin, inside_cos, 5, false);
    }
    refine_best();
  }
  if (best_cost == kInf) return std::nullopt;
  return best_q;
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
      masks[i] = hi > crit[i] ? Feasibility(b, 0.5 * (crit[i] + hi)) : 0;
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
  std::array<JointVector, 8> q;
  Branch b;
  for (int elbow : {1, -1}) {
    if (!MakeBranch(R07, p_CW, elbow, &b)) continue;
    if (elbow == -1 && b.q4 == 0.0) break;
    for (int k = 0; k < samples; ++k) {
      const double psi = -kPi + kTwoPi * k / samples;
      const int mask = SolutionsAt(b, psi, mid, &q);
      for (int combo = 0; combo < 4; ++combo) {
        if (!(mask & (1 << combo))) continue;
        out.push_back({psi, elbow, combo < 2 ? 1 : -1, combo % 2 == 0 ? 1 : -1, q[combo]});
      }
    }
  }
  return out;
}

std::vector<JointVector> AnalyticSrsIk::AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                             const JointVector& q_near,
                                                             const JointVector& closest,
                                                             int count) const {
  std::vector<JointVector> candidates;
  for (const ArmAngleSolution& s : SampledSolutions(X_WT, 24)) candidates.push_back(s.q);
  return PickDistinctSolutions(std::move(candidates), q_near, closest, count);
}

}  // namespace ctamp
