#include "ctamp/collision/fcl_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <random>
#include <thread>

#include "ctamp/common/error.h"
#include "ctamp/robot/ik.h"
#include "ctamp/scene/grasp.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
const std::filesystem::path kScenes = std::filesystem::path(CTAMP_DATA_DIR) / "scenes";

const RobotModel& Robot() {
  static const RobotModel robot = RobotModel::LoadDefault();
  return robot;
}

using Pairs = std::vector<std::pair<std::string, std::string>>;

bool HasPair(const Pairs& pairs, const std::string& a, const std::string& b) {
  const auto p = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
  return std::find(pairs.begin(), pairs.end(), p) != pairs.end();
}

std::string Describe(const Pairs& pairs) {
  std::string s;
  for (const auto& [a, b] : pairs) s += a + "/" + b + " ";
  return s.empty() ? "(none)" : s;
}

FixedBody Box(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  FixedBody b;
  b.name = name;
  b.X_WB.translation() = centre;
  b.size = size;
  return b;
}

MovableObject Cup(const std::string& name, const Eigen::Vector3d& p_WO) {
  MovableObject cup;
  cup.name = name;
  cup.kind = "cup";
  cup.radius = 0.04;
  cup.height = 0.09;
  cup.grasps[static_cast<int>(GraspType::kTop)] = GraspParams{.delta = 0.08, .epsilon = 0.01};
  cup.grasps[static_cast<int>(GraspType::kSide)] = GraspParams{.delta = 0.05, .epsilon = 0.05};
  cup.X_WO.translation() = p_WO;
  return cup;
}

/// A TCP pose pointing down (a top grasp's orientation) at p.
Eigen::Isometry3d DownAt(const Eigen::Vector3d& p, double yaw = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rotation(Eigen::Vector3d::UnitZ(), yaw) * GraspRotation(GraspType::kTop);
  X.translation() = p;
  return X;
}

/// An IK solution for `arm` at X_WT (the closest to one of a fixed list of seeds) that leaves
/// `state` collision free in `world`, `state` holding `arm` at that solution; fails the test
/// when there is none.
std::optional<JointVector> TryFreeIk(const FclCollisionWorld& world, WorldState state, Arm arm,
                                     const Eigen::Isometry3d& X_WT) {
  const auto ik = MakeIkSolver(Robot(), arm);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int attempt = 0; attempt < 200; ++attempt) {
    JointVector seed;
    for (int j = 0; j < kArmDofs; ++j) seed[j] = u(rng);
    const std::optional<JointVector> q = ik->SolveClosest(X_WT, seed);
    if (!q) continue;
    state.q[Index(arm)] = *q;
    if (!world.InCollision(state)) return *q;
  }
  return std::nullopt;
}

JointVector FreeIk(const FclCollisionWorld& world, const WorldState& state, Arm arm,
                   const Eigen::Isometry3d& X_WT) {
  const std::optional<JointVector> q = TryFreeIk(world, state, arm, X_WT);
  if (!q) ADD_FAILURE() << "no collision-free IK solution for " << X_WT.translation().transpose();
  return q.value_or(JointVector::Zero());
}

/// Any IK solution for `arm` at X_WT.
JointVector AnyIk(Arm arm, const Eigen::Isometry3d& X_WT) {
  const std::optional<JointVector> q =
      MakeIkSolver(Robot(), arm)->SolveClosest(X_WT, JointVector::Zero());
  if (!q) ADD_FAILURE() << "no IK solution for " << X_WT.translation().transpose();
  return q.value_or(JointVector::Zero());
}

/// The shipped pick-and-place scene.
const Scene& PickPlace() {
  static const Scene scene = LoadScene(kScenes / "pick_place.yaml");
  return scene;
}

TEST(FclWorldTest, ShippedScenesStartCollisionFree) {
  for (const char* name : {"pick_place.yaml", "stacking.yaml", "fill_glass.yaml", "regrasp.yaml"}) {
    if (!std::filesystem::exists(kScenes / name)) continue;
    const Scene scene = LoadScene(kScenes / name);
    const FclCollisionWorld world(Robot(), scene);
    const WorldState state = InitialWorldState(scene);
    EXPECT_FALSE(world.InCollision(state)) << name << ": " << Describe(world.CollidingPairs(state));
    EXPECT_TRUE(world.CollidingPairs(state).empty()) << name;
  }
}

TEST(FclWorldTest, BoxAndCylinderTouchWhenOverlappingOnly) {
  Scene scene;
  scene.bodies.push_back(Box("block", {2.0, 0, 0.1}, {0.2, 0.2, 0.2}));
  scene.objects.push_back(Cup("cup", {2.0, 0.5, 0.0}));
  const FclCollisionWorld world(Robot(), scene);
  WorldState state = InitialWorldState(scene);
  EXPECT_FALSE(world.InCollision(state));

  // Beside the block: separated by 1 cm, then overlapping it by 1 cm.
  state.X_WO[0].translation() = Eigen::Vector3d(2.0, 0.1 + 0.04 + 0.01, 0.05);
  EXPECT_FALSE(world.InCollision(state));
  EXPECT_EQ(world.DescribeCollisions(state), "");
  state.X_WO[0].translation() = Eigen::Vector3d(2.0, 0.1 + 0.04 - 0.01, 0.05);
  EXPECT_TRUE(world.InCollision(state));
  EXPECT_TRUE(HasPair(world.CollidingPairs(state), "cup", "block"));
  // The same pairs in words, for search traces; nothing when there is no collision.
  const std::string words = world.DescribeCollisions(state);
  EXPECT_TRUE(words == "block / cup" || words == "cup / block") << words;

  // Standing on the block's top (resting contact), then sunk 5 mm into it.
  state.X_WO[0].translation() = Eigen::Vector3d(2.0, 0.0, 0.2);
  EXPECT_FALSE(world.InCollision(state));
  state.X_WO[0].translation() = Eigen::Vector3d(2.0, 0.0, 0.195);
  EXPECT_TRUE(world.InCollision(state));

  // Lying on its side (Ox1) on the block: resting too.
  state.X_WO[0] = ObjectPose({1.95, 0.0, 0.2 + 0.04}, Orientation::kOx1, 0.0);
  EXPECT_FALSE(world.InCollision(state));
}

TEST(FclWorldTest, LinkAndTableCollideWhereTheArmIs) {
  // A block around the left elbow at the zero configuration, then the same block 0.4 m higher.
  std::vector<Eigen::Isometry3d> X_WL;
  Robot().LinkPoses(JointVector::Zero(), JointVector::Zero(), &X_WL);
  int elbow = -1;
  for (std::size_t i = 0; i < Robot().links().size(); ++i) {
    if (Robot().links()[i].name == "left_arm_link4") elbow = static_cast<int>(i);
  }
  ASSERT_GE(elbow, 0);
  const Eigen::Vector3d p_elbow = X_WL[elbow].translation();
  for (double lift : {0.0, 0.4}) {
    Scene scene;
    scene.bodies.push_back(Box("table", p_elbow + Eigen::Vector3d(0, 0, lift), {0.1, 0.1, 0.05}));
    const FclCollisionWorld world(Robot(), scene);
    const WorldState state = InitialWorldState(scene);
    const Pairs pairs = world.CollidingPairs(state);
    if (lift == 0.0) {
      EXPECT_TRUE(world.InCollision(state));
      EXPECT_TRUE(HasPair(pairs, "left_arm_link4", "table")) << Describe(pairs);
      EXPECT_TRUE(world.ArmInCollision(state, Arm::kLeft));
      EXPECT_FALSE(world.ArmInCollision(state, Arm::kRight));
    } else {
      EXPECT_FALSE(world.InCollision(state)) << Describe(pairs);
    }
  }
}

TEST(FclWorldTest, ArmReachingIntoTheTableCollides) {
  const Scene& scene = PickPlace();
  const FclCollisionWorld world(Robot(), scene);
  WorldState state = InitialWorldState(scene);
  // Above the table top (0.80) the hand can be free; 3 cm below it the hand is in the slab.
  state.q[0] = FreeIk(world, state, Arm::kLeft, DownAt({0.75, 0.25, 0.95}));
  EXPECT_FALSE(world.InCollision(state)) << Describe(world.CollidingPairs(state));
  state.q[0] = AnyIk(Arm::kLeft, DownAt({0.75, 0.25, 0.77}));
  EXPECT_TRUE(world.InCollision(state));
  EXPECT_TRUE(HasPair(world.CollidingPairs(state), "left_hand", "table"))
      << Describe(world.CollidingPairs(state));
  EXPECT_TRUE(world.ArmInCollision(state, Arm::kLeft));
}

TEST(FclWorldTest, CrossingHandsCollide) {
  Scene scene;  // no scene bodies: only the robot
  const FclCollisionWorld world(Robot(), scene);
  WorldState state = InitialWorldState(scene);
  state.q[0] = FreeIk(world, state, Arm::kLeft, DownAt({0.75, 0.25, 1.0}));
  state.q[1] = FreeIk(world, state, Arm::kRight, DownAt({0.75, -0.25, 1.0}));
  EXPECT_FALSE(world.InCollision(state)) << Describe(world.CollidingPairs(state));
  // Both TCPs at the same point, the hands turned against each other.
  state.q[0] = AnyIk(Arm::kLeft, DownAt({0.75, 0.0, 1.0}, 0.0));
  state.q[1] = AnyIk(Arm::kRight, DownAt({0.75, 0.0, 1.0}, kPi / 2));
  EXPECT_TRUE(world.InCollision(state));
  EXPECT_TRUE(HasPair(world.CollidingPairs(state), "left_hand", "right_hand"))
      << Describe(world.CollidingPairs(state));
  EXPECT_TRUE(world.ArmInCollision(state, Arm::kLeft));
  EXPECT_TRUE(world.ArmInCollision(state, Arm::kRight));
}

TEST(FclWorldTest, HeldObjectMovesWithItsHand) {
  Scene scene;
  // A post whose top is 4 cm below the TCP at (0.8, 0.4, 0.95): the hand (reaching 2 cm past
  // the TCP) clears it, a cup held 8 cm below the TCP does not.
  scene.bodies.push_back(Box("post", {0.8, 0.4, 0.86}, {0.06, 0.06, 0.1}));
  scene.objects.push_back(Cup("cup", {0.0, 1.5, 0.0}));  // parked far away
  const FclCollisionWorld world(Robot(), scene);
  WorldState state = InitialWorldState(scene);
  state.q[0] = FreeIk(world, state, Arm::kLeft, DownAt({0.8, 0.4, 0.95}));
  EXPECT_FALSE(world.InCollision(state)) << Describe(world.CollidingPairs(state));

  // Held by a top grasp: the cup's base is 8 cm below the TCP, inside the post.
  state.held[0] = 0;
  state.X_TO[0] = GraspTransform(scene.objects[0], GraspType::kTop, 0.0).inverse();
  EXPECT_TRUE(world.InCollision(state));
  EXPECT_TRUE(HasPair(world.CollidingPairs(state), "cup", "post"));
  EXPECT_TRUE(world.ArmInCollision(state, Arm::kLeft));
  // The held cup is not where X_WO says: moving its stale entry changes nothing.
  state.X_WO[0].translation() = Eigen::Vector3d(0.6, 0.2, 0.85);
  EXPECT_TRUE(HasPair(world.CollidingPairs(state), "cup", "post"));

  // Lifted 10 cm with the hand, it clears the post.
  state.q[0] = FreeIk(world, state, Arm::kLeft, DownAt({0.8, 0.4, 1.05}));
  EXPECT_FALSE(world.InCollision(state)) << Describe(world.CollidingPairs(state));
  const auto shapes = world.ShapePoses(state);
  const auto cup = std::find_if(shapes.begin(), shapes.end(),
                                [](const ShapePose& s) { return s.name == "cup"; });
  ASSERT_NE(cup, shapes.end());
  // The cylinder's centre: TCP - delta + height / 2.
  EXPECT_TRUE(
      cup->X_WS.translation().isApprox(Eigen::Vector3d(0.8, 0.4, 1.05 - 0.08 + 0.045), 1e-6))
      << cup->X_WS.translation().transpose();
}

TEST(FclWorldTest, HandMayTouchOnlyTheObjectItGraspsOrApproaches) {
  const Scene& scene = PickPlace();
  const FclCollisionWorld world(Robot(), scene);
  WorldState state = InitialWorldState(scene);
  const MovableObject& cup = scene.objects[0];
  // A grasp pose (the first grasp angle with a collision-free IK solution): the hand's box
  // reaches 2 cm past the TCP, into the cup.
  state.touching[0] = 0;
  Eigen::Isometry3d X_OT;
  std::optional<JointVector> q;
  for (double theta = 0; theta < 2 * kPi && !q; theta += 0.5) {
    X_OT = GraspTransform(cup, GraspType::kTop, theta);
    q = TryFreeIk(world, state, Arm::kLeft, cup.X_WO * X_OT);
  }
  ASSERT_TRUE(q.has_value());
  state.q[0] = *q;
  EXPECT_FALSE(world.InCollision(state)) << Describe(world.CollidingPairs(state));
  state.touching[0] = -1;
  EXPECT_TRUE(world.InCollision(state));
  EXPECT_EQ(world.CollidingPairs(state), (Pairs{{"cup1", "left_hand"}}));
  // The right hand touching it does not excuse the left hand.
  state.touching = {-1, 0};
  EXPECT_TRUE(world.InCollision(state));
  // Just released by the left hand: still allowed.
  state.touching = {-1, -1};
  state.released = {0, -1};
  EXPECT_FALSE(world.InCollision(state));
  state.released = {-1, -1};

  state.touching = {-1, -1};
  state.held[0] = 0;
  state.X_TO[0] = X_OT.inverse();
  EXPECT_FALSE(world.InCollision(state)) << Describe(world.CollidingPairs(state));
}

TEST(FclWorldTest, StackedObjectsMayNest) {
  Scene scene;
  scene.objects.push_back(Cup("cup1", {0.0, 1.5, 0.0}));
  scene.objects.push_back(Cup("cup2", {0.0, 1.5, 0.025}));
  const FclCollisionWorld world(Robot(), scene);
  WorldState state = InitialWorldState(scene);
  EXPECT_TRUE(world.InCollision(state));
  EXPECT_TRUE(HasPair(world.CollidingPairs(state), "cup1", "cup2"));
  state.stands_on = {-1, 0};
  EXPECT_FALSE(world.InCollision(state));
}

TEST(FclWorldTest, ObjectCollidesSeesFixedBodiesAndStandingObjectsButNotTheRobot) {
  Scene scene;
  // A board whose underside is at 0.95, and two cups far from the robot.
  scene.bodies.push_back(Box("board", {0.0, 1.5, 0.96}, {0.3, 0.3, 0.02}));
  scene.objects.push_back(Cup("cup1", {0.0, 1.5, 0.80}));
  scene.objects.push_back(Cup("cup2", {0.3, 1.5, 0.80}));
  const FclCollisionWorld world(Robot(), scene);
  WorldState state = InitialWorldState(scene);
  ObjectCollision hit = world.ObjectCollides(state, 0);
  EXPECT_TRUE(hit.known);
  EXPECT_FALSE(hit.collides);
  // cup1 raised 9 cm: its top (0.98) is in the board.
  state.X_WO[0].translation().z() = 0.89;
  hit = world.ObjectCollides(state, 0);
  EXPECT_TRUE(hit.collides);
  EXPECT_EQ(hit.other, -1);
  EXPECT_TRUE(world.InCollision(state));
  // cup2 moved onto cup1's spot: the other object, unless it stands on it.
  state.X_WO[0].translation().z() = 0.80;
  state.X_WO[1].translation() = Eigen::Vector3d(0.0, 1.5, 0.83);
  hit = world.ObjectCollides(state, 1);
  EXPECT_TRUE(hit.collides);
  EXPECT_EQ(hit.other, 0);
  state.stands_on = {-1, 0};
  EXPECT_FALSE(world.ObjectCollides(state, 1).collides);
  // A cup inside the robot's torso is the full check's business only.
  WorldState in_robot = InitialWorldState(scene);
  in_robot.X_WO[0].translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  EXPECT_TRUE(world.InCollision(in_robot));
  EXPECT_FALSE(world.ObjectCollides(in_robot, 0).collides);
}

TEST(FclWorldTest, ShapePosesFollowTheRobotsForwardKinematics) {
  const Scene& scene = PickPlace();
  const FclCollisionWorld world(Robot(), scene);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  WorldState state = InitialWorldState(scene);
  for (int trial = 0; trial < 20; ++trial) {
    for (auto& q : state.q) {
      for (int j = 0; j < kArmDofs; ++j) q[j] = angle(rng);
    }
    std::vector<Eigen::Isometry3d> X_WL;
    Robot().LinkPoses(state.q[0], state.q[1], &X_WL);
    const auto shapes = world.ShapePoses(state);
    int checked = 0;
    for (std::size_t l = 0; l < Robot().links().size(); ++l) {
      const RobotLink& link = Robot().links()[l];
      if (link.shapes.size() != 1) continue;
      const auto it = std::find_if(shapes.begin(), shapes.end(),
                                   [&](const ShapePose& s) { return s.name == link.name; });
      ASSERT_NE(it, shapes.end()) << link.name;
      EXPECT_TRUE(it->X_WS.isApprox(X_WL[l] * link.shapes[0].X_LS, 1e-9)) << link.name;
      ++checked;
    }
    EXPECT_GT(checked, 10);
    for (Arm a : kBothArms) {
      const std::string name = std::string(ToString(a)) + "_hand";
      const auto it = std::find_if(shapes.begin(), shapes.end(),
                                   [&](const ShapePose& s) { return s.name == name; });
      ASSERT_NE(it, shapes.end());
      EXPECT_EQ(it->owner, ShapePose::Owner::kHand);
      EXPECT_TRUE(it->X_WS.isApprox(
          Robot().TcpPose(a, state.q[Index(a)]) * Robot().arm(a).hand.X_LS, 1e-9));
    }
  }
  const auto shapes = world.ShapePoses(state);
  EXPECT_EQ(
      std::count_if(shapes.begin(), shapes.end(),
                    [](const ShapePose& s) { return s.owner == ShapePose::Owner::kFixedBody; }),
      static_cast<long>(scene.bodies.size()));
}

/// Random configurations of one arm, the other parked at zero.
std::vector<WorldState> RandomStates(const Scene& scene, Arm arm, int n, unsigned seed) {
  std::mt19937 rng(seed);
  const ArmChain& chain = Robot().arm(arm);
  std::vector<WorldState> states;
  for (int i = 0; i < n; ++i) {
    WorldState s = InitialWorldState(scene);
    for (int j = 0; j < kArmDofs; ++j) {
      s.q[Index(arm)][j] =
          std::uniform_real_distribution<double>(chain.joints[j].lower, chain.joints[j].upper)(rng);
    }
    states.push_back(s);
  }
  return states;
}

TEST(FclWorldTest, OneArmCheckAgreesWithTheFullCheck) {
  const Scene& scene = PickPlace();
  const FclCollisionWorld world(Robot(), scene);
  int colliding = 0;
  for (Arm arm : kBothArms) {
    for (const WorldState& s : RandomStates(scene, arm, 400, 11 + Index(arm))) {
      const bool full = world.InCollision(s);
      EXPECT_EQ(world.ArmInCollision(s, arm), full);
      EXPECT_EQ(world.CollidingPairs(s).empty(), !full);
      colliding += full;
    }
  }
  // Random configurations hit the table, the torso or the arm itself often, but not always.
  EXPECT_GT(colliding, 50);
  EXPECT_LT(colliding, 750);
}

TEST(FclWorldTest, ConcurrentQueriesGiveTheSameAnswers) {
  const Scene& scene = PickPlace();
  const FclCollisionWorld world(Robot(), scene);
  const std::vector<WorldState> states = RandomStates(scene, Arm::kLeft, 300, 5);
  std::vector<char> expected;
  for (const WorldState& s : states) expected.push_back(world.InCollision(s));
  std::vector<char> got_a(states.size()), got_b(states.size());
  std::thread a([&] {
    for (std::size_t i = 0; i < states.size(); ++i) got_a[i] = world.InCollision(states[i]);
  });
  std::thread b([&] {
    for (std::size_t i = states.size(); i-- > 0;)
      got_b[i] = world.ArmInCollision(states[i], Arm::kLeft);
  });
  a.join();
  b.join();
  EXPECT_EQ(got_a, expected);
  EXPECT_EQ(got_b, expected);
}

TEST(FclWorldTest, AdjacentLinksAreNotCheckedButDistantOnesAre) {
  Scene scene;
  const FclCollisionWorld world(Robot(), scene);
  // The zero configuration is free although adjacent shapes overlap at every joint.
  EXPECT_FALSE(world.InCollision(InitialWorldState(scene)));
  // Pairs overlapping at zero are reported as ignored, and none spans the two arms.
  for (const auto& [a, b] : world.IgnoredRobotPairs()) {
    EXPECT_FALSE(a.rfind("left", 0) == 0 && b.rfind("right", 0) == 0) << a << " " << b;
  }
  // A larger separation only removes pairs, and on random configurations some of the removed
  // ones (within one arm, two or three joints apart) do collide.
  const FclCollisionWorld lax(Robot(), scene, {.min_link_separation = 4});
  int removed = 0;
  for (const WorldState& s : RandomStates(scene, Arm::kLeft, 300, 17)) {
    const Pairs strict_pairs = world.CollidingPairs(s);
    const Pairs lax_pairs = lax.CollidingPairs(s);
    for (const auto& p : lax_pairs) EXPECT_TRUE(HasPair(strict_pairs, p.first, p.second));
    removed += static_cast<int>(strict_pairs.size() - lax_pairs.size());
  }
  EXPECT_GT(removed, 0);
}

TEST(FclWorldTest, RejectsInvalidOptions) {
  Scene scene;
  EXPECT_THROW(FclCollisionWorld(Robot(), scene, {.resting_tolerance = -1}), InputError);
  EXPECT_THROW(FclCollisionWorld(Robot(), scene, {.min_link_separation = 0}), InputError);
}

}  // namespace
}  // namespace ctamp
