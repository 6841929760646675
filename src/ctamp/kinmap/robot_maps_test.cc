#include "ctamp/kinmap/robot_maps.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace ctamp {
namespace {

namespace fs = std::filesystem;

// A small map file written by the format-version-2 writer (5 KB, top/Oz1 at 40 cm).
const fs::path kVersion2 = fs::path(CTAMP_TEST_DATA_DIR) / "kinmap" / "v2_top_oz1_r0.4.ctkm";
const fs::path kVersion3 = fs::path(CTAMP_TEST_DATA_DIR) / "kinmap" / "v3_top_oz1_r0.4.ctkm";

class LoadCachedMapsTest : public ::testing::TestWithParam<fs::path> {};

TEST_P(LoadCachedMapsTest, RewritesAnOlderFormatVersionInTheCurrentOne) {
  const fs::path dir = fs::temp_directory_path() /
                       ("ctamp_robot_maps_test_" +
                        std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                        GetParam().stem().string());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cached = dir / "maps.ctkm";
  fs::copy_file(GetParam(), cached);
  const std::uint32_t old_version = KinematicMaps::Load(cached).format_version();
  ASSERT_LT(old_version, kKinmapFormatVersion);

  const KinematicMaps first = LoadCachedMaps(cached, "");
  EXPECT_EQ(first.format_version(), old_version);  // this load read the old file
  const KinematicMaps again = KinematicMaps::Load(cached);
  EXPECT_EQ(again.format_version(), kKinmapFormatVersion);
  EXPECT_EQ(again.robot_identity(), first.robot_identity());
  for (Arm a : kBothArms) {
    EXPECT_EQ(again.map(a, 0).reachable, first.map(a, 0).reachable);
    EXPECT_EQ(again.map(a, 0).gamma_min, first.map(a, 0).gamma_min);
    EXPECT_EQ(again.map(a, 0).gamma_max, first.map(a, 0).gamma_max);
  }
  // A file of the current version is left as it is.
  const fs::file_time_type written = fs::last_write_time(cached);
  EXPECT_EQ(LoadCachedMaps(cached, "").format_version(), kKinmapFormatVersion);
  EXPECT_EQ(fs::last_write_time(cached), written);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Versions2And3, LoadCachedMapsTest,
                         ::testing::Values(kVersion2, kVersion3));

TEST(LoadOrBuildMapsTest, CopiesTheFileOfTheOldCacheNameAndLeavesIt) {
  const fs::path dir = fs::temp_directory_path() /
                       ("ctamp_robot_maps_legacy_" +
                        std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const char* old_env = std::getenv("CTAMP_CACHE_DIR");
  const std::string saved_env = old_env != nullptr ? old_env : "";
  ::setenv("CTAMP_CACHE_DIR", dir.c_str(), 1);
  const RobotModel robot = RobotModel::LoadDefault();
  const KinmapOptions options{
      .resolution = 0.4, .angle_step = 0.5, .pairs = {"top/Oz1"}, .progress = false};
  const KinematicMaps built = BuildKinematicMaps(robot, options);
  const fs::path legacy = LegacyMapCachePath(robot, options);
  EXPECT_EQ(legacy.parent_path(), dir);
  EXPECT_NE(MapCachePath(robot, options), legacy);
  built.Save(legacy);
  const fs::file_time_type written = fs::last_write_time(legacy);

  // Loaded, not built (a build would hold every pair), and saved under the current name.
  const KinematicMaps loaded = LoadOrBuildMaps(robot, options, "");
  EXPECT_EQ(loaded.pairs().size(), 1u);
  EXPECT_EQ(loaded.build_time_s(), built.build_time_s());
  ASSERT_TRUE(fs::exists(MapCachePath(robot, options)));
  EXPECT_EQ(KinematicMaps::Load(MapCachePath(robot, options)).format_version(),
            kKinmapFormatVersion);
  EXPECT_EQ(fs::last_write_time(legacy), written);
  EXPECT_EQ(LoadOrBuildMaps(robot, options, "").pairs().size(), 1u);

  if (old_env != nullptr) {
    ::setenv("CTAMP_CACHE_DIR", saved_env.c_str(), 1);
  } else {
    ::unsetenv("CTAMP_CACHE_DIR");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ctamp
