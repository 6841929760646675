#include "ctamp/motion/path_planner.h"

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <thread>

#include "ctamp/common/error.h"
#include "ctamp/motion/fake_path_planner.h"
#include "ctamp/motion/joint_box_checker.h"
#include "ctamp/motion/ompl_path_planner.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

JointVector Q(double q0, double q1 = 0, double q2 = 0) {
  JointVector q = JointVector::Constant(0.1);
  q[0] = q0;
  q[1] = q1;
  q[2] = q2;
  return q;
}

// A wall across joint 0 at [-0.2, 0.2] over the whole range of the other joints, open where
// joint 1 lies in (gap_lo, gap_hi); no gap when gap_lo >= gap_hi.
std::vector<JointBox> Wall(double gap_lo, double gap_hi) {
  JointBox below{.lo = JointVector::Constant(-10), .hi = JointVector::Constant(10)};
  below.lo[0] = -0.2;
  below.hi[0] = 0.2;
  if (gap_lo >= gap_hi) return {below};
  JointBox above = below;
  below.hi[1] = gap_lo;
  above.lo[1] = gap_hi;
  return {below, above};
}

// Half the validity step at the default resolution for joint limits of +-pi: planning against
// boxes inflated by it keeps whole segments out of the original boxes.
const double kHalfStep = 0.5 * 0.005 * std::sqrt(7.0) * 2 * kPi;

PathRequest Request(const JointVector& from, const JointVector& to) {
  return {.arm = Arm::kLeft,
          .q_start = from,
          .q_goal = to,
          .lower = JointVector::Constant(-kPi),
          .upper = JointVector::Constant(kPi),
          .time_limit_s = 5.0,
          .seed = 42};
}

// Every waypoint within limits and valid, and every segment valid when sampled every 1 mrad.
void ExpectValidPath(const PathResult& result, const PathRequest& request,
                     const JointBoxChecker& checker) {
  ASSERT_TRUE(result.solved()) << result.BriefReport();
  ASSERT_GE(result.waypoints.size(), 2u);
  EXPECT_EQ(result.waypoints.front(), request.q_start);
  EXPECT_EQ(result.waypoints.back(), request.q_goal);
  for (const JointVector& q : result.waypoints) {
    EXPECT_TRUE((q.array() >= request.lower.array()).all()) << q.transpose();
    EXPECT_TRUE((q.array() <= request.upper.array()).all()) << q.transpose();
    EXPECT_FALSE(checker.InCollision(q)) << q.transpose();
  }
  for (std::size_t i = 1; i < result.waypoints.size(); ++i) {
    const JointVector& a = result.waypoints[i - 1];
    const JointVector& b = result.waypoints[i];
    const int n = std::max(1, static_cast<int>((b - a).norm() / 1e-3));
    for (int k = 0; k <= n; ++k) {
      ASSERT_FALSE(checker.InCollision(JointVector(a + (b - a) * (double(k) / n))))
          << "segment " << i;
    }
  }
}

TEST(OmplPathPlannerTest, SolvesFreeSpaceWithTheStraightLine) {
  const JointBoxChecker checker(Arm::kLeft);
  const OmplPathPlanner planner(checker);
  const PathRequest request = Request(Q(-1, 0.5, 2), Q(1.5, -2, -1));
  const PathResult result = planner.PlanPath(request);
  ExpectValidPath(result, request, checker);
  EXPECT_TRUE(result.straight_line);
  EXPECT_EQ(result.waypoints.size(), 2u);
  // Start, goal, and one check per 0.5% of the extent along the segment.
  const double extent = std::sqrt(7.0) * 2 * kPi;
  const double steps = (request.q_goal - request.q_start).norm() / (0.005 * extent);
  EXPECT_GE(result.validity_checks, static_cast<std::int64_t>(steps));
  EXPECT_EQ(result.validity_checks, checker.calls());
}

TEST(OmplPathPlannerTest, SolvesAWallWithAGapWithRrtConnect) {
  const JointBoxChecker checker(Arm::kLeft, Wall(0.5, 1.0));
  const JointBoxChecker padded(Arm::kLeft, Inflate(Wall(0.5, 1.0), kHalfStep));
  const OmplPathPlanner planner(padded);
  const PathRequest request = Request(Q(-1), Q(1));
  const PathResult result = planner.PlanPath(request);
  ExpectValidPath(result, request, checker);
  EXPECT_FALSE(result.straight_line);
  EXPECT_GT(result.waypoints.size(), 2u);
  // The path passes the wall through the gap.
  bool through_gap = false;
  for (const JointVector& q : result.waypoints) {
    through_gap |= std::abs(q[0]) <= 0.2 && q[1] > 0.5 && q[1] < 1.0;
  }
  for (std::size_t i = 1; i < result.waypoints.size() && !through_gap; ++i) {
    const JointVector& a = result.waypoints[i - 1];
    const JointVector& b = result.waypoints[i];
    if ((a[0] < -0.2 && b[0] > 0.2) || (a[0] > 0.2 && b[0] < -0.2)) {
      const double t = (0 - a[0]) / (b[0] - a[0]);
      const double q1 = a[1] + t * (b[1] - a[1]);
      through_gap = q1 > 0.5 && q1 < 1.0;
    }
  }
  EXPECT_TRUE(through_gap);
}

TEST(OmplPathPlannerTest, SolvesAWideGapWithPlainRrt) {
  const JointBoxChecker checker(Arm::kLeft, Wall(-0.5, 2.5));
  const JointBoxChecker padded(Arm::kLeft, Inflate(Wall(-0.5, 2.5), kHalfStep));
  const OmplPathPlanner planner(padded, {.algorithm = PlannerAlgorithm::kRrt});
  const PathRequest request = Request(Q(-1, -1), Q(1, -1));
  const PathResult result = planner.PlanPath(request);
  ExpectValidPath(result, request, checker);
  EXPECT_FALSE(result.straight_line);
}

TEST(OmplPathPlannerTest, WithoutTheStraightLineRrtConnectStillSolvesFreeSpace) {
  const JointBoxChecker checker(Arm::kLeft);
  const OmplPathPlanner planner(checker, {.try_straight_line = false});
  const PathRequest request = Request(Q(-1), Q(1));
  const PathResult result = planner.PlanPath(request);
  ExpectValidPath(result, request, checker);
  EXPECT_FALSE(result.straight_line);
}

TEST(OmplPathPlannerTest, ReportsAStartOrGoalInCollision) {
  const JointBoxChecker checker(Arm::kLeft, Wall(0.5, 1.0));
  const OmplPathPlanner planner(checker);
  const PathResult start = planner.PlanPath(Request(Q(0), Q(1)));
  EXPECT_EQ(start.status, PathStatus::kStartInvalid);
  EXPECT_TRUE(start.waypoints.empty());
  EXPECT_EQ(start.validity_checks, 1);
  const PathResult goal = planner.PlanPath(Request(Q(1), Q(0.1)));
  EXPECT_EQ(goal.status, PathStatus::kGoalInvalid);
  EXPECT_TRUE(goal.waypoints.empty());
  EXPECT_EQ(goal.validity_checks, 2);
}

TEST(OmplPathPlannerTest, ReportsAStartOrGoalOutsideTheJointLimits) {
  const JointBoxChecker checker(Arm::kLeft);
  const OmplPathPlanner planner(checker);
  EXPECT_EQ(planner.PlanPath(Request(Q(3.5), Q(1))).status, PathStatus::kStartInvalid);
  EXPECT_EQ(planner.PlanPath(Request(Q(1), Q(-3.5))).status, PathStatus::kGoalInvalid);
}

TEST(OmplPathPlannerTest, OnlyTheMovingArmIsReplacedInTheWorld) {
  // The right arm's configuration in the world lies in the box, but the left arm moves.
  const JointBoxChecker right_checker(Arm::kRight, Wall(0.5, 1.0));
  const OmplPathPlanner planner(right_checker);
  PathRequest request = Request(Q(-1), Q(1));
  request.world.q[Index(Arm::kRight)] = Q(0);
  EXPECT_EQ(planner.PlanPath(request).status, PathStatus::kStartInvalid);
  request.world.q[Index(Arm::kRight)] = Q(1);
  request.world.q[Index(Arm::kLeft)] = Q(0);  // ignored
  const PathResult result = planner.PlanPath(request);
  EXPECT_TRUE(result.straight_line) << result.BriefReport();
}

TEST(OmplPathPlannerTest, TimesOutOnAnImpossibleProblemWithinItsBudget) {
  const JointBoxChecker checker(Arm::kLeft, Wall(0, 0));
  const OmplPathPlanner planner(checker);
  PathRequest request = Request(Q(-1), Q(1));
  request.time_limit_s = 0.2;
  const PathResult result = planner.PlanPath(request);
  EXPECT_EQ(result.status, PathStatus::kTimeout);
  EXPECT_TRUE(result.waypoints.empty());
  EXPECT_FALSE(result.message.empty());
}

TEST(OmplPathPlannerTest, ObeysADeadlineThatHasPassed) {
  const JointBoxChecker checker(Arm::kLeft);
  const OmplPathPlanner planner(checker);
  PathRequest request = Request(Q(-1), Q(1));
  request.deadline = PathRequest::Clock::now() - std::chrono::seconds(1);
  const PathResult result = planner.PlanPath(request);
  EXPECT_EQ(result.status, PathStatus::kTimeout);
  EXPECT_EQ(result.validity_checks, 2);  // start and goal only
}

TEST(OmplPathPlannerTest, StopsAfterTheValidityCheckBudget) {
  const JointBoxChecker checker(Arm::kLeft, Wall(0, 0));
  const OmplPathPlanner planner(checker, {.max_validity_checks = 5000});
  const PathResult result = planner.PlanPath(Request(Q(-1), Q(1)));
  EXPECT_EQ(result.status, PathStatus::kTimeout);
  EXPECT_GE(result.validity_checks, 5000);
  // The budget is checked once per planner iteration, whose extensions cost at most a few
  // hundred checks here.
  EXPECT_LT(result.validity_checks, 6000);
  EXPECT_NE(result.message.find("validity checks"), std::string::npos);
}

TEST(OmplPathPlannerTest, SameRequestGivesTheSamePathWhateverWasPlannedBefore) {
  const JointBoxChecker checker(Arm::kLeft, Wall(0.5, 1.0));
  const OmplPathPlanner planner(checker);
  const PathRequest a = Request(Q(-1), Q(1));
  const PathRequest b = Request(Q(-1.5, 2), Q(1.2, -2));
  const PathResult first = planner.PlanPath(a);
  ASSERT_TRUE(first.solved());
  ASSERT_FALSE(first.straight_line);
  const PathResult other = planner.PlanPath(b);
  ASSERT_TRUE(other.solved());
  // Draw from OMPL's process-wide seed stream, as any other OMPL user in the process would.
  for (int i = 0; i < 10; ++i) ompl::RNG().uniform01();
  const PathResult again = planner.PlanPath(a);
  EXPECT_EQ(again.waypoints, first.waypoints);
  EXPECT_EQ(again.validity_checks, first.validity_checks);
  // A second planner, as in another run of the program, agrees too.
  const OmplPathPlanner fresh(checker);
  EXPECT_EQ(fresh.PlanPath(a).waypoints, first.waypoints);
  // Another run seed explores differently.
  PathRequest reseeded = a;
  reseeded.seed = 43;
  const PathResult different = planner.PlanPath(reseeded);
  ASSERT_TRUE(different.solved());
  EXPECT_NE(different.waypoints, first.waypoints);
}

TEST(OmplPathPlannerTest, ConcurrentCallsGiveTheSequentialResults) {
  const JointBoxChecker checker(Arm::kLeft, Wall(0.5, 1.0));
  const OmplPathPlanner planner(checker);
  const PathRequest a = Request(Q(-1), Q(1));
  const PathRequest b = Request(Q(1.5, 2), Q(-1.2, -2));
  const JointPath expected_a = planner.PlanPath(a).waypoints;
  const JointPath expected_b = planner.PlanPath(b).waypoints;
  ASSERT_FALSE(expected_a.empty());
  ASSERT_FALSE(expected_b.empty());
  for (int round = 0; round < 3; ++round) {
    JointPath got_a, got_b;
    std::thread ta([&] { got_a = planner.PlanPath(a).waypoints; });
    std::thread tb([&] { got_b = planner.PlanPath(b).waypoints; });
    ta.join();
    tb.join();
    EXPECT_EQ(got_a, expected_a);
    EXPECT_EQ(got_b, expected_b);
  }
}

TEST(OmplPathPlannerTest, RejectsMalformedRequestsAndOptions) {
  const JointBoxChecker checker(Arm::kLeft);
  const OmplPathPlanner planner(checker);
  PathRequest nan = Request(Q(-1), Q(1));
  nan.q_start[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)planner.PlanPath(nan), InputError);
  PathRequest limits = Request(Q(-1), Q(1));
  limits.lower[2] = 1;
  limits.upper[2] = 0;
  EXPECT_THROW((void)planner.PlanPath(limits), InputError);
  PathRequest budget = Request(Q(-1), Q(1));
  budget.time_limit_s = 0;
  EXPECT_THROW((void)planner.PlanPath(budget), InputError);
  EXPECT_THROW(OmplPathPlanner(checker, {.validity_resolution = 0}), InputError);
  EXPECT_THROW(OmplPathPlanner(checker, {.range = -1}), InputError);
  EXPECT_THROW(OmplPathPlanner(checker, {.goal_bias = 1.5}), InputError);
  EXPECT_THROW(OmplPathPlanner(checker, {.max_validity_checks = -1}), InputError);
}

TEST(PathSeedTest, DependsOnSeedArmAndOrderButNotOnTheSignOfZero) {
  const JointVector a = Q(0.3, 0.0), b = Q(-1.0, 2.0);
  const std::uint64_t s = PathSeed(7, Arm::kLeft, a, b);
  EXPECT_EQ(s, PathSeed(7, Arm::kLeft, a, b));
  EXPECT_NE(s, PathSeed(8, Arm::kLeft, a, b));
  EXPECT_NE(s, PathSeed(7, Arm::kRight, a, b));
  EXPECT_NE(s, PathSeed(7, Arm::kLeft, b, a));
  EXPECT_NE(s, PathSeed(7, Arm::kLeft, a, Q(-1.0, 2.0 + 1e-15)));
  EXPECT_EQ(s, PathSeed(7, Arm::kLeft, Q(0.3, -0.0), b));
}

TEST(PathLengthTest, SumsSegmentLengths) {
  EXPECT_EQ(PathLength({}), 0);
  EXPECT_EQ(PathLength({Q(1)}), 0);
  EXPECT_DOUBLE_EQ(PathLength({Q(0), Q(3), Q(3, 4)}), 7.0);
}

TEST(MakeArmValidityTest, ReplacesOnlyTheMovingArm) {
  const JointBoxChecker checker(Arm::kRight, Wall(0, 0));
  WorldState world;
  world.q[Index(Arm::kLeft)] = Q(0);
  const JointValidityFn right = MakeArmValidity(checker, world, Arm::kRight);
  EXPECT_FALSE(right(Q(0)));
  EXPECT_TRUE(right(Q(1)));
  world.q[Index(Arm::kRight)] = Q(0);
  const JointValidityFn left = MakeArmValidity(checker, world, Arm::kLeft);
  EXPECT_FALSE(left(Q(1)));  // the right arm stays in the wall
}

TEST(FakePathPlannerTest, FollowsItsRuleAndRecordsRequests) {
  const FakePathPlanner fake(FakePathPlanner::FailTowards({Q(1)}, PathStatus::kGoalInvalid));
  const PathResult ok = fake.PlanPath(Request(Q(0), Q(2)));
  EXPECT_TRUE(ok.solved());
  EXPECT_EQ(ok.waypoints, (JointPath{Q(0), Q(2)}));
  const PathResult bad = fake.PlanPath(Request(Q(0), Q(1)));
  EXPECT_EQ(bad.status, PathStatus::kGoalInvalid);
  EXPECT_TRUE(bad.waypoints.empty());
  ASSERT_EQ(fake.calls(), 2u);
  EXPECT_EQ(fake.requests()[1].q_goal, Q(1));
  PathRequest nan = Request(Q(0), Q(1));
  nan.q_goal[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)fake.PlanPath(nan), InputError);
}

TEST(PathStatusTest, HasNames) {
  EXPECT_EQ(ToString(PathStatus::kSolved), "solved");
  EXPECT_EQ(ToString(PathStatus::kStartInvalid), "start_invalid");
  EXPECT_EQ(ToString(PathStatus::kGoalInvalid), "goal_invalid");
  EXPECT_EQ(ToString(PathStatus::kTimeout), "timeout");
  EXPECT_EQ(ToString(PlannerAlgorithm::kRrtConnect), "rrt_connect");
}

}  // namespace
}  // namespace ctamp
