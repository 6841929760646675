#include "ctamp/kinmap/covering_arc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;

std::vector<std::uint8_t> Samples(int n, std::initializer_list<int> feasible) {
  std::vector<std::uint8_t> s(n, 0);
  for (int k : feasible) s[k] = 1;
  return s;
}

TEST(CoveringArcTest, SampleCountGivesAStepNoLargerThanRequested) {
  EXPECT_EQ(AngleSampleCount(0.1), 63);
  EXPECT_LE(kTwoPi / AngleSampleCount(0.1), 0.1);
  EXPECT_EQ(AngleSampleCount(kTwoPi / 8), 8);
}

TEST(CoveringArcTest, NoFeasibleSampleGivesNoArc) {
  EXPECT_FALSE(CoveringArc(Samples(10, {})).has_value());
}

TEST(CoveringArcTest, AllOrAllButOneFeasibleGivesTheFullCircle) {
  std::vector<std::uint8_t> all(12, 1);
  ASSERT_TRUE(CoveringArc(all)->IsFull());
  all[5] = 0;
  ASSERT_TRUE(CoveringArc(all)->IsFull());
  all[6] = 0;
  EXPECT_FALSE(CoveringArc(all)->IsFull());
}

TEST(CoveringArcTest, ARunIsWidenedByOneStepOnEachSide) {
  const int n = 20;
  const double step = kTwoPi / n;
  const auto arc = CoveringArc(Samples(n, {4, 5, 6, 7}));
  ASSERT_TRUE(arc);
  EXPECT_NEAR(arc->lo, -kPi + 3 * step, 1e-12);
  EXPECT_NEAR(arc->hi, -kPi + 8 * step, 1e-12);
}

TEST(CoveringArcTest, ARunAcrossPiStaysOneArc) {
  const int n = 20;
  const double step = kTwoPi / n;
  const auto arc = CoveringArc(Samples(n, {18, 19, 0, 1}));
  ASSERT_TRUE(arc);
  EXPECT_NEAR(arc->lo, -kPi + 17 * step, 1e-12);
  EXPECT_NEAR(arc->hi - arc->lo, 5 * step, 1e-12);
  EXPECT_TRUE(arc->ContainsModulo(kPi));
  EXPECT_TRUE(arc->ContainsModulo(-kPi + 1 * step));
  EXPECT_FALSE(arc->ContainsModulo(0.0));
}

TEST(CoveringArcTest, TwoRunsAreCoveredAcrossTheSmallerGap) {
  const int n = 20;
  const double step = kTwoPi / n;
  // Gaps: 3..9 (7 samples) and 12..19 (8 samples): the arc skips the larger one.
  const auto arc = CoveringArc(Samples(n, {0, 1, 2, 10, 11}));
  ASSERT_TRUE(arc);
  EXPECT_NEAR(arc->lo, -kPi - step, 1e-12);
  EXPECT_NEAR(arc->hi, -kPi + 12 * step, 1e-12);
}

TEST(CoveringArcTest, ContainsModuloHandlesShiftedArcs) {
  const Arc arc{4.0, 5.0};  // beyond π, as unwrapped maps hold
  EXPECT_TRUE(arc.ContainsModulo(4.5 - kTwoPi));
  EXPECT_TRUE(arc.ContainsModulo(4.5 + 2 * kTwoPi));
  EXPECT_FALSE(arc.ContainsModulo(3.9));
  EXPECT_TRUE((Arc{-10, -10 + kTwoPi}).ContainsModulo(123.0));
}

// Property: a feasible interval of the real circle at least one step wide, sampled, gives an
// arc that covers all of it.
TEST(CoveringArcTest, CoversEveryAngleOfASampledIntervalBetweenSamples) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 8 + static_cast<int>(unit(rng) * 60);
    const double step = kTwoPi / n;
    const double start = -kPi + kTwoPi * unit(rng);
    const double width = step + (kTwoPi - step) * unit(rng);
    std::vector<std::uint8_t> s(n);
    auto inside = [&](double g) {
      return std::fmod(std::fmod(g - start, kTwoPi) + kTwoPi, kTwoPi) <= width;
    };
    for (int k = 0; k < n; ++k) s[k] = inside(-kPi + k * step) ? 1 : 0;
    const auto arc = CoveringArc(s);
    ASSERT_TRUE(arc) << trial;
    for (int t = 0; t <= 100; ++t) {
      const double g = start + width * t / 100.0;
      ASSERT_TRUE(arc->ContainsModulo(g)) << "trial " << trial << " gamma " << g;
    }
  }
}

TEST(UnwrapArcsTest, MakesNeighboursContinuousAndKeepsEachArcModuloTwoPi) {
  // A 12 x 3 x 1 grid whose arcs' midpoints wind once and a half round the circle along x,
  // given wrapped into [-π, π).
  const Eigen::Vector3i size(12, 3, 1);
  const int count = size.prod();
  std::vector<std::uint8_t> reachable(count, 1);
  reachable[13] = 0;  // a hole
  std::vector<Arc> arcs(count), original(count);
  for (int c = 0; c < count; ++c) {
    const int i = c % size.x();
    const double mid = std::remainder(-2.0 + 0.8 * i, kTwoPi);
    arcs[c] = original[c] = Arc{mid - 0.3, mid + 0.3};
  }
  UnwrapArcs(size, reachable, &arcs);
  for (int c = 0; c < count; ++c) {
    if (!reachable[c]) continue;
    const double shift = arcs[c].lo - original[c].lo;
    EXPECT_NEAR(std::remainder(shift, kTwoPi), 0.0, 1e-12);
    EXPECT_NEAR(arcs[c].hi - arcs[c].lo, 0.6, 1e-12);
    const int i = c % size.x();
    if (i + 1 < size.x() && reachable[c + 1]) {
      EXPECT_NEAR(arcs[c + 1].lo - arcs[c].lo, 0.8, 1e-9) << c;
    }
  }
}

TEST(UnwrapArcsTest, UnwrapsAThreeDimensionalFieldThatWrapsManyTimes) {
  const Eigen::Vector3i size(9, 8, 7);
  const int count = size.prod();
  std::vector<std::uint8_t> reachable(count, 1);
  std::vector<Arc> arcs(count);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  int wrapped_jumps = 0;
  for (int c = 0; c < count; ++c) {
    const int i = c % 9, j = (c / 9) % 8, k = c / 72;
    const double mid = std::remainder(0.9 * i - 0.7 * j + 0.5 * k, kTwoPi);
    const double half = 0.2 + 1.5 * unit(rng);  // mixed widths change the fill order
    arcs[c] = Arc{mid - half, mid + half};
    if (i > 0 && std::abs(mid - 0.5 * (arcs[c - 1].lo + arcs[c - 1].hi)) > kPi) ++wrapped_jumps;
  }
  EXPECT_GT(wrapped_jumps, 20);
  UnwrapArcs(size, reachable, &arcs);
  for (int c = 0; c < count; ++c) {
    const int i = c % 9, j = (c / 9) % 8;
    const double mid = 0.5 * (arcs[c].lo + arcs[c].hi);
    if (i > 0) EXPECT_NEAR(mid - 0.5 * (arcs[c - 1].lo + arcs[c - 1].hi), 0.9, 1e-9);
    if (j > 0) EXPECT_NEAR(mid - 0.5 * (arcs[c - 9].lo + arcs[c - 9].hi), -0.7, 1e-9);
    if (c >= 72) EXPECT_NEAR(mid - 0.5 * (arcs[c - 72].lo + arcs[c - 72].hi), 0.5, 1e-9);
  }
}

TEST(UnwrapArcsTest, PutsTheCutOfAFieldWindingRoundALineAmongTheLateCells) {
  // A 21 x 21 slice round a centre, the arcs following the azimuth (as an arm's grasp angles
  // follow it round the shoulder), narrowest in front (x > centre). With the cells behind the
  // centre delayed by their azimuth, as build_maps.cc does, the field is
  // continuous everywhere but on the line straight behind the centre.
  const Eigen::Vector3i size(21, 21, 1);
  const int count = size.prod();
  std::vector<std::uint8_t> reachable(count, 0);
  std::vector<double> delay(count, 0.0);
  std::vector<Arc> arcs(count);
  for (int c = 0; c < count; ++c) {
    const int x = c % 21 - 10, y = c / 21 - 10;
    const double r = std::hypot(x, y);
    if (r < 3 || r > 10) continue;  // an annulus: the field winds round the hole
    reachable[c] = 1;
    delay[c] = x < 0 ? 16.0 + 40.0 * std::abs(std::atan2(y, x)) : 0.0;
    const double mid = std::atan2(y, x);
    const double half = x > 0 ? 0.1 + 0.01 * r : 0.5;
    arcs[c] = Arc{mid - half, mid + half};
  }
  UnwrapArcs(size, reachable, &arcs, delay);
  int jumps_elsewhere = 0, jumps_behind = 0;
  for (int c = 0; c < count; ++c) {
    if (!reachable[c]) continue;
    const double mid = 0.5 * (arcs[c].lo + arcs[c].hi);
    EXPECT_LT(std::abs(mid), 2 * kPi);
    for (int d : {c + 1, c + 21}) {
      if (d >= count || !reachable[d] || (d == c + 1 && c % 21 == 20)) continue;
      if (std::abs(0.5 * (arcs[d].lo + arcs[d].hi) - mid) > kPi) {
        // Straight behind: the vertical step between rows y = -1, 0, 1 left of the hole.
        const int x = c % 21 - 10, y = c / 21 - 10;
        (x < -2 && d == c + 21 && y >= -1 && y <= 0 ? jumps_behind : jumps_elsewhere) += 1;
      }
    }
  }
  EXPECT_EQ(jumps_elsewhere, 0);
  EXPECT_GT(jumps_behind, 0);  // the winding forces a cut somewhere
}

TEST(UnwrapArcsTest, CentresFullArcsOnTheirNeighbours) {
  const Eigen::Vector3i size(5, 1, 1);
  std::vector<std::uint8_t> reachable(5, 1);
  // Cell 2 is the seed (the narrowest arc); cell 4 is given wrapped.
  std::vector<Arc> arcs = {
      {2.5, 3.0}, {2.7, 3.2}, {2.9, 3.3}, {-kPi, kPi}, {3.3 - kTwoPi, 3.8 - kTwoPi}};
  UnwrapArcs(size, reachable, &arcs);
  EXPECT_NEAR(arcs[2].lo, 2.9, 1e-12);
  EXPECT_NEAR(arcs[3].lo, 3.1 - kPi, 1e-12);
  EXPECT_NEAR(arcs[3].hi, 3.1 + kPi, 1e-12);
  EXPECT_NEAR(arcs[4].lo, 3.3, 1e-12);
  EXPECT_NEAR(arcs[0].lo, 2.5, 1e-12);
}

}  // namespace
}  // namespace ctamp
