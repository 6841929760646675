#include <gtest/gtest.h>

#include <numbers>

#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/geometry/orientation.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(OrientationTest, TemplateFrameTakesMainAxisToTheNamedWorldAxis) {
  const std::pair<Orientation, Eigen::Vector3d> expected[] = {
      {Orientation::kOx1, Eigen::Vector3d::UnitX()},
      {Orientation::kOx2, -Eigen::Vector3d::UnitX()},
      {Orientation::kOy1, Eigen::Vector3d::UnitY()},
      {Orientation::kOy2, -Eigen::Vector3d::UnitY()},
      {Orientation::kOz1, Eigen::Vector3d::UnitZ()},
      {Orientation::kOz2, -Eigen::Vector3d::UnitZ()}};
  for (const auto& [o, axis] : expected) {
    const Eigen::Matrix3d O = ObjectTemplateFrame(o);
    EXPECT_TRUE((O * Eigen::Vector3d::UnitZ()).isApprox(axis, 1e-12)) << ToString(o);
    EXPECT_TRUE(ReferenceAxis(o).isApprox(axis, 1e-12)) << ToString(o);
    EXPECT_NEAR(O.determinant(), 1.0, 1e-12);
    EXPECT_TRUE((O.transpose() * O).isIdentity(1e-12));
  }
}

TEST(OrientationTest, ParsesAndPrintsEveryOrientation) {
  for (Orientation o : kAllOrientations) EXPECT_EQ(ParseOrientation(ToString(o)), o);
  EXPECT_EQ(ParseOrientation("Oz3"), std::nullopt);
  EXPECT_EQ(ParseOrientation("oz1"), std::nullopt);
  for (GraspType g : kAllGraspTypes) EXPECT_EQ(ParseGraspType(ToString(g)), g);
  EXPECT_EQ(ParseGraspType("handle"), std::nullopt);
}

TEST(OrientationTest, GraspRotationsAreProperAndApproachAsDocumented) {
  EXPECT_TRUE((GraspRotation(GraspType::kTop).col(2)).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((GraspRotation(GraspType::kSide).col(2)).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((GraspRotation(GraspType::kBottom).col(2)).isApprox(Eigen::Vector3d::UnitZ()));
  for (GraspType g : kAllGraspTypes) EXPECT_NEAR(GraspRotation(g).determinant(), 1.0, 1e-12);
}

// Equation (2) needs the angle about u_k to be the angle about the object's own axis for every
// orientation: O^T Rot(u_k, a) O == Rot_z(a).
TEST(OrientationTest, RotationAboutReferenceAxisIsRotationAboutMainAxis) {
  for (Orientation o : kAllOrientations) {
    const Eigen::Matrix3d O = ObjectTemplateFrame(o);
    for (double a : {-2.0, 0.3, 1.7}) {
      const Eigen::Matrix3d lhs = O.transpose() * Rotation(ReferenceAxis(o), a) * O;
      EXPECT_TRUE(lhs.isApprox(Rotation(Eigen::Vector3d::UnitZ(), a), 1e-12)) << ToString(o);
    }
  }
}

TEST(HybridPoseTest, RoundTripsThroughRigidTransform) {
  const HybridPose pose{.template_frame = TcpTemplateFrame(GraspType::kSide, Orientation::kOy1),
                        .axis = ReferenceAxis(Orientation::kOy1),
                        .angle = 2.4,
                        .p = {0.6, 0.25, 0.9}};
  const auto back = ToHybridPose(pose.ToTransform(), pose.template_frame, pose.axis);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->angle, 2.4, 1e-12);
  EXPECT_TRUE(back->p.isApprox(pose.p));
}

TEST(HybridPoseTest, RefusesARotationOffTheAxis) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rotation(Eigen::Vector3d::UnitX(), 0.5);
  EXPECT_FALSE(ToHybridPose(X, Eigen::Matrix3d::Identity(), Eigen::Vector3d::UnitZ()).has_value());
}

TEST(HybridPoseTest, WrapsAnglesIntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(2.5 + 2 * kPi), 2.5, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
}

}  // namespace
}  // namespace ctamp
