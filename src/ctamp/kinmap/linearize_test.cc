#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "ctamp/common/error.h"
#include "ctamp/kinmap/build_maps.h"
#include "ctamp/kinmap/fake_arm_ik.h"
#include "ctamp/kinmap/kinematic_maps.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kH = 0.05;

// A hand-made map on a 20 x 20 x 20 grid of 5 cm cells from the world origin: cells are
// reachable inside a ball of radius 0.4 m around (0.5, 0.5, 0.5) and hold
// gamma_max = f(r) + 0.3 sin(9x), gamma_min = gamma_max - 1 with f linear.
double Field(const Eigen::Vector3d& r) { return 1.0 + 2.0 * r.x() - 1.5 * r.y() + 0.5 * r.z(); }

KinematicMaps SyntheticMaps(double wiggle) {
  MapGrid grid{
      .resolution = kH, .origin = Eigen::Vector3i::Zero(), .size = Eigen::Vector3i(20, 20, 20)};
  KinematicMap m;
  const int n = grid.CellCount();
  m.reachable.assign(n, 0);
  m.gamma_min.assign(n, 0);
  m.gamma_max.assign(n, 0);
  for (int c = 0; c < n; ++c) {
    const Eigen::Vector3d r = grid.Centre(c);
    if ((r - Eigen::Vector3d(0.5, 0.5, 0.5)).norm() > 0.4) continue;
    m.reachable[c] = 1;
    m.gamma_max[c] = static_cast<float>(Field(r) + wiggle * std::sin(9 * r.x()));
    m.gamma_min[c] = m.gamma_max[c] - 1.0f;
  }
  std::array<ArmMaps, 2> arms;
  for (ArmMaps& a : arms) {
    a.grid = grid;
    a.p_W_shoulder = Eigen::Vector3d(0.5, 0.5, 0.5);
    a.reach = 0.4;
    a.maps = {m};
  }
  KinematicMaps maps("synthetic", "id", kH, 0.1, {*FindMapPair("top/Oz1")}, std::move(arms), 0);
  // The raw fit: the tests below check the planes against the cells the box touches.
  maps.set_linearize_options({.dilation_cells = 0, .angle_margin_steps = 0});
  return maps;
}

Box3 MakeBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { return {lo, hi}; }

// Every reachable cell the box touches is bounded at sampled points of cell ∩ box.
void ExpectConservative(const KinematicMaps& maps, const Box3& box, const LinearBounds& b) {
  const ArmMaps& am = maps.arm(Arm::kLeft);
  const KinematicMap& m = am.maps[0];
  for (int c = 0; c < am.grid.CellCount(); ++c) {
    if (!m.reachable[c]) continue;
    const Eigen::Vector3d centre = am.grid.Centre(c);
    Box3 cell{centre.array() - kH / 2, centre.array() + kH / 2};
    Box3 inter{cell.lo.cwiseMax(box.lo), cell.hi.cwiseMin(box.hi)};
    if ((inter.lo.array() > inter.hi.array()).any()) continue;
    ASSERT_TRUE(b.feasible);
    for (int corner = 0; corner < 8; ++corner) {
      Eigen::Vector3d r;
      for (int d = 0; d < 3; ++d) r[d] = (corner >> d & 1) ? inter.hi[d] : inter.lo[d];
      EXPECT_GE(b.n_hi.dot(r) + b.m_hi, m.gamma_max[c]) << "cell " << c;
      EXPECT_LE(b.n_lo.dot(r) + b.m_lo, m.gamma_min[c]) << "cell " << c;
    }
  }
}

TEST(LinearizeTest, RecoversALinearFieldInsideTheWorkspace) {
  const KinematicMaps maps = SyntheticMaps(0.0);
  const Box3 box = MakeBox({0.40, 0.42, 0.45}, {0.52, 0.55, 0.58});
  const LinearBounds b = maps.Linearize(Arm::kLeft, "top/Oz1", box);
  ASSERT_TRUE(b.feasible);
  EXPECT_TRUE(b.n_hi.isApprox(Eigen::Vector3d(2.0, -1.5, 0.5), 1e-5)) << b.n_hi.transpose();
  EXPECT_TRUE(b.n_lo.isApprox(Eigen::Vector3d(2.0, -1.5, 0.5), 1e-5));
  // Shifted only by what the plane varies over half a cell, so it bounds whole cells.
  const double half_cell = 0.5 * kH * (2.0 + 1.5 + 0.5);
  const Eigen::Vector3d r(0.47, 0.5, 0.5);
  EXPECT_NEAR(b.n_hi.dot(r) + b.m_hi, Field(r) + half_cell, 1e-5);
  EXPECT_NEAR(b.n_lo.dot(r) + b.m_lo, Field(r) - 1.0 - half_cell, 1e-5);
  ExpectConservative(maps, box, b);
}

TEST(LinearizeTest, IsConservativeOnRandomBoxesInsideAcrossAndOutside) {
  const KinematicMaps maps = SyntheticMaps(0.3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Vector3d lo, size;
    for (int d = 0; d < 3; ++d) {
      lo[d] = -0.1 + 1.1 * unit(rng);
      size[d] = 0.01 + 0.2 * unit(rng);
    }
    const Box3 box{lo, lo + size};
    const LinearBounds b = maps.Linearize(Arm::kLeft, "top/Oz1", box);
    if (b.feasible) {
      ++feasible;
    } else {
      ++infeasible;
    }
    ExpectConservative(maps, box, b);
  }
  EXPECT_GT(feasible, 50);
  EXPECT_GT(infeasible, 10);
}

TEST(LinearizeTest, BoxOutsideTheWorkspaceIsInfeasible) {
  const KinematicMaps maps = SyntheticMaps(0.0);
  // Inside the grid but outside the reachable ball, and outside the grid altogether.
  EXPECT_FALSE(
      maps.Linearize(Arm::kLeft, "top/Oz1", MakeBox({0.0, 0.0, 0.0}, {0.1, 0.1, 0.1})).feasible);
  EXPECT_FALSE(maps.Linearize(Arm::kLeft, "top/Oz1", MakeBox({3, 3, 3}, {4, 4, 4})).feasible);
  EXPECT_FALSE(
      maps.Linearize(Arm::kLeft, "top/Oz1", MakeBox({-2, 0.4, 0.4}, {-1, 0.6, 0.6})).feasible);
}

TEST(LinearizeTest, BoxAcrossTheEdgeOfTheGridUsesTheCellsInside) {
  const KinematicMaps maps = SyntheticMaps(0.0);
  const Box3 box = MakeBox({0.45, 0.45, 0.80}, {0.55, 0.55, 2.0});
  const LinearBounds b = maps.Linearize(Arm::kLeft, "top/Oz1", box);
  ASSERT_TRUE(b.feasible);
  ExpectConservative(maps, box, b);
}

TEST(LinearizeTest, IncludesACellWhoseCentreLiesOutsideTheBox) {
  // The box [0.905, 0.92] in x holds no cell centre (centres at 0.90 and 0.95), but TCPs in it
  // lie in the cell of 0.90, the only reachable one along this row.
  const KinematicMaps maps = SyntheticMaps(0.0);
  const Box3 box = MakeBox({0.905, 0.495, 0.495}, {0.92, 0.505, 0.505});
  const LinearBounds b = maps.Linearize(Arm::kLeft, "top/Oz1", box);
  ASSERT_TRUE(b.feasible);
  const Eigen::Vector3d centre(0.9, 0.5, 0.5);
  EXPECT_GE(b.n_hi.dot(Eigen::Vector3d(0.91, 0.5, 0.5)) + b.m_hi, Field(centre) - 1e-6);
  ExpectConservative(maps, box, b);
}

TEST(LinearizeTest, ThinBoxGivesNoSlopeAcrossItsSingleLayer) {
  const KinematicMaps maps = SyntheticMaps(0.0);
  const Box3 box = MakeBox({0.35, 0.35, 0.501}, {0.6, 0.6, 0.502});
  const LinearBounds b = maps.Linearize(Arm::kLeft, "top/Oz1", box);
  ASSERT_TRUE(b.feasible);
  EXPECT_NEAR(b.n_hi.z(), 0.0, 1e-12);
  EXPECT_NEAR(b.n_hi.x(), 2.0, 1e-5);
  ExpectConservative(maps, box, b);
}

TEST(LinearizeTest, LargeBoxesGetConstantBounds) {
  KinematicMaps maps = SyntheticMaps(0.3);
  maps.set_linearize_options({.max_fit_cells = 100, .dilation_cells = 0, .angle_margin_steps = 0});
  const Box3 box = MakeBox({0.3, 0.3, 0.3}, {0.7, 0.7, 0.7});  // 9^3 cells
  const LinearBounds b = maps.Linearize(Arm::kLeft, "top/Oz1", box);
  ASSERT_TRUE(b.feasible);
  EXPECT_TRUE(b.n_hi.isZero());
  EXPECT_TRUE(b.n_lo.isZero());
  float lo = 1e9, hi = -1e9;
  const ArmMaps& am = maps.arm(Arm::kLeft);
  for (int c = 0; c < am.grid.CellCount(); ++c) {
    const Eigen::Vector3d r = am.grid.Centre(c);
    if (!am.maps[0].reachable[c] || (r.array() < 0.275).any() || (r.array() > 0.725).any())
      continue;
    lo = std::min(lo, am.maps[0].gamma_min[c]);
    hi = std::max(hi, am.maps[0].gamma_max[c]);
  }
  EXPECT_EQ(b.m_lo, lo);
  EXPECT_EQ(b.m_hi, hi);
  EXPECT_THROW(maps.set_linearize_options({.max_fit_cells = 0}), InputError);
}

// The default options also bound the values of the neighbouring cells and one angle step more,
// so that a TCP off a cell centre or between two sampled angles is not cut off.
TEST(LinearizeTest, DilationBoundsTheNeighbouringCellsAndOneAngleStep) {
  KinematicMaps maps = SyntheticMaps(0.3);
  const Box3 point = MakeBox(Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(0.5, 0.5, 0.5));
  const LinearBounds raw = maps.Linearize(Arm::kLeft, "top/Oz1", point);
  maps.set_linearize_options({});
  const LinearBounds dilated = maps.Linearize(Arm::kLeft, "top/Oz1", point);
  ASSERT_TRUE(raw.feasible && dilated.feasible);
  const Eigen::Vector3d p(0.5, 0.5, 0.5);
  EXPECT_LE(dilated.n_lo.dot(p) + dilated.m_lo,
            raw.n_lo.dot(p) + raw.m_lo - maps.angle_step() + 1e-9);
  EXPECT_GE(dilated.n_hi.dot(p) + dilated.m_hi,
            raw.n_hi.dot(p) + raw.m_hi + maps.angle_step() - 1e-9);
  // Every neighbouring cell's values hold at the point.
  const MapGrid& grid = maps.arm(Arm::kLeft).grid;
  const KinematicMap& map = maps.map(Arm::kLeft, 0);
  const int centre = *grid.CellOf(p);
  const Eigen::Vector3i c = grid.Coords(centre);
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int cell = grid.Index(c.x() + dx, c.y() + dy, c.z() + dz);
        if (!map.reachable[cell]) continue;
        EXPECT_LE(dilated.n_lo.dot(p) + dilated.m_lo, map.gamma_min[cell] + 1e-6);
        EXPECT_GE(dilated.n_hi.dot(p) + dilated.m_hi, map.gamma_max[cell] - 1e-6);
      }
    }
  }
  EXPECT_THROW(maps.set_linearize_options({.dilation_cells = -1}), InputError);
  EXPECT_THROW(maps.set_linearize_options({.angle_margin_steps = -0.5}), InputError);
}

TEST(LinearizeTest, RejectsBadInput) {
  const KinematicMaps maps = SyntheticMaps(0.0);
  EXPECT_THROW(maps.Linearize(Arm::kLeft, "side/Oz9", MakeBox({0.4, 0.4, 0.4}, {0.5, 0.5, 0.5})),
               InputError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(maps.Linearize(Arm::kLeft, "top/Oz1", MakeBox({nan, 0.4, 0.4}, {0.5, 0.5, 0.5})),
               InputError);
  // An empty box holds no TCP position.
  EXPECT_FALSE(
      maps.Linearize(Arm::kLeft, "top/Oz1", MakeBox({0.5, 0.4, 0.4}, {0.4, 0.5, 0.5})).feasible);
  // Unbounded boxes are clamped to the grid.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(
      maps.Linearize(Arm::kLeft, "top/Oz1", MakeBox({-inf, -inf, -inf}, {inf, inf, inf})).feasible);
}

// On a built map: TCP positions anywhere in a random grasp-size box, at a reachable cell's arc
// value, satisfy the planes (the map read as constant over each cell).
TEST(LinearizeTest, BoundsCellValuesOfABuiltMap) {
  const KinematicMaps maps = BuildKinematicMaps(FakeArmSetups(true), "fake", "id",
                                                {.resolution = 0.1,
                                                 .angle_step = 0.3,
                                                 .pairs = {"side/Oz1"},
                                                 .threads = 2,
                                                 .progress = false});
  const ArmMaps& am = maps.arm(Arm::kRight);
  const KinematicMap& m = am.maps[0];
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> unit(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int c = static_cast<int>(unit(rng) * am.grid.CellCount());
    if (!m.reachable[c]) continue;
    const Eigen::Vector3d r =
        am.grid.Centre(c) +
        Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 0.1;
    Eigen::Vector3d size(0.02 + 0.08 * unit(rng), 0.02 + 0.08 * unit(rng), 0.02 + 0.08 * unit(rng));
    Box3 box;
    box.lo = r - size.cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    box.hi = box.lo + size;
    const LinearBounds b = maps.Linearize(Arm::kRight, "side/Oz1", box);
    ASSERT_TRUE(b.feasible);
    ++checked;
    EXPECT_GE(b.n_hi.dot(r) + b.m_hi, m.gamma_max[c]);
    EXPECT_LE(b.n_lo.dot(r) + b.m_lo, m.gamma_min[c]);
  }
  EXPECT_GT(checked, 300);
}

}  // namespace
}  // namespace ctamp
