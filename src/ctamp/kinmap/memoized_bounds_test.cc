#include "ctamp/kinmap/memoized_bounds.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ctamp {
namespace {

// Bounds that depend on every argument, and count the calls.
class CountingBounds final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm arm, std::string_view pair, const Box3& box) const override {
    ++calls;
    if (pair == "unknown") throw std::invalid_argument("unknown pair");
    LinearBounds b;
    b.feasible = box.hi.x() > 0;
    b.n_lo = box.lo + Eigen::Vector3d::Constant(Index(arm));
    b.m_lo = static_cast<double>(pair.size());
    b.n_hi = box.hi;
    b.m_hi = b.m_lo + 1;
    return b;
  }
  mutable int calls = 0;
};

Box3 MakeBox(double x) { return Box3{Eigen::Vector3d(x, 0.1, 0.2), Eigen::Vector3d(x + 1, 1, 2)}; }

void ExpectSame(const LinearBounds& a, const LinearBounds& b) {
  EXPECT_EQ(a.feasible, b.feasible);
  EXPECT_EQ(a.n_lo, b.n_lo);
  EXPECT_EQ(a.m_lo, b.m_lo);
  EXPECT_EQ(a.n_hi, b.n_hi);
  EXPECT_EQ(a.m_hi, b.m_hi);
}

TEST(MemoizedBoundsTest, AnswersARepeatedRequestFromMemoryWithTheSameBounds) {
  const CountingBounds inner;
  const MemoizedBounds memo(inner);
  const LinearBounds first = memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(0.5));
  const LinearBounds again = memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(0.5));
  EXPECT_EQ(inner.calls, 1);
  EXPECT_EQ(memo.hits(), 1);
  EXPECT_EQ(memo.misses(), 1);
  ExpectSame(again, first);
  ExpectSame(again, inner.Linearize(Arm::kLeft, "top/Oz1", MakeBox(0.5)));
}

TEST(MemoizedBoundsTest, AsksAgainWhenTheArmThePairOrTheBoxDiffer) {
  const CountingBounds inner;
  const MemoizedBounds memo(inner);
  const LinearBounds base = memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(0.5));
  const LinearBounds right = memo.Linearize(Arm::kRight, "top/Oz1", MakeBox(0.5));
  const LinearBounds side = memo.Linearize(Arm::kLeft, "side/Oz1", MakeBox(0.5));
  const LinearBounds nudged = memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(0.5 + 1e-12));
  EXPECT_EQ(inner.calls, 4);
  EXPECT_EQ(memo.hits(), 0);
  EXPECT_NE(right.n_lo, base.n_lo);
  EXPECT_NE(side.m_lo, base.m_lo);
  EXPECT_NE(nudged.n_lo, base.n_lo);
  // -0.0 and 0.0 are the same box.
  (void)memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(0.0));
  (void)memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(-0.0));
  EXPECT_EQ(memo.hits(), 1);
}

TEST(MemoizedBoundsTest, ForgetsEverythingWhenFullAndPassesExceptionsOn) {
  const CountingBounds inner;
  const MemoizedBounds memo(inner, 2);
  (void)memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(1));
  (void)memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(2));
  (void)memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(3));  // clears, then remembers box 3
  (void)memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(3));
  (void)memo.Linearize(Arm::kLeft, "top/Oz1", MakeBox(1));
  EXPECT_EQ(inner.calls, 4);
  EXPECT_THROW((void)memo.Linearize(Arm::kLeft, "unknown", MakeBox(1)), std::invalid_argument);
  EXPECT_THROW((void)memo.Linearize(Arm::kLeft, "unknown", MakeBox(1)), std::invalid_argument);
  EXPECT_EQ(inner.calls, 6);
}

}  // namespace
}  // namespace ctamp
