#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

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
  // The message of the InputError Load or then VerifyAll throws, or "" when it loads.
  static std::string LoadError(const fs::path& p, std::string_view identity = {}) {
    try {
      KinematicMaps::Load(p, identity).VerifyAll();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  // Where the version-4 file `bytes_` keeps what the tests change.
  std::uint64_t HeaderSize() const {
    std::uint64_t header;
    std::memcpy(&header, bytes_.data() + 20, 8);
    return header;
  }
  // The first byte of the cell arrays: after the header and its checksum, at a multiple of 64.
  std::size_t DataStart() const { return (HeaderSize() + 8 + 63) / 64 * 64; }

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

TEST_F(MapFileTest, LoadUsesTheMappedFileInPlaceAndKeepsItAlive) {
  const KinematicMaps loaded = KinematicMaps::Load(path_);
  const KinematicMap& m = loaded.map(Arm::kLeft, 1);
  EXPECT_TRUE(m.reachable.is_view());
  EXPECT_TRUE(m.gamma_min.is_view());
  EXPECT_FALSE(Maps().map(Arm::kLeft, 1).gamma_min.is_view());
  EXPECT_FALSE(
      KinematicMaps::Parse(bytes_, "in_memory.ctkm").map(Arm::kLeft, 1).gamma_min.is_view());
  // The mapping outlives the file's name, and a copy shares it.
  fs::remove(path_);
  Maps().Save(path_);
  const KinematicMaps copy = loaded;
  EXPECT_EQ(copy.map(Arm::kLeft, 1).gamma_max, Maps().map(Arm::kLeft, 1).gamma_max);
  EXPECT_EQ(copy.map(Arm::kLeft, 1).gamma_max.data(), m.gamma_max.data());
  // Writing to a view makes the values owned, leaving the other copies alone.
  KinematicMap changed = m;
  changed.gamma_max[0] = 42.0f;
  EXPECT_FALSE(changed.gamma_max.is_view());
  EXPECT_EQ(changed.gamma_max[0], 42.0f);
  EXPECT_NE(m.gamma_max[0], 42.0f);
  EXPECT_EQ(changed.gamma_max.size(), m.gamma_max.size());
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
  // Bytes at any address (the sanitizer build catches a misaligned read).
  const std::string shifted = " " + bytes_;
  const KinematicMaps odd =
      KinematicMaps::Parse(std::string_view(shifted).substr(1), "in_memory.ctkm");
  EXPECT_EQ(odd.map(Arm::kRight, 1).gamma_min, maps.map(Arm::kRight, 1).gamma_min);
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
  // Every byte of the header region and a spread of data bytes; the cells' chunks by VerifyAll.
  for (std::size_t i = 0; i < bytes_.size(); i += (i < 1200 ? 1 : 997)) {
    std::string bad = bytes_;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    const std::string error = LoadError(Write("flip.ctkm", bad));
    ASSERT_NE(error, "") << "byte " << i;
    EXPECT_NE(error.find("flip.ctkm"), std::string::npos) << error;
    if (i >= 28) {
      EXPECT_TRUE(error.find("checksum mismatch") != std::string::npos ||
                  error.find("padding byte") != std::string::npos)
          << i << ": " << error;
    }
  }
}

TEST_F(MapFileTest, ACorruptedChunkFailsWhereItIsReadAndNowhereElse) {
  // A byte of the right arm's `pour` map (the last map): its gamma_max array ends the file.
  std::string bad = bytes_;
  bad[bytes_.size() - 5] = static_cast<char>(bad[bytes_.size() - 5] ^ 0x01);
  const fs::path file = Write("chunk.ctkm", bad);
  const KinematicMaps maps = KinematicMaps::Load(file, "0123456789abcdef");  // the header is fine
  const Box3 box{Eigen::Vector3d(0.3, 0.2, 1.1), Eigen::Vector3d(0.36, 0.27, 1.18)};
  const LinearBounds good = Maps().Linearize(Arm::kLeft, "top/Oz1", box);
  const LinearBounds read = maps.Linearize(Arm::kLeft, "top/Oz1", box);
  EXPECT_EQ(read.feasible, good.feasible);
  EXPECT_EQ(read.m_lo, good.m_lo);
  EXPECT_EQ(read.m_hi, good.m_hi);
  EXPECT_EQ(maps.map(Arm::kRight, 0).gamma_max, Maps().map(Arm::kRight, 0).gamma_max);
  // Every read of the corrupted chunk throws, the first and the later ones.
  const Box3 everywhere{Eigen::Vector3d::Constant(-10), Eigen::Vector3d::Constant(10)};
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      maps.Linearize(Arm::kRight, "pour", everywhere);
      ADD_FAILURE() << "read a corrupted chunk";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_EQ(e.field(), "checksum");
      EXPECT_NE(std::string(e.what()).find("checksum mismatch in chunk "), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("of map right pour"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(maps.map(Arm::kRight, 1), InputError);
  EXPECT_THROW(maps.arm(Arm::kRight), InputError);
  EXPECT_THROW(maps.VerifyAll(), InputError);
  EXPECT_THROW(maps.Save(dir_ / "resaved.ctkm"), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "resaved.ctkm"));
  // Parse checks everything at once.
  EXPECT_THROW(KinematicMaps::Parse(bad, "in_memory.ctkm"), InputError);
}

TEST_F(MapFileTest, ThreadsReadingAFreshLoadAgree) {
  const KinematicMaps maps = KinematicMaps::Load(path_);
  const Box3 box{Eigen::Vector3d(0.2, -0.3, 0.9), Eigen::Vector3d(0.5, 0.3, 1.3)};
  const LinearBounds expected = Maps().Linearize(Arm::kRight, "pour", box);
  std::vector<std::thread> threads;
  std::atomic<int> agree{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      const LinearBounds b = maps.Linearize(Arm::kRight, "pour", box);
      if (b.feasible == expected.feasible && b.m_lo == expected.m_lo && b.m_hi == expected.m_hi)
        ++agree;
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(agree.load(), 4);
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

TEST_F(MapFileTest, WritesVersion4WithAHeaderChecksumAndOnePerChunk) {
  std::uint32_t version;
  std::memcpy(&version, bytes_.data() + 8, 4);
  EXPECT_EQ(version, 4u);
  const std::uint64_t header = HeaderSize();
  std::uint64_t stored;
  std::memcpy(&stored, bytes_.data() + header, 8);
  EXPECT_EQ(stored, XXH3_64bits(bytes_.data(), header));
  // The last u64 of the header is the last chunk's checksum: the right arm's `pour` map's, whose
  // gamma_max array ends the file.
  const auto n = static_cast<std::size_t>(Maps().arm(Arm::kRight).grid.CellCount());
  ASSERT_LE(n, 4096u);  // one chunk per map
  const std::size_t gamma_max = bytes_.size() - 4 * n;
  const std::size_t gamma_min = (gamma_max - 4 * n) / 8 * 8;
  const std::size_t flags = (gamma_min - n) / 8 * 8;
  XXH3_state_t state;
  XXH3_INITSTATE(&state);
  XXH3_64bits_reset(&state);
  XXH3_64bits_update(&state, bytes_.data() + flags, n);
  XXH3_64bits_update(&state, bytes_.data() + gamma_min, 4 * n);
  XXH3_64bits_update(&state, bytes_.data() + gamma_max, 4 * n);
  std::memcpy(&stored, bytes_.data() + header - 8, 8);
  EXPECT_EQ(stored, XXH3_64bits_digest(&state));
  EXPECT_EQ(DataStart() % 64, 0u);
}

// A small map file written by the format-version-2 writer (5 KB, top/Oz1 at 40 cm).
const fs::path kVersion2 = fs::path(CTAMP_TEST_DATA_DIR) / "kinmap" / "v2_top_oz1_r0.4.ctkm";

TEST_F(MapFileTest, ReadsVersion2FilesWithTheirCrc32) {
  const KinematicMaps v2 = KinematicMaps::Load(kVersion2);
  EXPECT_EQ(v2.format_version(), 2u);
  EXPECT_EQ(KinematicMaps::Load(path_).format_version(), 4u);
  ASSERT_EQ(v2.pairs().size(), 1u);
  EXPECT_FALSE(v2.map(Arm::kLeft, 0).gamma_min.is_view());  // unaligned: copied
  EXPECT_GT(v2.map(Arm::kLeft, 0).ReachableCount(), 0);
  // Saved again: version 4, the same maps.
  v2.Save(dir_ / "v4.ctkm");
  const KinematicMaps v4 = KinematicMaps::Load(dir_ / "v4.ctkm");
  EXPECT_EQ(v4.format_version(), 4u);
  EXPECT_EQ(v4.robot_identity(), v2.robot_identity());
  for (Arm a : kBothArms) {
    EXPECT_EQ(v4.arm(a).grid.size, v2.arm(a).grid.size);
    EXPECT_EQ(v4.map(a, 0).reachable, v2.map(a, 0).reachable);
    EXPECT_EQ(v4.map(a, 0).gamma_min, v2.map(a, 0).gamma_min);
    EXPECT_EQ(v4.map(a, 0).gamma_max, v2.map(a, 0).gamma_max);
  }
  // Its CRC-32 still guards it.
  std::ifstream in(kVersion2, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::string bad = bytes;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 1);
  EXPECT_NE(LoadError(Write("v2bad.ctkm", bad)).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(LoadError(Write("v2cut.ctkm", bytes.substr(0, bytes.size() - 1))).find("truncated"),
            std::string::npos);
}

// The same maps as the v2 file, written by the format-version-3 writer (whole-file XXH3-64).
const fs::path kVersion3 = fs::path(CTAMP_TEST_DATA_DIR) / "kinmap" / "v3_top_oz1_r0.4.ctkm";

TEST_F(MapFileTest, ReadsVersion3FilesCheckedWhole) {
  const KinematicMaps v3 = KinematicMaps::Load(kVersion3);
  EXPECT_EQ(v3.format_version(), 3u);
  EXPECT_TRUE(v3.map(Arm::kLeft, 0).gamma_min.is_view());
  const KinematicMaps v2 = KinematicMaps::Load(kVersion2);
  for (Arm a : kBothArms) {
    EXPECT_EQ(v3.map(a, 0).reachable, v2.map(a, 0).reachable);
    EXPECT_EQ(v3.map(a, 0).gamma_max, v2.map(a, 0).gamma_max);
  }
  std::ifstream in(kVersion3, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  bytes[bytes.size() - 100] = static_cast<char>(bytes[bytes.size() - 100] ^ 1);
  // Refused at once, without reading a cell.
  try {
    KinematicMaps::Load(Write("v3bad.ctkm", bytes));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
  }
}

// Maps like Maps() with one cell of the left arm's first map changed by `change`: what a
// broken writer would save, with valid checksums.
KinematicMaps WithBadCell(const std::function<void(KinematicMap*)>& change) {
  const KinematicMaps& good = Maps();
  std::array<ArmMaps, 2> arms = {good.arm(Arm::kLeft), good.arm(Arm::kRight)};
  change(&arms[0].maps[0]);
  return KinematicMaps(good.robot_name(), good.robot_identity(), good.resolution(),
                       good.angle_step(), good.pairs(), arms, good.build_time_s());
}

TEST_F(MapFileTest, RefusesAnInvalidCellEvenWithAValidChecksum) {
  const auto first_reachable = [](const KinematicMap& m) {
    return static_cast<std::size_t>(std::find(m.reachable.begin(), m.reachable.end(), 1) -
                                    m.reachable.begin());
  };
  const std::size_t c = first_reachable(Maps().map(Arm::kLeft, 0));
  ASSERT_LT(c, Maps().map(Arm::kLeft, 0).reachable.size());
  const Box3 everywhere{Eigen::Vector3d::Constant(-10), Eigen::Vector3d::Constant(10)};
  const auto error = [&](const KinematicMaps& broken, const std::string& name) {
    broken.Save(dir_ / name);
    const KinematicMaps loaded = KinematicMaps::Load(dir_ / name);
    // The other maps read fine; the broken one throws where it is read.
    EXPECT_NO_THROW(loaded.Linearize(Arm::kLeft, "pour", everywhere));
    std::string linearize;
    try {
      loaded.Linearize(Arm::kLeft, "top/Oz1", everywhere);
    } catch (const InputError& e) {
      linearize = e.what();
    }
    EXPECT_NE(linearize, "");
    return linearize;
  };
  const float nan = std::nanf("");
  EXPECT_NE(error(WithBadCell([&](KinematicMap* m) { m->gamma_max[c] = nan; }), "nan.ctkm")
                .find("cells: "),
            std::string::npos);
  EXPECT_NE(error(WithBadCell([&](KinematicMap* m) {
                    m->gamma_min[c] = -1;
                    m->gamma_max[c] = -2;
                  }),
                  "order.ctkm")
                .find("arc is invalid"),
            std::string::npos);
  EXPECT_NE(error(WithBadCell([&](KinematicMap* m) { m->reachable[c] = 2; }), "flag.ctkm")
                .find("cells: "),
            std::string::npos);
  // A reachable count that does not match its cells: the header's count with the header's
  // checksum fixed up, found by VerifyAll.
  std::string bad = bytes_;
  const auto count = static_cast<std::uint32_t>(Maps().map(Arm::kLeft, 0).ReachableCount());
  // Its offset: the fixed header, the names, four numbers, the pairs, the left arm's grid,
  // shoulder and reach.
  std::size_t at =
      28 + 4 + Maps().robot_name().size() + 4 + Maps().robot_identity().size() + 8 + 8 + 4 + 8 + 4;
  for (const MapPair& p : Maps().pairs()) at += 4 + p.name.size() + 12 * 8;
  at += 12 + 12 + 24 + 8;
  std::uint32_t stated;
  std::memcpy(&stated, bytes_.data() + at, 4);
  ASSERT_EQ(stated, count);
  ASSERT_LT(at, HeaderSize());
  const std::uint32_t wrong = count + 1;
  std::memcpy(bad.data() + at, &wrong, 4);
  const std::uint64_t h = XXH3_64bits(bad.data(), HeaderSize());
  std::memcpy(bad.data() + HeaderSize(), &h, 8);
  const fs::path file = Write("count.ctkm", bad);
  EXPECT_NO_THROW(KinematicMaps::Load(file).Linearize(Arm::kLeft, "top/Oz1", everywhere));
  EXPECT_NE(LoadError(file).find("reachable_count"), std::string::npos) << LoadError(file);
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
