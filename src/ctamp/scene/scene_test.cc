#include "ctamp/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/geometry/hybrid_pose.h"

namespace ctamp {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(CTAMP_DATA_DIR) / "scenes";
const std::filesystem::path kBad = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "bad" / "scene";
constexpr double kPi = std::numbers::pi;

constexpr char kMinimal[] = R"(
bodies:
  table:
    size: [0.6, 1.2, 0.05]
    position: [0.6, 0.0, 0.775]
    yaw_deg: 90
locations:
  table:
    body: table
    size: [0.5, 1.0]
    position: [0.6, 0.0]
    yaw_deg: 90
objects:
  cup1:
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.07, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.06}
    location: table
    pose: {x: 0.9, y: 0.2, yaw: 0.5}
  lying:
    radius: 0.03
    height: 0.2
    grasps: {bottom: {delta: 0.02, epsilon: 0.01}}
    location: table
    orientation: Oy1
    pose: {x: 0.4, y: -0.2}
)";

TEST(SceneTest, EveryShippedSceneLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scene scene = LoadScene(entry.path());
    EXPECT_FALSE(scene.objects.empty());
    EXPECT_FALSE(scene.locations.empty());
    for (const MovableObject& o : scene.objects) {
      EXPECT_NE(scene.FindLocation(o.initial_location), nullptr) << o.name;
    }
    ++count;
  }
  EXPECT_GE(count, 3);
}

TEST(SceneTest, TheTaskScenesHaveATable) {
  for (const char* name : {"pick_place.yaml", "stacking.yaml", "fill_glass.yaml"}) {
    const Scene scene = LoadScene(kScenes / name);
    EXPECT_NE(scene.FindLocation("table"), nullptr) << name;
    EXPECT_NE(scene.FindBody("table"), nullptr) << name;
  }
}

TEST(SceneTest, PickPlaceHasThreeCupsOnTheTableAndARack) {
  const Scene scene = LoadScene(kScenes / "pick_place.yaml");
  EXPECT_EQ(scene.name, "pick_place");
  ASSERT_EQ(scene.objects.size(), 3u);
  const Location* rack = scene.FindLocation("rack");
  ASSERT_NE(rack, nullptr);
  EXPECT_EQ(rack->body, "rack");
  const FixedBody* rack_body = scene.FindBody("rack");
  ASSERT_NE(rack_body, nullptr);
  EXPECT_NEAR(rack->X_WL.translation().z(),
              rack_body->X_WB.translation().z() + rack_body->size.z() / 2, 1e-12);
  for (const MovableObject& cup : scene.objects) {
    EXPECT_EQ(cup.initial_location, "table");
    EXPECT_TRUE(cup.grasp(GraspType::kTop).has_value());
    EXPECT_FALSE(cup.grasp(GraspType::kBottom).has_value());
    EXPECT_TRUE(cup.stackable);
    // Standing upright on the table top.
    EXPECT_NEAR(cup.X_WO.translation().z(), 0.80, 1e-12);
    EXPECT_NEAR(cup.X_WO.linear().col(2).z(), 1.0, 1e-12);
  }
}

TEST(SceneTest, FillGlassBottleHasPourParameters) {
  const Scene scene = LoadScene(kScenes / "fill_glass.yaml");
  const MovableObject* bottle = scene.FindObject("bottle");
  ASSERT_NE(bottle, nullptr);
  ASSERT_TRUE(bottle->pour.has_value());
  EXPECT_LT(bottle->pour->tcp_offset.lo.y(), bottle->pour->tcp_offset.hi.y());
  EXPECT_FALSE(scene.FindObject("glass")->pour.has_value());
  EXPECT_EQ(scene.FindObjectIndex("bottle"), 1);
  EXPECT_EQ(scene.FindObjectIndex("cup9"), -1);
}

TEST(SceneTest, ComputesObjectPosesFromLocationOrientationAndYaw) {
  const Scene scene = ParseScene(kMinimal, "minimal.yaml");
  EXPECT_EQ(scene.name, "minimal");
  const MovableObject& cup = *scene.FindObject("cup1");
  EXPECT_EQ(cup.kind, "object");
  EXPECT_EQ(cup.initial_orientation, Orientation::kOz1);
  EXPECT_TRUE(cup.X_WO.translation().isApprox(Eigen::Vector3d(0.9, 0.2, 0.8), 1e-12));
  EXPECT_TRUE(cup.X_WO.linear().isApprox(Rotation(Eigen::Vector3d::UnitZ(), 0.5), 1e-12));
  EXPECT_DOUBLE_EQ(cup.initial_angle, 0.5);
  EXPECT_DOUBLE_EQ(cup.grasp(GraspType::kSide)->epsilon, 0.06);
  EXPECT_FALSE(cup.stackable);

  // Lying (Oy1: the object's z axis along the world's +y), the centre of its base one radius
  // above the surface.
  const MovableObject& lying = *scene.FindObject("lying");
  EXPECT_NEAR(lying.X_WO.translation().z(), 0.8 + 0.03, 1e-12);
  EXPECT_TRUE(lying.X_WO.linear().col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-12));

  // The location's yaw turns its rectangle: its x axis is the world's y.
  const Location& table = *scene.FindLocation("table");
  EXPECT_TRUE(table.half_size.isApprox(Eigen::Vector2d(0.25, 0.5)));
  EXPECT_TRUE(
      (table.X_WL * Eigen::Vector3d(0.25, 0, 0)).isApprox(Eigen::Vector3d(0.6, 0.25, 0.8), 1e-12));
  // The same pose just outside the turned rectangle is refused.
  std::string outside = kMinimal;
  outside.replace(outside.find("x: 0.9, y: 0.2"), 14, "x: 0.9, y: 0.3");
  EXPECT_THROW(ParseScene(outside, "outside.yaml"), InputError);
}

TEST(SceneTest, RestingHeightDependsOnOrientation) {
  MovableObject o;
  o.radius = 0.04;
  o.height = 0.1;
  EXPECT_DOUBLE_EQ(RestingHeight(o, Orientation::kOz1), 0.0);
  EXPECT_DOUBLE_EQ(RestingHeight(o, Orientation::kOz2), 0.1);
  EXPECT_DOUBLE_EQ(RestingHeight(o, Orientation::kOx1), 0.04);
  // Upside down, the object's top (origin + height along its z) touches the surface.
  const Eigen::Isometry3d X = ObjectPose(Eigen::Vector3d(0, 0, 0.1), Orientation::kOz2, 0.3);
  EXPECT_NEAR((X * Eigen::Vector3d(0, 0, 0.1)).z(), 0.0, 1e-12);
}

TEST(SceneTest, OverrideObjectPoseKeepsTheOrientation) {
  Scene scene = ParseScene(kMinimal, "minimal.yaml");
  // Lying (Oy1): the origin one radius above the surface.
  OverrideObjectPose(&scene, "lying", Eigen::Vector4d(0.4, 0.1, 0.83, 0.25));
  const MovableObject& lying = *scene.FindObject("lying");
  EXPECT_TRUE(lying.X_WO.translation().isApprox(Eigen::Vector3d(0.4, 0.1, 0.83)));
  EXPECT_TRUE(lying.X_WO.isApprox(ObjectPose({0.4, 0.1, 0.83}, Orientation::kOy1, 0.25)));
  EXPECT_THROW(OverrideObjectPose(&scene, "nope", Eigen::Vector4d::Zero()), InputError);
  EXPECT_THROW(OverrideObjectPose(&scene, "cup1", Eigen::Vector4d(NAN, 0, 0, 0)), InputError);
}

// The message of the InputError that `f` throws, with its field; fails when none is thrown.
template <typename F>
std::string ErrorOf(F f, const std::string& field) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

TEST(SceneTest, OverrideObjectPoseKeepsTheObjectOnItsLocation) {
  Scene scene = ParseScene(kMinimal, "minimal.yaml");
  // The turned table location spans x 0.1..1.1 and y -0.25..0.25 (0.5 x 1.0 m about z).
  const std::string past_edge = ErrorOf(
      [&] { OverrideObjectPose(&scene, "cup1", Eigen::Vector4d(1.3, 0.0, 0.8, 0)); }, "cup1");
  EXPECT_NE(past_edge.find("location 'table'"), std::string::npos) << past_edge;
  EXPECT_NE(past_edge.find("(1.3, 0)"), std::string::npos) << past_edge;
  const std::string floating = ErrorOf(
      [&] { OverrideObjectPose(&scene, "cup1", Eigen::Vector4d(0.6, 0.0, 0.9, 0)); }, "cup1");
  EXPECT_NE(floating.find("z = 0.9 is not on location 'table'"), std::string::npos) << floating;
  // Within 1 mm of the surface, inside the rectangle: accepted.
  OverrideObjectPose(&scene, "cup1", Eigen::Vector4d(1.09, 0.24, 0.8005, 0));
  EXPECT_NEAR(scene.FindObject("cup1")->X_WO.translation().x(), 1.09, 1e-12);
}

// An angle as a scene file writes it, with every digit.
std::string Yaml(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

TEST(SceneTest, WrapsEveryInputAngleIntoTheHalfOpenInterval) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> yaw(-1000, 1000);
  for (int i = 0; i < 50; ++i) {
    const double y = i == 0 ? 90.0 : yaw(rng);
    SCOPED_TRACE(y);
    const double wrapped = WrapAngle(y);
    std::string text = kMinimal;
    text.replace(text.find("yaw: 0.5"), 8, "yaw: " + Yaml(y));
    const Scene scene = ParseScene(text, "yaw.yaml");
    const MovableObject& cup = *scene.FindObject("cup1");
    EXPECT_GT(cup.initial_angle, -kPi);
    EXPECT_LE(cup.initial_angle, kPi);
    EXPECT_EQ(cup.initial_angle, wrapped);
    EXPECT_TRUE(cup.X_WO.isApprox(ObjectPose({0.9, 0.2, 0.8}, Orientation::kOz1, wrapped), 1e-9));
    // The same through the --object setter.
    Scene moved = ParseScene(kMinimal, "minimal.yaml");
    OverrideObjectPose(&moved, "cup1", Eigen::Vector4d(0.9, 0.2, 0.8, y));
    EXPECT_EQ(moved.FindObject("cup1")->initial_angle, wrapped);
  }
  // Degrees too: 450 degrees is a quarter turn.
  std::string deg = kMinimal;
  deg.replace(deg.find("yaw: 0.5"), 8, "yaw_deg: 450");
  EXPECT_NEAR(ParseScene(deg, "deg.yaml").FindObject("cup1")->initial_angle, kPi / 2, 1e-12);
}

TEST(SceneTest, PlacementRegionKeepsTheFootprintOnTheRectangle) {
  const Scene scene = ParseScene(kMinimal, "minimal.yaml");
  const Location& table = *scene.FindLocation("table");  // half sizes 0.25 x 0.5
  const PlacementRegion region =
      PlacementRegionFor(table, *scene.FindObject("cup1"), Orientation::kOz1);
  EXPECT_NEAR(region.x_lo, -0.21, 1e-12);
  EXPECT_NEAR(region.x_hi, 0.21, 1e-12);
  EXPECT_NEAR(region.y_hi, 0.46, 1e-12);
  EXPECT_TRUE(region.footprint.isApprox(Eigen::Vector2d(0.08, 0.08), 1e-12));
  EXPECT_TRUE(region.Fits());
  Location narrow = table;
  narrow.half_size.x() = 0.02;  // 4 cm wide, the cup 8 cm
  EXPECT_FALSE(PlacementRegionFor(narrow, *scene.FindObject("cup1"), Orientation::kOz1).Fits());
}

TEST(SceneTest, ReadsInitialArmConfigurations) {
  const Scene scene = ParseScene(
      std::string(kMinimal) + "initial_q:\n  right: [0, 0.1, 0, -0.5, 0, 0.2, 0]\n", "q.yaml");
  EXPECT_TRUE(scene.initial_q[0].isZero());
  EXPECT_DOUBLE_EQ(scene.initial_q[1][3], -0.5);
  try {
    ParseScene(std::string(kMinimal) + "initial_q:\n  left: [0, 0.1]\n", "q.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "initial_q.left");
    EXPECT_EQ(e.line(), 30);
  }
}

TEST(SceneTest, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScene(kBad / "no_such_file.yaml"), InputError);
  EXPECT_THROW(ParseScene("", "empty.yaml"), InputError);
}

struct BadCase {
  const char* file;
  int line;
  const char* field;
  const char* message;  ///< a fragment of the message
};

class BadSceneTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadSceneTest, NamesTheLineAndTheKey) {
  const BadCase& c = GetParam();
  const std::filesystem::path file = kBad / c.file;
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  try {
    LoadScene(file);
    FAIL() << "expected an InputError for " << c.file;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadSceneTest,
    ::testing::Values(
        BadCase{"unknown_key.yaml", 15, "objects.cup1.colour", "unknown key"},
        BadCase{"missing_radius.yaml", 13, "objects.cup1.radius", "missing required field"},
        BadCase{"nan_height.yaml", 16, "objects.cup1.height", "finite"},
        BadCase{"negative_radius.yaml", 15, "objects.cup1.radius", "positive"},
        BadCase{"not_a_number.yaml", 15, "objects.cup1.radius", "expected a number"},
        BadCase{"duplicate_object.yaml", 21, "objects.cup1", "duplicate"},
        BadCase{"unknown_location.yaml", 19, "objects.cup1.location", "unknown location 'shelf'"},
        BadCase{"outside_location.yaml", 20, "objects.cup1.pose", "inside the rectangle"},
        BadCase{"unknown_orientation.yaml", 20, "objects.cup1.orientation", "Oz3"},
        BadCase{"negative_body_size.yaml", 5, "bodies.table.size", "positive"},
        BadCase{"unknown_body.yaml", 9, "locations.table.body", "unknown body 'desk'"},
        BadCase{"location_off_body.yaml", 11, "locations.table.position", "not on the top"},
        BadCase{"rectangle_off_body.yaml", 10, "locations.table.size", "beyond the top face"},
        BadCase{"unknown_grasp.yaml", 19, "objects.cup1.grasps.handle", "unknown key"},
        BadCase{"missing_stack_height.yaml", 13, "objects.cup1.stack_height", "stackable"},
        BadCase{"pour_inverted.yaml", 23, "objects.cup1.pour.tcp_offset_max", "below"},
        BadCase{"malformed.yaml", 15, "", "malformed YAML"},
        BadCase{"short_vector.yaml", 6, "bodies.table.position", "list of 3"},
        BadCase{"name_clash.yaml", 13, "objects.table", "share its name"},
        BadCase{"both_yaws.yaml", 20, "objects.cup1.pose.yaw_deg", "not both"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string name = info.param.file;
      return name.substr(0, name.find('.'));
    });

}  // namespace
}  // namespace ctamp
