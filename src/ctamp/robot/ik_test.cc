#include "ctamp/robot/ik.h"

#include <gtest/gtest.h>

#include <random>

#include "ctamp/robot/numeric_ik.h"

namespace ctamp {
namespace {

const std::filesystem::path kTestRobots = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "robots";

JointVector Filled(double v) { return JointVector::Constant(v); }

TEST(PickDistinctSolutionsTest, KeepsTheNearestThatAreApartFromTheClosestAndOneAnother) {
  const JointVector near = Filled(0.0);
  const JointVector closest = Filled(0.0);
  // Distances from near: 0.05 (same as closest), 0.5, 0.52 (same as 0.5), 1.0, 2.0.
  const std::vector<JointVector> candidates{
      Filled(2.0 / std::sqrt(7.0)), Filled(0.52 / std::sqrt(7.0)), Filled(0.05 / std::sqrt(7.0)),
      Filled(1.0 / std::sqrt(7.0)), Filled(0.5 / std::sqrt(7.0))};
  const std::vector<JointVector> picked = PickDistinctSolutions(candidates, near, closest, 2);
  ASSERT_EQ(picked.size(), 2u);
  EXPECT_NEAR(picked[0].norm(), 0.5, 1e-12);
  EXPECT_NEAR(picked[1].norm(), 1.0, 1e-12);
  EXPECT_EQ(PickDistinctSolutions(candidates, near, closest, 10).size(), 3u);
  EXPECT_TRUE(PickDistinctSolutions(candidates, near, closest, 0).empty());
}

// Every alternative is a solution of the pose within the limits, apart from the closest and
// from the others, and they come nearest first.
void ExpectValidAlternatives(const RobotModel& robot, Arm a, const IkSolver& ik, unsigned seed,
                             int min_found) {
  const ArmChain& chain = robot.arm(a);
  std::mt19937 rng(seed);
  int found = 0;
  for (int k = 0; k < 20; ++k) {
    const JointVector q = chain.RandomWithinLimits(&rng);
    const JointVector near = chain.RandomWithinLimits(&rng);
    const Eigen::Isometry3d X = robot.TcpPose(a, q);
    const std::optional<JointVector> closest = ik.SolveClosest(X, near);
    ASSERT_TRUE(closest.has_value());
    const std::vector<JointVector> others = ik.AlternativeSolutions(X, near, *closest, 6);
    EXPECT_LE(others.size(), 6u);
    found += static_cast<int>(others.size());
    for (std::size_t i = 0; i < others.size(); ++i) {
      EXPECT_TRUE(chain.WithinLimits(others[i]));
      const Eigen::Isometry3d Y = robot.TcpPose(a, others[i]);
      EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-6);
      EXPECT_LT(Eigen::AngleAxisd(Y.linear().transpose() * X.linear()).angle(), 1e-6);
      EXPECT_GE((others[i] - *closest).norm(), kDistinctSolutions);
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE((others[i] - others[j]).norm(), kDistinctSolutions);
        EXPECT_LE((others[j] - near).norm(), (others[i] - near).norm());
      }
    }
  }
  EXPECT_GE(found, min_found);
}

TEST(IkSolverTest, AnalyticAlternativesLieOnTheSelfMotion) {
  const RobotModel robot = RobotModel::LoadDefault();
  for (Arm a : kBothArms) {
    const std::unique_ptr<IkSolver> ik = MakeIkSolver(robot, a);
    ASSERT_TRUE(ik->IsAnalytic());
    // A 7-DoF arm has a circle of solutions: most poses have several distinct ones.
    ExpectValidAlternatives(robot, a, *ik, 5 + Index(a), 60);
  }
}

TEST(IkSolverTest, NumericAlternativesComeFromTheRestarts) {
  const RobotModel robot =
      RobotModel::Load(kTestRobots / "offset_arms.urdf", kTestRobots / "offset_arms.profile.yaml");
  const NumericIk ik(robot, Arm::kLeft);
  ExpectValidAlternatives(robot, Arm::kLeft, ik, 9, 20);
}

}  // namespace
}  // namespace ctamp
