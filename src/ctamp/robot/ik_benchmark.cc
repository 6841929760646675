// IK and FK timings on the default robot: the exact existence test for reachable poses, poses
// that fail only on joint limits and poses out of reach; the closest solution; FK. Then the
// Panda-like arm of data/robots/panda_dual: the semi-analytic IK against the numeric one. Then
// the UR-like 6-DoF arm of data/robots/ur_dual: the closest branch, all branches, and the
// numeric solver on it.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "ctamp/common/data_dir.h"
#include "ctamp/robot/numeric_ik.h"
#include "ctamp/robot/semi_analytic_ik.h"
#include "ctamp/robot/srs_ik.h"
#include "ctamp/robot/ur_ik.h"

namespace ctamp {
namespace {

const RobotModel& Robot() {
  static const RobotModel robot = RobotModel::LoadDefault();
  return robot;
}

const AnalyticSrsIk& Ik() {
  static const AnalyticSrsIk ik(Robot(), Arm::kLeft, *DetectSrsGeometry(Robot(), Arm::kLeft));
  return ik;
}

struct Poses {
  std::vector<Eigen::Isometry3d> reachable, limit_fail, out_of_reach;
  std::vector<JointVector> q;
};

// Reachable: FK of random configurations. Limit failures: random poses whose wrist is within
// reach but which have no solution within limits. Out of reach: wrist beyond the stretched arm.
const Poses& TestPoses() {
  static const Poses poses = [] {
    Poses p;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> s(-1.0, 1.0);
    const ArmChain& c = Robot().arm(Arm::kLeft);
    while (p.reachable.size() < 1000) {
      const JointVector q = c.RandomWithinLimits(&rng);
      p.q.push_back(q);
      p.reachable.push_back(Robot().TcpPose(Arm::kLeft, q));
    }
    // The wrist centre of a TCP pose, from the canonical SRS form, and its reachable range
    // |d_se - d_ew| .. d_se + d_ew (the elbow limit ±120° keeps the lower bound above that).
    const SrsGeometry& g = Ik().geometry();
    const Eigen::Vector3d S = g.X_WC.translation();
    while (p.limit_fail.size() < 1000 || p.out_of_reach.size() < 1000) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(Eigen::Vector4d(s(rng), s(rng), s(rng), s(rng)).normalized())
                       .toRotationMatrix();
      X.translation() = S + 1.2 * Eigen::Vector3d(s(rng), s(rng), s(rng));
      const double wrist = (g.X_WC.inverse() * X * g.X_7T.inverse()).translation().norm();
      if (wrist > g.d_se + g.d_ew + 0.05) {
        if (p.out_of_reach.size() < 1000) p.out_of_reach.push_back(X);
      } else if (wrist > 0.45 && wrist < g.d_se + g.d_ew - 0.01 && !Ik().HasSolution(X)) {
        // The wrist is well within reach: the pose fails only on the joint limits.
        if (p.limit_fail.size() < 1000) p.limit_fail.push_back(X);
      }
    }
    return p;
  }();
  return poses;
}

void BM_HasSolutionReachable(benchmark::State& state) {
  const auto& poses = TestPoses().reachable;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Ik().HasSolution(poses[i]));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_HasSolutionReachable);

void BM_HasSolutionJointLimitFail(benchmark::State& state) {
  const auto& poses = TestPoses().limit_fail;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Ik().HasSolution(poses[i]));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_HasSolutionJointLimitFail);

void BM_HasSolutionOutOfReach(benchmark::State& state) {
  const auto& poses = TestPoses().out_of_reach;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Ik().HasSolution(poses[i]));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_HasSolutionOutOfReach);

void BM_SolveClosestNearMidRange(benchmark::State& state) {
  const auto& poses = TestPoses().reachable;
  const ArmChain& c = Robot().arm(Arm::kLeft);
  const JointVector mid = 0.5 * (c.LowerLimits() + c.UpperLimits());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Ik().SolveClosest(poses[i], mid));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_SolveClosestNearMidRange);

void BM_SolveClosestNearOriginal(benchmark::State& state) {
  const Poses& p = TestPoses();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Ik().SolveClosest(p.reachable[i], p.q[i]));
    i = (i + 1) % p.q.size();
  }
}
BENCHMARK(BM_SolveClosestNearOriginal);

void BM_NumericSolveClosestNearMidRange(benchmark::State& state) {
  static const NumericIk numeric(Robot(), Arm::kLeft);
  const auto& poses = TestPoses().reachable;
  const ArmChain& c = Robot().arm(Arm::kLeft);
  const JointVector mid = 0.5 * (c.LowerLimits() + c.UpperLimits());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(numeric.SolveClosest(poses[i], mid));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_NumericSolveClosestNearMidRange);

void BM_TcpPose(benchmark::State& state) {
  const Poses& p = TestPoses();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Robot().TcpPose(Arm::kLeft, p.q[i]));
    i = (i + 1) % p.q.size();
  }
}
BENCHMARK(BM_TcpPose);

void BM_LinkPosesBothArms(benchmark::State& state) {
  const Poses& p = TestPoses();
  std::vector<Eigen::Isometry3d> X_WL;
  std::size_t i = 0;
  for (auto _ : state) {
    Robot().LinkPoses(p.q[i], p.q[(i + 1) % p.q.size()], &X_WL);
    benchmark::DoNotOptimize(X_WL.data());
    i = (i + 1) % p.q.size();
  }
}
BENCHMARK(BM_LinkPosesBothArms);

const RobotModel& Panda() {
  static const RobotModel robot =
      RobotModel::Load(DataDir() / "robots" / "panda_dual" / "panda_dual.urdf",
                       DataDir() / "robots" / "panda_dual" / "panda_dual.profile.yaml");
  return robot;
}

const SemiAnalyticIk& PandaIk() {
  static const SemiAnalyticIk ik(Panda(), Arm::kLeft,
                                 *DetectSemiAnalyticGeometry(Panda(), Arm::kLeft));
  return ik;
}

// FK of random configurations of the Panda's left arm, and random poses around its shoulder
// (about half of them reachable).
struct PandaPoses {
  std::vector<Eigen::Isometry3d> reachable, random;
  std::vector<JointVector> q;
};

const PandaPoses& PandaTestPoses() {
  static const PandaPoses poses = [] {
    PandaPoses p;
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> s(-1.0, 1.0);
    const ArmChain& c = Panda().arm(Arm::kLeft);
    const Eigen::Vector3d S = PandaIk().geometry().S;
    for (int k = 0; k < 1000; ++k) {
      p.q.push_back(c.RandomWithinLimits(&rng));
      p.reachable.push_back(Panda().TcpPose(Arm::kLeft, p.q.back()));
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(Eigen::Vector4d(s(rng), s(rng), s(rng), s(rng)).normalized())
                       .toRotationMatrix();
      X.translation() = S + 0.8 * Eigen::Vector3d(s(rng), s(rng), s(rng));
      p.random.push_back(X);
    }
    return p;
  }();
  return poses;
}

void BM_PandaSemiAnalyticHasSolutionReachable(benchmark::State& state) {
  const auto& poses = PandaTestPoses().reachable;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(PandaIk().HasSolution(poses[i]));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_PandaSemiAnalyticHasSolutionReachable);

void BM_PandaSemiAnalyticHasSolutionRandomPose(benchmark::State& state) {
  const auto& poses = PandaTestPoses().random;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(PandaIk().HasSolution(poses[i]));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_PandaSemiAnalyticHasSolutionRandomPose);

void BM_PandaSemiAnalyticSolveClosestNearMidRange(benchmark::State& state) {
  const auto& poses = PandaTestPoses().reachable;
  const ArmChain& c = Panda().arm(Arm::kLeft);
  const JointVector mid = 0.5 * (c.LowerLimits() + c.UpperLimits());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(PandaIk().SolveClosest(poses[i], mid));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_PandaSemiAnalyticSolveClosestNearMidRange);

void BM_PandaSemiAnalyticSolveClosestNearOriginal(benchmark::State& state) {
  const PandaPoses& p = PandaTestPoses();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(PandaIk().SolveClosest(p.reachable[i], p.q[i]));
    i = (i + 1) % p.q.size();
  }
}
BENCHMARK(BM_PandaSemiAnalyticSolveClosestNearOriginal);

void BM_PandaNumericSolveClosestNearMidRange(benchmark::State& state) {
  static const NumericIk numeric(Panda(), Arm::kLeft);
  const auto& poses = PandaTestPoses().reachable;
  const ArmChain& c = Panda().arm(Arm::kLeft);
  const JointVector mid = 0.5 * (c.LowerLimits() + c.UpperLimits());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(numeric.SolveClosest(poses[i], mid));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_PandaNumericSolveClosestNearMidRange);

// The UR-like 6-DoF arm (data/robots/ur_dual, analytic IK of ur_ik.h), left arm: FK of 1000
// random configurations within the limits.
const RobotModel& UrRobot() {
  static const RobotModel robot =
      RobotModel::Load(DataDir() / "robots" / "ur_dual" / "ur_dual.urdf",
                       DataDir() / "robots" / "ur_dual" / "ur_dual.profile.yaml");
  return robot;
}

const AnalyticUrIk& UrIk() {
  static const AnalyticUrIk ik(UrRobot(), Arm::kLeft, *DetectUrGeometry(UrRobot(), Arm::kLeft));
  return ik;
}

const std::vector<Eigen::Isometry3d>& UrPoses() {
  static const std::vector<Eigen::Isometry3d> poses = [] {
    std::vector<Eigen::Isometry3d> out;
    std::mt19937 rng(1);
    for (int k = 0; k < 1000; ++k) {
      out.push_back(
          UrRobot().TcpPose(Arm::kLeft, UrRobot().arm(Arm::kLeft).RandomWithinLimits(&rng)));
    }
    return out;
  }();
  return poses;
}

JointVector UrMidRange() {
  const ArmChain& c = UrRobot().arm(Arm::kLeft);
  return 0.5 * (c.LowerLimits() + c.UpperLimits());
}

void BM_UrSolveClosestNearMidRange(benchmark::State& state) {
  const auto& poses = UrPoses();
  const JointVector mid = UrMidRange();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(UrIk().SolveClosest(poses[i], mid));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_UrSolveClosestNearMidRange);

void BM_UrAllBranches(benchmark::State& state) {
  const auto& poses = UrPoses();
  const JointVector mid = UrMidRange();
  std::size_t i = 0, branches = 0;
  for (auto _ : state) {
    const std::vector<JointVector> all = UrIk().Branches(poses[i], mid);
    branches += all.size();
    benchmark::DoNotOptimize(all.data());
    i = (i + 1) % poses.size();
  }
  state.counters["branches"] =
      benchmark::Counter(static_cast<double>(branches), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_UrAllBranches);

void BM_UrNumericSolveClosestNearMidRange(benchmark::State& state) {
  static const NumericIk numeric(UrRobot(), Arm::kLeft);
  const auto& poses = UrPoses();
  const JointVector mid = UrMidRange();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(numeric.SolveClosest(poses[i], mid));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_UrNumericSolveClosestNearMidRange);

}  // namespace
}  // namespace ctamp
