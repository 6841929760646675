#include "ctamp/kinmap/robot_maps.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/robot/ik.h"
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
  } else {
    std::array<Eigen::Vector3d, kArmDofs> p, axes;
    robot.JointAxes(a, JointVector::Zero(), &p, &axes);
    setup.p_W_shoulder = p[0];
    setup.reach = chain.reach;
  }
  return setup;
}

KinematicMaps BuildKinematicMaps(const RobotModel& robot, const KinmapOptions& options,
                                 KinmapSummary* summary) {
  return BuildKinematicMaps({MakeArmSetup(robot, Arm::kLeft), MakeArmSetup(robot, Arm::kRight)},
                            robot.name(), robot.identity(), options, summary);
}

std::filesystem::path MapCachePath(const RobotModel& robot, const KinmapOptions& options) {
  return CacheDir() / fmt::format("kinmap-{}-{}-r{:.4f}-a{:.4f}.ctkm", robot.name(),
                                  robot.identity(), options.resolution, options.angle_step);
}

KinematicMaps LoadOrBuildMaps(const RobotModel& robot, const KinmapOptions& options,
                              const std::filesystem::path& path_or_empty) {
  if (!path_or_empty.empty()) return KinematicMaps::Load(path_or_empty, robot.identity());
  options.Validate();
  const std::filesystem::path path = MapCachePath(robot, options);
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    try {
      return KinematicMaps::Load(path, robot.identity());
    } catch (const InputError& e) {
      std::fprintf(stderr, "ctamp: cached kinematic maps are unusable (%s); rebuilding them\n",
                   e.what());
    }
  } else {
    std::fprintf(stderr,
                 "ctamp: no kinematic maps for robot %s at %s; building them (done once)\n",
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
