#include "ctamp/common/error.h"

#include <gtest/gtest.h>

namespace ctamp {
namespace {

TEST(InputErrorTest, NamesFileLineAndField) {
  const InputError e("scene.yaml", 12, "objects.cup1.radius", "must be positive, got -0.1");
  EXPECT_STREQ(e.what(), "scene.yaml:12: objects.cup1.radius: must be positive, got -0.1");
  EXPECT_EQ(e.file(), "scene.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "objects.cup1.radius");
}

TEST(InputErrorTest, OmitsLineWhenUnknown) {
  const InputError e("--seed", 0, "", "must be a non-negative integer");
  EXPECT_STREQ(e.what(), "--seed: must be a non-negative integer");
}

TEST(InputErrorTest, StaysOnOneLineWhateverTheInputHeld) {
  const InputError e("seq.txt", 3, "keyword", std::string("unknown action 'a\nb\x01\0'", 22));
  EXPECT_EQ(std::string(e.what()), "seq.txt:3: keyword: unknown action 'a\\x0ab\\x01\\x00'");
}

TEST(InputErrorTest, ChecksThatAnInputFileIsAFile) {
  EXPECT_THROW(RequireInputFile(CTAMP_TEST_DATA_DIR, "scene"), InputError);
  EXPECT_THROW(RequireInputFile("/no/such/file.yaml", "scene"), InputError);
  EXPECT_NO_THROW(RequireInputFile(std::string(CTAMP_TEST_DATA_DIR) + "/bad/cases.txt", "case"));
}

TEST(DemandTest, AbortsWithTheCondition) {
  EXPECT_DEATH(CTAMP_DEMAND(1 + 1 == 3), "CTAMP_DEMAND\\(1 \\+ 1 == 3\\) failed");
}

}  // namespace
}  // namespace ctamp
