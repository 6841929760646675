#include "ctamp/constraints/network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/kinmap/kinematic_bounds.h"
#include "ctamp/scene/grasp.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

MovableObject Cup(const std::string& name, double x, double y, double gamma,
                  const std::string& location = "table") {
  MovableObject cup;
  cup.name = name;
  cup.kind = "cup";
  cup.radius = 0.04;
  cup.height = 0.1;
  cup.grasps[static_cast<int>(GraspType::kTop)] = GraspParams{.delta = 0.34, .epsilon = 0.0};
  cup.grasps[static_cast<int>(GraspType::kSide)] = GraspParams{.delta = 0.05, .epsilon = 0.06};
  cup.grasps[static_cast<int>(GraspType::kBottom)] = GraspParams{.delta = 0.03, .epsilon = 0.01};
  cup.stackable = true;
  cup.stack_height = 0.02;
  cup.stack_same_orientation = true;
  cup.initial_location = location;
  cup.initial_orientation = Orientation::kOz1;
  cup.initial_angle = gamma;
  cup.X_WO = ObjectPose({x, y, 0.1}, Orientation::kOz1, gamma);
  return cup;
}

Location Rectangle(const std::string& name, double x, double y, double z, double yaw, double hx,
                   double hy) {
  Location l;
  l.name = name;
  l.X_WL = Eigen::Isometry3d::Identity();
  l.X_WL.linear() = Rotation(Eigen::Vector3d::UnitZ(), yaw);
  l.X_WL.translation() = Eigen::Vector3d(x, y, z);
  l.half_size = Eigen::Vector2d(hx, hy);
  return l;
}

/// The §VI-A scene: one cup at (0.6, 0.25, 0.1), angle 0, on a table whose top is z = 0.1.
Scene OneCupScene() {
  Scene scene;
  scene.name = "one_cup";
  scene.locations = {Rectangle("table", 0.7, 0.0, 0.1, 0.0, 0.3, 0.5),
                     Rectangle("rack", 0.8, 0.4, 0.2, 0.3, 0.15, 0.1)};
  scene.objects = {Cup("cup1", 0.6, 0.25, 0.0)};
  return scene;
}

/// Seven objects as in §VIII-A (28 initial variables).
Scene SevenCupScene() {
  Scene scene;
  scene.name = "seven_cups";
  scene.locations = {Rectangle("table", 0.7, 0.0, 0.1, 0.0, 0.3, 0.6),
                     Rectangle("rack", 0.8, 0.4, 0.2, 0.0, 0.2, 0.2)};
  for (int i = 0; i < 7; ++i) {
    scene.objects.push_back(
        Cup("cup" + std::to_string(i + 1), 0.5 + 0.05 * i, -0.3 + 0.1 * i, 0.1 * i));
  }
  return scene;
}

Sequence Parse(const std::string& text, const Scene& scene) {
  return ParseSequence(text, "test.txt", scene);
}

const LinearRow* FindRow(const ConstraintNetwork& net, const std::string& label) {
  for (const LinearRow& row : net.rows) {
    if (row.label == label) return &row;
  }
  return nullptr;
}

double Coef(const ConstraintNetwork& net, const LinearRow& row, const std::string& var) {
  const int v = net.FindVariable(var);
  double c = 0;
  for (const auto& t : row.terms) {
    if (t.var == v) c += t.coef;
  }
  return c;
}

double Activity(const LinearRow& row, const std::vector<double>& x) {
  double a = 0;
  for (const auto& t : row.terms) a += t.coef * x[t.var];
  return a;
}

/// Interval propagation over the linear rows, enough to see what equalities imply.
Domain Propagate(const ConstraintNetwork& net, Domain d, int sweeps = 20) {
  for (int s = 0; s < sweeps; ++s) {
    for (const LinearRow& row : net.rows) {
      for (const auto& t : row.terms) {
        double rest_lo = 0, rest_hi = 0;
        for (const auto& u : row.terms) {
          if (&u == &t) continue;
          rest_lo += u.coef > 0 ? u.coef * d.lo[u.var] : u.coef * d.hi[u.var];
          rest_hi += u.coef > 0 ? u.coef * d.hi[u.var] : u.coef * d.lo[u.var];
        }
        // lo <= c x + rest <= hi
        double lo = (row.lo - rest_hi) / t.coef, hi = (row.hi - rest_lo) / t.coef;
        if (t.coef < 0) std::swap(lo, hi);
        if (std::isfinite(lo)) d.lo[t.var] = std::max(d.lo[t.var], lo);
        if (std::isfinite(hi)) d.hi[t.var] = std::min(d.hi[t.var], hi);
      }
    }
  }
  return d;
}

TEST(NetworkTest, PickPlaceOfSectionVGHasSixConstraintsOnSixteenVariables) {
  const Scene scene = OneCupScene();
  const Sequence seq = Parse(
      "pick right_hand top Oz1 cup1\n"
      "place right_hand top table Oz1 cup1\n",
      scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  EXPECT_EQ(net.variables.size(), 16u);
  const std::vector<std::string> expected = {"C_G(1)", "C_K(1)", "C_G(2)",
                                             "C_T(2)", "C_P(2)", "C_K(2)"};
  EXPECT_EQ(ConstraintInstances(net), expected);
  // Variables of §V-G: p_cup(0), gamma_cup(0); r(1), gamma_r(1); p_cup(2), gamma_cup(2),
  // r(2), gamma_r(2).
  for (const char* name : {"cup1.x@0", "cup1.gamma@0", "right.x@1", "right.gamma@1", "cup1.z@2",
                           "cup1.gamma@2", "right.y@2", "right.gamma@2"}) {
    EXPECT_GE(net.FindVariable(name), 0) << name;
  }
  const Variable& x0 = net.variables[net.FindVariable("cup1.x@0")];
  EXPECT_EQ(x0.lo, 0.6);
  EXPECT_EQ(x0.hi, 0.6);
  EXPECT_EQ(x0.action, 0);
  const Variable& g1 = net.variables[net.FindVariable("right.gamma@1")];
  EXPECT_EQ(g1.lo, -10);
  EXPECT_EQ(g1.hi, 10);
  EXPECT_EQ(g1.action, 1);
  ASSERT_EQ(net.kinematic.size(), 2u);
  EXPECT_EQ(net.kinematic[0].pair, MapPairName(GraspType::kTop, Orientation::kOz1));
  EXPECT_EQ(net.kinematic[0].arm, Arm::kRight);
  EXPECT_EQ(net.kinematic[0].vars[3], net.FindVariable("right.gamma@1"));
  ASSERT_EQ(net.actions.size(), 2u);
  EXPECT_EQ(net.actions[0].tcp[0], net.FindVariable("right.x@1"));
  EXPECT_EQ(net.actions[0].object[0], -1);
  EXPECT_EQ(net.actions[1].object[3], net.FindVariable("cup1.gamma@2"));
  EXPECT_TRUE(net.periodic.empty());
  EXPECT_EQ(InitialDomains(net).size(), 1u);
}

TEST(NetworkTest, TopGraspOfSectionVIAFixesTheTcpAboveTheCup) {
  const Scene scene = OneCupScene();
  const ConstraintNetwork net = BuildNetwork(scene, Parse("pick right_hand top Oz1 cup1", scene));
  const Domain d = Propagate(net, InitialDomain(net));
  // r = p + (0, 0, 0.34) (§VI-A).
  EXPECT_NEAR(d.lo[net.FindVariable("right.x@1")], 0.6, 1e-12);
  EXPECT_NEAR(d.hi[net.FindVariable("right.x@1")], 0.6, 1e-12);
  EXPECT_NEAR(d.lo[net.FindVariable("right.y@1")], 0.25, 1e-12);
  EXPECT_NEAR(d.lo[net.FindVariable("right.z@1")], 0.44, 1e-12);
  EXPECT_NEAR(d.hi[net.FindVariable("right.z@1")], 0.44, 1e-12);
  // The grasp angle is free: only the kinematic map bounds it.
  EXPECT_EQ(d.lo[net.FindVariable("right.gamma@1")], -10);
}

TEST(NetworkTest, GraspAndTransferRowsHoldForEveryNominalGrasp) {
  // Property: for each grasp type and pair of orientations, a rigid grasp (scene/grasp.h) at
  // pick and release satisfies C_G at both states and equation (2).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  Scene scene = OneCupScene();
  scene.locations.push_back(Rectangle("shelf", 0.6, 0.0, 0.3, 0.0, 1.0, 1.0));
  for (GraspType g : kAllGraspTypes) {
    for (Orientation o1 : {Orientation::kOz1}) {
      for (Orientation o2 : kAllOrientations) {
        const std::string text = "pick left_hand " + std::string(ToString(g)) + " " +
                                 std::string(ToString(o1)) + " cup1\nplace_regrasp left_hand " +
                                 std::string(ToString(g)) + " " + std::string(ToString(o2)) +
                                 " cup1\n";
        const ConstraintNetwork net = BuildNetwork(scene, Parse(text, scene));
        for (int trial = 0; trial < 20; ++trial) {
          const MovableObject& cup = scene.objects[0];
          const double theta = angle(rng);
          const double gamma2 = angle(rng);
          const Eigen::Isometry3d X_WO1 = cup.X_WO;
          const Eigen::Isometry3d X_WO2 = ObjectPose({0.5, 0.1, 0.9}, o2, gamma2);
          const Eigen::Isometry3d X_OT = GraspTransform(cup, g, theta);
          const auto T1 = ToHybridPose(X_WO1 * X_OT, TcpTemplateFrame(g, o1), ReferenceAxis(o1));
          const auto T2 = ToHybridPose(X_WO2 * X_OT, TcpTemplateFrame(g, o2), ReferenceAxis(o2));
          ASSERT_TRUE(T1 && T2);
          std::vector<double> x(net.variables.size(), 0.0);
          auto set = [&](const std::string& who, int state, const Eigen::Vector3d& p, double a) {
            x[net.FindVariable(who + ".x@" + std::to_string(state))] = p.x();
            x[net.FindVariable(who + ".y@" + std::to_string(state))] = p.y();
            x[net.FindVariable(who + ".z@" + std::to_string(state))] = p.z();
            x[net.FindVariable(who + ".gamma@" + std::to_string(state))] = a;
          };
          set("cup1", 0, X_WO1.translation(), cup.initial_angle);
          set("left", 1, T1->p, T1->angle);
          set("cup1", 2, X_WO2.translation(), gamma2);
          // gamma_r(2) may differ from the wrapped angle by 2 pi: pick the representative.
          const double g1 = T1->angle, go = gamma2 - cup.initial_angle;
          double g2 = T2->angle;
          g2 += 2 * kPi * std::round((g1 + go - g2) / (2 * kPi));
          set("left", 2, T2->p, g2);
          for (const LinearRow& row : net.rows) {
            const double a = Activity(row, x);
            EXPECT_GE(a, row.lo - 1e-9) << row.label << " " << text;
            EXPECT_LE(a, row.hi + 1e-9) << row.label << " " << text;
          }
        }
      }
    }
  }
}

TEST(NetworkTest, PlacementRowsKeepTheFootprintOnTheRotatedRectangle) {
  const Scene scene = OneCupScene();
  const ConstraintNetwork net = BuildNetwork(
      scene, Parse("pick left_hand top Oz1 cup1\nplace left_hand top rack Oz1 cup1\n", scene));
  const Location& rack = scene.locations[1];
  const PlacementRegion region = PlacementRegionFor(rack, scene.objects[0], Orientation::kOz1);
  EXPECT_NEAR(region.x_hi, 0.15 - 0.04, 1e-12);
  EXPECT_NEAR(region.y_lo, -0.1 + 0.04, 1e-12);
  EXPECT_EQ(region.z_L, 0.0);
  // Points of the shrunk rectangle satisfy C_P, points just outside do not.
  std::vector<const LinearRow*> rows;
  for (const LinearRow& row : net.rows) {
    if (ConstraintInstanceName(row) == "C_P(2)") rows.push_back(&row);
  }
  ASSERT_EQ(rows.size(), 3u);
  auto inside = [&](double xl, double yl, double zl) {
    const Eigen::Vector3d p = rack.X_WL * Eigen::Vector3d(xl, yl, zl);
    std::vector<double> x(net.variables.size(), 0.0);
    x[net.FindVariable("cup1.x@2")] = p.x();
    x[net.FindVariable("cup1.y@2")] = p.y();
    x[net.FindVariable("cup1.z@2")] = p.z();
    for (const LinearRow* row : rows) {
      const double a = Activity(*row, x);
      if (a < row->lo - 1e-9 || a > row->hi + 1e-9) return false;
    }
    return true;
  };
  EXPECT_TRUE(inside(0, 0, 0));
  EXPECT_TRUE(inside(0.11, -0.06, 0));
  EXPECT_FALSE(inside(0.115, 0, 0));
  EXPECT_FALSE(inside(0, 0.065, 0));
  EXPECT_FALSE(inside(0, 0, 0.01));
}

TEST(NetworkTest, PlacementRegionOfLyingAndUpsideDownObjects) {
  const Scene scene = OneCupScene();
  const MovableObject& cup = scene.objects[0];
  const Location table = Rectangle("t", 0, 0, 0.7, 0, 0.3, 0.2);
  const PlacementRegion up = PlacementRegionFor(table, cup, Orientation::kOz2);
  EXPECT_NEAR(up.z_L, cup.height, 1e-12);
  const PlacementRegion lying = PlacementRegionFor(table, cup, Orientation::kOx1);
  // Main axis along +x: the cylinder covers [x, x + h] by [y - r, y + r].
  EXPECT_NEAR(lying.x_lo, -0.3, 1e-12);
  EXPECT_NEAR(lying.x_hi, 0.3 - cup.height, 1e-12);
  EXPECT_NEAR(lying.y_hi, 0.2 - cup.radius, 1e-12);
  EXPECT_NEAR(lying.z_L, cup.radius, 1e-12);
  const PlacementRegion neg = PlacementRegionFor(table, cup, Orientation::kOy2);
  EXPECT_NEAR(neg.y_lo, -0.2 + cup.height, 1e-12);
  EXPECT_NEAR(neg.y_hi, 0.2, 1e-12);
}

TEST(NetworkTest, ObjectLargerThanTheLocationGivesContradictoryRows) {
  Scene scene = OneCupScene();
  scene.locations.push_back(Rectangle("coaster", 0.5, 0.0, 0.1, 0.0, 0.05, 0.2));
  const Sequence sequence =
      Parse("pick left_hand top Oz1 cup1\nplace left_hand top coaster Oz1 cup1\n", scene);
  // ParseSequence refuses a location too small for the object; a scene changed after parsing
  // still gets a network, whose rows then say no placement exists.
  scene.locations.back().half_size.x() = 0.03;
  const ConstraintNetwork net = BuildNetwork(scene, sequence);
  const LinearRow* lower = FindRow(net, "C_P(2) x lower");
  const LinearRow* upper = FindRow(net, "C_P(2) x upper");
  ASSERT_TRUE(lower && upper);
  EXPECT_EQ(upper->lo, -kInf);
  EXPECT_EQ(lower->hi, kInf);
  EXPECT_GT(lower->lo, upper->hi);
  const Domain d = Propagate(net, InitialDomain(net), 2);
  const int x = net.FindVariable("cup1.x@2");
  EXPECT_GT(d.lo[x], d.hi[x]);
}

TEST(NetworkTest, FivePickPlacesOfSevenObjectsCountAsInSectionVIIIA) {
  const Scene scene = SevenCupScene();
  std::string text;
  for (int i = 1; i <= 5; ++i) {
    text += "pick left_hand top Oz1 cup" + std::to_string(i) + "\n";
    text += "place left_hand top rack Oz1 cup" + std::to_string(i) + "\n";
  }
  const Sequence seq = Parse(text, scene);
  // 28 initial variables, +4 per pick, +8 per place (§VIII-A).
  EXPECT_EQ(BuildNetworkPrefix(scene, seq, 0).variables.size(), 28u);
  EXPECT_EQ(BuildNetworkPrefix(scene, seq, 1).variables.size(), 32u);
  EXPECT_EQ(BuildNetworkPrefix(scene, seq, 2).variables.size(), 40u);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  EXPECT_EQ(net.variables.size(), 88u);  // the paper reports 84, see docs/constraints.md
  EXPECT_EQ(CountPaperRows(net), 115);   // as the paper: 115 constraints
  EXPECT_EQ(ConstraintInstances(net).size(), 30u);
  // Our rows: C_G 3, C_T 1 + 3, C_P 3 per pick-place.
  EXPECT_EQ(net.rows.size(), 5u * 10u);
  EXPECT_EQ(net.kinematic.size(), 10u);
}

TEST(NetworkTest, StackCountsNineVariablesAndItsEqualitiesFixTheUpperCups) {
  Scene scene = SevenCupScene();
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup1\n"
      "place left_hand top table Oz1 cup1\n"
      "pick left_hand top Oz1 cup2\n"
      "stack left_hand top cup1 Oz1 cup2\n"
      "pick left_hand top Oz1 cup3\n"
      "stack left_hand top cup2 Oz1 cup3\n",
      scene);
  EXPECT_EQ(BuildNetworkPrefix(scene, seq, 4).variables.size() -
                BuildNetworkPrefix(scene, seq, 3).variables.size(),
            9u);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  ASSERT_EQ(net.periodic.size(), 2u);
  EXPECT_EQ(net.variables[net.periodic[0]].name, "k@stack4");
  const DomainList list = InitialDomains(net);
  ASSERT_EQ(list.size(), 9u);
  // Instantiate the first place (Alg. 2 line 7) in the k = (0, 0) domain: both cups above are
  // then fixed by the stack equalities.
  Domain d = list[4];
  EXPECT_EQ(d.lo[net.periodic[0]], 0);
  EXPECT_EQ(d.lo[net.periodic[1]], 0);
  const std::array<int, 4> bottom = net.actions[1].object;
  const double value[4] = {0.7, -0.1, 0.1, 0.4};
  for (int c = 0; c < 4; ++c) d.lo[bottom[c]] = d.hi[bottom[c]] = value[c];
  d = Propagate(net, d);
  const char* coord[4] = {"x", "y", "z", "gamma"};
  for (int c = 0; c < 4; ++c) {
    const int v4 = net.FindVariable(std::string("cup2.") + coord[c] + "@4");
    const int v6 = net.FindVariable(std::string("cup3.") + coord[c] + "@6");
    const double expect4 = value[c] + (c == 2 ? 0.02 : 0.0);
    const double expect6 = value[c] + (c == 2 ? 0.04 : 0.0);
    EXPECT_NEAR(d.lo[v4], expect4, 1e-12) << coord[c];
    EXPECT_NEAR(d.hi[v4], expect4, 1e-12) << coord[c];
    EXPECT_NEAR(d.lo[v6], expect6, 1e-12) << coord[c];
    EXPECT_NEAR(d.hi[v6], expect6, 1e-12) << coord[c];
  }
  // The grasp boxes of the stacking TCPs follow (top grasp, epsilon 0).
  EXPECT_NEAR(d.hi[net.FindVariable("left.z@6")], 0.1 + 0.04 + 0.34, 1e-12);
}

TEST(NetworkTest, StackWithoutEqualOrientationHasNoPeriodicVariable) {
  Scene scene = SevenCupScene();
  scene.objects[0].stack_same_orientation = false;
  const Sequence seq =
      Parse("pick left_hand top Oz1 cup2\nstack left_hand top cup1 Oz1 cup2\n", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  EXPECT_TRUE(net.periodic.empty());
  EXPECT_EQ(FindRow(net, "C_S(2) gamma"), nullptr);
  // The stack point refers to cup1's initial (fixed) pose.
  const LinearRow* z = FindRow(net, "C_S(2) z");
  ASSERT_NE(z, nullptr);
  EXPECT_EQ(Coef(net, *z, "cup1.z@0"), -1.0);
  EXPECT_EQ(z->lo, 0.02);
}

TEST(NetworkTest, FinalOrientationAddsAPeriodicVariableOnTheLastState) {
  const Scene scene = OneCupScene();
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\nfinal cup1 2.5\n", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  ASSERT_EQ(net.periodic.size(), 1u);
  const LinearRow* row = FindRow(net, "C_F(cup1) gamma");
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->kind, ConstraintKind::kFinalOrientation);
  EXPECT_EQ(row->lo, 2.5);
  EXPECT_EQ(Coef(net, *row, "cup1.gamma@2"), 1.0);
  EXPECT_NEAR(Coef(net, *row, "k@final.cup1"), -2 * kPi, 1e-15);
  EXPECT_EQ(InitialDomains(net).size(), 3u);
  // Without finals (the prefix for the culprit search), no periodic variable.
  NetworkOptions no_finals;
  no_finals.include_finals = false;
  EXPECT_TRUE(BuildNetwork(scene, seq, no_finals).periodic.empty());
  EXPECT_TRUE(BuildNetworkPrefix(scene, seq, 1).periodic.empty());
}

TEST(NetworkTest, NumFinalsKeepsTheFirstGoalsOnly) {
  const Scene scene = SevenCupScene();
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n"
      "pick left_hand top Oz1 cup2\nplace left_hand top table Oz1 cup2\n"
      "final cup2 1\nfinal cup1 2\n",
      scene);
  NetworkOptions first;
  first.num_finals = 1;
  const ConstraintNetwork net = BuildNetwork(scene, seq, first);
  EXPECT_NE(FindRow(net, "C_F(cup2) gamma"), nullptr);
  EXPECT_EQ(FindRow(net, "C_F(cup1) gamma"), nullptr);
  EXPECT_EQ(net.periodic.size(), 1u);
  first.num_finals = 0;
  EXPECT_TRUE(BuildNetwork(scene, seq, first).periodic.empty());
  first.num_finals = 5;  // more than there are: all of them
  EXPECT_EQ(BuildNetwork(scene, seq, first).periodic.size(), 2u);
  first.num_finals = -2;
  EXPECT_THROW(BuildNetwork(scene, seq, first), InputError);
}

// An object's angle may turn by angle_bound from where it starts, wherever in (-π, π] that is;
// a TCP's angle lies about 0, where the maps hold it.
TEST(NetworkTest, AngleDomainsFollowTheInitialAngles) {
  Scene scene = OneCupScene();
  scene.objects[0] = Cup("cup1", 0.6, 0.25, 3.0);
  const ConstraintNetwork net = BuildNetwork(
      scene, Parse("pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n", scene));
  const NetworkOptions defaults;
  const Variable& object = net.variables[net.FindVariable("cup1.gamma@2")];
  EXPECT_DOUBLE_EQ(object.lo, 3.0 - defaults.angle_bound);
  EXPECT_DOUBLE_EQ(object.hi, 3.0 + defaults.angle_bound);
  const Variable& tcp = net.variables[net.FindVariable("left.gamma@2")];
  EXPECT_DOUBLE_EQ(tcp.lo, -defaults.angle_bound);
  EXPECT_DOUBLE_EQ(tcp.hi, defaults.angle_bound);
  const Variable& initial = net.variables[net.FindVariable("cup1.gamma@0")];
  EXPECT_EQ(initial.lo, 3.0);
  EXPECT_EQ(initial.hi, 3.0);
}

TEST(NetworkTest, PrefixRowsAreASubsetOfLongerPrefixes) {
  const Scene scene = SevenCupScene();
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n"
      "pick right_hand side Oz1 cup2\nstack right_hand side cup1 Oz1 cup2\nfinal cup2 1\n",
      scene);
  for (int k = 0; k < 4; ++k) {
    const ConstraintNetwork a = BuildNetworkPrefix(scene, seq, k);
    const ConstraintNetwork b = BuildNetworkPrefix(scene, seq, k + 1);
    ASSERT_LE(a.rows.size(), b.rows.size());
    for (size_t r = 0; r < a.rows.size(); ++r) {
      EXPECT_EQ(a.rows[r].label, b.rows[r].label);
      ASSERT_EQ(a.rows[r].terms.size(), b.rows[r].terms.size());
      for (size_t t = 0; t < a.rows[r].terms.size(); ++t) {
        EXPECT_EQ(a.rows[r].terms[t].var, b.rows[r].terms[t].var);
        EXPECT_EQ(a.rows[r].terms[t].coef, b.rows[r].terms[t].coef);
      }
    }
    for (size_t v = 0; v < a.variables.size(); ++v) {
      EXPECT_EQ(a.variables[v].name, b.variables[v].name);
    }
    EXPECT_EQ(a.actions.size(), static_cast<size_t>(k));
  }
  EXPECT_THROW(BuildNetworkPrefix(scene, seq, 5), InputError);
  EXPECT_THROW(BuildNetworkPrefix(scene, seq, -1), InputError);
}

TEST(NetworkTest, RegraspChainsTheTransfersThroughTheHandOver) {
  // Fig. 3 and Fig. 11: the two pick-place sub-graphs share the hand-over pose of the cup.
  Scene scene = OneCupScene();
  scene.locations.push_back(Rectangle("tray", 0.5, -0.3, 0.15, 0.0, 0.15, 0.15));
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup1\n"
      "place_regrasp left_hand top Oy1 cup1\n"
      "pick_regrasp right_hand bottom Oy1 cup1\n"
      "place right_hand bottom tray Oz2 cup1\n",
      scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  // Grasp of action 3 relative to the hand-over pose cup1@2.
  const LinearRow* g3 = FindRow(net, "C_G(3) w");
  ASSERT_NE(g3, nullptr);
  EXPECT_NE(Coef(net, *g3, "cup1.y@2"), 0.0);
  EXPECT_NE(Coef(net, *g3, "right.y@3"), 0.0);
  // Transfer of action 4 from the grasp at action 3.
  const LinearRow* t4 = FindRow(net, "C_T(4) gamma");
  ASSERT_NE(t4, nullptr);
  EXPECT_EQ(Coef(net, *t4, "right.gamma@4"), 1.0);
  EXPECT_EQ(Coef(net, *t4, "right.gamma@3"), -1.0);
  EXPECT_EQ(Coef(net, *t4, "cup1.gamma@4"), -1.0);
  EXPECT_EQ(Coef(net, *t4, "cup1.gamma@2"), 1.0);
  EXPECT_EQ(net.kinematic[2].pair, MapPairName(GraspType::kBottom, Orientation::kOy1));
  EXPECT_EQ(net.kinematic[3].pair, MapPairName(GraspType::kBottom, Orientation::kOz2));
  // The place_regrasp assigns an object pose (x, y, z, gamma sampled in the air).
  EXPECT_EQ(net.actions[1].object[0], net.FindVariable("cup1.x@2"));
  EXPECT_EQ(net.actions[2].object[0], -1);
  EXPECT_EQ(net.variables.size(), 4u + 4 + 8 + 4 + 8);
}

Scene GlassBottleScene() {
  Scene scene;
  scene.name = "glass_bottle";
  scene.locations = {Rectangle("table", 0.7, 0.0, 0.8, 0.0, 0.35, 0.6)};
  MovableObject glass = Cup("glass", 0.6, 0.3, 0.0);
  glass.X_WO.translation().z() = 0.8;
  MovableObject bottle = Cup("bottle", 0.6, -0.3, 0.0);
  bottle.X_WO.translation().z() = 0.8;
  bottle.pour = PourParams{.tcp_offset = {.lo = {-0.05, -0.2, 0.15}, .hi = {0.05, -0.1, 0.25}}};
  scene.objects = {glass, bottle};
  return scene;
}

TEST(NetworkTest, PourConstraintsOfFigure13) {
  const Scene scene = GlassBottleScene();
  const Sequence seq = Parse(
      "pick left_hand top Oz1 glass\n"
      "place left_hand top table Oz1 glass\n"
      "move_away left_hand\n"
      "pick right_hand side Oz1 bottle\n"
      "pour_prepare right_hand side glass bottle\n"
      "pour right_hand side glass bottle\n",
      scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  const std::vector<std::string> expected = {
      "C_G(1)", "C_K(1)",     "C_G(2)", "C_T(2)",     "C_P(2)",     "C_K(2)", "C_G(4)",
      "C_K(4)", "C_Pour1(5)", "C_K(5)", "C_Pour2(6)", "C_Pour3(6)", "C_K(6)"};
  EXPECT_EQ(ConstraintInstances(net), expected);
  EXPECT_EQ(net.actions[2].tcp[0], -1);  // move_away assigns nothing
  const LinearRow* pour1 = FindRow(net, "C_Pour1(5) y");
  ASSERT_NE(pour1, nullptr);
  EXPECT_EQ(Coef(net, *pour1, "right.y@5"), 1.0);
  EXPECT_EQ(Coef(net, *pour1, "glass.y@2"), -1.0);  // the glass where it was put down
  EXPECT_EQ(pour1->lo, -0.2);
  EXPECT_EQ(pour1->hi, -0.1);
  EXPECT_EQ(FindRow(net, "C_Pour1(5) gamma")->lo, 0.0);
  const LinearRow* pour3 = FindRow(net, "C_Pour3(6) gamma");
  ASSERT_NE(pour3, nullptr);
  // The bottle's TCP stands on the -y side of the glass: tipping by -pi/2 about +x brings
  // its mouth over the glass.
  EXPECT_NEAR(pour3->lo, -kPi / 2, 1e-15);
  EXPECT_EQ(pour3->lo, pour3->hi);
  const Eigen::Vector3d mouth =
      Rotation(Eigen::Vector3d::UnitX(), pour3->lo) * Eigen::Vector3d::UnitZ();
  EXPECT_GT(mouth.y(), 0.99);
  PourParams left_side = *scene.objects[1].pour;
  left_side.tcp_offset.lo.y() = 0.1;
  left_side.tcp_offset.hi.y() = 0.2;
  EXPECT_NEAR(PourEndAngle(left_side), kPi / 2, 1e-15);
  ASSERT_EQ(net.kinematic.size(), 5u);
  EXPECT_EQ(net.kinematic[3].pair, MapPairName(GraspType::kSide, Orientation::kOz1));
  EXPECT_EQ(net.kinematic[4].pair, kPourPairName);
  // Pour2: the TCP does not move while pouring.
  Domain d = InitialDomain(net);
  for (int c = 0; c < 3; ++c) {
    d.lo[net.actions[4].tcp[c]] = d.hi[net.actions[4].tcp[c]] = 0.5 + c;
  }
  d = Propagate(net, d);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(d.lo[net.actions[5].tcp[c]], 0.5 + c, 1e-12);
}

TEST(NetworkTest, PourWithoutPourParametersIsRefused) {
  Scene scene = GlassBottleScene();
  scene.objects[1].pour.reset();
  const Sequence seq =
      Parse("pick right_hand side Oz1 bottle\npour_prepare right_hand side glass bottle\n", scene);
  try {
    BuildNetwork(scene, seq);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "object");
  }
}

TEST(NetworkTest, TooManyPeriodicVariablesAndBadOptionsAreRefused) {
  const Scene scene = SevenCupScene();
  std::string text = "pick left_hand top Oz1 cup2\nstack left_hand top cup1 Oz1 cup2\n";
  text += "pick left_hand top Oz1 cup3\nstack left_hand top cup2 Oz1 cup3\n";
  const Sequence seq = Parse(text, scene);
  NetworkOptions options;
  options.max_periodic = 1;
  EXPECT_THROW(BuildNetwork(scene, seq, options), InputError);
  options = {};
  options.position_bound = std::nan("");
  EXPECT_THROW(BuildNetwork(scene, seq, options), InputError);
  options = {};
  options.angle_bound = -1;
  EXPECT_THROW(BuildNetwork(scene, seq, options), InputError);
}

TEST(NetworkTest, InitialDomainsEnumerateEveryCombinationOfK) {
  const Scene scene = SevenCupScene();
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup2\nstack left_hand top cup1 Oz1 cup2\nfinal cup2 0.5\n", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  ASSERT_EQ(net.periodic.size(), 2u);
  const DomainList list = InitialDomains(net);
  ASSERT_EQ(list.size(), 9u);
  std::set<std::pair<double, double>> seen;
  for (const Domain& d : list) {
    EXPECT_EQ(d.lo[net.periodic[0]], d.hi[net.periodic[0]]);
    seen.insert({d.lo[net.periodic[0]], d.lo[net.periodic[1]]});
  }
  EXPECT_EQ(seen.size(), 9u);
}

/// A kinematic map that cannot reach beyond x = 0.9 and allows any angle elsewhere.
class ShortArmBounds : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    ++calls;
    if (box.lo.x() > 0.9) return {};  // no reachable cell in the box
    return {.feasible = true, .m_lo = -2 * kPi, .m_hi = 2 * kPi};
  }
  mutable int calls = 0;
};

TEST(NetworkTest, UnreachableGraspIsInconsistentBeforeAnySearch) {
  Scene scene = SevenCupScene();
  scene.objects[1].X_WO.translation().x() = 1.2;  // cup2 out of reach
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup1\nplace left_hand top rack Oz1 cup1\n"
      "pick left_hand top Oz1 cup2\nplace left_hand top rack Oz1 cup2\n",
      scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  const ShortArmBounds bounds;
  DomainList domains = InitialDomains(net);
  const FilterSummary summary = FilterDomainList(net, bounds, FilterOptions{}, &domains);
  EXPECT_FALSE(summary.consistent());
  EXPECT_TRUE(domains.empty());
  EXPECT_GT(bounds.calls, 0);
  // The culprit is the third action, the first grasp of cup2.
  const int culprit = FirstInconsistentPrefix(
      static_cast<int>(seq.actions.size()),
      [&](int k) { return BuildNetworkPrefix(scene, seq, k); }, bounds, FilterOptions{});
  EXPECT_EQ(culprit, 3);
  // With cup2 in reach the same sequence is consistent.
  scene.objects[1].X_WO.translation().x() = 0.6;
  const ConstraintNetwork ok = BuildNetwork(scene, seq);
  domains = InitialDomains(ok);
  EXPECT_TRUE(FilterDomainList(ok, bounds, FilterOptions{}, &domains).consistent());
}

/// §VI-D: the TCP can grasp the cup only at gamma = 1.3 and release it on the rack only at
/// gamma = 1.3 + 2 pi (one extra turn of the wrist).
class ExtraTurnBounds : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    double lo = 1.3, hi = 1.3 + 2 * kPi;
    if (box.hi.x() < 0.65) hi = 1.3;            // at the cup's initial place (x = 0.6)
    if (box.lo.x() > 0.65) lo = 1.3 + 2 * kPi;  // on the rack
    return {.feasible = true, .m_lo = lo, .m_hi = hi};
  }
};

TEST(NetworkTest, WrapAroundOfSectionVIDIsConsistentThanksToTheDomainList) {
  Scene scene = OneCupScene();
  scene.objects[0].initial_angle = 2.5;
  scene.objects[0].X_WO = ObjectPose({0.6, 0.25, 0.1}, Orientation::kOz1, 2.5);
  const Sequence seq = Parse(
      "pick left_hand top Oz1 cup1\nplace left_hand top rack Oz1 cup1\nfinal cup1 2.5\n", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  const ExtraTurnBounds bounds;
  DomainList domains = InitialDomains(net);
  ASSERT_EQ(domains.size(), 3u);
  const FilterSummary summary = FilterDomainList(net, bounds, FilterOptions{}, &domains);
  ASSERT_TRUE(summary.consistent()) << summary.message;
  ASSERT_EQ(domains.size(), 1u);
  EXPECT_EQ(summary.domains_created, 3);
  EXPECT_EQ(summary.domains_kept, 1);
  // Only k = +1 survives: the cup ends at 2.5 + 2 pi.
  const int k = net.periodic[0];
  EXPECT_EQ(domains[0].lo[k], 1.0);
  const int g2 = net.FindVariable("cup1.gamma@2");
  EXPECT_NEAR(domains[0].lo[g2], 2.5 + 2 * kPi, 1e-5);
  EXPECT_NEAR(domains[0].hi[g2], 2.5 + 2 * kPi, 1e-5);
  // The k = 0 domain alone (no domain list) would reject the sequence.
  DomainList only_k0 = {InitialDomains(net)[1]};
  EXPECT_FALSE(FilterDomainList(net, bounds, FilterOptions{}, &only_k0).consistent());
}

}  // namespace
}  // namespace ctamp
