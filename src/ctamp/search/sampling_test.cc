#include "ctamp/search/sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

// Star discrepancy of 2-D points, approximated on the anchored boxes [0, a) x [0, b) with a, b
// on a 64 x 64 grid: max |fraction of points inside - area|.
double StarDiscrepancy2d(const std::vector<Eigen::Vector2d>& points) {
  constexpr int kGrid = 64;
  double worst = 0;
  for (int i = 1; i <= kGrid; ++i) {
    for (int j = 1; j <= kGrid; ++j) {
      const double a = double(i) / kGrid, b = double(j) / kGrid;
      const auto inside = std::count_if(points.begin(), points.end(),
                                        [&](const auto& p) { return p.x() < a && p.y() < b; });
      worst = std::max(worst, std::abs(double(inside) / points.size() - a * b));
    }
  }
  return worst;
}

TEST(RadicalInverseTest, VanDerCorputBaseTwoStartsWithHalvesAndQuarters) {
  const std::vector<double> v = VanDerCorput(7);
  const std::vector<double> expected = {0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
  EXPECT_EQ(v, expected);  // exact in base 2
}

TEST(RadicalInverseTest, MirrorsTheDigitsInAnyBase) {
  EXPECT_DOUBLE_EQ(RadicalInverse(1, 3), 1.0 / 3);
  EXPECT_DOUBLE_EQ(RadicalInverse(2, 3), 2.0 / 3);
  EXPECT_DOUBLE_EQ(RadicalInverse(3, 3), 1.0 / 9);
  EXPECT_DOUBLE_EQ(RadicalInverse(5, 3), 1.0 / 9 + 2.0 / 3);  // 5 = 12 in base 3 -> 0.21
  EXPECT_DOUBLE_EQ(RadicalInverse(6, 10), 0.6);
  EXPECT_DOUBLE_EQ(RadicalInverse(123, 10), 0.321);
  EXPECT_EQ(RadicalInverse(0, 7), 0.0);
  EXPECT_LT(RadicalInverse(std::numeric_limits<std::uint64_t>::max(), 3), 1.0);
  EXPECT_LT(RadicalInverse(std::numeric_limits<std::uint64_t>::max(), 2), 1.0);
  EXPECT_THROW((void)RadicalInverse(1, 1), InputError);
}

TEST(RadicalInverseTest, FirstBasePowerPointsFormTheRegularGrid) {
  // The first b^k points (indices 0..b^k-1) are exactly the multiples of b^-k.
  std::vector<double> v = VanDerCorput(242, 3);  // indices 1..242, plus index 0 = 0
  v.push_back(0.0);
  std::sort(v.begin(), v.end());
  for (int i = 0; i < 243; ++i) EXPECT_NEAR(v[i], i / 243.0, 1e-12);
}

TEST(HaltonTest, PointsLieInTheUnitCubeAndUseTheFirstPrimes) {
  for (int dims : {1, 2, 3, 4, kMaxHaltonDims}) {
    const auto points = Halton(1000, dims);
    ASSERT_EQ(points.size(), 1000u);
    for (const Eigen::VectorXd& p : points) {
      ASSERT_EQ(p.size(), dims);
      EXPECT_TRUE((p.array() >= 0).all() && (p.array() < 1).all()) << p.transpose();
    }
  }
  const Eigen::VectorXd p = HaltonPoint(1, 4);
  EXPECT_DOUBLE_EQ(p[0], 1.0 / 2);
  EXPECT_DOUBLE_EQ(p[1], 1.0 / 3);
  EXPECT_DOUBLE_EQ(p[2], 1.0 / 5);
  EXPECT_DOUBLE_EQ(p[3], 1.0 / 7);
  EXPECT_EQ(Halton(5, 3)[4], HaltonPoint(5, 3));
}

TEST(HaltonTest, HasLowerDiscrepancyThanPseudoRandomPoints) {
  constexpr int kN = 500;
  std::vector<Eigen::Vector2d> halton, random;
  for (const Eigen::VectorXd& p : Halton(kN, 2)) halton.emplace_back(p[0], p[1]);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < kN; ++i) random.emplace_back(u(rng), u(rng));
  const double d_halton = StarDiscrepancy2d(halton);
  const double d_random = StarDiscrepancy2d(random);
  // Halton's star discrepancy is O(log(n)^2 / n); about 0.01 at n = 500, pseudo-random points
  // are near 1/sqrt(n) ~ 0.045.
  EXPECT_LT(d_halton, 0.015);
  EXPECT_LT(d_halton, 0.5 * d_random);
}

TEST(SequenceOptionsTest, OffsetSkipsPointsReproducibly) {
  const auto all = VanDerCorput(20, 5);
  const auto skipped = VanDerCorput(10, 5, {.offset = 10});
  EXPECT_EQ(std::vector<double>(all.begin() + 10, all.end()), skipped);
  EXPECT_EQ(SampleAngles(8, {.offset = 3}), SampleAngles(8, {.offset = 3}));
  EXPECT_NE(SampleAngles(8, {.offset = 3}), SampleAngles(8, {.offset = 4}));
  const auto halton = Halton(12, 4);
  EXPECT_EQ(Halton(2, 4, {.offset = 10})[1], halton[11]);
  EXPECT_THROW((void)VanDerCorput(2, 2, {.offset = std::numeric_limits<std::uint64_t>::max()}),
               InputError);
}

TEST(SampleAnglesTest, SpreadsOverTheCircleInVanDerCorputOrder) {
  const std::vector<double> a = SampleAngles(10);
  ASSERT_EQ(a.size(), 10u);
  EXPECT_DOUBLE_EQ(a[0], 0.0);
  EXPECT_DOUBLE_EQ(a[1], -kPi / 2);
  EXPECT_DOUBLE_EQ(a[2], kPi / 2);
  EXPECT_DOUBLE_EQ(a[3], -3 * kPi / 4);
  for (double x : a) EXPECT_TRUE(x >= -kPi && x < kPi) << x;
  EXPECT_EQ(std::set<double>(a.begin(), a.end()).size(), a.size());
  // The first 2^k - 1 angles, with -pi, form the regular grid of step 2pi / 2^k.
  std::vector<double> grid = SampleAngles(15);
  grid.push_back(-kPi);
  std::sort(grid.begin(), grid.end());
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(grid[i], -kPi + i * 2 * kPi / 16, 1e-12);
  EXPECT_TRUE(SampleAngles(0).empty());
  EXPECT_THROW((void)SampleAngles(-1), InputError);
}

TEST(SamplePlacementsTest, CoversTheRectangleAndAllAngles) {
  const Eigen::Vector2d half(0.3, 0.1);
  const auto p = SamplePlacements(500, half);
  ASSERT_EQ(p.size(), 500u);
  Eigen::Vector3d lo = p[0], hi = p[0];
  for (const Eigen::Vector3d& s : p) {
    EXPECT_TRUE(s.x() >= -0.3 && s.x() < 0.3 && s.y() >= -0.1 && s.y() < 0.1);
    EXPECT_TRUE(s.z() >= -kPi && s.z() < kPi);
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  // 500 low-discrepancy points come within 1% of every side.
  EXPECT_LT(lo.x(), -0.297);
  EXPECT_GT(hi.x(), 0.297);
  EXPECT_LT(lo.y(), -0.099);
  EXPECT_GT(hi.y(), 0.099);
  EXPECT_LT(lo.z(), -0.99 * kPi);
  EXPECT_GT(hi.z(), 0.99 * kPi);
  // Each quarter of the rectangle holds about a quarter of the points.
  const auto q =
      std::count_if(p.begin(), p.end(), [](const auto& s) { return s.x() < 0 && s.y() < 0; });
  EXPECT_NEAR(q, 125, 5);
  // The first point is the rectangle's centre line, then the mirrored Halton digits.
  EXPECT_DOUBLE_EQ(p[0].x(), 0.0);
  EXPECT_DOUBLE_EQ(p[0].y(), -0.1 + 0.2 / 3);
  // A zero-size rectangle is a point.
  for (const auto& s : SamplePlacements(5, Eigen::Vector2d::Zero()))
    EXPECT_EQ(s.head<2>(), Eigen::Vector2d::Zero());
  EXPECT_THROW((void)SamplePlacements(5, Eigen::Vector2d(-0.1, 0.1)), InputError);
  EXPECT_THROW((void)SamplePlacements(5, Eigen::Vector2d(std::nan(""), 0.1)), InputError);
}

TEST(SampleRegraspTest, StaysInTheBoxAndIsDeterministic) {
  const Box3 box{.lo = Eigen::Vector3d(0.4, -0.2, 0.8), .hi = Eigen::Vector3d(0.6, 0.2, 1.0)};
  const auto r = SampleRegrasp(2000, box);
  ASSERT_EQ(r.size(), 2000u);
  for (const Eigen::Vector4d& s : r) {
    EXPECT_TRUE(box.Contains(s.head<3>()));
    EXPECT_TRUE((s.head<3>().array() < box.hi.array()).all());
    EXPECT_TRUE(s[3] >= -kPi && s[3] < kPi);
  }
  EXPECT_EQ(r, SampleRegrasp(2000, box));
  EXPECT_EQ(SampleRegrasp(100, box, {.offset = 1900}),
            std::vector<Eigen::Vector4d>(r.begin() + 1900, r.end()));
  // No two samples coincide.
  std::set<std::array<double, 4>> distinct;
  for (const auto& s : r) distinct.insert({s[0], s[1], s[2], s[3]});
  EXPECT_EQ(distinct.size(), r.size());
  Box3 bad = box;
  bad.lo.z() = 1.1;
  EXPECT_THROW((void)SampleRegrasp(5, bad), InputError);
}

TEST(HaltonTest, RejectsBadDimensionsAndCounts) {
  EXPECT_THROW((void)Halton(5, 0), InputError);
  EXPECT_THROW((void)Halton(5, kMaxHaltonDims + 1), InputError);
  EXPECT_THROW((void)HaltonPoint(1, 0), InputError);
  EXPECT_THROW((void)Halton(-1, 2), InputError);
  EXPECT_THROW((void)VanDerCorput(3, 1), InputError);
}

}  // namespace
}  // namespace ctamp
