#include "ctamp/robot/robot_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

const std::filesystem::path kRobots = std::filesystem::path(CTAMP_DATA_DIR) / "robots";
const std::filesystem::path kBad = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "bad" / "robot";
const std::filesystem::path kUrdf = kRobots / "justin_torso.urdf";
const std::filesystem::path kProfile = kRobots / "justin_torso.profile.yaml";

constexpr double kDeg = M_PI / 180.0;
// Distances of the default robot (docs/INTERPRETATIONS.md "Robot").
constexpr double kTcpFromShoulder = 0.40 + 0.39 + 0.118 + 0.10;

// The left shoulder and the left arm's base z axis (out of the torso, tilted 30° down).
const Eigen::Vector3d kLeftShoulder(0.35, 0.256, 1.48);
const Eigen::Vector3d kLeftZ(0, std::cos(30 * kDeg), -std::sin(30 * kDeg));

TEST(RobotModelTest, LoadsDefaultRobotWithTwoSevenJointArms) {
  const RobotModel robot = RobotModel::LoadDefault();
  EXPECT_EQ(robot.name(), "justin_torso");
  EXPECT_EQ(robot.identity().size(), 16u);
  for (Arm a : kBothArms) {
    const ArmChain& chain = robot.arm(a);
    EXPECT_EQ(chain.arm, a);
    EXPECT_EQ(chain.base_link, std::string(ToString(a)) + "_arm_base");
    EXPECT_EQ(chain.joints[0].name, std::string(ToString(a)) + "_arm_joint1");
    EXPECT_EQ(chain.joints[6].name, std::string(ToString(a)) + "_arm_joint7");
    EXPECT_NEAR(chain.joints[5].lower, -45 * kDeg, 1e-9);
    EXPECT_NEAR(chain.joints[5].upper, 80 * kDeg, 1e-9);
    EXPECT_NEAR(chain.joints[6].upper, 135 * kDeg, 1e-9);
    EXPECT_NEAR(chain.joints[1].upper, 120 * kDeg, 1e-9);
    EXPECT_NEAR(chain.reach, kTcpFromShoulder, 1e-9);
    EXPECT_EQ(chain.links.size(), 8u);  // link1..link7 and the flange
    EXPECT_EQ(chain.hand.type, CollisionShape::Type::kBox);
    EXPECT_NEAR(chain.hand.size.y(), 0.16, 1e-12);
    EXPECT_NEAR(chain.X_FT.translation().z(), 0.10, 1e-12);
    for (int li : chain.links) EXPECT_EQ(robot.links()[li].name.rfind(ToString(a), 0), 0u);
  }
  // Parents precede children.
  for (std::size_t i = 0; i < robot.links().size(); ++i) {
    EXPECT_LT(robot.links()[i].parent, static_cast<int>(i));
  }
}

TEST(RobotModelTest, IdentityChangesWithProfileContents) {
  const RobotModel a = RobotModel::Load(kUrdf, kProfile);
  const RobotModel b = RobotModel::LoadDefault();
  EXPECT_EQ(a.identity(), b.identity());
  const std::filesystem::path copy =
      std::filesystem::temp_directory_path() / "ctamp_robot_model_test_profile.yaml";
  std::filesystem::copy_file(kProfile, copy, std::filesystem::copy_options::overwrite_existing);
  { std::ofstream(copy, std::ios::app) << "# a comment\n"; }
  EXPECT_NE(RobotModel::Load(kUrdf, copy).identity(), a.identity());
  std::filesystem::remove(copy);
}

TEST(RobotModelTest, ParseOfTheFileTextsEqualsLoad) {
  const auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const RobotModel loaded = RobotModel::Load(kUrdf, kProfile);
  const RobotModel parsed = RobotModel::Parse(read(kUrdf), kUrdf, read(kProfile), "p.yaml");
  EXPECT_EQ(parsed.identity(), loaded.identity());
  EXPECT_EQ(parsed.links().size(), loaded.links().size());
  const JointVector q = JointVector::Constant(0.3);
  EXPECT_TRUE(parsed.TcpPose(Arm::kRight, q).isApprox(loaded.TcpPose(Arm::kRight, q)));
  try {
    RobotModel::Parse(read(kUrdf), kUrdf, "name: x\n", "p.yaml");
    ADD_FAILURE() << "a profile without arms parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "p.yaml");
    EXPECT_EQ(e.field(), "arms");
  }
}

TEST(RobotModelTest, ZeroConfigurationStretchesLeftArmAlongTiltedBaseAxis) {
  const RobotModel robot = RobotModel::LoadDefault();
  const Eigen::Isometry3d X_WT = robot.TcpPose(Arm::kLeft, JointVector::Zero());
  EXPECT_TRUE(X_WT.translation().isApprox(kLeftShoulder + kTcpFromShoulder * kLeftZ, 1e-12));
  EXPECT_TRUE(X_WT.linear().col(2).isApprox(kLeftZ, 1e-12));
  EXPECT_TRUE(X_WT.linear().col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  const Eigen::Isometry3d X_WF = robot.FlangePose(Arm::kLeft, JointVector::Zero());
  EXPECT_TRUE(
      X_WF.translation().isApprox(kLeftShoulder + (kTcpFromShoulder - 0.10) * kLeftZ, 1e-12));
  // The base pose: the shoulder point.
  EXPECT_TRUE(robot.ArmBasePose(Arm::kLeft).translation().isApprox(kLeftShoulder, 1e-12));
}

TEST(RobotModelTest, ShoulderPitchOfNinetyDegreesPointsArmForward) {
  const RobotModel robot = RobotModel::LoadDefault();
  JointVector q = JointVector::Zero();
  q[1] = 90 * kDeg;  // about y_B: z_B turns into x_B = world x
  for (Arm a : kBothArms) {
    const Eigen::Vector3d shoulder(0.35, a == Arm::kLeft ? 0.256 : -0.256, 1.48);
    const Eigen::Isometry3d X_WT = robot.TcpPose(a, q);
    EXPECT_TRUE(
        X_WT.translation().isApprox(shoulder + Eigen::Vector3d(kTcpFromShoulder, 0, 0), 1e-12))
        << X_WT.translation().transpose();
    EXPECT_TRUE(X_WT.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  }
}

TEST(RobotModelTest, ElbowBendMovesForearmAlongBaseX) {
  const RobotModel robot = RobotModel::LoadDefault();
  JointVector q = JointVector::Zero();
  q[3] = 90 * kDeg;
  const Eigen::Vector3d expected =
      kLeftShoulder + 0.40 * kLeftZ + (0.39 + 0.118 + 0.10) * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(robot.TcpPose(Arm::kLeft, q).translation().isApprox(expected, 1e-12));
}

TEST(RobotModelTest, LinkPosesAgreeWithFlangePose) {
  const RobotModel robot = RobotModel::LoadDefault();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Eigen::Isometry3d> X_WL;
  for (int k = 0; k < 20; ++k) {
    JointVector ql, qr;
    for (int i = 0; i < kArmDofs; ++i) {
      ql[i] = u(rng);
      qr[i] = u(rng);
    }
    robot.LinkPoses(ql, qr, &X_WL);
    ASSERT_EQ(X_WL.size(), robot.links().size());
    for (Arm a : kBothArms) {
      const int tip = robot.arm(a).links.back();
      EXPECT_EQ(robot.links()[tip].name, robot.arm(a).tip_link);
      const Eigen::Isometry3d X_WF = robot.FlangePose(a, a == Arm::kLeft ? ql : qr);
      EXPECT_TRUE(X_WL[tip].isApprox(X_WF, 1e-12));
    }
  }
}

TEST(RobotModelTest, JacobianMatchesFiniteDifferences) {
  const RobotModel robot = RobotModel::LoadDefault();
  JointVector q;
  q << 0.3, -0.7, 0.4, 1.1, -0.2, 0.5, 0.9;
  Eigen::Matrix<double, 6, kArmDofs> J;
  const Eigen::Isometry3d X = robot.TcpPoseAndJacobian(Arm::kRight, q, &J);
  const double h = 1e-6;
  for (int i = 0; i < kArmDofs; ++i) {
    JointVector qh = q;
    qh[i] += h;
    const Eigen::Isometry3d Xh = robot.TcpPose(Arm::kRight, qh);
    const Eigen::Vector3d v = (Xh.translation() - X.translation()) / h;
    const Eigen::AngleAxisd d(Xh.linear() * X.linear().transpose());
    const Eigen::Vector3d w = d.axis() * d.angle() / h;
    EXPECT_LT((v - J.block<3, 1>(0, i)).norm(), 1e-5) << i;
    EXPECT_LT((w - J.block<3, 1>(3, i)).norm(), 1e-5) << i;
  }
}

// True when the world point p_W lies inside `shape` posed at X_WS (with `slack` metres).
bool ShapeContains(const CollisionShape& shape, const Eigen::Isometry3d& X_WS,
                   const Eigen::Vector3d& p_W, double slack = 1e-9) {
  const Eigen::Vector3d p = X_WS.inverse() * p_W;
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case CollisionShape::Type::kBox:
      return (p.cwiseAbs() - 0.5 * s).maxCoeff() <= slack;
    case CollisionShape::Type::kCylinder:
      return p.head<2>().norm() <= s[0] + slack && std::abs(p.z()) <= 0.5 * s[1] + slack;
    case CollisionShape::Type::kSphere:
      return p.norm() <= s[0] + slack;
    case CollisionShape::Type::kCapsule: {
      const double z = std::clamp(p.z(), -0.5 * s[1], 0.5 * s[1]);
      return (p - Eigen::Vector3d(0, 0, z)).norm() <= s[0] + slack;
    }
  }
  return false;
}

// The default arms' collision model has no gap (docs/INTERPRETATIONS.md "Robot"): at random
// configurations, every point of a 3 cm tube around each arm's centre line (shoulder, elbow,
// wrist, flange, TCP) lies inside one of that arm's link shapes or its hand box, so nothing
// thinner than 3 cm passes through an arm between two shapes.
TEST(RobotModelTest, DefaultArmCollisionModelIsContinuous) {
  const RobotModel robot = RobotModel::LoadDefault();
  constexpr double kTube = 0.03;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Isometry3d> X_WL;
  int points = 0;
  int uncovered = 0;
  std::string first_gap;
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q_left = robot.arm(Arm::kLeft).RandomWithinLimits(&rng);
    const JointVector q_right = robot.arm(Arm::kRight).RandomWithinLimits(&rng);
    robot.LinkPoses(q_left, q_right, &X_WL);
    for (Arm a : kBothArms) {
      const ArmChain& chain = robot.arm(a);
      const JointVector& q = a == Arm::kLeft ? q_left : q_right;
      std::array<Eigen::Vector3d, kArmDofs> p_WJ, axis_W;
      robot.JointAxes(a, q, &p_WJ, &axis_W);
      const Eigen::Isometry3d X_WT = robot.TcpPose(a, q);
      // Shoulder (joints 1-3), elbow (joint 4), wrist (joints 5-7), flange, TCP.
      const std::vector<Eigen::Vector3d> line = {
          p_WJ[0], p_WJ[3], p_WJ[4], robot.FlangePose(a, q).translation(), X_WT.translation()};
      ASSERT_NEAR((line[1] - line[0]).norm(), 0.40, 1e-9);
      ASSERT_NEAR((line[2] - line[1]).norm(), 0.39, 1e-9);
      const Eigen::Isometry3d X_WH = X_WT * chain.hand.X_LS;
      const auto covered = [&](const Eigen::Vector3d& p) {
        if (ShapeContains(chain.hand, X_WH, p)) return true;
        for (int li : chain.links) {
          for (const CollisionShape& s : robot.links()[li].shapes) {
            if (ShapeContains(s, X_WL[li] * s.X_LS, p)) return true;
          }
        }
        return false;
      };
      for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        const Eigen::Vector3d d = line[k + 1] - line[k];
        const Eigen::Vector3d u = d.normalized();
        const Eigen::Vector3d v = u.unitOrthogonal();
        const Eigen::Vector3d w = u.cross(v);
        for (int i = 0; i < 40; ++i) {
          const double t = unit(rng);
          const double angle = 2 * M_PI * unit(rng);
          const double r = kTube * std::sqrt(unit(rng));
          for (const Eigen::Vector3d& p :
               {Eigen::Vector3d(line[k] + t * d),
                Eigen::Vector3d(line[k] + t * d +
                                r * (std::cos(angle) * v + std::sin(angle) * w))}) {
            ++points;
            if (covered(p)) continue;
            if (uncovered++ == 0) {
              first_gap = std::string(ToString(a)) + " arm, segment " + std::to_string(k) +
                          " at t = " + std::to_string(t) + ", " +
                          std::to_string((p - line[k] - t * d).norm()) + " m off the axis";
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(points, 50 * 2 * 4 * 40 * 2);
  EXPECT_EQ(uncovered, 0) << "first point in no shape: " << first_gap;
}

TEST(RobotModelTest, ChainsWithinLimitsCheck) {
  const RobotModel robot = RobotModel::LoadDefault();
  const ArmChain& c = robot.arm(Arm::kLeft);
  JointVector q = 0.5 * (c.LowerLimits() + c.UpperLimits());
  EXPECT_TRUE(c.WithinLimits(q));
  q[5] = c.joints[5].upper + 1e-6;
  EXPECT_FALSE(c.WithinLimits(q));
  EXPECT_TRUE(c.WithinLimits(q, 1e-5));
  q[5] = std::nan("");
  EXPECT_FALSE(c.WithinLimits(q, 1.0));
}

// Loads and returns the InputError, failing the test when none is thrown.
InputError LoadError(const std::filesystem::path& urdf, const std::filesystem::path& profile) {
  try {
    RobotModel::Load(urdf, profile);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << urdf << " + " << profile;
  return InputError("", 0, "", "");
}

TEST(RobotModelTest, RejectsUnknownTipLink) {
  const InputError e = LoadError(kUrdf, kBad / "missing_link.profile.yaml");
  EXPECT_EQ(e.field(), "arms.left.tip_link");
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(std::string(e.what()).find("left_arm_palm"), std::string::npos);
}

TEST(RobotModelTest, LoadsSixJointArmsWithTheUnusedEntryFixed) {
  const std::filesystem::path dir = kRobots / "ur_dual";
  const RobotModel robot = RobotModel::Load(dir / "ur_dual.urdf", dir / "ur_dual.profile.yaml");
  for (Arm a : kBothArms) {
    const ArmChain& chain = robot.arm(a);
    EXPECT_EQ(chain.dofs, 6);
    EXPECT_EQ(chain.ActiveJoints().size(), 6u);
    EXPECT_EQ(chain.ActiveJoints().back().name, std::string(ToString(a)) + "_wrist_3_joint");
    EXPECT_TRUE(chain.joints[6].name.empty());
    EXPECT_EQ(chain.LowerLimits()[6], 0.0);
    EXPECT_EQ(chain.UpperLimits()[6], 0.0);
    // The UR5e's published DH parameters: at q = 0 the flange is at (a2 + a3, -(d4 + d6),
    // d1 - d5) in the arm's base frame.
    const Eigen::Vector3d p_BF =
        robot.ArmBasePose(a).inverse() * robot.FlangePose(a, JointVector::Zero()).translation();
    EXPECT_TRUE(p_BF.isApprox(Eigen::Vector3d(-0.8172, -0.2329, 0.0628), 1e-12)) << p_BF;
    // The unused entry moves nothing and has a zero Jacobian column.
    std::mt19937 rng(4);
    JointVector q = chain.RandomWithinLimits(&rng);
    EXPECT_EQ(q[6], 0.0);
    EXPECT_TRUE(chain.WithinLimits(q));
    Eigen::Matrix<double, 6, kArmDofs> J;
    const Eigen::Isometry3d X = robot.TcpPoseAndJacobian(a, q, &J);
    EXPECT_TRUE(J.col(6).isZero());
    EXPECT_GT(J.col(5).norm(), 0.5);
    q[6] = 1.0;
    EXPECT_TRUE(robot.TcpPose(a, q).isApprox(X, 1e-15));
    EXPECT_FALSE(chain.WithinLimits(q));
  }
}

TEST(RobotModelTest, RejectsChainWithFiveJoints) {
  const InputError e = LoadError(kUrdf, kBad / "five_joints.profile.yaml");
  EXPECT_EQ(e.field(), "arms.left");
  EXPECT_NE(std::string(e.what()).find("5 revolute joints, expected 6 or 7"), std::string::npos);
}

TEST(RobotModelTest, RejectsUnknownProfileKeyWithItsLine) {
  const InputError e = LoadError(kUrdf, kBad / "unknown_key.profile.yaml");
  EXPECT_EQ(e.field(), "arms.left.colour");
  EXPECT_EQ(e.line(), 6);
  EXPECT_NE(e.file().find("unknown_key.profile.yaml"), std::string::npos);
}

TEST(RobotModelTest, RejectsNegativeHandSize) {
  const InputError e = LoadError(kUrdf, kBad / "negative_size.profile.yaml");
  EXPECT_EQ(e.field(), "arms.left.hand.size");
  EXPECT_EQ(e.line(), 10);
}

TEST(RobotModelTest, RejectsNanAndNonNumbers) {
  EXPECT_EQ(LoadError(kUrdf, kBad / "nan_offset.profile.yaml").field(),
            "arms.left.tcp_offset.xyz[1]");
  const InputError e = LoadError(kUrdf, kBad / "not_a_number.profile.yaml");
  EXPECT_EQ(e.field(), "arms.left.tcp_offset.xyz[1]");
  EXPECT_EQ(e.line(), 8);
  EXPECT_NE(std::string(e.what()).find("zero"), std::string::npos);
}

TEST(RobotModelTest, RejectsMalformedYamlWithLine) {
  const InputError e = LoadError(kUrdf, kBad / "malformed.profile.yaml");
  EXPECT_GT(e.line(), 0);
}

TEST(RobotModelTest, RejectsPrismaticJointInArmChain) {
  const InputError e = LoadError(kBad / "prismatic_joint.urdf", kProfile);
  EXPECT_EQ(e.field(), "joint 'left_arm_joint4'");
}

TEST(RobotModelTest, RejectsMalformedUrdfAndNegativeShape) {
  EXPECT_EQ(LoadError(kBad / "malformed.urdf", kProfile).field(), "robot");
  const InputError e = LoadError(kBad / "negative_box.urdf", kProfile);
  EXPECT_NE(std::string(e.what()).find("base_plate"), std::string::npos) << e.what();
}

TEST(RobotModelTest, RejectsUnreadableFile) {
  const InputError e = LoadError(kRobots / "no_such_robot.urdf", kProfile);
  EXPECT_EQ(e.field(), "file");
  EXPECT_NE(e.file().find("no_such_robot.urdf"), std::string::npos);
}

const std::filesystem::path kTestRobots = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "robots";
const std::filesystem::path kMeshUrdf = kTestRobots / "mesh_torso" / "mesh_torso.urdf";
const std::filesystem::path kMeshProfile = kTestRobots / "mesh_torso" / "mesh_torso.profile.yaml";

/// A fresh temporary folder.
std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ctamp_robot_model_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RobotModelTest, LoadsMeshCollisionsThroughPackageUris) {
  const RobotModel robot =
      RobotModel::Load(kMeshUrdf, kMeshProfile, {.mesh_paths = {.package_paths = {kTestRobots}}});
  const RobotModel primitives = RobotModel::LoadDefault();
  ASSERT_EQ(robot.links().size(), primitives.links().size());
  int meshes = 0;
  for (std::size_t i = 0; i < robot.links().size(); ++i) {
    const auto& shapes = robot.links()[i].shapes;
    ASSERT_EQ(shapes.size(), primitives.links()[i].shapes.size()) << robot.links()[i].name;
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      ASSERT_EQ(shapes[k].type, CollisionShape::Type::kMesh);
      ASSERT_NE(shapes[k].mesh, nullptr);
      ++meshes;
      // Each mesh circumscribes its primitive closely: its bounding box is the primitive's
      // (a box exactly; a cylinder's polygon up to 1/cos(pi/24); a sphere's up to ~15%). That
      // also checks the STL scale, the COLLADA unit (millimetres) and the OBJ reader.
      const CollisionShape& p = primitives.links()[i].shapes[k];
      Eigen::Vector3d want = p.size;
      if (p.type == CollisionShape::Type::kCylinder) {
        want = Eigen::Vector3d(2 * p.size[0], 2 * p.size[0], p.size[1]);
      } else if (p.type == CollisionShape::Type::kSphere) {
        want = Eigen::Vector3d::Constant(2 * p.size[0]);
      }
      for (int d = 0; d < 3; ++d) {
        EXPECT_GE(shapes[k].size[d], want[d] - 1e-6) << robot.links()[i].name;
        EXPECT_LE(shapes[k].size[d], want[d] * 1.2) << robot.links()[i].name;
      }
      EXPECT_TRUE(shapes[k].X_LS.isApprox(p.X_LS));
    }
  }
  EXPECT_EQ(meshes, 19);
  EXPECT_NE(robot.identity(), primitives.identity());
}

TEST(RobotModelTest, AMissingMeshNamesTheLinkAndTheFile) {
  // Without the package path, nothing resolves package://mesh_torso.
  try {
    RobotModel::Load(kMeshUrdf, kMeshProfile, {.mesh_paths = {.use_ros_package_path = false}});
    FAIL() << "loaded without the package path";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kMeshUrdf.string());
    EXPECT_GT(e.line(), 0);
    EXPECT_EQ(e.field(), "link 'base_plate' collision mesh");
    EXPECT_NE(std::string(e.what()).find("package://mesh_torso/meshes/base_plate_0.stl"),
              std::string::npos)
        << e.what();
  }
  // An unreadable mesh file (relative path from the URDF's folder).
  const auto dir = TempDir("bad_mesh");
  std::ofstream(dir / "junk.stl") << "not a mesh";
  std::string urdf = Slurp(kUrdf);
  const std::string box = "<box size=\"0.5 0.6 0.04\"/>";
  urdf.replace(urdf.find(box), box.size(), "<mesh filename=\"junk.stl\"/>");
  std::ofstream(dir / "robot.urdf") << urdf;
  try {
    RobotModel::Load(dir / "robot.urdf", kProfile);
    FAIL() << "junk mesh accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "link 'base_plate' collision mesh");
    EXPECT_NE(std::string(e.what()).find("junk.stl"), std::string::npos) << e.what();
  }
}

TEST(RobotModelTest, ReadsSrdfDisabledCollisions) {
  const auto dir = TempDir("srdf");
  std::ofstream(dir / "ok.srdf")
      << "<?xml version=\"1.0\"?>\n<robot name=\"justin_torso\">\n"
         "  <disable_collisions link1=\"torso\" link2=\"left_arm_link2\" reason=\"Never\"/>\n"
         "  <disable_collisions link1=\"left_arm_link4\" link2=\"left_arm_link2\"/>\n"
         "</robot>\n";
  const RobotModel robot = RobotModel::Load(kUrdf, kProfile, {.srdf = dir / "ok.srdf"});
  ASSERT_EQ(robot.disabled_link_pairs().size(), 2u);
  EXPECT_TRUE(robot.has_srdf());
  EXPECT_EQ(robot.disabled_link_pairs()[0],
            (DisabledLinkPair{"left_arm_link2", "left_arm_link4", "srdf"}));
  EXPECT_EQ(robot.disabled_link_pairs()[1],
            (DisabledLinkPair{"left_arm_link2", "torso", "srdf: Never"}));
  EXPECT_NE(robot.identity(), RobotModel::LoadDefault().identity());

  std::ofstream(dir / "bad.srdf") << "<robot name=\"x\">\n\n  <disable_collisions link1=\"torso\" "
                                     "link2=\"elbow\"/>\n</robot>\n";
  try {
    RobotModel::Load(kUrdf, kProfile, {.srdf = dir / "bad.srdf"});
    FAIL() << "unknown link accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "disable_collisions link2");
  }
  std::ofstream(dir / "broken.srdf") << "<robot>\n<disable_collisions";
  EXPECT_THROW(RobotModel::Load(kUrdf, kProfile, {.srdf = dir / "broken.srdf"}), InputError);
}

TEST(RobotModelTest, WithDisabledPairsAddsPairsAndRefusesUnknownLinks) {
  RobotModel robot = RobotModel::LoadDefault();
  const std::string identity = robot.identity();
  const RobotModel more =
      std::move(robot).WithDisabledPairs({{"torso", "left_arm_link3", "always"}});
  ASSERT_EQ(more.disabled_link_pairs().size(), 1u);
  EXPECT_EQ(more.disabled_link_pairs()[0].link1, "left_arm_link3");
  EXPECT_EQ(more.identity(), identity);
  EXPECT_THROW(RobotModel::LoadDefault().WithDisabledPairs({{"torso", "nope", "x"}}), InputError);
}

}  // namespace
}  // namespace ctamp
