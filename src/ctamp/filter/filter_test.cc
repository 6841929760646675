#include "ctamp/filter/filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

int AddVar(ConstraintNetwork* net, const std::string& name, double lo, double hi, int action = 0) {
  net->variables.push_back({.name = name, .lo = lo, .hi = hi, .action = action});
  return static_cast<int>(net->variables.size()) - 1;
}

void AddRow(ConstraintNetwork* net, std::vector<LinearRow::Term> terms, double lo, double hi,
            const std::string& label, ConstraintKind kind = ConstraintKind::kGrasp) {
  net->rows.push_back(
      {.terms = std::move(terms), .lo = lo, .hi = hi, .kind = kind, .action = 1, .label = label});
}

// A fake kinematic map: reachable only for TCP boxes meeting [-1.2, 1.2]^3; over a box wider
// than 0.1 m it gives the constant bounds [-2pi, 2pi], over a small box the planes of the
// §VI-A example (3.3x - 2.5y + 0.1z - 2.1 <= gamma <= 4.6x - 1.1y + 2.9z - 1.4).
class FakeMap final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view pair, const Box3& box) const override {
    ++calls;
    if (pair != "top/Oz1") throw InputError("maps", 0, "pair", std::string(pair));
    LinearBounds b;
    b.feasible = (box.hi.array() >= -1.2).all() && (box.lo.array() <= 1.2).all();
    if (!b.feasible) return b;
    if (box.Size().maxCoeff() > 0.1) {
      b.m_lo = -2 * kPi;
      b.m_hi = 2 * kPi;
    } else {
      b.n_lo = {3.3, -2.5, 0.1};
      b.m_lo = -2.1;
      b.n_hi = {4.6, -1.1, 2.9};
      b.m_hi = -1.4;
    }
    return b;
  }
  mutable int calls = 0;
};

// A map whose planes do not depend on the box: the polytope is fixed.
class FixedPlaneMap final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3&) const override {
    LinearBounds b;
    b.feasible = true;
    b.n_lo = {0.5, -0.3, 0.2};
    b.m_lo = -0.4;
    b.n_hi = {0.2, 0.4, -0.1};
    b.m_hi = 0.6;
    return b;
  }
};

// §VI-A: a cup at (0.6, 0.25, 0.1) with orientation 0, picked from the top by the right arm.
struct PickExample {
  ConstraintNetwork net;
  int cup[4];
  int tcp[4];
};

PickExample MakePickExample(double cup_x = 0.6) {
  PickExample e;
  const char* axes[] = {"x", "y", "z", "gamma"};
  const double cup[] = {cup_x, 0.25, 0.1, 0.0};
  for (int a = 0; a < 4; ++a) {
    e.cup[a] = AddVar(&e.net, std::string("cup.") + axes[a] + "@0", cup[a], cup[a]);
  }
  for (int a = 0; a < 4; ++a) {
    e.tcp[a] = AddVar(&e.net, std::string("right.") + axes[a] + "@1", -10, 10, 1);
  }
  AddRow(&e.net, {{e.tcp[0], 1}, {e.cup[0], -1}}, 0, 0, "C_G(1) x");
  AddRow(&e.net, {{e.tcp[1], 1}, {e.cup[1], -1}}, 0, 0, "C_G(1) y");
  AddRow(&e.net, {{e.tcp[2], 1}, {e.cup[2], -1}}, 0.34, 0.34, "C_G(1) z");
  e.net.kinematic.push_back({.arm = Arm::kRight,
                             .pair = "top/Oz1",
                             .vars = {e.tcp[0], e.tcp[1], e.tcp[2], e.tcp[3]},
                             .action = 1});
  e.net.actions.push_back({.arm = Arm::kRight,
                           .tcp = {e.tcp[0], e.tcp[1], e.tcp[2], e.tcp[3]},
                           .object = {-1, -1, -1, -1}});
  return e;
}

FilterOptions AllTricksOff() {
  return {.propagate = false,
          .eliminate_fixed = false,
          .substitute_equalities = false,
          .split_components = false,
          .warm_start = false,
          .skip_certified = false,
          .stop_when_kinematics_unchanged = false};
}

// Every option combination the property tests compare: all on, each single trick off, all off.
std::vector<std::pair<std::string, FilterOptions>> Variants() {
  std::vector<std::pair<std::string, FilterOptions>> v;
  v.push_back({"all on", {}});
  v.push_back({"no propagation", {.propagate = false}});
  v.push_back({"no fixed elimination", {.eliminate_fixed = false}});
  v.push_back({"no equality substitution", {.substitute_equalities = false}});
  v.push_back({"no components", {.split_components = false}});
  v.push_back({"no warm start", {.warm_start = false}});
  v.push_back({"no certificates", {.skip_certified = false}});
  v.push_back({"no early stop", {.stop_when_kinematics_unchanged = false}});
  v.push_back({"plain OBBT", AllTricksOff()});
  return v;
}

TEST(FilterTest, WorkedExampleOfSectionVIACollapsesTheTcpAndBoundsGamma) {
  for (const auto& [name, options] : Variants()) {
    SCOPED_TRACE(name);
    const PickExample e = MakePickExample();
    FakeMap map;
    Domain d = InitialDomain(e.net);
    const FilterSummary s = FilterDomain(e.net, map, options, &d);
    ASSERT_TRUE(s.consistent()) << s.message;
    EXPECT_NEAR(d.lo[e.tcp[0]], 0.6, 1e-6);
    EXPECT_NEAR(d.hi[e.tcp[0]], 0.6, 1e-6);
    EXPECT_NEAR(d.lo[e.tcp[1]], 0.25, 1e-6);
    EXPECT_NEAR(d.hi[e.tcp[1]], 0.25, 1e-6);
    EXPECT_NEAR(d.lo[e.tcp[2]], 0.44, 1e-6);
    EXPECT_NEAR(d.hi[e.tcp[2]], 0.44, 1e-6);
    // gamma: 3.3*0.6 - 2.5*0.25 + 0.1*0.44 - 2.1 = -0.701, 4.6*0.6 - 1.1*0.25 + 2.9*0.44 - 1.4.
    EXPECT_NEAR(d.lo[e.tcp[3]], -0.701, 1e-5);
    EXPECT_NEAR(d.hi[e.tcp[3]], 2.361, 1e-5);
    EXPECT_GE(s.linearize_calls, 2);
    EXPECT_EQ(s.linearize_calls, map.calls);
    EXPECT_LE(d.lo[e.tcp[3]], -0.701);  // conservative: never inside the exact value
    EXPECT_GE(d.hi[e.tcp[3]], 2.361);
  }
}

TEST(FilterTest, PropagationAloneSolvesTheWorkedExample) {
  const PickExample e = MakePickExample();
  FakeMap map;
  Domain d = InitialDomain(e.net);
  const FilterSummary s = FilterDomain(e.net, map, {}, &d);
  ASSERT_TRUE(s.consistent());
  EXPECT_EQ(s.lp_solves, 0);
  EXPECT_GE(s.propagation_fixed, 3);  // the TCP position
  const FilterSummary plain = FilterDomain(e.net, map, AllTricksOff(), &d);
  EXPECT_GT(plain.lp_solves, 0);
}

// The message names the kinematic row that propagation found violated: the TCP's gamma
// is held above the upper plane of the §VI-A example (2.361 at the grasp).
TEST(FilterTest, InconsistentKinematicRowIsNamedInTheMessage) {
  PickExample e = MakePickExample();
  e.net.variables[e.tcp[3]].lo = 3.0;
  FakeMap map;
  Domain d = InitialDomain(e.net);
  const FilterSummary s = FilterDomain(e.net, map, {}, &d);
  EXPECT_FALSE(s.consistent());
  EXPECT_TRUE(d.IsEmpty());
  EXPECT_NE(s.message.find("propagation over C_K(1) top/Oz1 upper"), std::string::npos)
      << s.message;
}

TEST(FilterTest, UnreachableGraspIsInconsistentWithoutAnyLp) {
  const PickExample e = MakePickExample(/*cup_x=*/3.0);
  FakeMap map;
  Domain d = InitialDomain(e.net);
  const FilterSummary s = FilterDomain(e.net, map, {}, &d);
  EXPECT_FALSE(s.consistent());
  EXPECT_TRUE(d.IsEmpty());
  EXPECT_EQ(s.lp_solves, 0);
  EXPECT_NE(s.message.find("C_K(1)"), std::string::npos) << s.message;
  // Plain Alg. 1 finds the same, after the LPs of the first pass.
  Domain d2 = InitialDomain(e.net);
  const FilterSummary plain = FilterDomain(e.net, map, AllTricksOff(), &d2);
  EXPECT_FALSE(plain.consistent());
  EXPECT_GT(plain.lp_solves, 0);
}

// Three cups stacked: cup2 = cup1 + (0, 0, 0.1), cup3 = cup2 + (0, 0, 0.1), equal angles;
// cup1 is placed somewhere on a table rectangle.
struct Stack {
  ConstraintNetwork net;
  int cup[3][4];
};

Stack MakeStack() {
  Stack s;
  const char* axes[] = {"x", "y", "z", "gamma"};
  for (int c = 0; c < 3; ++c) {
    for (int a = 0; a < 4; ++a) {
      s.cup[c][a] = AddVar(
          &s.net, "cup" + std::to_string(c + 1) + "." + axes[a] + "@" + std::to_string(2 * c + 2),
          -10, 10, 2 * c + 2);
    }
  }
  AddRow(&s.net, {{s.cup[0][0], 1}}, 0.3, 0.8, "C_P(2) x", ConstraintKind::kPlacement);
  AddRow(&s.net, {{s.cup[0][1], 1}}, -0.4, 0.4, "C_P(2) y", ConstraintKind::kPlacement);
  AddRow(&s.net, {{s.cup[0][2], 1}}, 0.1, 0.1, "C_P(2) z", ConstraintKind::kPlacement);
  AddRow(&s.net, {{s.cup[0][3], 1}}, -kPi, kPi, "gamma range", ConstraintKind::kPlacement);
  for (int c = 1; c < 3; ++c) {
    for (int a = 0; a < 4; ++a) {
      const double offset = a == 2 ? 0.1 : 0.0;
      AddRow(&s.net, {{s.cup[c][a], 1}, {s.cup[c - 1][a], -1}}, offset, offset,
             "C_S(" + std::to_string(2 * c + 2) + ") " + axes[a], ConstraintKind::kStack);
    }
  }
  // A coupling inequality that keeps an LP necessary: x + y of the top cup <= 0.9.
  AddRow(&s.net, {{s.cup[2][0], 1}, {s.cup[2][1], 1}}, -kInf, 0.9, "reach", ConstraintKind::kPour);
  return s;
}

TEST(FilterTest, ChainOfStackEqualitiesFixesDownstreamVariablesOnceOneIsFixed) {
  for (const auto& [name, options] : Variants()) {
    SCOPED_TRACE(name);
    const Stack s = MakeStack();
    FixedPlaneMap map;
    Domain d = InitialDomain(s.net);
    FilterSummary sum = FilterDomain(s.net, map, options, &d);
    ASSERT_TRUE(sum.consistent()) << sum.message;
    EXPECT_NEAR(d.lo[s.cup[2][2]], 0.3, 1e-6);
    EXPECT_NEAR(d.hi[s.cup[2][2]], 0.3, 1e-6);
    EXPECT_NEAR(d.hi[s.cup[2][0]], 0.8, 1e-6);
    EXPECT_NEAR(d.hi[s.cup[0][1]], 0.4, 1e-6);
    EXPECT_NEAR(d.lo[s.cup[0][1]], -0.4, 1e-6);
    // x + y <= 0.9 with x >= 0.3 caps y at 0.6: not active. With x fixed at 0.7 below it is.
    // The search places cup1 (Alg. 2, line 7): x = 0.7, y = 0.3, gamma = 1.
    d.lo[s.cup[0][0]] = d.hi[s.cup[0][0]] = 0.7;
    d.lo[s.cup[0][3]] = d.hi[s.cup[0][3]] = 1.0;
    sum = FilterDomain(s.net, map, options, &d);
    ASSERT_TRUE(sum.consistent()) << sum.message;
    for (int c = 1; c < 3; ++c) {
      EXPECT_NEAR(d.lo[s.cup[c][0]], 0.7, 1e-6);
      EXPECT_NEAR(d.hi[s.cup[c][0]], 0.7, 1e-6);
      EXPECT_NEAR(d.lo[s.cup[c][3]], 1.0, 1e-6);
      EXPECT_NEAR(d.hi[s.cup[c][3]], 1.0, 1e-6);
    }
    EXPECT_NEAR(d.hi[s.cup[0][1]], 0.2, 1e-6);  // through the top cup's reach row
    // A y beyond that is now inconsistent.
    d.lo[s.cup[0][1]] = d.hi[s.cup[0][1]] = 0.3;
    sum = FilterDomain(s.net, map, options, &d);
    EXPECT_FALSE(sum.consistent());
  }
}

TEST(FilterTest, EqualitySubstitutionRemovesTheStackVariablesFromTheLp) {
  const Stack s = MakeStack();
  FixedPlaneMap map;
  Domain d = InitialDomain(s.net);
  const FilterSummary on = FilterDomain(s.net, map, {}, &d);
  // x, y and gamma of cups 2 and 3 are substituted; z is fixed by C_P(2) z, so the z rows
  // become singleton rows (bounds) instead.
  EXPECT_EQ(on.eliminated_equalities, 6);
  Domain d2 = InitialDomain(s.net);
  const FilterSummary off = FilterDomain(s.net, map, {.substitute_equalities = false}, &d2);
  EXPECT_EQ(off.eliminated_equalities, 0);
  EXPECT_LT(on.lp_solves, off.lp_solves);
}

// §VI-D: a cup at orientation 2.5 picked with gamma_r(1) = 1.3 and placed with
// gamma_r(2) = 1.3 + 2pi; the final orientation is 2.5 modulo 2pi.
TEST(FilterTest, WrapAroundExampleKeepsOnlyThePlusOneCopy) {
  ConstraintNetwork net;
  const int c0 = AddVar(&net, "cup.gamma@0", 2.5, 2.5);
  const int r1 = AddVar(&net, "right.gamma@1", 1.3, 1.3, 1);
  const int r2 = AddVar(&net, "right.gamma@2", 1.3 + 2 * kPi, 1.3 + 2 * kPi, 2);
  const int c2 = AddVar(&net, "cup.gamma@2", -3 * kPi, 3 * kPi, 2);
  const int k = AddVar(&net, "k@final", -1, 1, 2);
  net.periodic.push_back(k);
  // Transfer (2): gamma_r(2) - gamma_r(1) - gamma_cup(2) + gamma_cup(0) = 0.
  AddRow(&net, {{r2, 1}, {r1, -1}, {c2, -1}, {c0, 1}}, 0, 0, "C_T(2) gamma",
         ConstraintKind::kTransfer);
  // Final orientation: gamma_cup(2) = 2.5 + 2pi k.
  AddRow(&net, {{c2, 1}, {k, -2 * kPi}}, 2.5, 2.5, "final gamma",
         ConstraintKind::kFinalOrientation);
  FixedPlaneMap map;
  for (const auto& [name, options] : Variants()) {
    SCOPED_TRACE(name);
    DomainList list = InitialDomains(net);
    ASSERT_EQ(list.size(), 3u);
    const FilterSummary s = FilterDomainList(net, map, options, &list);
    ASSERT_TRUE(s.consistent());
    EXPECT_EQ(s.domains_created, 3);
    EXPECT_EQ(s.domains_kept, 1);
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0].lo[k], 1.0);
    EXPECT_NEAR(list[0].lo[c2], 2.5 + 2 * kPi, 1e-6);
  }
  // Without the copies (k = 0 only) the sequence is inconsistent.
  Domain d = InitialDomain(net);
  d.lo[k] = d.hi[k] = 0;
  EXPECT_FALSE(FilterDomain(net, map, {}, &d).consistent());
}

// Random small feasible polytopes: `points` random points, rows whose range covers all of
// them (some equalities through a single point), variables in [-1, 1] or wider.
struct RandomPolytope {
  ConstraintNetwork net;
  std::vector<std::vector<double>> points;
};

RandomPolytope MakeRandomPolytope(std::mt19937* rng, int n, int num_rows, int num_points) {
  std::uniform_real_distribution<double> u(-1, 1);
  RandomPolytope p;
  for (int i = 0; i < n; ++i) {
    AddVar(&p.net, "v" + std::to_string(i), -1.5 - std::abs(u(*rng)), 1.5 + std::abs(u(*rng)));
  }
  for (int k = 0; k < num_points; ++k) {
    std::vector<double> x(n);
    for (double& v : x) v = u(*rng);
    p.points.push_back(x);
  }
  // Equalities through point 0 only, when there is one point: x_b = x_a + c.
  if (num_points == 1) {
    for (int e = 0; e < n / 4; ++e) {
      const int a = (*rng)() % n, b = (*rng)() % n;
      if (a == b) continue;
      const double c = p.points[0][b] - 2.0 * p.points[0][a];
      AddRow(&p.net, {{b, 1}, {a, -2}}, c, c, "eq" + std::to_string(e));
    }
  }
  for (int r = 0; r < num_rows; ++r) {
    std::vector<LinearRow::Term> terms;
    for (int j = 0; j < n; ++j) {
      if (u(*rng) < -0.6) terms.push_back({j, u(*rng)});
    }
    if (terms.empty()) continue;
    double lo = kInf, hi = -kInf;
    for (const auto& x : p.points) {
      double act = 0;
      for (const auto& t : terms) act += t.coef * x[t.var];
      lo = std::min(lo, act);
      hi = std::max(hi, act);
    }
    const int kind = (*rng)() % 3;
    AddRow(&p.net, terms, kind == 1 ? -kInf : lo - 0.01, kind == 2 ? kInf : hi + 0.01,
           "row" + std::to_string(r));
  }
  // A kinematic constraint on the first four variables (fixed planes).
  if (n >= 4) {
    double gmin = kInf, gmax = -kInf;
    FixedPlaneMap map;
    const LinearBounds b = map.Linearize(Arm::kLeft, "", {});
    for (const auto& x : p.points) {
      const Eigen::Vector3d r(x[0], x[1], x[2]);
      gmin = std::min(gmin, x[3] - b.n_lo.dot(r) - b.m_lo);
      gmax = std::max(gmax, x[3] - b.n_hi.dot(r) - b.m_hi);
    }
    if (gmin >= 0 && gmax <= 0) {
      p.net.kinematic.push_back(
          {.arm = Arm::kLeft, .pair = "p", .vars = {0, 1, 2, 3}, .action = 1});
    }
  }
  return p;
}

TEST(FilterTest, EveryOptionGivesTheBoundsOfPlainObbtOnRandomPolytopes) {
  std::mt19937 rng(42);
  FixedPlaneMap map;
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const RandomPolytope p =
        MakeRandomPolytope(&rng, 6 + trial % 10, 8 + trial % 7, trial % 3 == 0 ? 1 : 4);
    Domain reference = InitialDomain(p.net);
    const FilterSummary ref = FilterDomain(p.net, map, AllTricksOff(), &reference);
    ASSERT_TRUE(ref.consistent()) << ref.message;
    for (const auto& [name, options] : Variants()) {
      SCOPED_TRACE(name + " trial " + std::to_string(trial));
      Domain d = InitialDomain(p.net);
      const FilterSummary s = FilterDomain(p.net, map, options, &d);
      ASSERT_TRUE(s.consistent()) << s.message;
      for (std::size_t i = 0; i < d.lo.size(); ++i) {
        EXPECT_NEAR(d.lo[i], reference.lo[i], 1e-5) << p.net.variables[i].name;
        EXPECT_NEAR(d.hi[i], reference.hi[i], 1e-5) << p.net.variables[i].name;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(FilterTest, RandomFeasiblePointsStayInsideTheFilteredBox) {
  std::mt19937 rng(3);
  FixedPlaneMap map;
  for (int trial = 0; trial < 40; ++trial) {
    const RandomPolytope p =
        MakeRandomPolytope(&rng, 5 + trial % 12, 6 + trial % 9, trial % 4 == 0 ? 1 : 6);
    for (const auto& [name, options] : Variants()) {
      SCOPED_TRACE(name + " trial " + std::to_string(trial));
      Domain d = InitialDomain(p.net);
      // As the search does: fix some variables to the values of one feasible point.
      const auto& x = p.points[trial % p.points.size()];
      for (std::size_t i = 0; i < x.size(); i += 3) d.lo[i] = d.hi[i] = x[i];
      const FilterSummary s = FilterDomain(p.net, map, options, &d);
      ASSERT_TRUE(s.consistent()) << s.message;
      for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_LE(d.lo[i], x[i]) << p.net.variables[i].name;
        EXPECT_GE(d.hi[i], x[i]) << p.net.variables[i].name;
      }
    }
  }
}

// An LpSolver that counts solves and can claim infeasibility (the "numerical trouble" case).
class ScriptedLpSolver final : public LpSolver {
 public:
  ScriptedLpSolver(int* solves, int* spurious_left)
      : inner_(MakeClpLpSolver()), solves_(solves), spurious_left_(spurious_left) {}
  void Load(const LpModel& m) override { inner_->Load(m); }
  void SetColumnBounds(int c, double lo, double hi) override { inner_->SetColumnBounds(c, lo, hi); }
  void SetRow(int r, const LpRow& row) override { inner_->SetRow(r, row); }
  LpResult Optimize(int col, bool maximize, bool warm) override {
    ++*solves_;
    if (*spurious_left_ > 0) {
      --*spurious_left_;
      return {.status = LpStatus::kInfeasible, .value = 0, .iterations = 0};
    }
    return inner_->Optimize(col, maximize, warm);
  }
  std::span<const double> Solution() const override { return inner_->Solution(); }

 private:
  std::unique_ptr<LpSolver> inner_;
  int* solves_;
  int* spurious_left_;
};

TEST(FilterTest, SpuriousInfeasibilityIsConfirmedColdBeforeTheDomainIsEmptied) {
  const Stack s = MakeStack();
  FixedPlaneMap map;
  int solves = 0, spurious = 0;
  FilterOptions options{
      .make_lp_solver = [&] { return std::make_unique<ScriptedLpSolver>(&solves, &spurious); }};
  Domain d = InitialDomain(s.net);
  FilterSummary sum = FilterDomain(s.net, map, options, &d);
  ASSERT_TRUE(sum.consistent());
  EXPECT_GT(sum.lp_solves, 0);
  EXPECT_EQ(sum.lp_solves, solves);

  spurious = 1;  // the first LP claims infeasibility; the cold re-solve does not
  d = InitialDomain(s.net);
  sum = FilterDomain(s.net, map, options, &d);
  ASSERT_TRUE(sum.consistent()) << sum.message;
  EXPECT_GE(sum.lp_failures, 1);
  EXPECT_LE(d.lo[s.cup[0][0]], 0.3);

  spurious = 1;
  options.confirm_infeasible = false;
  d = InitialDomain(s.net);
  sum = FilterDomain(s.net, map, options, &d);
  EXPECT_FALSE(sum.consistent());
  EXPECT_TRUE(d.IsEmpty());
}

TEST(FilterTest, CertifiedBoundsSaveLpsWithoutChangingTheResult) {
  std::mt19937 rng(11);
  FixedPlaneMap map;
  const RandomPolytope p = MakeRandomPolytope(&rng, 16, 20, 5);
  Domain a = InitialDomain(p.net), b = InitialDomain(p.net);
  const FilterSummary on = FilterDomain(p.net, map, {.propagate = false}, &a);
  const FilterSummary off =
      FilterDomain(p.net, map, {.propagate = false, .skip_certified = false}, &b);
  EXPECT_GT(on.lp_skipped_certified, 0);
  EXPECT_LT(on.lp_solves, off.lp_solves);
  for (std::size_t i = 0; i < a.lo.size(); ++i) {
    EXPECT_NEAR(a.lo[i], b.lo[i], 1e-6);
    EXPECT_NEAR(a.hi[i], b.hi[i], 1e-6);
  }
}

TEST(FilterTest, FixedPolytopeNeedsOnePassUnlessEarlyStopIsOff) {
  std::mt19937 rng(5);
  FixedPlaneMap map;
  const RandomPolytope p = MakeRandomPolytope(&rng, 10, 12, 4);
  Domain a = InitialDomain(p.net), b = InitialDomain(p.net);
  EXPECT_EQ(FilterDomain(p.net, map, {}, &a).passes, 1);
  EXPECT_GE(
      FilterDomain(p.net, map, {.epsilon = 0, .stop_when_kinematics_unchanged = false}, &b).passes,
      2);
}

TEST(FilterTest, OnlyComponentsWhoseKinematicRowsChangedAreSolvedAgain) {
  // Two independent picks. Only LP (not propagation) shrinks the first TCP box below the
  // fake map's 0.1 m, so only its C_K rows change in pass 2; the second component is skipped.
  ConstraintNetwork net;
  FakeMap map;
  for (int p = 0; p < 2; ++p) {
    const std::string o = "o" + std::to_string(p);
    int x[4], r[4];
    for (int a = 0; a < 4; ++a) {
      x[a] = AddVar(&net, o + ".v" + std::to_string(a), -1, 1);
      r[a] = AddVar(&net, o + ".r" + std::to_string(a), -10, 10, p + 1);
    }
    const double half = p == 0 ? 0.02 : 0.2;
    for (int a = 0; a < 3; ++a) AddRow(&net, {{r[a], 1}, {x[a], -1}}, -half, half, o + " C_G");
    if (p == 0) {  // |v1| + |v2| <= 0.02 in two rows: implied by their sum, not by either
      AddRow(&net, {{x[1], 1}, {x[2], 1}}, -0.02, 0.02, o + " C_P+");
      AddRow(&net, {{x[1], 1}, {x[2], -1}}, -0.02, 0.02, o + " C_P-");
    }
    AddRow(&net, {{x[3], 1}, {r[3], -1}, {x[0], 0.3}}, -0.1, 0.1, o + " C_T");
    net.kinematic.push_back(
        {.arm = Arm::kLeft, .pair = "top/Oz1", .vars = {r[0], r[1], r[2], r[3]}, .action = p + 1});
  }
  Domain d = InitialDomain(net);
  d.lo[0] = d.hi[0] = 0.1;  // o0.v0, as a search step fixes it
  const FilterSummary s = FilterDomain(net, map, {}, &d);
  ASSERT_TRUE(s.consistent()) << s.message;
  EXPECT_EQ(s.passes, 2);
  // The second pick's constant C_K rows are bounds, so it splits into three components
  // ({v0, r0, v3, r3}, {v1, r1}, {v2, r2}); all three are skipped in pass 2.
  EXPECT_EQ(s.components_skipped, 3);
  EXPECT_LT(d.hi[7] - d.lo[7], 4 * kPi - 1);  // o0.r3: the planes of the small box apply
  // The same bounds as without the split.
  Domain e = InitialDomain(net);
  e.lo[0] = e.hi[0] = 0.1;
  const FilterSummary all = FilterDomain(net, map, {.split_components = false}, &e);
  ASSERT_TRUE(all.consistent());
  EXPECT_EQ(all.components_skipped, 0);
  for (std::size_t i = 0; i < d.lo.size(); ++i) {
    EXPECT_NEAR(d.lo[i], e.lo[i], 1e-5) << net.variables[i].name;
    EXPECT_NEAR(d.hi[i], e.hi[i], 1e-5) << net.variables[i].name;
  }
}

// `count` independent picks of objects on a table, each with its own TCP and kinematic
// constraint, and a coupling inequality per pick (so each needs LPs).
ConstraintNetwork IndependentPicks(int count) {
  ConstraintNetwork net;
  for (int p = 0; p < count; ++p) {
    const std::string o = "o" + std::to_string(p);
    int x[4], r[4];
    for (int a = 0; a < 4; ++a) {
      x[a] = AddVar(&net, o + ".v" + std::to_string(a) + "@0", -1, 1);
      r[a] = AddVar(&net, o + ".r" + std::to_string(a) + "@1", -10, 10, p + 1);
    }
    for (int a = 0; a < 3; ++a) AddRow(&net, {{r[a], 1}, {x[a], -1}}, -0.02, 0.02, o + " C_G");
    AddRow(&net, {{x[0], 1}, {x[1], 1}}, -0.3, 0.3, o + " C_P+");
    AddRow(&net, {{x[0], 1}, {x[1], -1}}, -0.3, 0.3, o + " C_P-");
    AddRow(&net, {{x[2], 1}, {x[0], 0.5}}, -0.1, 0.1, o + " C_P z");
    AddRow(&net, {{x[3], 1}, {r[3], -1}, {x[0], 0.3}}, -0.1, 0.1, o + " C_T");
    net.kinematic.push_back(
        {.arm = Arm::kLeft, .pair = "top/Oz1", .vars = {r[0], r[1], r[2], r[3]}, .action = p + 1});
  }
  return net;
}

TEST(FilterTest, CacheSkipsComponentsAtTheirFixpointWithTheSameBounds) {
  const ConstraintNetwork net = IndependentPicks(4);
  FakeMap map;
  FilterCache cache;
  Domain initial = InitialDomain(net);
  const FilterSummary first = FilterDomain(net, map, {}, &initial, &cache);
  ASSERT_TRUE(first.consistent()) << first.message;
  EXPECT_EQ(first.components_cached, 0);
  EXPECT_GT(cache.size(), 0u);
  // A search step: fix pick 0's object x; the other picks are unchanged.
  for (double x : {0.1, -0.05, 0.2}) {
    Domain with = initial, without = initial;
    with.lo[0] = with.hi[0] = without.lo[0] = without.hi[0] = x;
    const FilterSummary a = FilterDomain(net, map, {}, &with, &cache);
    const FilterSummary b = FilterDomain(net, map, {}, &without);
    ASSERT_TRUE(a.consistent());
    ASSERT_TRUE(b.consistent());
    EXPECT_GE(a.components_cached, 3);
    EXPECT_LT(a.lp_solves, b.lp_solves);
    for (std::size_t i = 0; i < with.lo.size(); ++i) {
      EXPECT_NEAR(with.lo[i], without.lo[i], 1e-6) << net.variables[i].name;
      EXPECT_NEAR(with.hi[i], without.hi[i], 1e-6) << net.variables[i].name;
    }
  }
  // Another network of a different size clears it.
  const ConstraintNetwork other = IndependentPicks(2);
  Domain d = InitialDomain(other);
  EXPECT_EQ(FilterDomain(other, map, {}, &d, &cache).components_cached, 0);
  cache.Clear();
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_THROW(FilterCache(0), InputError);
}

TEST(FilterTest, CachedSearchStepsKeepTheFeasiblePointsOfRandomPolytopes) {
  std::mt19937 rng(17);
  FixedPlaneMap map;
  for (int trial = 0; trial < 20; ++trial) {
    const RandomPolytope p = MakeRandomPolytope(&rng, 6 + trial % 8, 6 + trial % 6, 5);
    FilterCache cache;
    Domain d = InitialDomain(p.net);
    ASSERT_TRUE(FilterDomain(p.net, map, {}, &d, &cache).consistent());
    // Fix the variables of one feasible point one at a time, as a search would.
    const auto& x = p.points[trial % p.points.size()];
    for (std::size_t i = 0; i < x.size(); i += 2) {
      Domain plain = d;
      d.lo[i] = d.hi[i] = plain.lo[i] = plain.hi[i] = x[i];
      ASSERT_TRUE(FilterDomain(p.net, map, {}, &d, &cache).consistent());
      ASSERT_TRUE(FilterDomain(p.net, map, {}, &plain).consistent());
      for (std::size_t j = 0; j < x.size(); ++j) {
        EXPECT_LE(d.lo[j], x[j]);
        EXPECT_GE(d.hi[j], x[j]);
        EXPECT_NEAR(d.lo[j], plain.lo[j], 1e-5);
        EXPECT_NEAR(d.hi[j], plain.hi[j], 1e-5);
      }
    }
  }
}

TEST(FilterTest, CrossingBoundsWithinTheToleranceAreNotEmpty) {
  const PickExample e = MakePickExample();
  FakeMap map;
  Domain d = InitialDomain(e.net);
  d.lo[e.cup[0]] = 0.6 + 5e-8;  // lo > hi by 5e-8 < 1e-7
  EXPECT_TRUE(FilterDomain(e.net, map, {}, &d).consistent());
  Domain d2 = InitialDomain(e.net);
  d2.lo[e.cup[0]] = 0.6 + 1e-3;
  const FilterSummary s = FilterDomain(e.net, map, {}, &d2);
  EXPECT_FALSE(s.consistent());
  EXPECT_NE(s.message.find("cup.x@0"), std::string::npos) << s.message;
}

TEST(FilterTest, AnEmptyDomainStaysEmpty) {
  const PickExample e = MakePickExample();
  FakeMap map;
  Domain d;
  const FilterSummary s = FilterDomain(e.net, map, {}, &d);
  EXPECT_FALSE(s.consistent());
  EXPECT_EQ(map.calls, 0);
}

TEST(FilterTest, ANetworkWithoutVariablesIsConsistent) {
  const ConstraintNetwork net;
  FakeMap map;
  Domain d = InitialDomain(net);
  EXPECT_TRUE(FilterDomain(net, map, {}, &d).consistent());
  DomainList list = InitialDomains(net);
  EXPECT_TRUE(FilterDomainList(net, map, {}, &list).consistent());
  EXPECT_EQ(list.size(), 1u);
}

TEST(FilterTest, BadInputThrows) {
  const PickExample e = MakePickExample();
  FakeMap map;
  Domain d = InitialDomain(e.net);
  d.hi[e.tcp[0]] = std::nan("");
  EXPECT_THROW((void)FilterDomain(e.net, map, {}, &d), InputError);
  d = InitialDomain(e.net);
  EXPECT_THROW((void)FilterDomain(e.net, map, {.epsilon = -1}, &d), InputError);
  EXPECT_THROW((void)FilterDomain(e.net, map, {.bound_tolerance = std::nan("")}, &d), InputError);
  EXPECT_THROW((void)FilterDomain(e.net, map, {.max_passes = 0}, &d), InputError);
  EXPECT_THROW((void)FilterDomain(e.net, map, {.propagation_sweeps = 0}, &d), InputError);
  EXPECT_THROW((void)FilterDomain(e.net, map, {.lp_max_iterations = 0}, &d), InputError);
  ConstraintNetwork bad = e.net;
  bad.kinematic[0].pair = "side/Ox1";  // not in the fake maps
  EXPECT_THROW((void)FilterDomain(bad, map, {}, &d), InputError);
}

// Prefixes of a pick-place chain: action k (k >= 1) adds a TCP at the object plus 0.1 k in x;
// the TCP of action `culprit` is out of the map's reach.
ConstraintNetwork ChainPrefix(int k, int culprit) {
  ConstraintNetwork net;
  const int x = AddVar(&net, "cup.x@0", 0.2, 0.3);
  for (int a = 1; a <= k; ++a) {
    const std::string s = "@" + std::to_string(a);
    const double shift = a == culprit ? 5.0 : 0.1 * a;
    int r[4];
    r[0] = AddVar(&net, "tcp.x" + s, -10, 10, a);
    r[1] = AddVar(&net, "tcp.y" + s, -0.1, 0.1, a);
    r[2] = AddVar(&net, "tcp.z" + s, 0.3, 0.4, a);
    r[3] = AddVar(&net, "tcp.gamma" + s, -10, 10, a);
    AddRow(&net, {{r[0], 1}, {x, -1}}, shift, shift, "C_G" + s);
    net.kinematic.push_back(
        {.arm = Arm::kLeft, .pair = "top/Oz1", .vars = {r[0], r[1], r[2], r[3]}, .action = a});
  }
  return net;
}

TEST(FilterTest, FirstInconsistentPrefixFindsTheCulpritActionByBinarySearch) {
  FakeMap map;
  for (int culprit : {1, 4, 7, 10}) {
    int builds = 0;
    const int found = FirstInconsistentPrefix(10,
                                              [&](int k) {
                                                ++builds;
                                                return ChainPrefix(k, culprit);
                                              },
                                              map, {});
    EXPECT_EQ(found, culprit);
    EXPECT_LE(builds, 1 + 4);  // the full network, then ceil(log2(10)) probes
  }
  int builds = 0;
  EXPECT_EQ(FirstInconsistentPrefix(10,
                                    [&](int k) {
                                      ++builds;
                                      return ChainPrefix(k, /*culprit=*/99);
                                    },
                                    map, {}),
            0);
  EXPECT_EQ(builds, 1);
  // Monotonicity the binary search relies on: every prefix from the culprit on is
  // inconsistent, every shorter one consistent.
  for (int k = 1; k <= 10; ++k) {
    const ConstraintNetwork net = ChainPrefix(k, 6);
    DomainList list = InitialDomains(net);
    EXPECT_EQ(FilterDomainList(net, map, {}, &list).consistent(), k < 6) << k;
  }
  EXPECT_THROW((void)FirstInconsistentPrefix(-1, [](int) { return ConstraintNetwork{}; }, map, {}),
               InputError);
}

TEST(FilterTest, BriefReportNamesTheOutcome) {
  const PickExample e = MakePickExample(3.0);
  FakeMap map;
  DomainList list = InitialDomains(e.net);
  const FilterSummary s = FilterDomainList(e.net, map, {}, &list);
  EXPECT_TRUE(list.empty());
  const std::string report = s.BriefReport();
  EXPECT_EQ(report.rfind("inconsistent: 0/1 domains", 0), 0u) << report;
  EXPECT_NE(report.find("C_K(1)"), std::string::npos) << report;
}

// The side grasp of a bottle (fill_glass.yaml, `pick right_hand side Oz1 bottle`, coarse
// maps): over the initial TCP box the map gives the constants [-6.67588, 15.9043], over the
// grasp box [0.57, 0.67] x [-0.37, -0.27] x {0.92} the planes below. The minimum of gamma on
// the final rows is -2.356 (at x = 0.57, y = -0.37); filtering once returned 1.492, the
// minimum of the *upper* plane.
class SideGraspMap final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    ++calls;
    LinearBounds b;
    b.feasible = true;
    if (box.Size().maxCoeff() > 0.2) {
      b.m_lo = -6.67588;
      b.m_hi = 15.9043;
    } else {
      b.n_lo = {1.9634962025601417, 1.9634962138216956, 0};
      b.m_lo = -2.748893971580771;
      b.n_hi = {1.400062077990614e-15, 3.9269912355504926, 0};
      b.m_hi = 2.9452433039489585;
    }
    return b;
  }
  mutable int calls = 0;
};

ConstraintNetwork SideGraspNetwork() {
  ConstraintNetwork net;
  const char* axes[] = {"x", "y", "z", "gamma"};
  const double glass[] = {0.62, 0.3, 0.8, 0.0};
  const double bottle[] = {0.62, -0.32, 0.8, 0.0};
  for (int a = 0; a < 4; ++a)
    AddVar(&net, std::string("glass.") + axes[a] + "@0", glass[a], glass[a]);
  int obj[4], tcp[4];
  for (int a = 0; a < 4; ++a) {
    obj[a] = AddVar(&net, std::string("bottle.") + axes[a] + "@0", bottle[a], bottle[a]);
  }
  for (int a = 0; a < 4; ++a) {
    tcp[a] = AddVar(&net, std::string("right.") + axes[a] + "@1", -10, 10, 1);
  }
  AddRow(&net, {{tcp[0], 1}, {obj[0], -1}}, -0.05, 0.05, "C_G(1) u");
  AddRow(&net, {{tcp[1], 1}, {obj[1], -1}}, -0.05, 0.05, "C_G(1) v");
  AddRow(&net, {{tcp[2], 1}, {obj[2], -1}}, 0.12, 0.12, "C_G(1) w");
  net.kinematic.push_back({.arm = Arm::kRight,
                           .pair = "side/Oz1",
                           .vars = {tcp[0], tcp[1], tcp[2], tcp[3]},
                           .action = 1});
  net.actions.push_back({.arm = Arm::kRight,
                         .tcp = {tcp[0], tcp[1], tcp[2], tcp[3]},
                         .object = {obj[0], obj[1], obj[2], obj[3]}});
  return net;
}

TEST(FilterTest, SideGraspKeepsTheMinimumOfGammaUnderEveryOptionCombination) {
  const ConstraintNetwork net = SideGraspNetwork();
  const int gamma = 11, x = 8, y = 9;
  for (int mask = 0; mask < 128; ++mask) {
    SCOPED_TRACE("mask " + std::to_string(mask));
    FilterOptions o;
    o.propagate = (mask & 1) != 0;
    o.eliminate_fixed = (mask & 2) != 0;
    o.substitute_equalities = (mask & 4) != 0;
    o.split_components = (mask & 8) != 0;
    o.warm_start = (mask & 16) != 0;
    o.skip_certified = (mask & 32) != 0;
    o.stop_when_kinematics_unchanged = (mask & 64) != 0;
    SideGraspMap map;
    Domain d = InitialDomain(net);
    const FilterSummary s = FilterDomain(net, map, o, &d);
    ASSERT_TRUE(s.consistent()) << s.message;
    EXPECT_LE(d.lo[gamma], -2.35);
    EXPECT_NEAR(d.lo[gamma], -2.356194, 1e-4);
    EXPECT_NEAR(d.hi[gamma], 1.884956, 1e-4);
    EXPECT_NEAR(d.lo[x], 0.57, 1e-5);
    EXPECT_NEAR(d.hi[y], -0.27, 1e-5);
  }
}

// A map of the "true" kinematic set |gamma - g(r)| <= 0.01, g(r) = c.r + s r_x^2 (s > 0):
// over a box wider than 1 m the constants [-9, 9]; over a smaller one the tangent plane at
// the box centre (below, valid everywhere since g is convex) and the secant over the box
// (above, valid inside the box). So every shrink of the TCP box changes both C_K rows. One
// coefficient of c may be 1e-15, the badly scaled case of the side-grasp regression.
class ConvexBandMap final : public KinematicBounds {
 public:
  ConvexBandMap(Eigen::Vector3d c, double s) : c_(std::move(c)), s_(s) {}
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    LinearBounds b;
    b.feasible = true;
    if (box.Size().maxCoeff() > 1.0) {
      b.m_lo = -9;
      b.m_hi = 9;
      return b;
    }
    const double l = box.lo.x(), u = box.hi.x(), m = 0.5 * (l + u);
    b.n_lo = c_ + Eigen::Vector3d(2 * s_ * m, 0, 0);
    b.m_lo = -s_ * m * m - kBand;
    b.n_hi = c_ + Eigen::Vector3d(s_ * (l + u), 0, 0);
    b.m_hi = -s_ * l * u + kBand;
    return b;
  }
  double Gamma(const std::vector<double>& x) const {
    return c_.dot(Eigen::Vector3d(x[0], x[1], x[2])) + s_ * x[0] * x[0];
  }
  static constexpr double kBand = 0.01;

 private:
  Eigen::Vector3d c_;
  double s_;
};

TEST(FilterTest, PointsOfTheTrueKinematicSetSurviveRowsThatChangeBetweenPasses) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Eigen::Vector3d c(u(rng), trial % 3 == 0 ? 1.4e-15 : u(rng), u(rng));
    const ConvexBandMap map(c, 0.2 + std::abs(u(rng)));
    ConstraintNetwork net;
    const int n = 6 + trial % 5;
    for (int i = 0; i < n; ++i) AddVar(&net, "v" + std::to_string(i), -10, 10, 1);
    // Feasible points: the TCP (v0..v2) near a centre, v3 = gamma on the true set.
    std::vector<std::vector<double>> points(1 + trial % 4, std::vector<double>(n));
    const double cx = 0.5 * u(rng), cy = 0.5 * u(rng), cz = 0.5 * u(rng);
    for (auto& x : points) {
      x[0] = cx + 0.2 * u(rng);
      x[1] = cy + 0.2 * u(rng);
      x[2] = cz + 0.2 * u(rng);
      for (int i = 4; i < n; ++i) x[i] = u(rng);
      x[3] = map.Gamma(x) + ConvexBandMap::kBand * 0.9 * u(rng);
    }
    auto hull_row = [&](std::vector<LinearRow::Term> terms, double margin, int kind,
                        const std::string& label) {
      double lo = kInf, hi = -kInf;
      for (const auto& x : points) {
        double act = 0;
        for (const auto& t : terms) act += t.coef * x[t.var];
        lo = std::min(lo, act);
        hi = std::max(hi, act);
      }
      AddRow(&net, std::move(terms), kind == 1 ? -kInf : lo - margin,
             kind == 2 ? kInf : hi + margin, label);
    };
    for (int a = 0; a < 3; ++a)
      hull_row({{a, 1}, {4, 0.3 * u(rng)}}, 0.05, 0, "tcp" + std::to_string(a));
    for (int r = 0; r < 6 + trial % 5; ++r) {
      std::vector<LinearRow::Term> terms;
      for (int j = 0; j < n; ++j) {
        if (u(rng) < -0.5) terms.push_back({j, u(rng)});
      }
      if (!terms.empty())
        hull_row(std::move(terms), 0.01, static_cast<int>(rng() % 3), "row" + std::to_string(r));
    }
    net.kinematic.push_back({.arm = Arm::kLeft, .pair = "band", .vars = {0, 1, 2, 3}, .action = 1});
    for (int mask = 0; mask < 128; mask += 1 + static_cast<int>(rng() % 9)) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " mask " + std::to_string(mask));
      FilterOptions o;
      o.propagate = (mask & 1) != 0;
      o.eliminate_fixed = (mask & 2) != 0;
      o.substitute_equalities = (mask & 4) != 0;
      o.split_components = (mask & 8) != 0;
      o.warm_start = (mask & 16) != 0;
      o.skip_certified = (mask & 32) != 0;
      o.stop_when_kinematics_unchanged = (mask & 64) != 0;
      Domain d = InitialDomain(net);
      const FilterSummary s = FilterDomain(net, map, o, &d);
      ASSERT_TRUE(s.consistent()) << s.message;
      for (const auto& x : points) {
        for (int i = 0; i < n; ++i) {
          EXPECT_LE(d.lo[i], x[i]) << net.variables[i].name;
          EXPECT_GE(d.hi[i], x[i]) << net.variables[i].name;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace ctamp
