#include "ctamp/problem/problem.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

const fs::path kRobots = fs::path(CTAMP_DATA_DIR) / "robots";

// A folder of its own per test, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("ctamp_problem_test_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(ProblemTest, ResolvesShippedNamesAndKeepsPaths) {
  EXPECT_EQ(ResolveDataFile("stacking", DataKind::kScene),
            fs::path(CTAMP_DATA_DIR) / "scenes" / "stacking.yaml");
  EXPECT_EQ(ResolveDataFile("stacking", DataKind::kSequence),
            fs::path(CTAMP_DATA_DIR) / "sequences" / "stacking.txt");
  EXPECT_EQ(ResolveDataFile("no/such/file.yaml", DataKind::kScene), fs::path("no/such/file.yaml"));
  EXPECT_EQ(ResolveDataFile("no_such_name", DataKind::kScene), fs::path("no_such_name"));
  // A shipped problem's name is a scene too (the README's tour solves a plan in it).
  EXPECT_EQ(ResolveDataFile("tower_shelf", DataKind::kScene),
            fs::path(CTAMP_DATA_DIR) / "problems" / "tower_shelf.yaml");
  EXPECT_EQ(ResolveDataFile("tower_shelf", DataKind::kProblem),
            fs::path(CTAMP_DATA_DIR) / "problems" / "tower_shelf.yaml");
}

TEST(ProblemTest, DefaultRobotFilesAreTheShippedOnes) {
  const RobotFiles r = ResolveRobotFiles({});
  EXPECT_EQ(r.urdf, kRobots / "justin_torso.urdf");
  EXPECT_EQ(r.profile, kRobots / "justin_torso.profile.yaml");
  EXPECT_EQ(LoadRobot({}).identity(), RobotModel::LoadDefault().identity());
}

TEST(ProblemTest, FindsTheProfileBesideTheUrdf) {
  TempDir dir("beside");
  fs::copy_file(kRobots / "justin_torso.urdf", dir.path() / "mine.urdf");
  fs::copy_file(kRobots / "justin_torso.profile.yaml", dir.path() / "mine.profile.yaml");
  const RobotFiles r = ResolveRobotFiles({.urdf = dir.path() / "mine.urdf"});
  EXPECT_EQ(r.profile, dir.path() / "mine.profile.yaml");
  EXPECT_EQ(LoadRobot({.urdf = dir.path() / "mine.urdf"}).identity(),
            RobotModel::LoadDefault().identity());
}

TEST(ProblemTest, RefusesAMissingProfileAndAProfileWithoutUrdf) {
  TempDir dir("missing");
  fs::copy_file(kRobots / "justin_torso.urdf", dir.path() / "lonely.urdf");
  try {
    ResolveRobotFiles({.urdf = dir.path() / "lonely.urdf"});
    FAIL() << "no profile beside the URDF was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "RobotFiles.profile");
    EXPECT_NE(std::string(e.what()).find("lonely.profile.yaml"), std::string::npos) << e.what();
  }
  try {
    ResolveRobotFiles({.profile = kRobots / "justin_torso.profile.yaml"});
    FAIL() << "a profile without URDF was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "RobotFiles.urdf");
  }
}

TEST(ProblemTest, ParsesObjectOverrides) {
  const ObjectOverride o = ParseObjectOverride("cup1=0.9,0.3,0.8,-0.5");
  EXPECT_EQ(o.object, "cup1");
  EXPECT_EQ(o.xyz_yaw, Eigen::Vector4d(0.9, 0.3, 0.8, -0.5));
  for (const char* bad : {"cup1", "=1,2,3,4", "cup1=1,2,3", "cup1=1,2,3,4,5", "cup1=1,2,x,4",
                          "cup1=1,2,3,nan", "cup1=1,,3,4"}) {
    EXPECT_THROW(ParseObjectOverride(bad), InputError) << bad;
  }
}

TEST(ProblemTest, LoadsAProblemWithOverrides) {
  const Problem p = LoadProblem(
      {.scene = "pick_place", .sequence = "pick_place", .objects = {"cup1=0.6,0.1,0.8,0.25"}});
  EXPECT_EQ(p.scene_file, fs::path(CTAMP_DATA_DIR) / "scenes" / "pick_place.yaml");
  EXPECT_EQ(p.sequence_file, fs::path(CTAMP_DATA_DIR) / "sequences" / "pick_place.txt");
  ASSERT_TRUE(p.sequence.has_value());
  EXPECT_FALSE(p.sequence->actions.empty());
  ASSERT_EQ(p.overrides.size(), 1u);
  const MovableObject* cup = p.scene.FindObject("cup1");
  ASSERT_NE(cup, nullptr);
  EXPECT_NEAR(cup->X_WO.translation().x(), 0.6, 1e-12);
  EXPECT_NEAR(cup->X_WO.translation().y(), 0.1, 1e-12);
  EXPECT_THROW(LoadProblem({.scene = "pick_place", .objects = {"cup9=0,0,0,0"}}), InputError);
  EXPECT_THROW(LoadProblem({}), InputError);
  EXPECT_FALSE(LoadProblem({.scene = "pick_place"}).sequence.has_value());
}

TEST(ProblemTest, ResolvingRobotFilesKeepsThePackagePathsAndTheSrdf) {
  const RobotFiles given{.package_paths = {"/a", "/b"}, .srdf = "robot.srdf"};
  const RobotFiles resolved = ResolveRobotFiles(given);
  EXPECT_FALSE(resolved.urdf.empty());
  EXPECT_EQ(resolved.package_paths, given.package_paths);
  EXPECT_EQ(resolved.srdf, given.srdf);
}

}  // namespace
}  // namespace ctamp
