#include "ctamp/robot/srs_ik.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ctamp/common/data_dir.h"

namespace ctamp {
namespace {

std::string Text(const std::filesystem::path& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

double RotationError(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

class SrsIkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { robot_ = new RobotModel(RobotModel::LoadDefault()); }
  static void TearDownTestSuite() { delete robot_; }
  static const RobotModel& robot() { return *robot_; }
  static AnalyticSrsIk Solver(Arm a) {
    const std::optional<SrsGeometry> g = DetectSrsGeometry(robot(), a);
    EXPECT_TRUE(g.has_value());
    return AnalyticSrsIk(robot(), a, *g);
  }
  static RobotModel* robot_;
};
RobotModel* SrsIkTest::robot_ = nullptr;

TEST_F(SrsIkTest, DetectsDefaultArmsAsSrsWithJustinLengths) {
  for (Arm a : kBothArms) {
    const std::optional<SrsGeometry> g = DetectSrsGeometry(robot(), a);
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR(g->d_se, 0.40, 1e-12);
    EXPECT_NEAR(g->d_ew, 0.39, 1e-12);
    EXPECT_NEAR(g->X_7T.translation().norm(), 0.218, 1e-12);
    EXPECT_TRUE(MakeIkSolver(robot(), a)->IsAnalytic());
  }
}

TEST_F(SrsIkTest, CanonicalChainReproducesUrdfForwardKinematics) {
  std::mt19937 rng(3);
  for (Arm a : kBothArms) {
    const SrsGeometry g = *DetectSrsGeometry(robot(), a);
    for (int k = 0; k < 50; ++k) {
      const JointVector q = robot().arm(a).RandomWithinLimits(&rng);
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int i = 0; i < kArmDofs; ++i) {
        const Eigen::Vector3d axis =
            (i % 2 == 0) ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
        R = R * Eigen::AngleAxisd(g.sign[i] * q[i], axis).toRotationMatrix();
        if (i == 2) p += R * Eigen::Vector3d(0, 0, g.d_se);
        if (i == 3) p += R * Eigen::Vector3d(0, 0, g.d_ew);
      }
      Eigen::Isometry3d X_C7 = Eigen::Isometry3d::Identity();
      X_C7.linear() = R;
      X_C7.translation() = p;
      EXPECT_TRUE((g.X_WC * X_C7 * g.X_7T).isApprox(robot().TcpPose(a, q), 1e-12));
    }
  }
}

TEST_F(SrsIkTest, RoundTripsRandomConfigurationsOnBothArms) {
  for (Arm a : kBothArms) {
    const AnalyticSrsIk ik = Solver(a);
    const ArmChain& chain = robot().arm(a);
    const JointVector mid = 0.5 * (chain.LowerLimits() + chain.UpperLimits());
    for (unsigned seed = 1; seed <= 10; ++seed) {
      std::mt19937 rng(seed);
      for (int k = 0; k < 100; ++k) {
        const JointVector q = chain.RandomWithinLimits(&rng);
        const Eigen::Isometry3d X = robot().TcpPose(a, q);
        ASSERT_TRUE(ik.HasSolution(X)) << "seed " << seed << " k " << k;
        // Near the original configuration: the closest solution is the configuration itself.
        const std::optional<JointVector> same = ik.SolveClosest(X, q);
        ASSERT_TRUE(same.has_value());
        EXPECT_LT((*same - q).norm(), 1e-6) << "seed " << seed << " k " << k;
        // Near mid-range: some other solution, still exact and within limits.
        const std::optional<JointVector> other = ik.SolveClosest(X, mid);
        ASSERT_TRUE(other.has_value());
        EXPECT_TRUE(chain.WithinLimits(*other));
        const Eigen::Isometry3d Y = robot().TcpPose(a, *other);
        EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-9);
        EXPECT_LT(RotationError(Y.linear(), X.linear()), 1e-9);
        EXPECT_LE((*other - mid).norm(), (q - mid).norm() + 1e-6)
            << "seed " << seed << " k " << k << " q " << q.transpose() << " other "
            << other->transpose();
      }
    }
  }
}

TEST_F(SrsIkTest, RejectsPosesBeyondReach) {
  const AnalyticSrsIk ik = Solver(Arm::kLeft);
  Eigen::Isometry3d X = robot().TcpPose(Arm::kLeft, JointVector::Zero());
  EXPECT_TRUE(ik.HasSolution(X));  // fully stretched, q4 = 0 within limits
  const Eigen::Vector3d out = X.linear().col(2);
  X.translation() += 1e-6 * out;
  EXPECT_FALSE(ik.HasSolution(X));
  EXPECT_FALSE(ik.SolveClosest(X, JointVector::Zero()).has_value());
  EXPECT_TRUE(ik.FeasibleIntervals(X).empty());
  X.translation() = robot().ArmBasePose(Arm::kLeft).translation();  // wrist far too close
  EXPECT_FALSE(ik.HasSolution(X));
}

// A dense psi scan over every branch: the sampled ground truth for the exact test.
bool ScanHasSolution(const AnalyticSrsIk& ik, const Eigen::Isometry3d& X, int samples) {
  return !ik.SampledSolutions(X, samples).empty();
}

TEST_F(SrsIkTest, ExistenceAgreesWithDensePsiScanOnRandomPoses) {
  // Random TCP poses around the arm: positions in a box around the shoulder, uniform
  // rotations. The exact test must accept whenever the scan finds a solution, and every pose
  // it accepts must have a solution that SolveClosest finds and verifies by FK.
  for (Arm a : kBothArms) {
    const AnalyticSrsIk ik = Solver(a);
    const Eigen::Vector3d S = robot().ArmBasePose(a).translation();
    std::mt19937 rng(11 + Index(a));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int accepted = 0, scan_accepted = 0;
    for (int k = 0; k < 400; ++k) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = S + Eigen::Vector3d(u(rng), u(rng), u(rng));
      X.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                       .toRotationMatrix();
      const bool exact = ik.HasSolution(X);
      const bool scan = ScanHasSolution(ik, X, 2000);
      accepted += exact;
      scan_accepted += scan;
      if (scan) EXPECT_TRUE(exact) << k;
      if (exact) {
        const std::optional<JointVector> q = ik.SolveClosest(X, JointVector::Zero());
        ASSERT_TRUE(q.has_value()) << k;
        EXPECT_TRUE(robot().arm(a).WithinLimits(*q));
        EXPECT_TRUE(robot().TcpPose(a, *q).isApprox(X, 1e-9));
        EXPECT_FALSE(ik.FeasibleIntervals(X).empty());
      } else {
        EXPECT_TRUE(ik.FeasibleIntervals(X).empty());
      }
    }
    // Exact accepts a superset of the scan, and the scan misses only thin arcs.
    EXPECT_GE(accepted, scan_accepted);
    EXPECT_LE(accepted - scan_accepted, accepted / 20 + 1);
    EXPECT_GT(accepted, 20);
  }
}

TEST_F(SrsIkTest, FeasibleIntervalsContainOnlySolutions) {
  const AnalyticSrsIk ik = Solver(Arm::kRight);
  const ArmChain& chain = robot().arm(Arm::kRight);
  std::mt19937 rng(5);
  for (int k = 0; k < 50; ++k) {
    const JointVector q = chain.RandomWithinLimits(&rng);
    const Eigen::Isometry3d X = robot().TcpPose(Arm::kRight, q);
    const std::vector<ArmAngleInterval> arcs = ik.FeasibleIntervals(X);
    ASSERT_FALSE(arcs.empty());
    // Every sampled solution lies in an arc of its branch, and vice versa at arc midpoints.
    for (const ArmAngleSolution& s : ik.SampledSolutions(X, 90)) {
      EXPECT_TRUE(chain.WithinLimits(s.q));
      EXPECT_TRUE(robot().TcpPose(Arm::kRight, s.q).isApprox(X, 1e-9));
      bool inside = false;
      for (const ArmAngleInterval& r : arcs) {
        if (r.elbow != s.elbow || r.shoulder != s.shoulder || r.wrist != s.wrist) continue;
        for (double shift : {0.0, 2 * M_PI, -2 * M_PI}) {
          inside = inside || (s.psi + shift >= r.lo - 1e-9 && s.psi + shift <= r.hi + 1e-9);
        }
      }
      EXPECT_TRUE(inside) << "psi " << s.psi;
    }
    for (const ArmAngleInterval& r : arcs) {
      EXPECT_GE(r.lo, -M_PI);
      EXPECT_LT(r.lo, M_PI);
      EXPECT_GT(r.hi, r.lo);
    }
  }
}

TEST_F(SrsIkTest, PoseJustOutsideAJointLimitIsRejected) {
  // Wrist joint 6 range [-45, 80] degrees. With the arm straight up to the wrist (q2..q5 = 0
  // keeps every z axis on one line), bending q6 beyond +80 degrees gives a pose no other
  // configuration reaches: the flange direction relative to the forearm is the q6 angle, and
  // the forearm is the shoulder-wrist line only when the elbow is straight, which q4 = 0 forces
  // at full stretch.
  const AnalyticSrsIk ik = Solver(Arm::kLeft);
  const ArmChain& chain = robot().arm(Arm::kLeft);
  JointVector q = JointVector::Zero();
  q[5] = chain.joints[5].upper - 1e-3;
  EXPECT_TRUE(ik.HasSolution(robot().TcpPose(Arm::kLeft, q)));
  q[5] = chain.joints[5].upper + 1e-3;
  EXPECT_FALSE(ik.HasSolution(robot().TcpPose(Arm::kLeft, q)));
  q[5] = chain.joints[5].lower - 1e-3;
  EXPECT_FALSE(ik.HasSolution(robot().TcpPose(Arm::kLeft, q)));
  q[5] = chain.joints[5].lower + 1e-3;
  EXPECT_TRUE(ik.HasSolution(robot().TcpPose(Arm::kLeft, q)));
}

TEST_F(SrsIkTest, SolveClosestPrefersTheNearBranch) {
  const AnalyticSrsIk ik = Solver(Arm::kLeft);
  JointVector q;
  q << 0.4, 0.8, -0.3, 1.2, 0.5, 0.6, 0.2;
  const Eigen::Isometry3d X = robot().TcpPose(Arm::kLeft, q);
  // The elbow-flipped twin of q: the same pose with q4 negated.
  int twins = 0;
  for (const ArmAngleSolution& s : ik.SampledSolutions(X, 360)) twins += s.q[3] < 0;
  EXPECT_GT(twins, 0);
  JointVector near = q;
  near[3] = -q[3];
  const std::optional<JointVector> a = ik.SolveClosest(X, q);
  ASSERT_TRUE(a.has_value());
  EXPECT_GT((*a)[3], 0);
  const std::optional<JointVector> b = ik.SolveClosest(X, near);
  ASSERT_TRUE(b.has_value());
  EXPECT_LT((*b)[3], 0);
}

// The closest solution against a dense scan of the arm angle (3600 angles, every branch) on
// 300 random poses: on the default arms, whose limits let SolveClosest evaluate both joint
// groups as SSE2 pairs, and on a copy whose joints 1 and 5 turn a full circle, where it takes
// the scalar path (GroupAt). The search settles in another local minimum now and then (98% and
// 99% of these poses are within 1e-3 rad of the scan); the share of those within 1e-3 rad, and
// the median excess over the scan, in *median.
double ClosenessShare(const RobotModel& robot, double* median) {
  const std::optional<SrsGeometry> g = DetectSrsGeometry(robot, Arm::kLeft);
  EXPECT_TRUE(g.has_value());
  const AnalyticSrsIk ik(robot, Arm::kLeft, *g);
  const ArmChain& c = robot.arm(Arm::kLeft);
  const JointVector near = 0.5 * (c.LowerLimits() + c.UpperLimits());
  std::mt19937 rng(11);
  constexpr int kPoses = 300;
  int close = 0;
  std::vector<double> excess;
  for (int k = 0; k < kPoses; ++k) {
    const Eigen::Isometry3d X = robot.TcpPose(Arm::kLeft, c.RandomWithinLimits(&rng));
    const std::optional<JointVector> q = ik.SolveClosest(X, near);
    EXPECT_TRUE(q.has_value());
    if (!q) continue;
    EXPECT_LT((robot.TcpPose(Arm::kLeft, *q).translation() - X.translation()).norm(), 1e-9);
    double dense = std::numeric_limits<double>::infinity();
    for (const ArmAngleSolution& s : ik.SampledSolutions(X, 3600)) {
      dense = std::min(dense, (s.q - near).norm());
    }
    const double d = (*q - near).norm() - dense;
    excess.push_back(d);
    close += d < 1e-3;
  }
  std::sort(excess.begin(), excess.end());
  *median = excess[excess.size() / 2];
  return static_cast<double>(close) / kPoses;
}

TEST_F(SrsIkTest, SolveClosestIsAsCloseAsADenseScanOnMostPoses) {
  double median = 0;
  const double share = ClosenessShare(robot(), &median);
  EXPECT_GT(share, 0.93);
  EXPECT_LT(median, 1e-6);
  // The same arms with joints 1 and 5 unlimited within a turn.
  const std::filesystem::path dir = DataDir() / "robots";
  std::string text = Text(dir / "justin_torso.urdf");
  for (const std::string joint : {"left_arm_joint1", "left_arm_joint5"}) {
    const std::size_t at = text.find("<limit lower=", text.find("\"" + joint + "\""));
    ASSERT_NE(at, std::string::npos);
    const std::size_t end = text.find("effort=", at);
    text.replace(at, end - at, "<limit lower=\"-3.14159265358979\" upper=\"3.14159265358979\" ");
  }
  const RobotModel wide =
      RobotModel::Parse(text, "wide.urdf", Text(dir / "justin_torso.profile.yaml"), "profile");
  const double wide_share = ClosenessShare(wide, &median);
  EXPECT_GT(wide_share, 0.93);
  EXPECT_LT(median, 1e-6);
}

}  // namespace
}  // namespace ctamp
