#include "ctamp/search/depth_set.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace ctamp {
namespace {

TEST(DepthSetTest, InsertEraseContainsAcrossWords) {
  DepthSet s;
  for (int d : {0, 5, 63, 64, 127, 128, 200}) {
    EXPECT_FALSE(s.Contains(d)) << d;
    s.Insert(d);
    EXPECT_TRUE(s.Contains(d)) << d;
  }
  EXPECT_FALSE(s.Contains(1));
  EXPECT_FALSE(s.Contains(65));
  EXPECT_FALSE(s.Contains(201));
  EXPECT_FALSE(s.Contains(10000));
  EXPECT_FALSE(s.Contains(-1));
  s.Erase(64);
  s.Erase(0);
  s.Erase(9999);  // not in the set
  s.Erase(-3);
  EXPECT_FALSE(s.Contains(64));
  EXPECT_FALSE(s.Contains(0));
  EXPECT_TRUE(s.Contains(63));
  EXPECT_TRUE(s.Contains(127));
  EXPECT_TRUE(s.Contains(200));
}

TEST(DepthSetTest, BelowHoldsExactlyTheEarlierActions) {
  for (int d : {0, 1, 63, 64, 65, 130}) {
    const DepthSet s = DepthSet::Below(d);
    for (int i = -1; i <= d + 70; ++i) EXPECT_EQ(s.Contains(i), i >= 0 && i < d) << d << " " << i;
  }
}

TEST(DepthSetTest, EmptyAndHoldsAllBelowAcrossWords) {
  DepthSet s;
  EXPECT_TRUE(s.Empty());
  EXPECT_TRUE(s.HoldsAllBelow(0));
  EXPECT_FALSE(s.HoldsAllBelow(1));
  s.Insert(130);
  EXPECT_FALSE(s.Empty());
  s.Erase(130);
  EXPECT_TRUE(s.Empty());  // the spilled word is still there, all zero
  for (int d : {1, 63, 64, 65, 128, 130}) {
    DepthSet below = DepthSet::Below(d);
    EXPECT_TRUE(below.HoldsAllBelow(d)) << d;
    EXPECT_TRUE(below.HoldsAllBelow(d - 1)) << d;
    EXPECT_FALSE(below.HoldsAllBelow(d + 1)) << d;
    below.Erase(d / 2);
    EXPECT_FALSE(below.HoldsAllBelow(d)) << d;
    EXPECT_TRUE(below.HoldsAllBelow(d / 2)) << d;
  }
}

// Merge is set union, also when the two sets span different numbers of words.
TEST(DepthSetTest, MergeIsUnionAgainstStdSet) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> depth(0, 199);
  for (int trial = 0; trial < 50; ++trial) {
    DepthSet a, b;
    std::set<int> ra, rb;
    const int na = trial % 7, nb = (trial * 3) % 11;
    for (int i = 0; i < na; ++i) {
      const int d = trial % 2 == 0 ? depth(rng) % 64 : depth(rng);
      a.Insert(d);
      ra.insert(d);
    }
    for (int i = 0; i < nb; ++i) {
      const int d = depth(rng);
      b.Insert(d);
      rb.insert(d);
    }
    a.Merge(b);
    ra.insert(rb.begin(), rb.end());
    for (int i = 0; i < 260; ++i) EXPECT_EQ(a.Contains(i), ra.count(i) == 1) << trial << " " << i;
    for (int i = 0; i < 260; ++i) EXPECT_EQ(b.Contains(i), rb.count(i) == 1) << trial << " " << i;
  }
}

}  // namespace
}  // namespace ctamp
