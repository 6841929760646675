#include "ctamp/motion/smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "ctamp/common/error.h"
#include "ctamp/motion/joint_box_checker.h"
#include "ctamp/motion/ompl_path_planner.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

JointVector Q(double q0, double q1 = 0) {
  JointVector q = JointVector::Constant(0.1);
  q[0] = q0;
  q[1] = q1;
  return q;
}

const JointVector kLower = JointVector::Constant(-kPi);
const JointVector kUpper = JointVector::Constant(kPi);

// Half the validity step at the default resolution for joint limits of +-pi: planning and
// smoothing against boxes inflated by it keeps whole segments out of the original boxes.
const double kHalfStep = 0.5 * 0.005 * std::sqrt(7.0) * 2 * kPi;

// A wall across joint 0 at [-0.2, 0.2], open where joint 1 lies in (0.5, 1.0).
std::vector<JointBox> WallWithGap() {
  JointBox below{.lo = JointVector::Constant(-10), .hi = JointVector::Constant(10)};
  below.lo[0] = -0.2;
  below.hi[0] = 0.2;
  JointBox above = below;
  below.hi[1] = 0.5;
  above.lo[1] = 1.0;
  return {below, above};
}

bool SegmentsValid(const JointPath& path, const JointBoxChecker& checker) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const JointVector& a = path[i - 1];
    const JointVector& b = path[i];
    const int n = std::max(1, static_cast<int>((b - a).norm() / 1e-3));
    for (int k = 0; k <= n; ++k) {
      if (checker.InCollision(JointVector(a + (b - a) * (double(k) / n)))) return false;
    }
  }
  return true;
}

JointPath PlannedPath(const JointBoxChecker& checker, std::uint64_t seed) {
  const OmplPathPlanner planner(checker);
  const PathResult result = planner.PlanPath({.q_start = Q(-1.5),
                                              .q_goal = Q(1.5),
                                              .lower = kLower,
                                              .upper = kUpper,
                                              .time_limit_s = 5,
                                              .seed = seed});
  EXPECT_TRUE(result.solved() && !result.straight_line) << result.BriefReport();
  return result.waypoints;
}

TEST(SmoothPathTest, SmoothedPathIsValidNotLongerWithTheSameEndpoints) {
  const JointBoxChecker checker(Arm::kLeft, WallWithGap());
  const JointBoxChecker padded(Arm::kLeft, Inflate(WallWithGap(), kHalfStep));
  for (std::uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    const JointPath raw = PlannedPath(padded, seed);
    ASSERT_TRUE(SegmentsValid(raw, checker));
    const SmoothingSummary s = SmoothPath(raw, MakeArmValidity(padded, WorldState{}, Arm::kLeft),
                                          kLower, kUpper, {.seed = seed});
    ASSERT_GE(s.waypoints.size(), 2u);
    EXPECT_EQ(s.waypoints.front(), raw.front());
    EXPECT_EQ(s.waypoints.back(), raw.back());
    EXPECT_TRUE(SegmentsValid(s.waypoints, checker)) << "seed " << seed;
    // A raw RRTConnect path always has a detour to cut.
    EXPECT_LT(s.length_after, s.length_before) << s.BriefReport() << " raw " << raw.size();
    EXPECT_DOUBLE_EQ(s.length_before, PathLength(raw));
    EXPECT_DOUBLE_EQ(s.length_after, PathLength(s.waypoints));
    EXPECT_GT(s.validity_checks, 0);
    EXPECT_GE(s.rounds, 1);
    for (const JointVector& q : s.waypoints) {
      EXPECT_TRUE((q.array() >= kLower.array()).all() && (q.array() <= kUpper.array()).all());
    }
  }
}

TEST(SmoothPathTest, ShortensADetourInFreeSpaceToNearlyTheStraightLine) {
  const JointBoxChecker free(Arm::kLeft);
  const JointPath detour = {Q(-1, 0), Q(-0.5, 2), Q(0, -2), Q(0.5, 2), Q(1, 0)};
  const SmoothingSummary s =
      SmoothPath(detour, MakeArmValidity(free, WorldState{}, Arm::kLeft), kLower, kUpper);
  EXPECT_NEAR(s.length_after, (Q(1) - Q(-1)).norm(), 1e-6);
  EXPECT_LT(s.length_after, 0.5 * s.length_before);
}

TEST(SmoothPathTest, IsReproducibleForTheSameSeed) {
  const JointBoxChecker checker(Arm::kLeft, WallWithGap());
  const JointPath raw = PlannedPath(checker, 5);
  const JointValidityFn valid = MakeArmValidity(checker, WorldState{}, Arm::kLeft);
  const SmoothingSummary a = SmoothPath(raw, valid, kLower, kUpper, {.seed = 9});
  SmoothPath(PlannedPath(checker, 6), valid, kLower, kUpper, {.seed = 10}).waypoints.clear();
  const SmoothingSummary b = SmoothPath(raw, valid, kLower, kUpper, {.seed = 9});
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.validity_checks, b.validity_checks);
}

TEST(SmoothPathTest, LeavesShortPathsAlone) {
  const JointBoxChecker free(Arm::kLeft);
  const JointValidityFn valid = MakeArmValidity(free, WorldState{}, Arm::kLeft);
  const SmoothingSummary one = SmoothPath({Q(1)}, valid, kLower, kUpper);
  EXPECT_EQ(one.waypoints, (JointPath{Q(1)}));
  const SmoothingSummary two = SmoothPath({Q(1), Q(2)}, valid, kLower, kUpper);
  EXPECT_EQ(two.waypoints, (JointPath{Q(1), Q(2)}));
  EXPECT_EQ(two.rounds, 0);
}

TEST(SmoothPathTest, RejectsBadInput) {
  const JointBoxChecker free(Arm::kLeft);
  const JointValidityFn valid = MakeArmValidity(free, WorldState{}, Arm::kLeft);
  EXPECT_THROW((void)SmoothPath({}, valid, kLower, kUpper), InputError);
  EXPECT_THROW((void)SmoothPath({Q(4), Q(1)}, valid, kLower, kUpper), InputError);
  EXPECT_THROW(
      (void)SmoothPath({Q(std::numeric_limits<double>::quiet_NaN())}, valid, kLower, kUpper),
      InputError);
  EXPECT_THROW((void)SmoothPath({Q(0)}, valid, kUpper, kLower), InputError);
  EXPECT_THROW((void)SmoothPath({Q(0)}, valid, kLower, kUpper, {.max_rounds = 0}), InputError);
  EXPECT_THROW((void)SmoothPath({Q(0)}, valid, kLower, kUpper, {.range_ratio = 0}), InputError);
}

TEST(InterpolatePathTest, SpacesWaypointsAndKeepsTheOriginals) {
  const JointPath path = {Q(0), Q(1), Q(1, 0.25), Q(1, 0.25)};
  const JointPath dense = InterpolatePath(path, 0.3);
  // 1.0 / 0.3 -> 4 pieces, 0.25 -> 1 piece, 0 -> 1 piece.
  ASSERT_EQ(dense.size(), 1u + 4 + 1 + 1);
  EXPECT_EQ(dense[0], Q(0));
  EXPECT_EQ(dense[4], Q(1));
  EXPECT_EQ(dense[5], Q(1, 0.25));
  EXPECT_TRUE(dense[2].isApprox(Q(0.5)));
  for (std::size_t i = 1; i < dense.size(); ++i) {
    EXPECT_LE((dense[i] - dense[i - 1]).norm(), 0.3 + 1e-12);
  }
  EXPECT_NEAR(PathLength(dense), PathLength(path), 1e-12);
  EXPECT_TRUE(InterpolatePath({}, 0.1).empty());
  EXPECT_THROW((void)InterpolatePath(path, 0), InputError);
  EXPECT_THROW((void)InterpolatePath(path, std::numeric_limits<double>::infinity()), InputError);
}

}  // namespace
}  // namespace ctamp
