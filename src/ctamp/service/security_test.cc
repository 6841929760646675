#include "ctamp/service/security.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/service/rpc.h"

namespace ctamp::service {
namespace {

namespace fs = std::filesystem;

class AllowedRootsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("ctamp_security_" + std::to_string(::getpid()));
    fs::create_directories(base_ / "root" / "scenes");
    fs::create_directories(base_ / "outside");
    std::ofstream(base_ / "root" / "scenes" / "a.yaml") << "name: a\n";
    std::ofstream(base_ / "outside" / "secret.yaml") << "secret\n";
    fs::create_symlink(base_ / "outside" / "secret.yaml", base_ / "root" / "link.yaml");
    fs::create_directory_symlink(base_ / "outside", base_ / "root" / "dirlink");
  }
  void TearDown() override { fs::remove_all(base_); }

  /// The message of the refusal of `file`, empty when accepted.
  std::string Refusal(const AllowedRoots& roots, const fs::path& file) {
    try {
      roots.Check(file, "scene");
      return {};
    } catch (const RpcError& e) {
      EXPECT_EQ(e.code, ErrorCode::kInvalidParams);
      EXPECT_EQ(e.data.at("field"), "scene");
      return e.message;
    }
  }

  fs::path base_;
};

TEST_F(AllowedRootsTest, AcceptsFilesUnderARootAndNamesTheirCanonicalPath) {
  const AllowedRoots roots({base_ / "root"});
  EXPECT_EQ(roots.Check(base_ / "root" / "scenes" / "a.yaml", "scene"),
            fs::canonical(base_ / "root" / "scenes" / "a.yaml"));
  EXPECT_EQ(roots.Check(base_ / "root" / "scenes" / ".." / "scenes" / "a.yaml", "scene"),
            fs::canonical(base_ / "root" / "scenes" / "a.yaml"));
  // A missing file under a root passes: its loader reports it missing.
  EXPECT_EQ(Refusal(roots, base_ / "root" / "missing.yaml"), "");
}

TEST_F(AllowedRootsTest, RefusesPathsOutsideDotDotEscapesAndSymlinksOut) {
  const AllowedRoots roots({base_ / "root"});
  for (const fs::path& bad :
       {fs::path("/etc/passwd"), base_ / "outside" / "secret.yaml",
        base_ / "root" / ".." / "outside" / "secret.yaml", base_ / "root" / "link.yaml",
        base_ / "root" / "dirlink" / "secret.yaml", base_ / "root" / ".." / "outside" / "missing",
        base_ / "rootling" / "x.yaml"}) {
    const std::string message = Refusal(roots, bad);
    EXPECT_NE(message.find("outside the server's allowed roots"), std::string::npos) << bad;
    EXPECT_EQ(message.find("secret\n"), std::string::npos);
  }
}

TEST_F(AllowedRootsTest, RelativePathsResolveFromTheWorkingFolder) {
  const fs::path cwd = fs::current_path();
  fs::current_path(base_ / "root");
  const AllowedRoots roots({"."});
  EXPECT_EQ(Refusal(roots, "scenes/a.yaml"), "");
  EXPECT_NE(Refusal(roots, "../outside/secret.yaml"), "");
  fs::current_path(cwd);
}

TEST_F(AllowedRootsTest, ARootMustBeAnExistingFolder) {
  EXPECT_THROW(AllowedRoots({base_ / "nope"}), InputError);
  EXPECT_THROW(AllowedRoots({base_ / "root" / "scenes" / "a.yaml"}), InputError);
}

TEST_F(AllowedRootsTest, ATokenFileMustBeOwnerOnlyAndLongEnough) {
  const fs::path file = base_ / "token";
  std::ofstream(file) << "  0123456789abcdef-token \nsecond line\n";
  ::chmod(file.c_str(), 0600);
  EXPECT_EQ(ReadTokenFile(file), "0123456789abcdef-token");
  ::chmod(file.c_str(), 0640);
  EXPECT_THROW(ReadTokenFile(file), InputError);
  ::chmod(file.c_str(), 0602);
  EXPECT_THROW(ReadTokenFile(file), InputError);
  std::ofstream(file) << "short\n";
  ::chmod(file.c_str(), 0600);
  EXPECT_THROW(ReadTokenFile(file), InputError);
  EXPECT_THROW(ReadTokenFile(base_ / "missing"), InputError);
}

}  // namespace
}  // namespace ctamp::service
