#include "ctamp/common/shard.h"

#include <gtest/gtest.h>

#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

TEST(ShardTest, SlicesCoverEveryItemOnceAndDifferByAtMostOne) {
  for (int items : {0, 1, 5, 7, 100}) {
    for (int count : {1, 2, 3, 4, 8, 13}) {
      std::vector<int> seen(items, 0);
      int smallest = items, largest = 0;
      for (int k = 0; k < count; ++k) {
        const Shard s{k, count};
        ASSERT_LE(s.First(items), s.Last(items));
        for (int i = s.First(items); i < s.Last(items); ++i) ++seen[i];
        smallest = std::min(smallest, s.Last(items) - s.First(items));
        largest = std::max(largest, s.Last(items) - s.First(items));
      }
      for (int i = 0; i < items; ++i) EXPECT_EQ(seen[i], 1) << items << " " << count << " " << i;
      EXPECT_LE(largest - smallest, 1);
    }
  }
  EXPECT_EQ(Shard{}.First(10), 0);
  EXPECT_EQ(Shard{}.Last(10), 10);
  EXPECT_EQ((Shard{1, 3}.First(10)), 3);
  EXPECT_EQ((Shard{1, 3}.Last(10)), 6);
}

TEST(ShardTest, ParsesKOfNAndRefusesTheRest) {
  const Shard s = ParseShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(s.ToString(), "2/5");
  EXPECT_TRUE(ParseShard("0/1").whole());
  for (const char* bad :
       {"", "3", "/4", "1/", "4/4", "-1/4", "1/0", "a/b", "1/4x", "1/ 4", "0/2000000"}) {
    try {
      ParseShard(bad);
      ADD_FAILURE() << "parsed '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--shard") << bad;
    }
  }
}

}  // namespace
}  // namespace ctamp
