#include "ctamp/robot/semi_analytic_ik.h"

#include <gtest/gtest.h>

#include <random>

#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/robot/srs_ik.h"

namespace ctamp {
namespace {

const RobotModel& Panda() {
  static const RobotModel robot =
      RobotModel::Load(DataDir() / "robots" / "panda_dual" / "panda_dual.urdf",
                       DataDir() / "robots" / "panda_dual" / "panda_dual.profile.yaml");
  return robot;
}

bool SamePose(const Eigen::Isometry3d& X, const Eigen::Isometry3d& Y, double tol) {
  return (X.translation() - Y.translation()).norm() < tol &&
         Eigen::AngleAxisd(X.linear().transpose() * Y.linear()).angle() < tol;
}

TEST(SemiAnalyticIkTest, PandaArmsGetTheSemiAnalyticSolver) {
  for (Arm a : kBothArms) {
    EXPECT_FALSE(DetectSrsGeometry(Panda(), a).has_value());
    const std::optional<SemiAnalyticGeometry> g = DetectSemiAnalyticGeometry(Panda(), a);
    ASSERT_TRUE(g.has_value());
    // The shoulder is 0.333 m above the arm's base, W is 0.316 + 0.384 m above it at q = 0.
    const Eigen::Vector3d base = Panda().ArmBasePose(a).translation();
    EXPECT_LT((g->S - base - Eigen::Vector3d(0, 0, 0.333)).norm(), 1e-12);
    EXPECT_LT((g->W - base - Eigen::Vector3d(0, 0, 1.033)).norm(), 1e-12);
    const std::unique_ptr<IkSolver> ik = MakeIkSolver(Panda(), a);
    EXPECT_EQ(ik->Name(), "semi_analytic");
    EXPECT_FALSE(ik->IsAnalytic());
  }
}

TEST(SemiAnalyticIkTest, DefaultRobotIsSrsAndHasTheStructureToo) {
  const RobotModel robot = RobotModel::LoadDefault();
  EXPECT_TRUE(DetectSemiAnalyticGeometry(robot, Arm::kLeft).has_value());
  EXPECT_EQ(MakeIkSolver(robot, Arm::kLeft)->Name(), "analytic_srs");
}

// Every branch at the configuration's own joint-7 angle is a solution, and one of them is the
// configuration itself: the closed forms of all four subproblems are right.
TEST(SemiAnalyticIkTest, BranchesAtTheTrueJoint7AngleContainTheConfiguration) {
  for (Arm a : kBothArms) {
    const SemiAnalyticIk ik(Panda(), a, *DetectSemiAnalyticGeometry(Panda(), a));
    const ArmChain& chain = Panda().arm(a);
    std::mt19937 rng(3 + Index(a));
    int branches = 0;
    for (int k = 0; k < 300; ++k) {
      const JointVector q = chain.RandomWithinLimits(&rng);
      const Eigen::Isometry3d X = Panda().TcpPose(a, q);
      std::array<JointVector, 8> s;
      const int mask = ik.SolutionsAt(X, q[6], q, &s);
      double nearest = 1e9;
      for (int b = 0; b < 8; ++b) {
        if ((mask >> b & 1) == 0) continue;
        ++branches;
        EXPECT_TRUE(chain.WithinLimits(s[b]));
        EXPECT_TRUE(SamePose(Panda().TcpPose(a, s[b]), X, 1e-9)) << k << " branch " << b;
        nearest = std::min(nearest, (s[b] - q).norm());
      }
      EXPECT_LT(nearest, 1e-7) << k;
    }
    EXPECT_GT(branches, 300);  // other branches are within the limits too, at times
  }
}

TEST(SemiAnalyticIkTest, FindsSolutionsOfRandomReachablePoses) {
  for (Arm a : kBothArms) {
    const SemiAnalyticIk ik(Panda(), a, *DetectSemiAnalyticGeometry(Panda(), a));
    const ArmChain& chain = Panda().arm(a);
    const JointVector mid = 0.5 * (chain.LowerLimits() + chain.UpperLimits());
    std::mt19937 rng(11 + Index(a));
    int found = 0, exists = 0;
    constexpr int kSamples = 1000;
    for (int k = 0; k < kSamples; ++k) {
      const JointVector q = chain.RandomWithinLimits(&rng);
      const Eigen::Isometry3d X = Panda().TcpPose(a, q);
      exists += ik.HasSolution(X);
      const std::optional<JointVector> s = ik.SolveClosest(X, mid);
      if (!s) continue;
      ++found;
      EXPECT_TRUE(chain.WithinLimits(*s));
      EXPECT_TRUE(SamePose(Panda().TcpPose(a, *s), X, 1e-9)) << k;
      // Near q itself, the solution is q.
      const std::optional<JointVector> own = ik.SolveClosest(X, q);
      ASSERT_TRUE(own.has_value());
      EXPECT_LT((*own - q).norm(), 1e-7);
    }
    EXPECT_GE(found, kSamples * 995 / 1000);
    EXPECT_GE(exists, kSamples * 995 / 1000);
  }
}

// The closest solution to mid-range (as `robot check` asks) is mostly as close as the best of a
// dense joint-7 sampling (about 9 in 10); the others lie in basins the 16-point grid misses.
TEST(SemiAnalyticIkTest, ClosestSolutionMatchesADenseSearch) {
  const SemiAnalyticIk ik(Panda(), Arm::kLeft, *DetectSemiAnalyticGeometry(Panda(), Arm::kLeft));
  const ArmChain& chain = Panda().arm(Arm::kLeft);
  std::mt19937 rng(17);
  int compared = 0, as_good = 0;
  for (int k = 0; k < 150; ++k) {
    const Eigen::Isometry3d X = Panda().TcpPose(Arm::kLeft, chain.RandomWithinLimits(&rng));
    const JointVector q_near = 0.5 * (chain.LowerLimits() + chain.UpperLimits());
    double dense = 1e9;
    std::array<JointVector, 8> s;
    constexpr int kDense = 3000;
    for (int i = 0; i < kDense; ++i) {
      const double q7 = chain.joints[6].lower +
                        (chain.joints[6].upper - chain.joints[6].lower) * i / (kDense - 1);
      const int mask = ik.SolutionsAt(X, q7, q_near, &s);
      for (int b = 0; b < 8; ++b) {
        if (mask >> b & 1) dense = std::min(dense, (s[b] - q_near).norm());
      }
    }
    const std::optional<JointVector> q = ik.SolveClosest(X, q_near);
    if (dense == 1e9) continue;
    ASSERT_TRUE(q.has_value()) << k;
    ++compared;
    as_good += (*q - q_near).norm() <= dense + 1e-3;
  }
  EXPECT_GT(compared, 140);
  EXPECT_GE(as_good, compared * 85 / 100);
}

// The exact rejection never rejects a pose that has a solution, and rejects poses far away.
TEST(SemiAnalyticIkTest, ProvablyUnreachableIsANecessaryCondition) {
  for (Arm a : kBothArms) {
    const SemiAnalyticIk ik(Panda(), a, *DetectSemiAnalyticGeometry(Panda(), a));
    std::mt19937 rng(23);
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Isometry3d X = Panda().TcpPose(a, Panda().arm(a).RandomWithinLimits(&rng));
      ASSERT_FALSE(ik.ProvablyUnreachable(X)) << k;
    }
    std::uniform_real_distribution<double> u(-1, 1);
    int proven = 0;
    for (int k = 0; k < 2000; ++k) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                       .toRotationMatrix();
      X.translation() = ik.geometry().S + 1.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      if (!ik.ProvablyUnreachable(X)) continue;
      ++proven;
      EXPECT_FALSE(ik.HasSolution(X));
    }
    EXPECT_GT(proven, 500);
  }
}

TEST(SemiAnalyticIkTest, RejectsPosesOutOfReach) {
  const SemiAnalyticIk ik(Panda(), Arm::kLeft, *DetectSemiAnalyticGeometry(Panda(), Arm::kLeft));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Panda().ArmBasePose(Arm::kLeft).translation() + Eigen::Vector3d(1.2, 0, 0.3);
  EXPECT_TRUE(ik.ProvablyUnreachable(far));
  EXPECT_FALSE(ik.HasSolution(far));
  EXPECT_FALSE(ik.SolveClosest(far, JointVector::Zero()).has_value());
}

// The hint reorders the sweep, never changes its answer: a solver that answered other poses
// before gives the same answers as a fresh one.
TEST(SemiAnalyticIkTest, AnswersDoNotDependOnCallHistory) {
  const SemiAnalyticGeometry g = *DetectSemiAnalyticGeometry(Panda(), Arm::kRight);
  const SemiAnalyticIk used(Panda(), Arm::kRight, g);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d S = g.S;
  int yes = 0, total = 0;
  for (int k = 0; k < 400; ++k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                     .toRotationMatrix();
    X.translation() = S + 0.9 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const SemiAnalyticIk fresh(Panda(), Arm::kRight, g);
    const bool a = used.HasSolution(X);
    EXPECT_EQ(a, fresh.HasSolution(X)) << k;
    yes += a;
    ++total;
  }
  // Both outcomes were exercised.
  EXPECT_GT(yes, total / 10);
  EXPECT_LT(yes, total * 9 / 10);
}

TEST(SemiAnalyticIkTest, AlternativesAreDistinctSolutions) {
  const SemiAnalyticIk ik(Panda(), Arm::kLeft, *DetectSemiAnalyticGeometry(Panda(), Arm::kLeft));
  std::mt19937 rng(9);
  const ArmChain& chain = Panda().arm(Arm::kLeft);
  int total = 0;
  for (int k = 0; k < 20; ++k) {
    const JointVector q = chain.RandomWithinLimits(&rng);
    const Eigen::Isometry3d X = Panda().TcpPose(Arm::kLeft, q);
    const std::vector<JointVector> alt = ik.AlternativeSolutions(X, q, q, 4);
    for (std::size_t i = 0; i < alt.size(); ++i) {
      EXPECT_TRUE(SamePose(Panda().TcpPose(Arm::kLeft, alt[i]), X, 1e-9));
      EXPECT_GE((alt[i] - q).norm(), kDistinctSolutions);
      for (std::size_t j = 0; j < i; ++j) EXPECT_GE((alt[i] - alt[j]).norm(), kDistinctSolutions);
    }
    total += static_cast<int>(alt.size());
  }
  EXPECT_GT(total, 20);
}

TEST(SemiAnalyticIkTest, OptionsAreValidated) {
  const SemiAnalyticGeometry g = *DetectSemiAnalyticGeometry(Panda(), Arm::kLeft);
  EXPECT_THROW(SemiAnalyticIk(Panda(), Arm::kLeft, g, {.sweep_samples = 1}), InputError);
  EXPECT_THROW(SemiAnalyticIk(Panda(), Arm::kLeft, g, {.refine_steps = -1}), InputError);
}

}  // namespace
}  // namespace ctamp
