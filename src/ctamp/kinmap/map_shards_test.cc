#include "ctamp/kinmap/map_shards.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "ctamp/common/error.h"
#include "ctamp/kinmap/fake_arm_ik.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

constexpr const char* kIdentity = "0123456789abcdef";

// Four pairs, two of them one family: top/Oz1 and bottom/Oz2 (derived), side/Ox1, pour.
KinmapOptions Options() {
  return {.resolution = 0.1,
          .angle_step = 0.3,
          .pairs = {"top/Oz1", "bottom/Oz2", "side/Ox1", "pour"},
          .threads = 2,
          .progress = false};
}

std::array<ArmSetup, 2> Arms() {
  std::array<ArmSetup, 2> arms = FakeArmSetups(true);
  arms[1].mirror_D = Eigen::Vector3d(1, -1, 1).asDiagonal();
  return arms;
}

const KinematicMaps& Whole() {
  static const KinematicMaps maps = BuildKinematicMaps(Arms(), "fake", kIdentity, Options());
  return maps;
}

void ExpectSameMaps(const KinematicMaps& a, const KinematicMaps& b) {
  ASSERT_EQ(a.pairs().size(), b.pairs().size());
  EXPECT_EQ(a.angle_step(), b.angle_step());
  EXPECT_EQ(a.robot_identity(), b.robot_identity());
  for (Arm arm : kBothArms) {
    EXPECT_EQ(a.arm(arm).grid.origin, b.arm(arm).grid.origin);
    EXPECT_EQ(a.arm(arm).grid.size, b.arm(arm).grid.size);
    for (int p = 0; p < static_cast<int>(a.pairs().size()); ++p) {
      EXPECT_EQ(a.map(arm, p).reachable, b.map(arm, p).reachable) << p;
      EXPECT_EQ(a.map(arm, p).gamma_min, b.map(arm, p).gamma_min) << p;
      EXPECT_EQ(a.map(arm, p).gamma_max, b.map(arm, p).gamma_max) << p;
    }
  }
}

class MapShardsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ctamp_map_shards_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Builds and saves the n shards; returns their files.
  std::vector<fs::path> SaveShards(int n, const KinmapOptions& options = Options()) {
    std::vector<fs::path> files;
    for (int k = 0; k < n; ++k) {
      files.push_back(dir_ / ("shard-" + std::to_string(k) + ".ctkmshard"));
      SaveMapShard(BuildKinematicMapShard(Arms(), "fake", kIdentity, options, {k, n}),
                   files.back());
    }
    return files;
  }
  static KinematicMaps Merge(const std::vector<fs::path>& files, KinmapSummary* summary = nullptr) {
    std::vector<KinematicMapShard> shards;
    std::vector<std::string> names;
    for (const fs::path& f : files) {
      shards.push_back(LoadMapShard(f));
      names.push_back(f.string());
    }
    return MergeKinematicMapShards(Arms(), kIdentity, shards, names, summary);
  }
  static InputError MergeError(const std::vector<fs::path>& files) {
    try {
      Merge(files);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "merged";
    return InputError("", 0, "", "");
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void Write(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
  }

  fs::path dir_;
};

TEST_F(MapShardsTest, MergedShardsEqualTheWholeBuild) {
  const std::vector<MapBuildUnit> units = MapBuildUnits(Arms(), Options());
  // bottom/Oz2 is derived from top/Oz1: 3 pairs tested on each arm.
  ASSERT_EQ(units.size(), 6u);
  EXPECT_EQ(units[3].arm, 1);
  for (int n : {1, 2, static_cast<int>(units.size()), 7}) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::vector<fs::path> files = SaveShards(n);
    KinmapSummary summary;
    const KinematicMaps merged = Merge({files.rbegin(), files.rend()}, &summary);
    ExpectSameMaps(merged, Whole());
    EXPECT_EQ(summary.pairs, 4);
    EXPECT_EQ(summary.tested_pairs, 3);
    // Saved, the merged maps are the whole build's file but for the build time.
    merged.Save(dir_ / "merged.ctkm");
    const KinematicMaps loaded = KinematicMaps::Load(dir_ / "merged.ctkm", kIdentity);
    ExpectSameMaps(loaded, Whole());
  }
  // Each shard holds its slice of the units only.
  const KinematicMapShard last = LoadMapShard(SaveShards(2)[1]);
  EXPECT_EQ(last.units, std::vector<MapBuildUnit>(units.begin() + Shard{1, 2}.First(units.size()),
                                                  units.end()));
  EXPECT_EQ(last.commit.empty(), false);
}

TEST_F(MapShardsTest, RefusesMissingRepeatedOrForeignShards) {
  const std::vector<fs::path> files = SaveShards(3);
  InputError e = MergeError({files[0], files[2]});
  EXPECT_EQ(e.file(), dir_.string());
  EXPECT_NE(std::string(e.what()).find("shard 1/3 is missing"), std::string::npos) << e.what();
  e = MergeError({files[0], files[1], files[1], files[2]});
  EXPECT_EQ(e.file(), files[1].string());
  EXPECT_NE(std::string(e.what()).find("is also"), std::string::npos) << e.what();
  // Another resolution, another shard count.
  KinmapOptions coarse = Options();
  coarse.resolution = 0.2;
  const fs::path other = dir_ / "other.ctkmshard";
  SaveMapShard(BuildKinematicMapShard(Arms(), "fake", kIdentity, coarse, {1, 3}), other);
  e = MergeError({files[0], other, files[2]});
  EXPECT_EQ(e.file(), other.string());
  EXPECT_EQ(e.field(), "resolution");
  SaveMapShard(BuildKinematicMapShard(Arms(), "fake", kIdentity, Options(), {1, 4}), other);
  EXPECT_EQ(MergeError({files[0], other, files[2]}).field(), "shard.count");
  // Another robot.
  SaveMapShard(BuildKinematicMapShard(Arms(), "fake", "fedcba9876543210", Options(), {1, 3}),
               other);
  e = MergeError({files[0], other, files[2]});
  EXPECT_EQ(e.file(), other.string());
  EXPECT_EQ(e.field(), "robot_identity");
}

TEST_F(MapShardsTest, RefusesCorruptedOrTruncatedFiles) {
  const std::vector<fs::path> files = SaveShards(2);
  const std::string bytes = Read(files[1]);
  const auto error = [&](const std::string& content) {
    Write(files[1], content);
    try {
      LoadMapShard(files[1]);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), files[1].string());
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x20;
  EXPECT_NE(error(flipped).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(error(bytes.substr(0, bytes.size() - 3)).find("truncated at byte"), std::string::npos);
  EXPECT_NE(error(bytes + "x").find("header declares"), std::string::npos);
  EXPECT_NE(error("").find("bad magic"), std::string::npos);
  std::string version = bytes;
  version[8] = 7;
  EXPECT_NE(error(version).find("shard format version 7"), std::string::npos);
  // A map file is no shard file.
  Whole().Save(dir_ / "maps.ctkm");
  EXPECT_THROW(LoadMapShard(dir_ / "maps.ctkm"), InputError);
  EXPECT_THROW(LoadMapShard(dir_ / "missing.ctkmshard"), InputError);
  Write(files[1], bytes);
  EXPECT_NO_THROW(Merge(files));
}

}  // namespace
}  // namespace ctamp
