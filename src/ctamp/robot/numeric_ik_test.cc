#include "ctamp/robot/numeric_ik.h"

#include <gtest/gtest.h>

#include <random>

#include "ctamp/common/error.h"
#include "ctamp/robot/srs_ik.h"

namespace ctamp {
namespace {

const std::filesystem::path kTestRobots = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "robots";

RobotModel OffsetArms() {
  return RobotModel::Load(kTestRobots / "offset_arms.urdf",
                          kTestRobots / "offset_arms.profile.yaml");
}

TEST(NumericIkTest, NonSrsRobotSelectsNumericSolver) {
  const RobotModel robot = OffsetArms();
  for (Arm a : kBothArms) {
    EXPECT_FALSE(DetectSrsGeometry(robot, a).has_value());
    const std::unique_ptr<IkSolver> ik = MakeIkSolver(robot, a);
    EXPECT_FALSE(ik->IsAnalytic());
    EXPECT_NE(dynamic_cast<const NumericIk*>(ik.get()), nullptr);
  }
  // The finger joints are movable but not on the chains: held at 0, not arm joints.
  int fingers = 0;
  for (const RobotLink& l : robot.links()) {
    if (l.name.find("finger") != std::string::npos) {
      ++fingers;
      EXPECT_TRUE(l.movable);
      EXPECT_EQ(l.arm, -1);
    }
  }
  EXPECT_EQ(fingers, 2);
}

TEST(NumericIkTest, RoundTripsOnNonSrsArms) {
  const RobotModel robot = OffsetArms();
  for (Arm a : kBothArms) {
    const NumericIk ik(robot, a);
    const ArmChain& chain = robot.arm(a);
    std::mt19937 rng(21 + Index(a));
    int solved = 0, near_ok = 0;
    constexpr int kSamples = 60;
    for (int k = 0; k < kSamples; ++k) {
      const JointVector q = chain.RandomWithinLimits(&rng);
      const Eigen::Isometry3d X = robot.TcpPose(a, q);
      // Starting next to a solution, DLS (minimum-norm steps) ends on the self-motion
      // manifold about as close to the start as that solution (not exactly: the steps are
      // linearised).
      JointVector near = q;
      near.array() += 0.05;
      near = near.cwiseMin(chain.UpperLimits());
      const std::optional<JointVector> close = ik.SolveClosest(X, near);
      ASSERT_TRUE(close.has_value()) << k;
      near_ok += (*close - near).norm() <= 1.5 * (q - near).norm();
      EXPECT_TRUE(robot.TcpPose(a, *close).isApprox(X, 1e-9));
      // From mid-range, restarts find some solution almost always.
      const std::optional<JointVector> s =
          ik.SolveClosest(X, 0.5 * (chain.LowerLimits() + chain.UpperLimits()));
      if (!s) continue;
      ++solved;
      EXPECT_TRUE(chain.WithinLimits(*s));
      const Eigen::Isometry3d Y = robot.TcpPose(a, *s);
      EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-9);
      EXPECT_LT(Eigen::AngleAxisd(Y.linear().transpose() * X.linear()).angle(), 1e-9);
    }
    EXPECT_GE(solved, kSamples * 9 / 10);
    EXPECT_GE(near_ok, kSamples * 9 / 10);
  }
}

TEST(NumericIkTest, AgreesWithAnalyticIkOnDefaultRobot) {
  const RobotModel robot = RobotModel::LoadDefault();
  const Arm a = Arm::kRight;
  const NumericIk numeric(robot, a);
  const AnalyticSrsIk analytic(robot, a, *DetectSrsGeometry(robot, a));
  std::mt19937 rng(4);
  int numeric_found = 0, reachable = 0;
  for (int k = 0; k < 60; ++k) {
    const JointVector q = robot.arm(a).RandomWithinLimits(&rng);
    const Eigen::Isometry3d X = robot.TcpPose(a, q);
    ASSERT_TRUE(analytic.HasSolution(X));
    ++reachable;
    if (const std::optional<JointVector> s = numeric.SolveClosest(X, JointVector::Zero())) {
      ++numeric_found;
      EXPECT_TRUE(robot.TcpPose(a, *s).isApprox(X, 1e-9));
    }
  }
  EXPECT_GE(numeric_found, reachable * 9 / 10);
  // Unreachable poses: the numeric solver must not invent solutions.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3, 0, 1);
  EXPECT_FALSE(analytic.HasSolution(far));
  EXPECT_FALSE(numeric.HasSolution(far));
}

TEST(NumericIkTest, IsDeterministic) {
  const RobotModel robot = OffsetArms();
  const NumericIk a(robot, Arm::kLeft), b(robot, Arm::kLeft);
  std::mt19937 rng(8);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Isometry3d X =
        robot.TcpPose(Arm::kLeft, robot.arm(Arm::kLeft).RandomWithinLimits(&rng));
    const auto x = a.SolveClosest(X, JointVector::Zero());
    const auto y = b.SolveClosest(X, JointVector::Zero());
    ASSERT_EQ(x.has_value(), y.has_value());
    if (x) EXPECT_EQ(*x, *y);
  }
}

TEST(NumericIkTest, OptionsAreValidated) {
  const RobotModel robot = OffsetArms();
  EXPECT_THROW(NumericIk(robot, Arm::kLeft, {.max_iterations = 0}), InputError);
  EXPECT_THROW(NumericIk(robot, Arm::kLeft, {.position_tolerance = -1}), InputError);
}

}  // namespace
}  // namespace ctamp
