#include "ctamp/kinmap/kinematic_maps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "ctamp/common/error.h"
#include "ctamp/geometry/orientation.h"
#include "ctamp/kinmap/build_maps.h"
#include "ctamp/kinmap/check_maps.h"
#include "ctamp/kinmap/fake_arm_ik.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

KinmapOptions Coarse() {
  return {.resolution = 0.1, .angle_step = 0.2, .threads = 2, .progress = false};
}

// One coarse build shared by the tests of this file (about a second).
const KinematicMaps& CoarseMaps() {
  static const KinematicMaps maps =
      BuildKinematicMaps(FakeArmSetups(true), "fake", "fake-identity", Coarse());
  return maps;
}

TEST(MapPairTest, HasEighteenGraspPairsAndPour) {
  const std::vector<MapPair> pairs = AllMapPairs();
  ASSERT_EQ(pairs.size(), 19u);
  std::set<std::string> names;
  for (const MapPair& p : pairs) {
    names.insert(p.name);
    EXPECT_TRUE((p.R_p.transpose() * p.R_p).isIdentity(1e-12)) << p.name;
    EXPECT_NEAR(p.R_p.determinant(), 1.0, 1e-12) << p.name;
    EXPECT_NEAR(p.axis.norm(), 1.0, 1e-12) << p.name;
  }
  EXPECT_EQ(names.size(), 19u);
  EXPECT_EQ(MapPairName(GraspType::kTop, Orientation::kOz1), "top/Oz1");
  EXPECT_EQ(MapPairName(GraspType::kSide, Orientation::kOx2), "side/Ox2");
  const auto top = FindMapPair("top/Oz1");
  ASSERT_TRUE(top);
  EXPECT_TRUE(top->R_p.isApprox(TcpTemplateFrame(GraspType::kTop, Orientation::kOz1)));
  EXPECT_TRUE(top->axis.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_FALSE(FindMapPair("top/Oz3"));
}

TEST(MapPairTest, PourRotatesTheForwardSideGraspAboutWorldX) {
  const auto pour = FindMapPair(kPourPairName);
  ASSERT_TRUE(pour);
  EXPECT_TRUE(pour->axis.isApprox(Eigen::Vector3d::UnitX()));
  // Hand pointing forward (+x), thumb (x_T) up at gamma = 0; a quarter turn tips the thumb
  // over to -y while the approach stays along +x.
  const Eigen::Matrix3d R0 = pour->RotationAt(0);
  EXPECT_TRUE(R0.col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(R0.col(0).isApprox(Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix3d R90 = pour->RotationAt(kPi / 2);
  EXPECT_TRUE(R90.col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(R90.col(0).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(KinematicMapsTest, GridCoversTheReachBall) {
  const KinematicMaps& maps = CoarseMaps();
  for (Arm a : kBothArms) {
    const ArmMaps& am = maps.arm(a);
    for (int dx = -1; dx <= 1; dx += 2) {
      for (int d = 0; d < 3; ++d) {
        Eigen::Vector3d p = am.p_W_shoulder;
        p[d] += dx * am.reach;
        EXPECT_TRUE(am.grid.CellOf(p).has_value());
      }
    }
    EXPECT_FALSE(am.grid.CellOf(am.p_W_shoulder + Eigen::Vector3d(am.reach + 0.2, 0, 0)));
    // Centres lie at world multiples of the resolution.
    const Eigen::Vector3d p = am.p_W_shoulder + Eigen::Vector3d(0.31, 0.02, -0.04);
    const Eigen::Vector3d expected = (p / 0.1).array().round().matrix() * 0.1;
    const int c = *am.grid.CellOf(p);
    EXPECT_TRUE(am.grid.Centre(c).isApprox(expected, 1e-9));
  }
  EXPECT_EQ(maps.pairs().size(), 19u);
  EXPECT_NEAR(maps.angle_step(), 2 * kPi / 32, 1e-12);
}

// Exhaustive at cell centres: every angle (dense, not just the samples) with an exact IK
// solution lies in its cell's arc; unreachable cells have none.
TEST(KinematicMapsTest, ArcsCoverEveryFeasibleAngleAtCellCentres) {
  const KinematicMaps& maps = CoarseMaps();
  int feasible = 0;
  int partial_arcs = 0;
  for (Arm a : kBothArms) {
    const ArmMaps& am = maps.arm(a);
    const FakeArmIk ik(am.p_W_shoulder, am.reach);
    for (int p : {0, 4, 8, 13, 17, 18}) {  // tested and derived pairs
      const MapPair& pair = maps.pairs()[p];
      const KinematicMap& m = maps.map(a, p);
      for (int c = 0; c < am.grid.CellCount(); ++c) {
        const auto arc = m.CellArc(c);
        if (arc && !arc->IsFull()) ++partial_arcs;
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.translation() = am.grid.Centre(c);
        for (int t = 0; t < 360; ++t) {
          const double gamma = -kPi + 2 * kPi * (t + 0.37) / 360;
          X.linear() = pair.RotationAt(gamma);
          if (!ik.HasSolution(X)) continue;
          ++feasible;
          ASSERT_TRUE(arc) << pair.name << " cell " << c;
          ASSERT_TRUE(arc->ContainsModulo(gamma)) << pair.name << " cell " << c << " " << gamma;
        }
      }
    }
  }
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(partial_arcs, 100);  // the test exercises partial arcs, not only full circles
}

TEST(KinematicMapsTest, RandomCheckFindsNoViolationAtCellCentres) {
  const KinematicMaps& maps = CoarseMaps();
  const FakeArmIk left(maps.arm(Arm::kLeft).p_W_shoulder, maps.arm(Arm::kLeft).reach);
  const FakeArmIk right(maps.arm(Arm::kRight).p_W_shoulder, maps.arm(Arm::kRight).reach);
  const CheckSummary s = CheckKinematicMaps(maps, {&left, &right}, {.samples = 20000, .seed = 3});
  EXPECT_EQ(s.on_grid.samples, 20000);
  EXPECT_GT(s.on_grid.feasible, 1000);
  EXPECT_EQ(s.on_grid.violations_cells, 0);
  EXPECT_EQ(s.on_grid.violations_linear, 0);
  EXPECT_EQ(s.off_grid.samples, 20000);
  EXPECT_GT(s.off_grid.feasible, 1000);
}

// Neighbouring partial arcs are within π of each other (midpoints) except along the cut that
// any unwrapping needs where the field winds round a line (here, the top grasps' angle follows
// the azimuth round the shoulder): those cuts are rare and fall between wide arcs.
TEST(KinematicMapsTest, NeighbouringArcsAreContinuousAwayFromTheCut) {
  const KinematicMaps& maps = CoarseMaps();
  int pairs_checked = 0;
  int jumps = 0;
  for (Arm a : kBothArms) {
    const MapGrid& g = maps.arm(a).grid;
    for (int p = 0; p < static_cast<int>(maps.pairs().size()); ++p) {
      const KinematicMap& m = maps.map(a, p);
      for (int c = 0; c < g.CellCount(); ++c) {
        const Eigen::Vector3i ijk = g.Coords(c);
        for (int d = 0; d < 3; ++d) {
          if (ijk[d] + 1 >= g.size[d]) continue;
          Eigen::Vector3i n = ijk;
          ++n[d];
          const int e = g.Index(n.x(), n.y(), n.z());
          const auto u = m.CellArc(c), v = m.CellArc(e);
          if (!u || !v || u->IsFull() || v->IsFull()) continue;
          ++pairs_checked;
          const double mid_u = 0.5 * (u->lo + u->hi), mid_v = 0.5 * (v->lo + v->hi);
          if (std::abs(mid_u - mid_v) > kPi) ++jumps;
        }
      }
    }
  }
  EXPECT_GT(pairs_checked, 1000);
  EXPECT_LT(jumps, pairs_checked / 20) << jumps << " of " << pairs_checked;
}

TEST(KinematicMapsTest, ResultDoesNotDependOnThreadsOrTheWristFilter) {
  KinmapOptions one = Coarse();
  one.threads = 1;
  one.pairs = {"top/Oz1", "side/Oy2", "pour"};
  KinmapOptions two = one;
  two.threads = 2;
  KinmapSummary with_filter, without_filter;
  const KinematicMaps a = BuildKinematicMaps(FakeArmSetups(true), "fake", "id", one, &with_filter);
  const KinematicMaps b =
      BuildKinematicMaps(FakeArmSetups(false), "fake", "id", two, &without_filter);
  ASSERT_EQ(a.pairs().size(), 3u);
  for (Arm arm : kBothArms) {
    for (int p = 0; p < 3; ++p) {
      EXPECT_EQ(a.map(arm, p).reachable, b.map(arm, p).reachable);
      EXPECT_EQ(a.map(arm, p).gamma_min, b.map(arm, p).gamma_min);
      EXPECT_EQ(a.map(arm, p).gamma_max, b.map(arm, p).gamma_max);
    }
  }
  EXPECT_EQ(with_filter.angle_tests, without_filter.angle_tests);
  EXPECT_LT(with_filter.ik_calls, without_filter.ik_calls);
  EXPECT_EQ(without_filter.ik_calls, without_filter.angle_tests);
  EXPECT_EQ(with_filter.threads, 1);
  EXPECT_EQ(without_filter.threads, 2);
  EXPECT_EQ(with_filter.pairs, 3);
  EXPECT_GT(with_filter.reachable_cells, 0);
}

TEST(KinematicMapsTest, MirrorSymmetryDerivesTheRightArmConservatively) {
  // Shoulders at ±0.27 so that the two grids mirror each other exactly.
  std::array<ArmSetup, 2> arms = FakeArmSetups(true, 0.27);
  arms[1].mirror_D = Eigen::Vector3d(1, -1, 1).asDiagonal();
  KinmapSummary mirrored, direct;
  const KinematicMaps maps = BuildKinematicMaps(arms, "fake", "id", Coarse(), &mirrored);
  BuildKinematicMaps(FakeArmSetups(true, 0.27), "fake", "id", Coarse(), &direct);
  ASSERT_TRUE(mirrored.mirrored);
  EXPECT_FALSE(direct.mirrored);
  EXPECT_EQ(2 * mirrored.angle_tests, direct.angle_tests);
  const ArmMaps& am = maps.arm(Arm::kRight);
  const FakeArmIk ik(am.p_W_shoulder, am.reach);
  int feasible = 0;
  for (int p = 0; p < static_cast<int>(maps.pairs().size()); ++p) {
    const MapPair& pair = maps.pairs()[p];
    const KinematicMap& m = maps.map(Arm::kRight, p);
    for (int c = 0; c < am.grid.CellCount(); ++c) {
      const auto arc = m.CellArc(c);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = am.grid.Centre(c);
      for (int t = 0; t < 90; ++t) {
        const double gamma = -kPi + 2 * kPi * (t + 0.41) / 90;
        X.linear() = pair.RotationAt(gamma);
        if (!ik.HasSolution(X)) continue;
        ++feasible;
        ASSERT_TRUE(arc && arc->ContainsModulo(gamma))
            << pair.name << " cell " << c << " " << gamma;
      }
    }
  }
  EXPECT_GT(feasible, 5000);
}

TEST(KinematicMapsTest, MayBeFeasibleReadsTheCellOfAPosition) {
  const KinematicMaps& maps = CoarseMaps();
  const ArmMaps& am = maps.arm(Arm::kLeft);
  const int top = maps.PairIndex("top/Oz1");
  ASSERT_GE(top, 0);
  int checked = 0;
  for (int c = 0; c < am.grid.CellCount() && checked < 50; ++c) {
    const auto arc = maps.map(Arm::kLeft, top).CellArc(c);
    if (!arc || arc->IsFull()) continue;
    ++checked;
    const Eigen::Vector3d p = am.grid.Centre(c) + Eigen::Vector3d(0.04, -0.04, 0.03);
    EXPECT_TRUE(maps.MayBeFeasible(Arm::kLeft, "top/Oz1", p, 0.5 * (arc->lo + arc->hi)));
    EXPECT_TRUE(maps.MayBeFeasible(Arm::kLeft, "top/Oz1", p, arc->lo + 2 * kPi + 1e-6));
    EXPECT_FALSE(maps.MayBeFeasible(Arm::kLeft, "top/Oz1", p, arc->lo - 1e-3));
  }
  EXPECT_GT(checked, 10);
  EXPECT_FALSE(maps.MayBeFeasible(Arm::kLeft, "top/Oz1", Eigen::Vector3d(5, 5, 5), 0.0));
  EXPECT_THROW(maps.MayBeFeasible(Arm::kLeft, "nope", Eigen::Vector3d::Zero(), 0.0), InputError);
}

TEST(KinmapOptionsTest, RejectsOutOfRangeValues) {
  EXPECT_NO_THROW(KinmapOptions{}.Validate());
  EXPECT_THROW((KinmapOptions{.resolution = -0.05}).Validate(), InputError);
  EXPECT_THROW((KinmapOptions{.resolution = std::nan("")}).Validate(), InputError);
  EXPECT_THROW((KinmapOptions{.angle_step = 0}).Validate(), InputError);
  EXPECT_THROW((KinmapOptions{.angle_step = 4}).Validate(), InputError);
  EXPECT_THROW((KinmapOptions{.pairs = {"top/Oz9"}}).Validate(), InputError);
  EXPECT_THROW((KinmapOptions{.pairs = {"pour", "pour"}}).Validate(), InputError);
  EXPECT_THROW((KinmapOptions{.threads = -1}).Validate(), InputError);
  EXPECT_THROW((CheckOptions{.samples = 0}).Validate(), InputError);
  EXPECT_THROW((CheckOptions{.box_min = 0.2, .box_max = 0.1}).Validate(), InputError);
}

}  // namespace
}  // namespace ctamp
