#include "ctamp/filter/lp_solver.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace ctamp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// x + y <= 1, x - y in [-0.5, 0.5], 0 <= x, y <= 10.
LpModel Triangle() {
  LpModel m;
  m.col_lo = {0, 0};
  m.col_hi = {10, 10};
  m.rows.push_back({.terms = {{0, 1}, {1, 1}}, .lo = -kInf, .hi = 1});
  m.rows.push_back({.terms = {{0, 1}, {1, -1}}, .lo = -0.5, .hi = 0.5});
  return m;
}

TEST(LpSolverTest, MinimisesAndMaximisesOneColumn) {
  auto lp = MakeClpLpSolver();
  lp->Load(Triangle());
  LpResult r = lp->Optimize(0, /*maximize=*/true, /*warm_start=*/true);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 0.75, 1e-9);  // x + y = 1, x - y = 0.5
  EXPECT_NEAR(lp->Solution()[1], 0.25, 1e-9);
  r = lp->Optimize(0, /*maximize=*/false, true);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 0.0, 1e-9);
  r = lp->Optimize(1, /*maximize=*/true, true);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 0.75, 1e-9);
}

TEST(LpSolverTest, ProvesInfeasibility) {
  LpModel m = Triangle();
  m.rows.push_back({.terms = {{0, 1}, {1, 1}}, .lo = 2, .hi = kInf});
  auto lp = MakeClpLpSolver();
  lp->Load(m);
  EXPECT_EQ(lp->Optimize(0, false, true).status, LpStatus::kInfeasible);
}

TEST(LpSolverTest, ReportsUnboundedColumns) {
  LpModel m;
  m.col_lo = {0, -kInf};
  m.col_hi = {1, kInf};
  m.rows.push_back({.terms = {{0, 1}, {1, -1}}, .lo = -kInf, .hi = 0});  // y >= x
  auto lp = MakeClpLpSolver();
  lp->Load(m);
  EXPECT_EQ(lp->Optimize(1, /*maximize=*/true, true).status, LpStatus::kUnbounded);
  const LpResult r = lp->Optimize(1, /*maximize=*/false, true);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 0.0, 1e-9);
}

TEST(LpSolverTest, ColumnBoundsAndRowChangesTakeEffectOnTheWarmModel) {
  auto lp = MakeClpLpSolver();
  lp->Load(Triangle());
  ASSERT_EQ(lp->Optimize(0, true, true).status, LpStatus::kOptimal);
  lp->SetColumnBounds(1, 0, 0.1);  // x - y <= 0.5 now caps x at 0.6
  LpResult r = lp->Optimize(0, true, true);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 0.6, 1e-9);
  lp->SetRow(1, {.terms = {{0, 1}, {1, -2}}, .lo = -0.5, .hi = 0.5});  // x <= 0.5 + 2y
  r = lp->Optimize(0, true, true);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 0.7, 1e-9);
  lp->SetRow(0, {.terms = {{0, 1}, {1, 1}}, .lo = 3, .hi = kInf});
  EXPECT_EQ(lp->Optimize(0, true, true).status, LpStatus::kInfeasible);
}

TEST(LpSolverTest, WarmAndColdStartsAgreeOnRandomPolytopes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 12;
    LpModel m;
    std::vector<double> x0(n);
    for (int j = 0; j < n; ++j) {
      m.col_lo.push_back(-2);
      m.col_hi.push_back(2);
      x0[j] = 0.5 * u(rng);
    }
    for (int r = 0; r < 20; ++r) {
      LpRow row;
      double act = 0;
      for (int j = 0; j < n; ++j) {
        if (u(rng) < -0.5) {
          row.terms.push_back({j, u(rng)});
          act += row.terms.back().coef * x0[j];
        }
      }
      if (row.terms.empty()) continue;
      row.lo = act - 0.1 - 0.2 * (u(rng) + 1);
      row.hi = act + 0.1 + 0.2 * (u(rng) + 1);
      m.rows.push_back(row);
    }
    auto warm = MakeClpLpSolver();
    auto cold = MakeClpLpSolver();
    warm->Load(m);
    cold->Load(m);
    long warm_iterations = 0, cold_iterations = 0;
    for (int j = 0; j < n; ++j) {
      for (bool maximize : {false, true}) {
        const LpResult a = warm->Optimize(j, maximize, true);
        const LpResult b = cold->Optimize(j, maximize, false);
        ASSERT_EQ(a.status, LpStatus::kOptimal);
        ASSERT_EQ(b.status, LpStatus::kOptimal);
        EXPECT_NEAR(a.value, b.value, 1e-8);
        warm_iterations += a.iterations;
        cold_iterations += b.iterations;
      }
    }
    EXPECT_LE(warm_iterations, cold_iterations);
  }
}

TEST(LpSolverTest, IterationLimitIsAFailureNotAProof) {
  LpModel m;
  const int n = 30;
  for (int j = 0; j < n; ++j) {
    m.col_lo.push_back(0);
    m.col_hi.push_back(10);
  }
  for (int r = 0; r < n; ++r) {
    LpRow row{.terms = {}, .lo = -kInf, .hi = 1.0 + r};
    for (int j = 0; j < n; ++j) row.terms.push_back({j, 1.0 + ((r * 7 + j * 3) % 5)});
    m.rows.push_back(row);
  }
  auto lp = MakeClpLpSolver({.max_iterations = 1});
  lp->Load(m);
  LpRow sum{.terms = {}, .lo = 0.5, .hi = kInf};
  for (int j = 0; j < n; ++j) sum.terms.push_back({j, 1.0});
  lp->SetRow(0, sum);  // makes the slack basis infeasible: phase 1 needs iterations
  const LpStatus s = lp->Optimize(n - 1, true, false).status;
  EXPECT_EQ(s, LpStatus::kFailed);
}

// The LP of the side grasp of docs/filtering.md's regression (filter_test.cc,
// SideGraspKeepsTheMinimumOfGammaUnderEveryOptionCombination): columns 0-7 fixed objects,
// 8-10 the TCP, 11 gamma; the upper plane has an x coefficient of 1.4e-15. Solved cold (slack
// basis), CLP's primal simplex called the vertex gamma = 1.492 optimal although gamma =
// -2.356 is feasible; the reported value must be a valid bound all the same.
TEST(LpSolverTest, ReportedOptimumIsAValidBoundOnABadlyScaledModel) {
  LpModel m;
  m.col_lo = {0.62, 0.3, 0.8, 0, 0.62, -0.32, 0.8, 0, 0.5699999, -0.3700001, 0.92, -2.3562};
  m.col_hi = {0.62, 0.3, 0.8, 0, 0.62, -0.32, 0.8, 0, 0.6700001, -0.2699999, 0.92, 1.88496};
  m.rows.push_back({.terms = {{8, 1}, {4, -1}}, .lo = -0.05, .hi = 0.05});
  m.rows.push_back({.terms = {{9, 1}, {5, -1}}, .lo = -0.05, .hi = 0.05});
  m.rows.push_back({.terms = {{10, 1}, {6, -1}}, .lo = 0.12, .hi = 0.12});
  m.rows.push_back({.terms = {{11, 1}, {8, -1.9634962025601417}, {9, -1.9634962138216956}},
                    .lo = -2.748893971580771,
                    .hi = kInf});
  m.rows.push_back({.terms = {{11, 1}, {8, -1.400062077990614e-15}, {9, -3.9269912355504926}},
                    .lo = -kInf,
                    .hi = 2.9452433039489585});
  for (const bool warm : {false, true}) {
    SCOPED_TRACE(warm ? "warm" : "cold");
    auto lp = MakeClpLpSolver();
    lp->Load(m);
    const LpResult lo = lp->Optimize(11, /*maximize=*/false, warm);
    ASSERT_EQ(lo.status, LpStatus::kOptimal);
    EXPECT_LE(lo.value, -2.3561939);  // the true minimum, at x = 0.57, y = -0.37
    const LpResult hi = lp->Optimize(11, /*maximize=*/true, warm);
    ASSERT_EQ(hi.status, LpStatus::kOptimal);
    EXPECT_GE(hi.value, 1.8849555);  // 2.94524 - 3.92699 * 0.27
    EXPECT_LE(hi.value, 1.88496);
  }
}

}  // namespace
}  // namespace ctamp
