#include "ctamp/filter/export_lp.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <coin/ClpSimplex.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/filter/filter.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

// Reachable for boxes meeting [-1.2, 1.2]^3; a plane gamma in [x - 1, 2 y + 1] on any box.
class PlaneMap final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    LinearBounds b;
    b.feasible = (box.hi.array() >= -1.2).all() && (box.lo.array() <= 1.2).all();
    b.n_lo = {1, 0, 0};
    b.m_lo = -1;
    b.n_hi = {0, 2, 0};
    b.m_hi = 1;
    return b;
  }
};

// The pick of §VI-A with names that need sanitising.
ConstraintNetwork Pick(double cup_x) {
  ConstraintNetwork net;
  const char* axes[] = {"x", "y", "z", "gamma"};
  const double cup[] = {cup_x, 0.25, 0.1, 0.0};
  for (int a = 0; a < 4; ++a) {
    net.variables.push_back(
        {.name = std::string("cup1.") + axes[a] + "@0", .lo = cup[a], .hi = cup[a], .action = 0});
  }
  for (int a = 0; a < 4; ++a) {
    net.variables.push_back(
        {.name = std::string("right.") + axes[a] + "@1", .lo = -10, .hi = 10, .action = 1});
  }
  for (int a = 0; a < 3; ++a) {
    const double off = a == 2 ? 0.34 : 0.0;
    net.rows.push_back({.terms = {{4 + a, 1}, {a, -1}},
                        .lo = off,
                        .hi = off,
                        .kind = ConstraintKind::kGrasp,
                        .action = 1,
                        .label = std::string("C_G(1) ") + axes[a]});
  }
  net.rows.push_back({.terms = {{4, 1}, {5, 1}},
                      .lo = -5,
                      .hi = 5,
                      .kind = ConstraintKind::kGrasp,
                      .action = 1,
                      .label = "ranged"});
  net.kinematic.push_back(
      {.arm = Arm::kRight, .pair = "top/Oz1", .vars = {4, 5, 6, 7}, .action = 1});
  return net;
}

// Writes `text` to a temporary file and reads it with CLP's LP reader.
std::unique_ptr<ClpSimplex> ReadWithClp(const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ctamp_export_lp_test_" + std::to_string(::getpid()) + ".lp"))
                               .string();
  {
    std::ofstream f(path);
    f << text;
  }
  auto model = std::make_unique<ClpSimplex>();
  model->setLogLevel(0);
  const int errors = model->readLp(path.c_str());
  std::remove(path.c_str());
  EXPECT_EQ(errors, 0) << text;
  return model;
}

double Optimize(ClpSimplex* m, int col, double sense) {
  for (int j = 0; j < m->numberColumns(); ++j) m->setObjectiveCoefficient(j, j == col ? 1 : 0);
  m->setOptimizationDirection(sense);
  m->primal();
  EXPECT_TRUE(m->isProvenOptimal());
  return m->primalColumnSolution()[col];
}

TEST(ExportLpTest, ClpReadsTheExportAndFindsTheFiltersBounds) {
  const ConstraintNetwork net = Pick(0.6);
  PlaneMap map;
  std::ostringstream out;
  ExportLp(net, InitialDomain(net), map, out);
  const std::string text = out.str();
  EXPECT_NE(text.find("cup1_x_0"), std::string::npos) << text;
  EXPECT_NE(text.find("right_gamma_1 = right.gamma@1"), std::string::npos) << text;
  EXPECT_NE(text.find("r3_lo:"), std::string::npos) << text;  // the ranged row, split
  EXPECT_NE(text.find("r3_hi:"), std::string::npos) << text;
  auto model = ReadWithClp(text);
  ASSERT_EQ(model->numberColumns(), 8);
  EXPECT_EQ(model->numberRows(), 3 + 2 + 2);
  EXPECT_EQ(model->getColumnName(7), "right_gamma_1");
  // gamma in [x - 1, 2y + 1] at the grasp point (0.6, 0.25): [-0.4, 1.5].
  EXPECT_NEAR(Optimize(model.get(), 7, 1), -0.4, 1e-9);
  EXPECT_NEAR(Optimize(model.get(), 7, -1), 1.5, 1e-9);
  // The filter agrees.
  Domain d = InitialDomain(net);
  ASSERT_TRUE(FilterDomain(net, map, {}, &d).consistent());
  EXPECT_NEAR(d.lo[7], -0.4, 1e-6);
  EXPECT_NEAR(d.hi[7], 1.5, 1e-6);
}

TEST(ExportLpTest, UnreachableBoxGivesAnInfeasibleLp) {
  const ConstraintNetwork net = Pick(3.0);
  PlaneMap map;
  Domain d = InitialDomain(net);
  for (int i = 4; i < 7; ++i) d.lo[i] = 2.9, d.hi[i] = 3.1;
  std::ostringstream out;
  ExportLp(net, d, map, out);
  auto model = ReadWithClp(out.str());
  model->primal();
  EXPECT_TRUE(model->isProvenPrimalInfeasible());
}

// As PlaneMap, with planes so loose that the LP of a box meeting the reachable cube is
// feasible: the cup at x = 3 is found unreachable only once a pass has narrowed the TCP box
// onto it.
class LooseMap final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    LinearBounds b;
    b.feasible = (box.hi.array() >= -1.2).all() && (box.lo.array() <= 1.2).all();
    b.m_lo = -20;
    b.m_hi = 20;
    return b;
  }
};

TEST(ExportLpTest, FindsTheLpThatProvesAnUnreachableCup) {
  const ConstraintNetwork net = Pick(3.0);
  LooseMap map;
  const Domain initial = InitialDomain(net);
  Domain filtered = initial;
  ASSERT_FALSE(FilterDomain(net, map, {}, &filtered).consistent());
  {
    // The LP of the initial domain does not reproduce the verdict.
    std::ostringstream out;
    ExportLp(net, initial, map, out);
    auto model = ReadWithClp(out.str());
    model->primal();
    EXPECT_TRUE(model->isProvenOptimal());
  }
  const InfeasibleLp lp = FindInfeasibleLp(net, initial, map, {});
  ASSERT_TRUE(lp.found);
  EXPECT_EQ(lp.passes, 1);
  EXPECT_NEAR(lp.domain.lo[4], 3.0, 1e-6);  // right.x@1 narrowed onto the cup
  EXPECT_NEAR(lp.domain.hi[4], 3.0, 1e-6);
  ASSERT_EQ(lp.constraints.size(), 1u);
  EXPECT_EQ(lp.constraints[0].label, "C_K(1) right top/Oz1 (no reachable cell in the TCP box)");
  EXPECT_EQ(lp.constraints[0].rows, "ck0_unreachable_lo, ck0_unreachable_hi");
  std::ostringstream out;
  ExportLp(net, lp.domain, map, out, {"the proof"});
  EXPECT_NE(out.str().find("\\ the proof\n"), std::string::npos) << out.str();
  auto model = ReadWithClp(out.str());
  model->primal();
  EXPECT_TRUE(model->isProvenPrimalInfeasible());
}

TEST(ExportLpTest, InfeasibleSubsetIsIrreducible) {
  // x in [0, 10] with x >= 5 (r0), x + y = 1 (r1, harmless), x <= 3 (r2): {r0, r2}.
  ConstraintNetwork net;
  net.variables = {{.name = "x", .lo = 0, .hi = 10}, {.name = "y", .lo = -100, .hi = 100}};
  const double inf = std::numeric_limits<double>::infinity();
  net.rows.push_back({.terms = {{0, 1}}, .lo = 5, .hi = inf, .label = "at least 5"});
  net.rows.push_back({.terms = {{0, 1}, {1, 1}}, .lo = 1, .hi = 1, .label = "sum"});
  net.rows.push_back({.terms = {{0, 1}}, .lo = -inf, .hi = 3, .label = "at most 3"});
  PlaneMap map;
  const InfeasibleLp lp = FindInfeasibleLp(net, InitialDomain(net), map, {});
  ASSERT_TRUE(lp.found);
  EXPECT_EQ(lp.passes, 0);
  ASSERT_EQ(lp.constraints.size(), 2u);
  EXPECT_EQ(lp.constraints[0].label, "at least 5");
  EXPECT_EQ(lp.constraints[0].rows, "r0");
  EXPECT_EQ(lp.constraints[1].label, "at most 3");
  // Without either, feasible: the same network minus r2 has no infeasible LP.
  net.rows.pop_back();
  EXPECT_FALSE(FindInfeasibleLp(net, InitialDomain(net), map, {}).found);
}

TEST(ExportLpTest, NamesAreMadeSafeAndUnique) {
  ConstraintNetwork net;
  for (const char* name : {"free", "2nd.x", "a.b", "a_b", "e12", "k@stack3"}) {
    net.variables.push_back({.name = name, .lo = -1, .hi = 1, .action = 0});
  }
  net.variables.push_back({.name = "unbounded",
                           .lo = -std::numeric_limits<double>::infinity(),
                           .hi = std::numeric_limits<double>::infinity(),
                           .action = 0});
  net.variables.push_back(
      {.name = "halfline", .lo = 0, .hi = std::numeric_limits<double>::infinity(), .action = 0});
  net.rows.push_back({.terms = {{0, 1}, {1, 1}, {2, 1}, {3, -1}, {4, 2}, {5, 1}, {6, 1}, {7, 1}},
                      .lo = -kPi,
                      .hi = std::numeric_limits<double>::infinity(),
                      .kind = ConstraintKind::kStack,
                      .action = 1,
                      .label = "sum"});
  PlaneMap map;
  std::ostringstream out;
  ExportLp(net, InitialDomain(net), map, out);
  const std::string text = out.str();
  EXPECT_NE(text.find("v_free"), std::string::npos);
  EXPECT_NE(text.find("v_2nd_x"), std::string::npos);
  EXPECT_NE(text.find("a_b_3"), std::string::npos);  // a.b took "a_b" first
  EXPECT_NE(text.find("v_e12"), std::string::npos);
  EXPECT_NE(text.find("k_stack3"), std::string::npos);
  EXPECT_NE(text.find("unbounded free"), std::string::npos);
  auto model = ReadWithClp(text);
  ASSERT_EQ(model->numberColumns(), 8);
  EXPECT_EQ(model->getColumnName(3), "a_b_3");
  EXPECT_GT(model->getColUpper()[7], 1e29);  // infinite
  EXPECT_EQ(model->getColLower()[7], 0.0);
  EXPECT_LT(model->getColLower()[6], -1e29);
}

TEST(ExportLpTest, EmptyOrMismatchedDomainThrows) {
  const ConstraintNetwork net = Pick(0.6);
  PlaneMap map;
  std::ostringstream out;
  EXPECT_THROW(ExportLp(net, Domain{}, map, out), InputError);
  Domain d = InitialDomain(net);
  d.lo.pop_back();
  d.hi.pop_back();
  EXPECT_THROW(ExportLp(net, d, map, out), InputError);
}

}  // namespace
}  // namespace ctamp
