#include "ctamp/scene/grasp.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

MovableObject Cup() {
  MovableObject cup;
  cup.name = "cup";
  cup.radius = 0.04;
  cup.height = 0.09;
  cup.grasps[static_cast<int>(GraspType::kTop)] = GraspParams{.delta = 0.08, .epsilon = 0.01};
  cup.grasps[static_cast<int>(GraspType::kSide)] = GraspParams{.delta = 0.05, .epsilon = 0.06};
  cup.grasps[static_cast<int>(GraspType::kBottom)] = GraspParams{.delta = 0.02, .epsilon = 0.0};
  return cup;
}

TEST(GraspTest, TopGraspIsAboveTheObjectApproachingDownwards) {
  const Eigen::Isometry3d X_OT = GraspTransform(Cup(), GraspType::kTop, 0.0);
  EXPECT_TRUE(X_OT.translation().isApprox(Eigen::Vector3d(0, 0, 0.08)));
  EXPECT_TRUE(X_OT.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(X_OT.linear().col(0).isApprox(Eigen::Vector3d::UnitX()));
}

TEST(GraspTest, SideGraspStandsEpsilonFromTheAxisAndApproachesIt) {
  const Eigen::Isometry3d X_OT = GraspTransform(Cup(), GraspType::kSide, 0.0);
  EXPECT_TRUE(X_OT.translation().isApprox(Eigen::Vector3d(-0.06, 0, 0.05)));
  // Approach along +x towards the axis, thumb (x_T) up.
  EXPECT_TRUE(X_OT.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(X_OT.linear().col(0).isApprox(Eigen::Vector3d::UnitZ()));
  // At theta = pi/2 the TCP has swung round to the -y side, still facing the axis.
  const Eigen::Isometry3d X_90 = GraspTransform(Cup(), GraspType::kSide, kPi / 2);
  EXPECT_TRUE(X_90.translation().isApprox(Eigen::Vector3d(0, -0.06, 0.05)));
  EXPECT_TRUE(X_90.linear().col(2).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(GraspTest, BottomGraspIsBelowTheBase) {
  const Eigen::Isometry3d X_OT = GraspTransform(Cup(), GraspType::kBottom, 1.0);
  EXPECT_TRUE(X_OT.translation().isApprox(Eigen::Vector3d(0, 0, -0.02)));
  EXPECT_TRUE(X_OT.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(GraspTest, MatchesTheTcpTemplateFrameRotatedAboutTheReferenceAxis) {
  // §IV-A: the world TCP rotation of a grasp on an object at angle gamma about u_k, grasped at
  // angle theta, is Rot(u_k, gamma + theta) * R_p with R_p = O_p * G(g).
  for (Orientation o : kAllOrientations) {
    for (GraspType g : kAllGraspTypes) {
      const double gamma = 0.7, theta = -1.9;
      const Eigen::Isometry3d X_WO = ObjectPose(Eigen::Vector3d(0.5, 0.1, 0.8), o, gamma);
      const Eigen::Isometry3d X_WT = X_WO * GraspTransform(Cup(), g, theta);
      const Eigen::Matrix3d expected =
          Rotation(ReferenceAxis(o), gamma + theta) * TcpTemplateFrame(g, o);
      EXPECT_TRUE(X_WT.linear().isApprox(expected, 1e-12)) << ToString(o) << " " << ToString(g);
    }
  }
}

TEST(GraspTest, RotatingTheGraspAngleKeepsTheTcpDistanceFromTheAxis) {
  for (double theta = -kPi; theta < kPi; theta += 0.3) {
    const Eigen::Vector3d p = GraspTransform(Cup(), GraspType::kSide, theta).translation();
    EXPECT_NEAR(p.head<2>().norm(), 0.06, 1e-12);
    EXPECT_NEAR(p.z(), 0.05, 1e-12);
  }
}

TEST(GraspTest, RejectsAGraspTypeTheObjectDoesNotAllow) {
  MovableObject bottle = Cup();
  bottle.grasps[static_cast<int>(GraspType::kTop)].reset();
  EXPECT_THROW(GraspTransform(bottle, GraspType::kTop, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace ctamp
