#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#define XXH_INLINE_ALL
#include <xxhash.h>

#include "ctamp/common/error.h"
#include "ctamp/kinmap/build_maps.h"
#include "ctamp/kinmap/fake_arm_ik.h"
#include "ctamp/kinmap/kinematic_maps.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

const KinematicMaps& Maps() {
  static const KinematicMaps maps =
      BuildKinematicMaps(FakeArmSetups(true), "fake_robot", "0123456789abcdef",
                         {.resolution = 0.1,
                          .angle_step = 0.3,
                          .pairs = {"top/Oz1", "pour"},
                          .threads = 2,
                          .progress = false});
  return maps;
}

class MapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ctamp_map_file_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = dir_ / "maps.ctkm";
    Maps().Save(path_);
    std::ifstream in(path_, std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  // The message of the InputError Load throws, or "" when it loads.
  static std::string LoadError(const fs::path& p, std::string_view identity = {}) {
    try {
      KinematicMaps::Load(p, identity);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  fs::path path_;
  std::string bytes_;
};

TEST_F(MapFileTest, RoundTripKeepsEverything) {
  const KinematicMaps loaded = KinematicMaps::Load(path_, "0123456789abcdef");
  const KinematicMaps& maps = Maps();
  EXPECT_EQ(loaded.robot_name(), "fake_robot");
  EXPECT_EQ(loaded.robot_identity(), "0123456789abcdef");
  EXPECT_EQ(loaded.resolution(), maps.resolution());
  EXPECT_EQ(loaded.angle_step(), maps.angle_step());
  EXPECT_EQ(loaded.build_time_s(), maps.build_time_s());
  ASSERT_EQ(loaded.pairs().size(), 2u);
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(loaded.pairs()[p].name, maps.pairs()[p].name);
    EXPECT_EQ(loaded.pairs()[p].R_p, maps.pairs()[p].R_p);
    EXPECT_EQ(loaded.pairs()[p].axis, maps.pairs()[p].axis);
  }
  for (Arm a : kBothArms) {
    EXPECT_EQ(loaded.arm(a).grid.origin, maps.arm(a).grid.origin);
    EXPECT_EQ(loaded.arm(a).grid.size, maps.arm(a).grid.size);
    EXPECT_EQ(loaded.arm(a).p_W_shoulder, maps.arm(a).p_W_shoulder);
    EXPECT_EQ(loaded.arm(a).reach, maps.arm(a).reach);
    for (int p = 0; p < 2; ++p) {
      EXPECT_EQ(loaded.map(a, p).reachable, maps.map(a, p).reachable);
      EXPECT_EQ(loaded.map(a, p).gamma_min, maps.map(a, p).gamma_min);
      EXPECT_EQ(loaded.map(a, p).gamma_max, maps.map(a, p).gamma_max);
    }
  }
  const Box3 box{Eigen::Vector3d(0.3, 0.2, 1.1), Eigen::Vector3d(0.36, 0.27, 1.18)};
  const LinearBounds x = maps.Linearize(Arm::kLeft, "top/Oz1", box);
  const LinearBounds y = loaded.Linearize(Arm::kLeft, "top/Oz1", box);
  EXPECT_EQ(x.feasible, y.feasible);
  EXPECT_EQ(x.n_hi, y.n_hi);
  EXPECT_EQ(x.m_hi, y.m_hi);
  // Saving again gives the same bytes.
  const fs::path again = dir_ / "again.ctkm";
  loaded.Save(again);
  std::ifstream in(again, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
            bytes_);
}

TEST_F(MapFileTest, ParseOfTheFileBytesEqualsLoad) {
  const KinematicMaps parsed = KinematicMaps::Parse(bytes_, "in_memory.ctkm", "0123456789abcdef");
  const KinematicMaps& maps = Maps();
  EXPECT_EQ(parsed.robot_identity(), "0123456789abcdef");
  ASSERT_EQ(parsed.pairs().size(), maps.pairs().size());
  for (Arm a : kBothArms) {
    EXPECT_EQ(parsed.arm(a).grid.size, maps.arm(a).grid.size);
    EXPECT_EQ(parsed.map(a, 1).gamma_max, maps.map(a, 1).gamma_max);
  }
  try {
    KinematicMaps::Parse(bytes_.substr(0, 30), "in_memory.ctkm");
    ADD_FAILURE() << "a truncated file parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "in_memory.ctkm");
  }
}

TEST_F(MapFileTest, SaveLeavesNoTemporaryFileAndReplacesAnOldOne) {
  Write("maps2.ctkm", "old contents");
  Maps().Save(dir_ / "maps2.ctkm");
  EXPECT_EQ(LoadError(dir_ / "maps2.ctkm"), "");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    ++files;
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 2);
}

TEST_F(MapFileTest, RefusesATruncatedFileAtAnyLength) {
  for (std::size_t n : {std::size_t{0}, std::size_t{5}, std::size_t{8}, std::size_t{19},
                        std::size_t{20}, std::size_t{100}, bytes_.size() / 2, bytes_.size() - 1}) {
    const std::string error = LoadError(Write("cut.ctkm", bytes_.substr(0, n)));
    ASSERT_NE(error, "") << n;
    EXPECT_NE(error.find("cut.ctkm"), std::string::npos) << error;
    if (n >= 8) {
      EXPECT_NE(error.find("truncated at byte " + std::to_string(n)), std::string::npos) << error;
    }
  }
}

TEST_F(MapFileTest, RefusesAnyFlippedByte) {
  // Every byte of the header region and a spread of data bytes.
  for (std::size_t i = 0; i < bytes_.size(); i += (i < 400 ? 1 : 997)) {
    std::string bad = bytes_;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    const std::string error = LoadError(Write("flip.ctkm", bad));
    ASSERT_NE(error, "") << "byte " << i;
    if (i >= 20)
      EXPECT_NE(error.find("checksum mismatch"), std::string::npos) << i << ": " << error;
  }
}

TEST_F(MapFileTest, RefusesAnotherVersion) {
  std::string bad = bytes_;
  bad[8] = 99;
  const std::string error = LoadError(Write("v99.ctkm", bad));
  EXPECT_NE(error.find("format version 99 not supported"), std::string::npos) << error;
}

TEST_F(MapFileTest, RefusesMapsOfAnotherRobot) {
  const std::string error = LoadError(path_, "fedcba9876543210");
  EXPECT_NE(error.find("built for robot hash 0123456789abcdef but the robot is fedcba9876543210"),
            std::string::npos)
      << error;
  EXPECT_EQ(LoadError(path_, "0123456789abcdef"), "");
}

TEST_F(MapFileTest, RefusesAFileWithoutTheMagic) {
  std::string bad = bytes_;
  bad[0] = 'X';
  EXPECT_NE(LoadError(Write("magic.ctkm", bad)).find("bad magic"), std::string::npos);
  EXPECT_NE(LoadError(Write("text.ctkm", "x,y,z\n1,2,3\n")).find("bad magic"), std::string::npos);
  EXPECT_NE(LoadError(dir_ / "missing.ctkm").find("cannot open"), std::string::npos);
  EXPECT_NE(LoadError(fs::path(CTAMP_TEST_DATA_DIR) / "bad" / "kinmap" / "not_a_map.ctkm")
                .find("bad magic"),
            std::string::npos);
}

TEST_F(MapFileTest, RefusesTrailingBytes) {
  const std::string error = LoadError(Write("long.ctkm", bytes_ + "extra"));
  EXPECT_NE(error.find("header declares"), std::string::npos) << error;
}

// The bytes of a version-3 file turned into the version-2 file of the same maps: version 2,
// its size, and a CRC-32 instead of the XXH3-64.
std::string AsVersion2(const std::string& v3) {
  std::string v2 = v3.substr(0, v3.size() - 8);
  const std::uint32_t version = 2;
  const std::uint64_t size = v2.size() + 4;
  std::memcpy(v2.data() + 8, &version, 4);
  std::memcpy(v2.data() + 12, &size, 8);
  const auto crc =
      static_cast<std::uint32_t>(crc32_z(0, reinterpret_cast<const Bytef*>(v2.data()), v2.size()));
  v2.append(reinterpret_cast<const char*>(&crc), 4);
  return v2;
}

// `bytes` with its XXH3-64 recomputed, so that a change reaches the checks after the checksum.
std::string WithChecksum(std::string bytes) {
  const std::uint64_t h = XXH3_64bits(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  return bytes;
}

TEST_F(MapFileTest, WritesVersion3WithAnXxh3Checksum) {
  std::uint32_t version;
  std::memcpy(&version, bytes_.data() + 8, 4);
  EXPECT_EQ(version, 3u);
  std::uint64_t stored;
  std::memcpy(&stored, bytes_.data() + bytes_.size() - 8, 8);
  EXPECT_EQ(stored, XXH3_64bits(bytes_.data(), bytes_.size() - 8));
}

TEST_F(MapFileTest, ReadsVersion2FilesWithTheirCrc32) {
  const std::string v2 = AsVersion2(bytes_);
  const KinematicMaps loaded = KinematicMaps::Load(Write("v2.ctkm", v2), "0123456789abcdef");
  EXPECT_EQ(loaded.format_version(), 2u);
  EXPECT_EQ(KinematicMaps::Load(path_).format_version(), 3u);
  for (Arm a : kBothArms) {
    for (int p = 0; p < 2; ++p) {
      EXPECT_EQ(loaded.map(a, p).gamma_min, Maps().map(a, p).gamma_min);
      EXPECT_EQ(loaded.map(a, p).reachable, Maps().map(a, p).reachable);
    }
  }
  std::string bad = v2;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 1);
  EXPECT_NE(LoadError(Write("v2bad.ctkm", bad)).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(LoadError(Write("v2cut.ctkm", v2.substr(0, v2.size() - 1))).find("truncated"),
            std::string::npos);
  // Saving what was loaded writes the current version.
  loaded.Save(dir_ / "resaved.ctkm");
  std::ifstream in(dir_ / "resaved.ctkm", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
            bytes_);
}

TEST_F(MapFileTest, RefusesAnInvalidCellEvenWithAValidChecksum) {
  // The last map block ends the file: N flags, N gamma_min, N gamma_max, then the checksum.
  const std::size_t n = static_cast<std::size_t>(Maps().arm(Arm::kRight).grid.CellCount());
  const std::size_t gamma_max = bytes_.size() - 8 - 4 * n;
  const std::size_t gamma_min = gamma_max - 4 * n;
  const std::size_t flags = gamma_min - n;
  const float nan = std::nanf("");
  const float lower = -1, upper = -2;
  std::string bad = bytes_;
  std::memcpy(bad.data() + gamma_max + 4 * 7, &nan, 4);
  EXPECT_NE(LoadError(Write("nan.ctkm", WithChecksum(bad))).find("cells: "), std::string::npos);
  bad = bytes_;
  std::memcpy(bad.data() + gamma_min + 4 * 3, &lower, 4);
  std::memcpy(bad.data() + gamma_max + 4 * 3, &upper, 4);
  EXPECT_NE(LoadError(Write("order.ctkm", WithChecksum(bad))).find("arc is invalid"),
            std::string::npos);
  bad = bytes_;
  bad[flags + 5] = 2;
  EXPECT_NE(LoadError(Write("flag.ctkm", WithChecksum(bad))).find("cells: "), std::string::npos);
  bad = bytes_;
  bad[flags + 5] = static_cast<char>(bad[flags + 5] ^ 1);
  EXPECT_NE(LoadError(Write("count.ctkm", WithChecksum(bad))).find("reachable_count"),
            std::string::npos);
}

// Inputs the fuzzer (fuzz/kinmap_fuzzer.cc) crashed on, with their size and checksum fixed
// up so that Load reaches the header they break.
const fs::path kFuzz = fs::path(CTAMP_TEST_DATA_DIR) / "bad" / "fuzz" / "kinmap";

TEST_F(MapFileTest, RefusesAGridWhoseCellCountOverflowsAnInt) {
  try {
    KinematicMaps::Load(kFuzz / "cell_count_overflow.ctkm");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "grid.size") << e.what();
    EXPECT_NE(std::string(e.what()).find("cells, more than the limit"), std::string::npos)
        << e.what();
  }
}

TEST_F(MapFileTest, RefusesAnAngleStepWhoseSampleCountOverflowsAnInt) {
  try {
    KinematicMaps::Load(kFuzz / "tiny_angle_step.ctkm");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "angle_step") << e.what();
  }
}

}  // namespace
}  // namespace ctamp
