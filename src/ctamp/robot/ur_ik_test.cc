#include "ctamp/robot/ur_ik.h"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "ctamp/robot/numeric_ik.h"
#include "ctamp/robot/srs_ik.h"

namespace ctamp {
namespace {

const std::filesystem::path kUrDir = std::filesystem::path(CTAMP_DATA_DIR) / "robots" / "ur_dual";
const std::filesystem::path kUrdf = kUrDir / "ur_dual.urdf";
const std::filesystem::path kProfile = kUrDir / "ur_dual.profile.yaml";
constexpr double kTwoPi = 2 * std::numbers::pi;

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The shipped UR-like robot with each `from` replaced by its `to` in its URDF (every
// occurrence).
RobotModel EditedUrRobot(std::initializer_list<std::pair<std::string, std::string>> edits) {
  std::string text = ReadText(kUrdf);
  for (const auto& [from, to] : edits) {
    std::size_t count = 0;
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      text.replace(at, from.size(), to);
      at += to.size();
      ++count;
    }
    EXPECT_GT(count, 0u) << from;
  }
  return RobotModel::Parse(text, kUrdf, ReadText(kProfile), kProfile);
}

bool SamePose(const Eigen::Isometry3d& X, const Eigen::Isometry3d& Y) {
  return (X.translation() - Y.translation()).norm() < 1e-7 &&
         Eigen::AngleAxisd(X.linear().transpose() * Y.linear()).angle() < 1e-7;
}

// The joint-space distance with every joint difference taken modulo whole turns.
double WrappedDistance(const JointVector& a, const JointVector& b) {
  JointVector d = a - b;
  for (int i = 0; i < kArmDofs; ++i) d[i] = std::remainder(d[i], kTwoPi);
  return d.norm();
}

TEST(UrIkTest, DetectsTheUrLikeArmsAndNotTheSrsOnes) {
  const RobotModel ur = RobotModel::Load(kUrdf, kProfile);
  for (Arm a : kBothArms) {
    EXPECT_EQ(ur.arm(a).dofs, 6);
    const std::optional<UrGeometry> g = DetectUrGeometry(ur, a);
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR((g->point[2] - g->point[1]).norm(), 0.425, 1e-9);  // UR5e's a2
    EXPECT_FALSE(DetectSrsGeometry(ur, a).has_value());
    const std::unique_ptr<IkSolver> ik = MakeIkSolver(ur, a);
    EXPECT_NE(dynamic_cast<const AnalyticUrIk*>(ik.get()), nullptr);
    EXPECT_EQ(ik->Name(), "analytic_ur");
  }
  const RobotModel srs = RobotModel::LoadDefault();
  for (Arm a : kBothArms) EXPECT_FALSE(DetectUrGeometry(srs, a).has_value());
}

TEST(UrIkTest, WristAxesThatDoNotMeetAreNotUrLike) {
  // Joint 6's origin moved 2 cm off axis 5: axes 5 and 6 no longer meet.
  const RobotModel robot = EditedUrRobot({{R"(xyz="0 0 0.0997" rpy="-1.5707963267949 0 0")",
                                           R"(xyz="0.02 0 0.0997" rpy="-1.5707963267949 0 0")"}});
  for (Arm a : kBothArms) {
    EXPECT_FALSE(DetectUrGeometry(robot, a).has_value());
    EXPECT_EQ(MakeIkSolver(robot, a)->Name(), "numeric");
  }
}

TEST(UrIkTest, FindsEveryBranchOfRandomConfigurations) {
  const RobotModel robot = RobotModel::Load(kUrdf, kProfile);
  int eight = 0, total = 0;
  constexpr int kSamples = 300;
  for (Arm a : kBothArms) {
    const AnalyticUrIk ik(robot, a, *DetectUrGeometry(robot, a));
    const ArmChain& chain = robot.arm(a);
    std::mt19937 rng(7 + Index(a));
    for (int k = 0; k < kSamples; ++k) {
      const JointVector q = chain.RandomWithinLimits(&rng);
      const Eigen::Isometry3d X = robot.TcpPose(a, q);
      const std::vector<JointVector> branches = ik.Branches(X, q);
      ASSERT_FALSE(branches.empty()) << k;
      ASSERT_LE(branches.size(), 8u);
      // The configuration the pose came from is one of the branches, exactly (wrapped near
      // itself), and the nearest: SolveClosest returns it.
      EXPECT_LT((branches.front() - q).norm(), 1e-6) << k;
      const std::optional<JointVector> closest = ik.SolveClosest(X, q);
      ASSERT_TRUE(closest.has_value());
      EXPECT_LT((*closest - q).norm(), 1e-6) << k;
      EXPECT_TRUE(ik.HasSolution(X));
      for (std::size_t b = 0; b < branches.size(); ++b) {
        EXPECT_TRUE(SamePose(robot.TcpPose(a, branches[b]), X)) << k << " branch " << b;
        EXPECT_TRUE(chain.WithinLimits(branches[b])) << k;
        EXPECT_EQ(branches[b][6], 0.0);
        for (std::size_t c = 0; c < b; ++c) {
          EXPECT_GT(WrappedDistance(branches[b], branches[c]), 1e-6) << "duplicate branch";
        }
      }
      eight += branches.size() == 8;
      total += 1;
    }
  }
  // A generic pose of a UR-like arm has up to 8 branches (some may be out of reach: the wrist
  // point moves with the q1 and q5 choices); with limits of +-2 pi (+-pi for the elbow) none
  // is lost to the limits (75 % of these poses show all 8).
  EXPECT_GT(eight, total * 2 / 3);
}

TEST(UrIkTest, AlternativesAreTheOtherBranches) {
  const RobotModel robot = RobotModel::Load(kUrdf, kProfile);
  const AnalyticUrIk ik(robot, Arm::kLeft, *DetectUrGeometry(robot, Arm::kLeft));
  std::mt19937 rng(3);
  int checked = 0;
  for (int k = 0; k < 50; ++k) {
    const JointVector q = robot.arm(Arm::kLeft).RandomWithinLimits(&rng);
    const Eigen::Isometry3d X = robot.TcpPose(Arm::kLeft, q);
    const std::vector<JointVector> branches = ik.Branches(X, q);
    const std::vector<JointVector> alternatives = ik.AlternativeSolutions(X, q, q, 16);
    EXPECT_EQ(alternatives, PickDistinctSolutions(branches, q, q, 16));
    if (branches.size() == 8) {
      ++checked;
      EXPECT_GE(alternatives.size(), 3u) << k;
    }
    for (const JointVector& alt : alternatives) {
      EXPECT_TRUE(SamePose(robot.TcpPose(Arm::kLeft, alt), X));
      EXPECT_GE((alt - q).norm(), kDistinctSolutions);
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(UrIkTest, RespectsNarrowJointLimits) {
  // Limits of +-2.5 rad on every joint: many branches fall outside them.
  const RobotModel robot =
      EditedUrRobot({{"6.28318530717959\"", "2.5\""}, {"3.14159265358979\"", "2.5\""}});
  const RobotModel wide = RobotModel::Load(kUrdf, kProfile);
  const ArmChain& chain = robot.arm(Arm::kRight);
  ASSERT_DOUBLE_EQ(chain.joints[0].upper, 2.5);
  ASSERT_DOUBLE_EQ(chain.joints[2].upper, 2.5);
  const AnalyticUrIk ik(robot, Arm::kRight, *DetectUrGeometry(robot, Arm::kRight));
  const AnalyticUrIk wide_ik(wide, Arm::kRight, *DetectUrGeometry(wide, Arm::kRight));
  std::mt19937 rng(11);
  int fewer = 0, none = 0;
  for (int k = 0; k < 200; ++k) {
    const JointVector q = wide.arm(Arm::kRight).RandomWithinLimits(&rng);
    const Eigen::Isometry3d X = wide.TcpPose(Arm::kRight, q);
    const JointVector mid = JointVector::Zero();
    const std::vector<JointVector> narrow = ik.Branches(X, mid);
    const std::vector<JointVector> all = wide_ik.Branches(X, mid);
    // Exactly the branches whose angles, moved by whole turns, fit the narrow limits.
    std::size_t fitting = 0;
    for (const JointVector& b : all) {
      bool fits = true;
      for (int i = 0; i < 6; ++i) {
        const double w = std::remainder(b[i], kTwoPi);
        fits = fits && std::abs(w) <= 2.5;
      }
      fitting += fits;
    }
    EXPECT_EQ(narrow.size(), fitting) << k;
    EXPECT_EQ(ik.HasSolution(X), fitting > 0) << k;
    for (const JointVector& b : narrow) {
      EXPECT_TRUE(chain.WithinLimits(b));
      EXPECT_TRUE(SamePose(robot.TcpPose(Arm::kRight, b), X));
    }
    fewer += narrow.size() < all.size();
    none += narrow.empty();
  }
  EXPECT_GT(fewer, 50);
  EXPECT_GT(none, 10);
  EXPECT_LT(none, 190);
}

TEST(UrIkTest, RejectsUnreachablePoses) {
  const RobotModel robot = RobotModel::Load(kUrdf, kProfile);
  const AnalyticUrIk ik(robot, Arm::kLeft, *DetectUrGeometry(robot, Arm::kLeft));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = robot.ArmBasePose(Arm::kLeft).translation() + Eigen::Vector3d(1.5, 0, 0);
  EXPECT_FALSE(ik.HasSolution(X));
  EXPECT_FALSE(ik.SolveClosest(X, JointVector::Zero()).has_value());
  EXPECT_TRUE(ik.Branches(X, JointVector::Zero()).empty());
}

TEST(UrIkTest, NumericSolverFindsOnlyAnalyticBranchesOnOtherSixJointArms) {
  // The numeric solver is what a 6R arm that is not UR-like gets. On the UR-like arm every
  // solution it converges to must be one of the analytic branches, and its restarts must
  // reach several of them.
  const RobotModel robot = RobotModel::Load(kUrdf, kProfile);
  const NumericIk numeric(robot, Arm::kLeft);
  const AnalyticUrIk exact(robot, Arm::kLeft, *DetectUrGeometry(robot, Arm::kLeft));
  std::mt19937 rng(5);
  int solved = 0, several = 0;
  constexpr int kSamples = 20;
  for (int k = 0; k < kSamples; ++k) {
    const JointVector q = robot.arm(Arm::kLeft).RandomWithinLimits(&rng);
    const Eigen::Isometry3d X = robot.TcpPose(Arm::kLeft, q);
    const std::vector<JointVector> branches = exact.Branches(X, q);
    const std::optional<JointVector> closest = numeric.SolveClosest(X, JointVector::Zero());
    if (!closest) continue;
    ++solved;
    std::vector<JointVector> found = numeric.AlternativeSolutions(X, *closest, *closest, 16);
    found.push_back(*closest);
    for (const JointVector& s : found) {
      EXPECT_TRUE(SamePose(robot.TcpPose(Arm::kLeft, s), X));
      EXPECT_EQ(s[6], 0.0);
      double nearest = 1e9;
      for (const JointVector& b : branches) nearest = std::min(nearest, WrappedDistance(s, b));
      EXPECT_LT(nearest, 1e-6) << k;
    }
    several += found.size() >= 3;
  }
  EXPECT_GT(solved, kSamples * 3 / 4);
  EXPECT_GT(several, kSamples / 2);
}

}  // namespace
}  // namespace ctamp
