#include "ctamp/search/search.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <set>
#include <thread>

#include "ctamp/constraints/build_network.h"
#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/motion/fake_path_planner.h"
#include "ctamp/scene/grasp.h"
#include "ctamp/search/instances.h"
#include "ctamp/search/test_scenes.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

// IK whose answer is a rule on the TCP pose; the configuration encodes the TCP position so
// that tests can tell instances apart.
class FakeIk final : public IkSolver {
 public:
  using Rule = std::function<bool(const Eigen::Isometry3d&)>;
  explicit FakeIk(Rule rule = [](const Eigen::Isometry3d&) { return true; })
      : rule_(std::move(rule)) {}
  bool HasSolution(const Eigen::Isometry3d& X_WT) const override { return rule_(X_WT); }
  std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                          const JointVector&) const override {
    if (!rule_(X_WT)) return std::nullopt;
    JointVector q = JointVector::Zero();
    q.head<3>() = X_WT.translation();
    q[3] = Eigen::AngleAxisd(X_WT.linear()).angle();
    return q;
  }
  // Two more solutions of every pose: the closest with joint 7 turned by 1 and by 2 rad.
  std::vector<JointVector> AlternativeSolutions(const Eigen::Isometry3d&, const JointVector&,
                                                const JointVector& closest,
                                                int count) const override {
    std::vector<JointVector> out;
    for (int k = 1; k <= std::min(count, 2); ++k) {
      out.push_back(closest);
      out.back()[6] += k;
    }
    return out;
  }
  bool IsAnalytic() const override { return true; }

 private:
  Rule rule_;
};

class FakeCollision final : public CollisionChecker {
 public:
  using Rule = std::function<bool(const WorldState&)>;
  using MoversRule = std::function<CollisionMovers(const WorldState&)>;
  using ObjectRule = std::function<ObjectCollision(const WorldState&, int)>;
  explicit FakeCollision(
      Rule rule = [](const WorldState&) { return false; }, MoversRule movers = {},
      ObjectRule object = {})
      : rule_(std::move(rule)), movers_(std::move(movers)), object_(std::move(object)) {}
  bool InCollision(const WorldState& state) const override { return rule_(state); }
  CollisionMovers CollidingMovers(const WorldState& state) const override {
    return movers_ ? movers_(state) : CollisionMovers{};
  }
  ObjectCollision ObjectCollides(const WorldState& state, int object) const override {
    return object_ ? object_(state, object) : ObjectCollision{};
  }

 private:
  Rule rule_;
  MoversRule movers_;
  ObjectRule object_;
};

// Accepts every TCP box with constant bounds, or rejects boxes by a rule.
class FakeBounds final : public KinematicBounds {
 public:
  using Rule = std::function<bool(Arm, const Box3&)>;
  explicit FakeBounds(Rule feasible = [](Arm, const Box3&) { return true; })
      : feasible_(std::move(feasible)) {}
  LinearBounds Linearize(Arm arm, std::string_view, const Box3& box) const override {
    LinearBounds b;
    b.feasible = feasible_(arm, box);
    b.m_lo = -4 * kPi;
    b.m_hi = 4 * kPi;
    return b;
  }

 private:
  Rule feasible_;
};

// Every TCP box feasible, the right TCP's yaw only within [lo, hi] (the left's anything).
class RightYawWindow final : public KinematicBounds {
 public:
  RightYawWindow(double lo, double hi) : lo_(lo), hi_(hi) {}
  LinearBounds Linearize(Arm arm, std::string_view, const Box3&) const override {
    LinearBounds b;
    b.feasible = true;
    b.m_lo = arm == Arm::kRight ? lo_ : -4 * kPi;
    b.m_hi = arm == Arm::kRight ? hi_ : 4 * kPi;
    return b;
  }

 private:
  double lo_;
  double hi_;
};

struct Fixture {
  Scene scene = testing_scenes::TwoCupScene();
  Sequence sequence;
  FakeIk ik;
  FakeCollision collision;
  FakePathPlanner planner;
  SearchProblem problem;

  Fixture(const std::string& text, FakeIk::Rule ik_rule = {},
          FakeCollision::Rule collision_rule = {},
          FakePathPlanner::Rule path_rule = FakePathPlanner::SolveAll())
      : ik(ik_rule ? ik_rule : [](const Eigen::Isometry3d&) { return true; }),
        collision(collision_rule ? collision_rule : [](const WorldState&) { return false; }),
        planner(std::move(path_rule)) {
    sequence = ParseSequence(text, "test.txt", scene);
    problem.scene = &scene;
    problem.sequence = &sequence;
    problem.ik = {&ik, &ik};
    problem.collision = &collision;
    problem.planner = &planner;
    for (Arm arm : kBothArms) {
      problem.lower[Index(arm)] = JointVector::Constant(-kPi);
      problem.upper[Index(arm)] = JointVector::Constant(kPi);
    }
  }
};

// The paper's greedy IK choice, as the tests below the collision-aware ones assume.
SearchOptions DfsOptions(int picks, int places) {
  return SearchOptions{.algorithm = Algorithm::kDfs,
                       .pick_samples = picks,
                       .place_samples = places,
                       .ik_alternatives = 0};
}

// DFS and a filtering search (`saf`, default the paper's Algorithm 2) on the fixture's problem
// with the same options; the latter with the sequence's network and `bounds`.
struct BothResults {
  SearchResult dfs;
  SearchResult saf;
};
BothResults SearchBoth(Fixture* f, const KinematicBounds& bounds, SearchOptions options,
                       Algorithm saf = Algorithm::kSafPaper) {
  const ConstraintNetwork network = BuildNetwork(f->scene, f->sequence);
  f->problem.network = &network;
  f->problem.bounds = &bounds;
  BothResults both;
  both.dfs = Search(f->problem, options);
  options.algorithm = saf;
  both.saf = Search(f->problem, options);
  f->problem.network = nullptr;
  f->problem.bounds = nullptr;
  return both;
}

constexpr const char* kPickPlace =
    "pick left_hand top Oz1 cup1\n"
    "place left_hand top table Oz1 cup1\n";

TEST(SearchTest, SolvesWithoutBacktrackingWhenEverythingSucceeds) {
  Fixture f(kPickPlace);
  const SearchResult result = Search(f.problem, DfsOptions(3, 4));
  EXPECT_EQ(result.summary.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(result.summary.configs, 2);
  EXPECT_EQ(result.summary.samples, 2);
  EXPECT_EQ(result.summary.backtracks, 0);
  ASSERT_EQ(result.steps.size(), 2u);
  EXPECT_EQ(f.planner.calls(), 2u);
}

TEST(SearchTest, ReportsTheCpuTimeOfItsThreadWithoutTheTimeItWaits) {
  // Each path request waits 20 ms without using the CPU, as a thread does that waits for a
  // core on a loaded machine: wall time counts it, CPU time does not.
  constexpr double kWaitS = 0.02;
  Fixture f(kPickPlace, {}, {}, [=](const PathRequest&) {
    std::this_thread::sleep_for(std::chrono::duration<double>(kWaitS));
    return PathStatus::kSolved;
  });
  for (const Algorithm a : {Algorithm::kDfs, Algorithm::kSaf}) {
    SearchOptions options = DfsOptions(3, 4);
    options.algorithm = a;
    const ConstraintNetwork network = BuildNetwork(f.scene, f.sequence);
    const FakeBounds bounds;
    f.problem.network = &network;
    f.problem.bounds = &bounds;
    const SearchResult result = Search(f.problem, options);
    ASSERT_EQ(result.summary.outcome, SearchOutcome::kSolved) << ToString(a);
    ASSERT_EQ(result.summary.configs, 2);
    EXPECT_GT(result.summary.cpu_time_s, 0) << ToString(a);
    EXPECT_LE(result.summary.cpu_time_s, result.summary.time_s - 2 * kWaitS * 0.9) << ToString(a);
  }
}

TEST(SearchTest, TheGraspIsRigidFromPickToPlace) {
  Fixture f(kPickPlace);
  const SearchResult result = Search(f.problem, DfsOptions(3, 4));
  ASSERT_EQ(result.steps.size(), 2u);
  const Eigen::Isometry3d X_OT_pick = f.scene.objects[0].X_WO.inverse() * result.steps[0].X_WT;
  const Eigen::Isometry3d& X_WO_placed = result.steps[1].after.X_WO[0];
  const Eigen::Isometry3d X_OT_place = X_WO_placed.inverse() * result.steps[1].X_WT;
  EXPECT_TRUE(X_OT_pick.isApprox(X_OT_place, 1e-12));
  // The first grasp angle of the Van der Corput order is 0: the top grasp straight above.
  EXPECT_TRUE(X_OT_pick.isApprox(GraspTransform(f.scene.objects[0], GraspType::kTop, 0.0), 1e-12));
  // The cup stands on the table: its origin at the surface height.
  EXPECT_NEAR(X_WO_placed.translation().z(), 0.8, 1e-12);
  EXPECT_EQ(result.steps[1].after.held[Index(Arm::kLeft)], -1);
}

TEST(SearchTest, CountsIkRejectionsAndTriesTheNextGraspAngle) {
  int calls = 0;
  Fixture f(kPickPlace, [&calls](const Eigen::Isometry3d&) { return ++calls > 2; });
  const SearchResult result = Search(f.problem, DfsOptions(5, 4));
  EXPECT_EQ(result.summary.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(result.summary.rejected_ik, 2);
  EXPECT_EQ(result.summary.samples, 4);
  EXPECT_EQ(result.steps[0].instance, 2);
}

TEST(SearchTest, TriesOtherIkSolutionsBeforeRejectingACollidingSample) {
  // Every closest solution collides (joint 7 at 0); the first alternative (joint 7 at 1) does
  // too on the place (the cup moved off x = 0.6), the second (at 2) is free everywhere.
  Fixture f(kPickPlace, {}, [](const WorldState& w) {
    const double q7 = w.q[Index(Arm::kLeft)][6];
    return q7 == 0.0 || (q7 == 1.0 && w.X_WO[0].translation().x() != 0.6);
  });
  const SearchResult greedy = Search(f.problem, DfsOptions(3, 4));
  EXPECT_EQ(greedy.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(greedy.summary.rejected_collision, 3);

  SearchOptions options = DfsOptions(3, 4);
  options.ik_alternatives = 1;
  const SearchResult one = Search(f.problem, options);
  EXPECT_EQ(one.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(one.summary.rejected_collision, 3 * 4);  // each pick works, no place does

  options.ik_alternatives = 2;
  const SearchResult two = Search(f.problem, options);
  ASSERT_EQ(two.summary.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(two.summary.rejected_collision, 0);
  EXPECT_EQ(two.summary.configs, 2);
  EXPECT_EQ(two.steps[0].q[6], 1.0);  // the nearest free alternative
  EXPECT_EQ(two.steps[1].q[6], 2.0);
  // Each sample: the closest, then its alternatives in order.
  EXPECT_EQ(two.summary.collision_checks, 2 + 3);
}

TEST(SearchTest, TheCollisionAwareIkChoiceIsTheDefault) {
  // As above: only the second alternative is free on the place.
  Fixture f(kPickPlace, {}, [](const WorldState& w) {
    const double q7 = w.q[Index(Arm::kLeft)][6];
    return q7 == 0.0 || (q7 == 1.0 && w.X_WO[0].translation().x() != 0.6);
  });
  const SearchResult result =
      Search(f.problem,
             SearchOptions{.algorithm = Algorithm::kDfs, .pick_samples = 3, .place_samples = 4});
  ASSERT_EQ(result.summary.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(result.steps[1].q[6], 2.0);
}

// When the checker says no link of the arm collides (only the hand, what it holds or other
// objects), no other arm angle can help: the alternatives are not tried.
TEST(SearchTest, SkipsTheIkAlternativesWhenNoLinkOfTheArmCollides) {
  // Every place collides (the cup put down meets something).
  const auto places_collide = [](const WorldState& w) { return w.released[0] == 0; };
  Fixture f(kPickPlace, {}, places_collide);
  SearchOptions options = DfsOptions(3, 4);
  options.ik_alternatives = 2;
  const SearchResult unnamed = Search(f.problem, options);
  const FakeCollision naming(places_collide, [](const WorldState&) {
    return CollisionMovers{
        .known = true, .arms = {true, false}, .arm_links = {false, false}, .objects = {0}};
  });
  f.problem.collision = &naming;
  const SearchResult named = Search(f.problem, options);
  for (const SearchResult* r : {&unnamed, &named}) {
    EXPECT_EQ(r->summary.outcome, SearchOutcome::kRejected);
    EXPECT_EQ(r->summary.rejected_collision, 3 * 4);
  }
  EXPECT_EQ(unnamed.summary.collision_checks, 3 + 3 * 4 * 3);  // each place: 1 + 2 alternatives
  EXPECT_EQ(named.summary.collision_checks, 3 + 3 * 4);
}

TEST(SearchTest, ParsesTheThreeAlgorithms) {
  for (const Algorithm a : {Algorithm::kDfs, Algorithm::kSafPaper, Algorithm::kSaf}) {
    EXPECT_EQ(ParseAlgorithm(ToString(a)), a);
  }
  EXPECT_EQ(ToString(Algorithm::kSafPaper), "saf-paper");
  EXPECT_FALSE(ParseAlgorithm("SAF").has_value());
  EXPECT_FALSE(UsesNetwork(Algorithm::kDfs));
  EXPECT_TRUE(UsesNetwork(Algorithm::kSafPaper));
}

TEST(SearchTest, TheInstanceSeedReordersTheInstancesOfEveryAction) {
  // Only places with y > 0.2 are reachable: the unshifted order finds one at instance 2.
  Fixture f(kPickPlace, [](const Eigen::Isometry3d& X) {
    return X.translation().y() > 0.2 || X.translation().x() == 0.6;
  });
  const SearchResult plain = Search(f.problem, DfsOptions(3, 50));
  ASSERT_EQ(plain.summary.outcome, SearchOutcome::kSolved);
  SearchOptions options = DfsOptions(3, 50);
  std::set<int> first_places, grasps;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    options.instance_seed = seed;
    const SearchResult a = Search(f.problem, options);
    const SearchResult b = Search(f.problem, options);
    ASSERT_EQ(a.summary.outcome, SearchOutcome::kSolved);
    ASSERT_EQ(a.steps[1].sampled, b.steps[1].sampled);  // deterministic
    grasps.insert(static_cast<int>(std::lround(1000 * a.steps[0].sampled[0])));
    first_places.insert(a.summary.samples);
  }
  // The seeds change the grasp angle tried first and how many places come before a good one.
  EXPECT_GE(grasps.size(), 6u);
  EXPECT_GE(first_places.size(), 3u);
}

TEST(SearchTest, ExhaustsTheSearchSpaceChronologically) {
  // Every place configuration collides: DFS tries each place instance under each grasp.
  Fixture f(kPickPlace, {}, [](const WorldState& w) {
    return w.held[0] == -1 && w.released[0] == 0 && w.X_WO[0].translation().x() != 0.6;
  });
  const SearchResult result = Search(f.problem, DfsOptions(3, 4));
  EXPECT_EQ(result.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(result.summary.samples, 3 + 3 * 4);
  EXPECT_EQ(result.summary.rejected_collision, 12);
  EXPECT_EQ(result.summary.configs, 3);
  EXPECT_EQ(result.summary.backtracks, 3);
  EXPECT_TRUE(result.steps.empty());
}

TEST(SearchTest, StopsAtTheConfigurationCutoff) {
  // Paths towards every place fail: each pick is explored, then each place is explored.
  Fixture f(kPickPlace, {}, {}, [](const PathRequest& r) {
    return r.world.held[0] == 0 ? PathStatus::kTimeout : PathStatus::kSolved;
  });
  SearchOptions options = DfsOptions(3, 4);
  options.max_configs = 7;
  const SearchResult result = Search(f.problem, options);
  EXPECT_EQ(result.summary.outcome, SearchOutcome::kCutoff);
  EXPECT_EQ(result.summary.configs, 7);
  // pick 1, its 4 places (failed), pick 2, its first place (failed): 7 configurations.
  EXPECT_EQ(result.summary.rejected_path, 5);
}

TEST(SearchTest, StopsWhenTheInterruptFlagIsSetAndPassesItToThePlanner) {
  // Every path towards a place fails; the flag is set (as by Ctrl-C) during the third path.
  std::atomic<bool> interrupt{false};
  int calls = 0;
  bool planner_saw_flag = true;
  Fixture f(kPickPlace, {}, {}, [&](const PathRequest& r) {
    planner_saw_flag = planner_saw_flag && r.interrupt == &interrupt;
    if (++calls == 3) interrupt = true;
    return r.world.held[0] == 0 ? PathStatus::kTimeout : PathStatus::kSolved;
  });
  SearchOptions options = DfsOptions(3, 4);
  options.interrupt = &interrupt;
  const SearchResult result = Search(f.problem, options);
  EXPECT_EQ(result.summary.outcome, SearchOutcome::kInterrupted);
  EXPECT_EQ(ToString(result.summary.outcome), "interrupted");
  EXPECT_EQ(result.summary.configs, 3);
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(planner_saw_flag);
  EXPECT_TRUE(result.steps.empty());
}

TEST(SearchTest, StacksOntoTheObjectBelowWithItsOrientation) {
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "stack left_hand top cup1 Oz1 cup2\n");
  const SearchResult result = Search(f.problem, DfsOptions(3, 4));
  ASSERT_EQ(result.summary.outcome, SearchOutcome::kSolved);
  const WorldState& after = result.steps[1].after;
  EXPECT_TRUE(after.X_WO[1].translation().isApprox(
      f.scene.objects[0].X_WO.translation() + Eigen::Vector3d(0, 0, 0.03), 1e-12));
  EXPECT_TRUE(after.X_WO[1].linear().isApprox(f.scene.objects[0].X_WO.linear(), 1e-12));
  EXPECT_EQ(result.summary.samples, 2);  // equal orientations: one stack instance
}

TEST(SearchTest, IsDeterministic) {
  Fixture f(kPickPlace, [](const Eigen::Isometry3d& X) { return X.translation().y() < 0.25; });
  const SearchResult a = Search(f.problem, DfsOptions(4, 20));
  const SearchResult b = Search(f.problem, DfsOptions(4, 20));
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].instance, b.steps[i].instance);
    EXPECT_EQ(a.steps[i].q, b.steps[i].q);
  }
  EXPECT_EQ(a.summary.samples, b.summary.samples);
}

TEST(SearchTest, SafRejectsAnUnreachableSequenceWithoutSearch) {
  Fixture f(kPickPlace);
  const ConstraintNetwork network = BuildNetwork(f.scene, f.sequence);
  const FakeBounds unreachable([](Arm, const Box3& box) { return box.hi.y() < 0.1; });
  f.problem.network = &network;
  f.problem.bounds = &unreachable;
  SearchOptions options = DfsOptions(3, 4);
  options.algorithm = Algorithm::kSaf;
  const SearchResult result = Search(f.problem, options);
  EXPECT_EQ(result.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(result.summary.configs, 0);
  EXPECT_EQ(result.summary.samples, 0);
  EXPECT_EQ(f.planner.calls(), 0u);
}

TEST(SearchTest, SafAndDfsReturnTheSameSolutionWhenTheFilterPrunesNothing) {
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "stack left_hand top cup1 Oz1 cup2\n"
      "move_away left_hand\n");
  const auto [dfs, saf] = SearchBoth(&f, FakeBounds(), DfsOptions(3, 4));
  ASSERT_EQ(dfs.summary.outcome, SearchOutcome::kSolved);
  ASSERT_EQ(saf.summary.outcome, SearchOutcome::kSolved) << saf.summary.BriefReport();
  ASSERT_EQ(dfs.steps.size(), saf.steps.size());
  for (std::size_t i = 0; i < dfs.steps.size(); ++i) EXPECT_EQ(dfs.steps[i].q, saf.steps[i].q);
  EXPECT_EQ(saf.summary.rejected_domain, 0);
  EXPECT_EQ(saf.summary.rejected_filter, 0);
  EXPECT_GT(saf.summary.filter_calls, 0);
}

TEST(SearchTest, DfsAndSafBothMeetAFinalGoal) {
  Fixture f(std::string(kPickPlace) + "final cup1 1.0\n");
  const auto [dfs, saf] = SearchBoth(&f, FakeBounds(), DfsOptions(3, 4));
  for (const SearchResult* r : {&dfs, &saf}) {
    ASSERT_EQ(r->summary.outcome, SearchOutcome::kSolved) << r->summary.BriefReport();
    ASSERT_EQ(r->steps.size(), 2u);
    EXPECT_TRUE(r->steps[1].after.X_WO[0].linear().isApprox(
        Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  }
  EXPECT_EQ(dfs.steps[1].q, saf.steps[1].q);
  EXPECT_EQ(saf.summary.rejected_domain, 0);
}

TEST(SearchTest, RejectsAFinalGoalOfAnObjectThatNeverMovesWithoutSearch) {
  Fixture f(std::string(kPickPlace) + "final cup2 0.5\n");
  const SearchResult result = Search(f.problem, DfsOptions(3, 4));
  EXPECT_EQ(result.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(result.summary.samples, 0);
  EXPECT_NE(result.summary.message.find("cup2"), std::string::npos) << result.summary.message;
}

TEST(SearchTest, SafPrunesAPlacementThatMakesTheRestInfeasible) {
  // The right arm cannot reach y < 0.1, so cup2 must be placed at y >= 0.1 for the second
  // pick (the first placement samples lie at y < 0.1). DFS learns it from IK failures after each
  // placement; SAF's filter knows it.
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "place left_hand top table Oz1 cup2\n"
      "move_away left_hand\n"
      "pick right_hand top Oz1 cup2\n");
  const FakeIk right_ik([](const Eigen::Isometry3d& X) { return X.translation().y() >= 0.1; });
  f.problem.ik[Index(Arm::kRight)] = &right_ik;
  const FakeBounds right_reach(
      [](Arm arm, const Box3& box) { return arm == Arm::kLeft || box.hi.y() >= 0.1; });
  const auto [dfs, saf] = SearchBoth(&f, right_reach, DfsOptions(3, 40));
  ASSERT_EQ(dfs.summary.outcome, SearchOutcome::kSolved);
  ASSERT_EQ(saf.summary.outcome, SearchOutcome::kSolved) << saf.summary.BriefReport();
  EXPECT_GT(saf.summary.rejected_domain + saf.summary.rejected_filter, 0);
  EXPECT_EQ(saf.summary.rejected_ik, 0);
  EXPECT_GT(dfs.summary.rejected_ik, 0);
  EXPECT_LT(saf.summary.configs, dfs.summary.configs);
  EXPECT_GE(saf.steps[1].after.X_WO[1].translation().y(), 0.1 - 0.011);
}

// The memory of Linearize answers: the same search (the same bounds bit for bit), with fewer
// requests reaching the maps.
TEST(SearchTest, TheLinearizeMemoryAnswersRepeatedRequestsWithoutChangingTheSearch) {
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "place left_hand top table Oz1 cup2\n"
      "move_away left_hand\n"
      "pick right_hand top Oz1 cup2\n");
  const FakeIk right_ik([](const Eigen::Isometry3d& X) { return X.translation().y() >= 0.1; });
  f.problem.ik[Index(Arm::kRight)] = &right_ik;
  class CountingBounds final : public KinematicBounds {
   public:
    LinearBounds Linearize(Arm arm, std::string_view pair, const Box3& box) const override {
      ++calls;
      return reach.Linearize(arm, pair, box);
    }
    FakeBounds reach{
        [](Arm arm, const Box3& box) { return arm == Arm::kLeft || box.hi.y() >= 0.1; }};
    mutable int calls = 0;
  } bounds;
  const ConstraintNetwork network = BuildNetwork(f.scene, f.sequence);
  f.problem.network = &network;
  f.problem.bounds = &bounds;
  SearchOptions options = DfsOptions(3, 40);
  options.algorithm = Algorithm::kSaf;
  options.adaptive_filter = false;  // filter every assignment: many requests
  options.linearize_memory = false;
  const SearchResult fresh = Search(f.problem, options);
  const int fresh_calls = bounds.calls;
  bounds.calls = 0;
  options.linearize_memory = true;
  const SearchResult remembered = Search(f.problem, options);
  ASSERT_EQ(fresh.summary.outcome, SearchOutcome::kSolved) << fresh.summary.BriefReport();
  ASSERT_EQ(remembered.summary.outcome, SearchOutcome::kSolved);
  EXPECT_GT(fresh.summary.filter_calls, 1);
  EXPECT_EQ(remembered.summary.filter_calls, fresh.summary.filter_calls);
  EXPECT_EQ(remembered.summary.lp_solves, fresh.summary.lp_solves);
  EXPECT_EQ(remembered.summary.configs, fresh.summary.configs);
  ASSERT_EQ(remembered.steps.size(), fresh.steps.size());
  for (std::size_t i = 0; i < fresh.steps.size(); ++i) {
    EXPECT_EQ(remembered.steps[i].instance, fresh.steps[i].instance);
    EXPECT_EQ(remembered.steps[i].q, fresh.steps[i].q);
  }
  EXPECT_LT(bounds.calls, fresh_calls);
}

// The look-ahead prunes an instance when no instance of the next action lies inside the
// filtered domains: here the right TCP's angle must lie in [0.1, 0.3] (bounds, not IK), which
// only a few placement angles of cup2 allow with the 3 grasp angles of the right pick. Without
// the look-ahead SAF explores move_away after every other placement and then rejects all
// three grasps at line 6; with it, move_away is pruned. Same solution, fewer configurations.
TEST(SearchTest, SafLookAheadPrunesWhenTheNextActionHasNoInstanceInsideTheDomains) {
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "place left_hand top table Oz1 cup2\n"
      "move_away left_hand\n"
      "pick right_hand top Oz1 cup2\n");
  const RightYawWindow bounds(0.1, 0.3);
  const ConstraintNetwork network = BuildNetwork(f.scene, f.sequence);
  f.problem.network = &network;
  f.problem.bounds = &bounds;
  SearchOptions options = DfsOptions(3, 40);
  options.algorithm = Algorithm::kSaf;
  options.adaptive_filter = false;  // the look-ahead reads filtered domains
  options.backjump = false;
  options.lookahead = false;
  const SearchResult plain = Search(f.problem, options);
  options.lookahead = true;
  const SearchResult ahead = Search(f.problem, options);
  ASSERT_EQ(plain.summary.outcome, SearchOutcome::kSolved) << plain.summary.BriefReport();
  ASSERT_EQ(ahead.summary.outcome, SearchOutcome::kSolved) << ahead.summary.BriefReport();
  ASSERT_EQ(plain.steps.size(), ahead.steps.size());
  for (std::size_t i = 0; i < plain.steps.size(); ++i) {
    EXPECT_EQ(plain.steps[i].instance, ahead.steps[i].instance);
  }
  EXPECT_GT(plain.summary.rejected_domain, 0);
  EXPECT_LT(ahead.summary.rejected_domain, plain.summary.rejected_domain);
  EXPECT_GT(ahead.summary.rejected_filter, plain.summary.rejected_filter);
  EXPECT_LT(ahead.summary.configs, plain.summary.configs);
}

// Adaptive filtering: a search that never backtracks filters nothing after the initial
// filtering, and returns the same solution as Algorithm 2, which filters every assignment.
TEST(SearchTest, AdaptiveFilteringSkipsFilteringUntilTheSearchBacktracks) {
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "stack left_hand top cup1 Oz1 cup2\n"
      "move_away left_hand\n");
  const auto [paper, saf] = [&] {
    const auto a = SearchBoth(&f, FakeBounds(), DfsOptions(3, 4), Algorithm::kSafPaper);
    const auto b = SearchBoth(&f, FakeBounds(), DfsOptions(3, 4), Algorithm::kSaf);
    return std::pair{a.saf, b.saf};
  }();
  ASSERT_EQ(paper.summary.outcome, SearchOutcome::kSolved);
  ASSERT_EQ(saf.summary.outcome, SearchOutcome::kSolved);
  EXPECT_GT(paper.summary.filter_calls, 0);
  EXPECT_EQ(paper.summary.filters_skipped, 0);
  EXPECT_EQ(saf.summary.filter_calls, 0);
  EXPECT_EQ(saf.summary.filters_skipped, 2);  // the pick and the stack
  ASSERT_EQ(paper.steps.size(), saf.steps.size());
  for (std::size_t i = 0; i < saf.steps.size(); ++i) EXPECT_EQ(paper.steps[i].q, saf.steps[i].q);
}

// Filtering after the geometric tests: the same search, but only instances that pass IK and
// collision are filtered.
TEST(SearchTest, FilteringAfterTheChecksFiltersOnlyWhatPassesThem) {
  // Only one place in four is reachable.
  Fixture f(kPickPlace, [](const Eigen::Isometry3d& X) {
    return X.translation().x() == 0.6 || X.translation().y() > 0.25;
  });
  const ConstraintNetwork network = BuildNetwork(f.scene, f.sequence);
  const FakeBounds bounds;
  f.problem.network = &network;
  f.problem.bounds = &bounds;
  SearchOptions options = DfsOptions(3, 40);
  options.algorithm = Algorithm::kSaf;
  options.adaptive_filter = false;
  options.filter_after_checks = false;
  const SearchResult before = Search(f.problem, options);
  options.filter_after_checks = true;
  const SearchResult after = Search(f.problem, options);
  ASSERT_EQ(before.summary.outcome, SearchOutcome::kSolved);
  ASSERT_EQ(after.summary.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(before.summary.configs, after.summary.configs);
  EXPECT_EQ(before.steps[1].instance, after.steps[1].instance);
  EXPECT_GT(after.summary.rejected_ik, 0);
  EXPECT_EQ(after.summary.filter_calls, 2);  // the accepted pick and place
  EXPECT_EQ(before.summary.filter_calls, after.summary.filter_calls + after.summary.rejected_ik);
}

// The lazy domain list: each filtering stops at the first domain that stays consistent; the
// same solution with fewer LPs, and an unreachable sequence is still rejected without search.
TEST(SearchTest, TheLazyDomainListFiltersUntilADomainStaysConsistent) {
  // The stack's periodic variable gives three domains.
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "stack left_hand top cup1 Oz1 cup2\n"
      "move_away left_hand\n");
  // Counts the linearisations: the work of filtering a domain.
  class CountingBounds final : public KinematicBounds {
   public:
    LinearBounds Linearize(Arm arm, std::string_view pair, const Box3& box) const override {
      ++calls;
      return inner.Linearize(arm, pair, box);
    }
    FakeBounds inner;
    mutable int calls = 0;
  };
  SearchOptions options = DfsOptions(3, 4);
  options.adaptive_filter = false;
  options.linearize_memory = false;  // the Linearize calls below count the filtering work
  options.lazy_domain_list = false;
  CountingBounds eager_bounds, lazy_bounds;
  const auto eager = SearchBoth(&f, eager_bounds, options, Algorithm::kSaf);
  options.lazy_domain_list = true;
  const auto lazy = SearchBoth(&f, lazy_bounds, options, Algorithm::kSaf);
  ASSERT_EQ(eager.saf.summary.outcome, SearchOutcome::kSolved);
  ASSERT_EQ(lazy.saf.summary.outcome, SearchOutcome::kSolved);
  ASSERT_EQ(eager.saf.summary.domains_created, 3);
  EXPECT_LT(lazy_bounds.calls, eager_bounds.calls);
  ASSERT_EQ(lazy.saf.steps.size(), eager.saf.steps.size());
  for (std::size_t i = 0; i < lazy.saf.steps.size(); ++i) {
    EXPECT_EQ(lazy.saf.steps[i].q, eager.saf.steps[i].q);
  }
  const FakeBounds unreachable([](Arm, const Box3& box) { return box.hi.y() < -0.5; });
  const auto rejected = SearchBoth(&f, unreachable, options, Algorithm::kSaf);
  EXPECT_EQ(rejected.saf.summary.outcome, SearchOutcome::kRejected);
  EXPECT_EQ(rejected.saf.summary.samples, 0);
}

// Backjumping: the right arm can never pick cup1, which nothing moves, so the failure depends
// on no choice: the search rejects at the first failure instead of trying every grasp and
// placement of cup2 as DFS and Algorithm 2 do.
TEST(SearchTest, BackjumpsOverChoicesTheFailureDoesNotDependOn) {
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "place left_hand top table Oz1 cup2\n"
      "move_away left_hand\n"
      "pick right_hand top Oz1 cup1\n");
  const FakeIk right_ik([](const Eigen::Isometry3d&) { return false; });
  f.problem.ik[Index(Arm::kRight)] = &right_ik;
  const auto paper = SearchBoth(&f, FakeBounds(), DfsOptions(3, 4), Algorithm::kSafPaper);
  SearchOptions options = DfsOptions(3, 4);
  options.backjump = false;
  const auto chronological = SearchBoth(&f, FakeBounds(), options, Algorithm::kSaf);
  const auto jumping = SearchBoth(&f, FakeBounds(), DfsOptions(3, 4), Algorithm::kSaf);
  for (const SearchResult* r : {&paper.dfs, &paper.saf, &chronological.saf, &jumping.saf}) {
    EXPECT_EQ(r->summary.outcome, SearchOutcome::kRejected);
  }
  EXPECT_EQ(paper.dfs.summary.configs, 3 + 3 * 4 + 3 * 4);
  EXPECT_EQ(paper.saf.summary.configs, paper.dfs.summary.configs);
  EXPECT_EQ(chronological.saf.summary.configs, paper.dfs.summary.configs);
  EXPECT_EQ(chronological.saf.summary.backjumped_actions, 0);
  EXPECT_EQ(jumping.saf.summary.configs, 3);  // one pick, one place, one move_away
  EXPECT_EQ(jumping.saf.summary.backjumped_actions, 3);
}

TEST(SearchTest, APlacedObjectInAFixedBodyBlamesOnlyWhatPlacedTheBodies) {
  // cup1 never moves and a board above it leaves no room for cup2 on it: every stack fails
  // whatever cup2's earlier pick, place and grasp were.
  Fixture f(
      "pick left_hand top Oz1 cup2\n"
      "place left_hand top table Oz1 cup2\n"
      "pick left_hand top Oz1 cup2\n"
      "stack left_hand top cup1 Oz1 cup2\n");
  const auto above_board = [](const WorldState& w, int o) {
    return w.held[0] != o && w.held[1] != o &&
           w.X_WO[static_cast<std::size_t>(o)].translation().z() > 0.81;
  };
  const FakeCollision board(
      [above_board](const WorldState& w) { return above_board(w, 1); },
      [](const WorldState&) {
        return CollisionMovers{.known = true, .arms = {false, false}, .objects = {1}};
      },
      [above_board](const WorldState& w, int o) {
        return ObjectCollision{.known = true, .collides = above_board(w, o), .other = -1};
      });
  f.problem.collision = &board;
  SearchOptions options = DfsOptions(3, 4);
  options.backjump = false;
  const auto chronological = SearchBoth(&f, FakeBounds(), options, Algorithm::kSaf);
  const auto jumping = SearchBoth(&f, FakeBounds(), DfsOptions(3, 4), Algorithm::kSaf);
  for (const SearchResult* r : {&chronological.dfs, &chronological.saf, &jumping.saf}) {
    EXPECT_EQ(r->summary.outcome, SearchOutcome::kRejected);
  }
  EXPECT_EQ(chronological.dfs.summary.configs, 3 + 3 * 4 + 3 * 4 * 3);
  EXPECT_EQ(chronological.saf.summary.configs, chronological.dfs.summary.configs);
  // The first stack tried fails on the board alone: back to the start, and done.
  EXPECT_EQ(jumping.saf.summary.configs, 3);
  EXPECT_EQ(jumping.saf.summary.backjumped_actions, 3);
  EXPECT_EQ(jumping.saf.summary.rejected_collision, 1);
}

TEST(SearchTest, AnInstanceOutsideTheInitialDomainsBlamesNoChoice) {
  // The right arm reaches cup2 (which never moves) only with a TCP yaw in [0.01, 0.05] rad,
  // between two of the sampled grasp angles: every instance of its pick lies outside the
  // domains of the initial filtering, whatever the left arm did before.
  Fixture f(
      "pick left_hand top Oz1 cup1\n"
      "place left_hand top table Oz1 cup1\n"
      "move_away left_hand\n"
      "pick right_hand top Oz1 cup2\n");
  const RightYawWindow narrow(0.01, 0.05);
  const FakeIk right_ik([](const Eigen::Isometry3d&) { return false; });
  f.problem.ik[Index(Arm::kRight)] = &right_ik;
  // Without the look-ahead, which would prune the move_away instead once the search filters.
  SearchOptions options = DfsOptions(3, 4);
  options.lookahead = false;
  const auto jumping = SearchBoth(&f, narrow, options, Algorithm::kSaf);
  options.backjump = false;
  const auto chronological = SearchBoth(&f, narrow, options, Algorithm::kSaf);
  for (const SearchResult* r : {&chronological.dfs, &chronological.saf, &jumping.saf}) {
    EXPECT_EQ(r->summary.outcome, SearchOutcome::kRejected);
  }
  EXPECT_EQ(chronological.saf.summary.configs, chronological.dfs.summary.configs);
  EXPECT_EQ(chronological.saf.summary.rejected_ik, 0);  // the domain check comes first
  EXPECT_EQ(jumping.saf.summary.configs, 3);            // one pick, one place, one move_away
  EXPECT_EQ(jumping.saf.summary.backjumped_actions, 3);
}

// SAF never rejects what DFS solves when the filter's bounds are conservative, explores no more
// configurations, and returns DFS's solution (docs/INTERPRETATIONS.md, history-independent
// randomness): on random reachability regions and random path failures that depend only on the two
// configurations a path connects.
TEST(SearchTest, SafAgreesWithDfsOnRandomInstances) {
  int solved = 0, backjumped = 0, named = 0;
  for (int seed = 0; seed < 40; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> threshold(-0.45, 0.45);
    const double right_min_y = threshold(rng);
    const double left_max_x = 0.55 + 0.2 * std::uniform_real_distribution<double>(0, 1)(rng);
    const std::uint64_t salt = rng();
    // The right arm (its configuration encodes the TCP position) collides with cup2 within
    // this distance, and says so through CollidingMovers.
    const double clearance = 0.25 * std::uniform_real_distribution<double>(0, 1)(rng);
    const auto right_hits_cup2 = [clearance](const WorldState& w) {
      const Eigen::Vector3d p = w.q[Index(Arm::kRight)].head<3>();
      return !p.isZero() && (p - w.X_WO[1].translation()).head<2>().norm() < clearance &&
             w.held[Index(Arm::kRight)] != 1;
    };
    Fixture f(
        "pick left_hand top Oz1 cup2\n"
        "place left_hand top table Oz1 cup2\n"
        "move_away left_hand\n"
        "pick right_hand top Oz1 cup1\n"
        "place right_hand top table Oz1 cup1\n",
        [left_max_x](const Eigen::Isometry3d& X) { return X.translation().x() <= left_max_x; },
        right_hits_cup2,
        [salt](const PathRequest& r) {
          const std::uint64_t h = PathSeed(salt, r.arm, r.q_start, r.q_goal);
          return h % 4 == 0 ? PathStatus::kTimeout : PathStatus::kSolved;
        });
    const FakeCollision naming(right_hits_cup2, [&](const WorldState& w) {
      ++named;
      return CollisionMovers{.known = true, .arms = {false, true}, .objects = {1}};
    });
    f.problem.collision = &naming;
    const FakeIk right_ik(
        [right_min_y](const Eigen::Isometry3d& X) { return X.translation().y() >= right_min_y; });
    f.problem.ik[Index(Arm::kRight)] = &right_ik;
    // Conservative: a box is feasible when it meets the arm's reachable region.
    const FakeBounds bounds([right_min_y, left_max_x](Arm arm, const Box3& box) {
      return arm == Arm::kLeft ? box.lo.x() <= left_max_x : box.hi.y() >= right_min_y;
    });
    for (const Algorithm algorithm : {Algorithm::kSafPaper, Algorithm::kSaf}) {
      const auto [dfs, saf] = SearchBoth(&f, bounds, DfsOptions(4, 12), algorithm);
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << ToString(algorithm));
      EXPECT_EQ(dfs.summary.outcome, saf.summary.outcome);
      EXPECT_LE(saf.summary.configs, dfs.summary.configs);
      if (algorithm == Algorithm::kSaf) backjumped += saf.summary.backjumped_actions;
      if (dfs.summary.outcome == SearchOutcome::kSolved &&
          saf.summary.outcome == SearchOutcome::kSolved) {
        if (algorithm == Algorithm::kSaf) ++solved;
        ASSERT_EQ(dfs.steps.size(), saf.steps.size());
        for (std::size_t i = 0; i < dfs.steps.size(); ++i) {
          EXPECT_EQ(dfs.steps[i].instance, saf.steps[i].instance);
        }
      }
    }
  }
  // The property is exercised on solvable and unsolvable instances, with jumps and named
  // collisions.
  EXPECT_GT(solved, 10);
  EXPECT_LT(solved, 40);
  EXPECT_GT(backjumped, 0);
  EXPECT_GT(named, 0);
}

// Input angles are wrapped into (-π, π] where they enter (the scene's yaws, the --object
// setter, `final` goals), so the turn they are written in changes nothing: for yaws and goals
// anywhere in [-1000, 1000] rad, DFS and SAF give the verdict and the solution they give for
// the same angles wrapped, and SAF never rejects what DFS solves.
TEST(SearchTest, AnInputAngleAndItsWrapGiveTheSameVerdictAndSolution) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> angle(-1000, 1000);
  std::uniform_real_distribution<double> unit(0, 1);
  const auto text = [](double v) {
    char out[32];
    std::snprintf(out, sizeof out, "%.17g", v);
    return std::string(out);
  };
  int solved = 0;
  const int runs = 16;
  for (int run = 0; run < runs; ++run) {
    const double yaw = run == 0 ? 90.0 : angle(rng);
    const double goal = angle(rng);
    // The left arm reaches x <= left_max_x: cup1, at x = 0.6, is out of reach in about a
    // quarter of the runs.
    const double left_max_x = 0.55 + 0.2 * unit(rng);
    SCOPED_TRACE("yaw " + text(yaw) + ", goal " + text(goal));
    const FakeBounds bounds(
        [left_max_x](Arm, const Box3& box) { return box.lo.x() <= left_max_x; });
    const auto search = [&](double y, double g) {
      Fixture f(
          std::string(kPickPlace) + "final cup1 " + text(g) + "\n",
          [left_max_x](const Eigen::Isometry3d& X) { return X.translation().x() <= left_max_x; });
      OverrideObjectPose(&f.scene, "cup1", Eigen::Vector4d(0.6, 0.2, 0.8, y));
      return SearchBoth(&f, bounds, DfsOptions(4, 30));
    };
    const BothResults as_written = search(yaw, goal);
    const BothResults wrapped = search(WrapAngle(yaw), WrapAngle(goal));
    for (const auto& [a, b] :
         {std::pair{&as_written.dfs, &wrapped.dfs}, std::pair{&as_written.saf, &wrapped.saf},
          std::pair{&as_written.saf, &as_written.dfs}}) {
      EXPECT_EQ(a->summary.outcome, b->summary.outcome) << a->summary.BriefReport();
      ASSERT_EQ(a->steps.size(), b->steps.size());
      for (std::size_t i = 0; i < a->steps.size(); ++i) {
        EXPECT_EQ(a->steps[i].instance, b->steps[i].instance);
        EXPECT_EQ(a->steps[i].sampled, b->steps[i].sampled);
        EXPECT_TRUE(a->steps[i].X_WT.isApprox(b->steps[i].X_WT, 1e-12));
        EXPECT_EQ(a->steps[i].q, b->steps[i].q);
      }
    }
    if (wrapped.dfs.summary.outcome == SearchOutcome::kSolved) ++solved;
  }
  EXPECT_GT(solved, 0);  // both verdicts are exercised
  EXPECT_LT(solved, runs);
}

}  // namespace
}  // namespace ctamp
