#include "ctamp/kinmap/robot_maps.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/semi_analytic_ik.h"
#include "ctamp/robot/srs_ik.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

// The range of cos(x) for x in [lo, hi].
std::pair<double, double> CosRange(double lo, double hi) {
  double cmin = std::min(std::cos(lo), std::cos(hi));
  double cmax = std::max(std::cos(lo), std::cos(hi));
  // Extremes inside the interval: cos = 1 at 2πk, -1 at π + 2πk.
  if (std::floor(hi / (2 * kPi)) >= std::ceil(lo / (2 * kPi))) cmax = 1;
  if (std::floor((hi - kPi) / (2 * kPi)) >= std::ceil((lo - kPi) / (2 * kPi))) cmin = -1;
  return {cmin, cmax};
}

}  // namespace

std::optional<Eigen::Matrix3d> MirrorSymmetry(const RobotModel& robot) {
  constexpr double kTol = 1e-9;
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  std::array<Eigen::Vector3d, kArmDofs> pl, al, pr, ar;
  robot.JointAxes(Arm::kLeft, JointVector::Zero(), &pl, &al);
  robot.JointAxes(Arm::kRight, JointVector::Zero(), &pr, &ar);
  const ArmChain& left = robot.arm(Arm::kLeft);
  const ArmChain& right = robot.arm(Arm::kRight);
  // q_right = sign .* q_left + offset, with the limit intervals mapped onto each other.
  if (left.dofs != right.dofs) return std::nullopt;
  JointVector sign = JointVector::Ones(), offset = JointVector::Zero();
  for (int i = 0; i < left.dofs; ++i) {
    if ((pr[i] - M * pl[i]).norm() > kTol) return std::nullopt;
    // M Rot(a, q) M = Rot(M a, -q): a right axis M a turns by -q, an axis -M a by +q.
    if ((ar[i] - M * al[i]).norm() < kTol) {
      sign[i] = -1;
    } else if ((ar[i] + M * al[i]).norm() < kTol) {
      sign[i] = 1;
    } else {
      return std::nullopt;
    }
    const double lo = sign[i] > 0 ? left.joints[i].lower : -left.joints[i].upper;
    const double hi = sign[i] > 0 ? left.joints[i].upper : -left.joints[i].lower;
    offset[i] = right.joints[i].lower - lo;
    if (std::abs(hi + offset[i] - right.joints[i].upper) > kTol) return std::nullopt;
  }
  const Eigen::Isometry3d X_L0 = robot.TcpPose(Arm::kLeft, JointVector::Zero());
  const Eigen::Isometry3d X_R0 = robot.TcpPose(Arm::kRight, offset);
  const Eigen::Matrix3d D = X_L0.linear().transpose() * M * X_R0.linear();
  // The FK agrees at random configurations (deterministic seed): a check of the whole chain,
  // TCP offsets included.
  std::uint64_t state = 0x9e3779b97f4a7c15ULL;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q = JointVector::Zero();
    for (int i = 0; i < left.dofs; ++i) {
      q[i] = left.joints[i].lower + (left.joints[i].upper - left.joints[i].lower) * uniform();
    }
    const Eigen::Isometry3d X_L = robot.TcpPose(Arm::kLeft, q);
    const Eigen::Isometry3d X_R = robot.TcpPose(Arm::kRight, sign.cwiseProduct(q) + offset);
    if ((X_R.translation() - M * X_L.translation()).norm() > 1e-9 ||
        (X_R.linear() - M * X_L.linear() * D).cwiseAbs().maxCoeff() > 1e-9) {
      return std::nullopt;
    }
  }
  return D;
}

ArmSetup MakeArmSetup(const RobotModel& robot, Arm a) {
  ArmSetup setup;
  setup.make_ik = [&robot, a] { return MakeIkSolver(robot, a); };
  const ArmChain& chain = robot.arm(a);
  if (const std::optional<SrsGeometry> g = DetectSrsGeometry(robot, a)) {
    // |SW|² = d_se² + d_ew² + 2 d_se d_ew cos(q4) in the canonical chain (srs_ik.h); the other
    // joints turn about S or W and leave |SW| unchanged.
    const double s4 = g->sign[3];
    const double lo = std::min(s4 * chain.joints[3].lower, s4 * chain.joints[3].upper);
    const double hi = std::max(s4 * chain.joints[3].lower, s4 * chain.joints[3].upper);
    const auto [cmin, cmax] = CosRange(lo, hi);
    const double base = g->d_se * g->d_se + g->d_ew * g->d_ew;
    const double cross = 2 * g->d_se * g->d_ew;
    // A little slack outward: the filter must never reject what the IK accepts.
    constexpr double kSlack = 1e-9;
    WristFilter w;
    w.p_WS = g->X_WC.translation();
    w.p_TW = g->X_7T.inverse().translation();
    w.d_min = std::sqrt(std::max(0.0, base + cross * cmin)) - kSlack;
    w.d_max = std::sqrt(std::max(0.0, base + cross * cmax)) + kSlack;
    setup.p_W_shoulder = w.p_WS;
    setup.reach = w.d_max + w.p_TW.norm() + kSlack;
    setup.wrist = w;
  } else if (const std::optional<SemiAnalyticGeometry> g = DetectSemiAnalyticGeometry(robot, a)) {
    // |SW| lies in ShoulderWristRange. W turns about axis 7, which is fixed in the TCP frame:
    // on a circle of radius r about C, W's foot on axis 7, so |SC| lies within r of that range
    // (the wrist filter's point is C), and |S T| <= |SW| + max |WT| over the circle.
    const SemiAnalyticIk ik(robot, a, *g);
    const auto [d_min, d_max] = ik.ShoulderWristRange();
    const Eigen::Vector3d& w7 = g->w[kArmDofs - 1];
    const Eigen::Vector3d C = g->p[kArmDofs - 1] + w7 * w7.dot(g->W - g->p[kArmDofs - 1]);
    const double r = (g->W - C).norm();
    const Eigen::Isometry3d X_TW = g->X_WT0.inverse(Eigen::Isometry);
    const Eigen::Vector3d p_TC = X_TW * C;
    const Eigen::Vector3d a_T = X_TW.linear() * w7;
    const double rho = (p_TC - a_T * a_T.dot(p_TC)).norm();
    constexpr double kSlack = 1e-9;
    WristFilter w;
    w.p_WS = g->S;
    w.p_TW = p_TC;
    w.d_min = std::max(0.0, d_min - r) - kSlack;
    w.d_max = d_max + r + kSlack;
    setup.p_W_shoulder = g->S;
    setup.reach = d_max + std::sqrt(p_TC.squaredNorm() + r * r + 2 * r * rho) + kSlack;
    setup.wrist = w;
  } else {
    std::array<Eigen::Vector3d, kArmDofs> p, axes;
    robot.JointAxes(a, JointVector::Zero(), &p, &axes);
    setup.p_W_shoulder = p[0];
    setup.reach = chain.reach;
  }
  if (a == Arm::kRight) setup.mirror_D = MirrorSymmetry(robot);
  return setup;
}

KinematicMaps BuildKinematicMaps(const RobotModel& robot, const KinmapOptions& options,
                                 KinmapSummary* summary) {
  return BuildKinematicMaps({MakeArmSetup(robot, Arm::kLeft), MakeArmSetup(robot, Arm::kRight)},
                            robot.name(), robot.identity(), options, summary);
}

std::filesystem::path MapCachePath(const RobotModel& robot, const KinmapOptions& options) {
  return CacheDir() / fmt::format("kinmap-{}-{}-r{:.4f}-a{:.4f}-v{}.ctkm", robot.name(),
                                  robot.identity(), options.resolution, options.angle_step,
                                  kKinmapFormatVersion);
}

std::filesystem::path LegacyMapCachePath(const RobotModel& robot, const KinmapOptions& options) {
  return CacheDir() / fmt::format("kinmap-{}-{}-r{:.4f}-a{:.4f}.ctkm", robot.name(),
                                  robot.identity(), options.resolution, options.angle_step);
}

KinematicMaps LoadCachedMaps(const std::filesystem::path& path, std::string_view identity) {
  KinematicMaps maps = KinematicMaps::Load(path, identity);
  if (maps.format_version() < kKinmapFormatVersion) {
    try {
      maps.Save(path);
    } catch (const InputError&) {
      // A cache that cannot be written: this and later processes load the old file.
    }
  }
  return maps;
}

KinematicMaps LoadOrBuildMaps(const RobotModel& robot, const KinmapOptions& options,
                              const std::filesystem::path& path_or_empty) {
  if (!path_or_empty.empty()) return KinematicMaps::Load(path_or_empty, robot.identity());
  options.Validate();
  const std::filesystem::path path = MapCachePath(robot, options);
  const std::filesystem::path legacy = LegacyMapCachePath(robot, options);
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    try {
      return LoadCachedMaps(path, robot.identity());
    } catch (const InputError& e) {
      std::fprintf(stderr, "ctamp: cached kinematic maps are unusable (%s); rebuilding them\n",
                   e.what());
    }
  } else if (std::filesystem::exists(legacy, ec)) {
    // The file an older ctamp wrote (versions 2 and 3), which it still uses: copied into the
    // current name and version, never replaced.
    try {
      KinematicMaps maps = KinematicMaps::Load(legacy, robot.identity());
      try {
        maps.Save(path);
      } catch (const InputError&) {
        // A cache that cannot be written: this and later processes load the old file.
      }
      return maps;
    } catch (const InputError& e) {
      std::fprintf(stderr, "ctamp: cached kinematic maps are unusable (%s); rebuilding them\n",
                   e.what());
    }
  } else {
    std::fprintf(stderr, "ctamp: no kinematic maps for robot %s at %s; building them (done once)\n",
                 robot.name().c_str(), path.string().c_str());
  }
  KinmapOptions all = options;
  all.pairs.clear();
  KinmapSummary summary;
  KinematicMaps maps = BuildKinematicMaps(robot, all, &summary);
  std::fprintf(stderr, "ctamp: %s\n", summary.BriefReport().c_str());
  maps.Save(path);
  std::fprintf(stderr, "ctamp: saved kinematic maps to %s\n", path.string().c_str());
  return maps;
}

}  // namespace ctamp
