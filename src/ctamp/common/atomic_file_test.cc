#include "ctamp/common/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ctamp_atomic_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  std::vector<fs::path> Entries(const fs::path& folder) const {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path().filename());
    return out;
  }

  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesTheBytesAndLeavesNoTemporaryFile) {
  const fs::path target = dir_ / "sub" / "out.bin";
  const std::string bytes("a\0b\nc", 5);
  WriteFileAtomically(target, bytes);
  EXPECT_EQ(Read(target), bytes);
  WriteFileAtomically(target, "second");
  EXPECT_EQ(Read(target), "second");
  EXPECT_EQ(Entries(dir_ / "sub"), std::vector<fs::path>{"out.bin"});
}

TEST_F(AtomicFileTest, TemporaryNamesAreUniqueAndBesideTheTarget) {
  const fs::path target = dir_ / "runs.csv";
  std::set<std::string> names;
  for (int i = 0; i < 1000; ++i) {
    const fs::path tmp = UniqueTempPath(target);
    EXPECT_EQ(tmp.parent_path(), dir_);
    EXPECT_EQ(tmp.filename().string().rfind("runs.csv.tmp.", 0), 0u) << tmp;
    names.insert(tmp.string());
  }
  EXPECT_EQ(names.size(), 1000u);
}

TEST_F(AtomicFileTest, ConcurrentWritersLeaveOneWholeFile) {
  const fs::path target = dir_ / "shared.txt";
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&target, t] {
      const std::string content(100000, static_cast<char>('a' + t));
      for (int i = 0; i < 10; ++i) WriteFileAtomically(target, content);
    });
  }
  for (std::thread& t : threads) t.join();
  const std::string content = Read(target);
  ASSERT_EQ(content.size(), 100000u);
  EXPECT_EQ(content, std::string(100000, content[0]));
  EXPECT_EQ(Entries(dir_), std::vector<fs::path>{"shared.txt"});
}

TEST_F(AtomicFileTest, FailureNamesTheTargetAndRemovesTheTemporaryFile) {
  // The target is a non-empty folder: the rename fails after the temporary file is written.
  const fs::path target = dir_ / "taken";
  fs::create_directories(target / "inside");
  try {
    WriteFileAtomically(target, "x");
    FAIL() << "renamed over a folder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), target.string());
  }
  EXPECT_EQ(Entries(dir_), std::vector<fs::path>{"taken"});
  // A parent that is a file.
  std::ofstream(dir_ / "plain") << "x";
  EXPECT_THROW(WriteFileAtomically(dir_ / "plain" / "out", "x"), InputError);
}

}  // namespace
}  // namespace ctamp
