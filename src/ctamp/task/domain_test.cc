#include "ctamp/task/domain.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/scene/scene.h"
#include "ctamp/task/goal.h"

namespace ctamp::task {
namespace {

using O = Orientation;
using G = GraspType;

TEST(DomainTest, GraspRulesFollowTheHandSide) {
  // Upright: from above or from the side; upside down: from below (now above) or the side.
  EXPECT_TRUE(GraspAllowed(G::kTop, O::kOz1));
  EXPECT_FALSE(GraspAllowed(G::kTop, O::kOz2));
  EXPECT_TRUE(GraspAllowed(G::kBottom, O::kOz2));
  EXPECT_FALSE(GraspAllowed(G::kBottom, O::kOz1));
  for (O o : kAllOrientations) EXPECT_TRUE(GraspAllowed(G::kSide, o)) << ToString(o);
  // Lying objects: top and bottom approach horizontally.
  for (O o : {O::kOx1, O::kOx2, O::kOy1, O::kOy2}) {
    EXPECT_TRUE(GraspAllowed(G::kTop, o)) << ToString(o);
    EXPECT_TRUE(GraspAllowed(G::kBottom, o)) << ToString(o);
  }
}

TEST(DomainTest, HandOversNeedHandsOnOppositeSides) {
  EXPECT_TRUE(GraspsOpposite(G::kTop, G::kBottom));
  EXPECT_TRUE(GraspsOpposite(G::kBottom, G::kTop));
  EXPECT_TRUE(GraspsOpposite(G::kSide, G::kSide));
  EXPECT_FALSE(GraspsOpposite(G::kTop, G::kTop));
  EXPECT_FALSE(GraspsOpposite(G::kBottom, G::kBottom));
  EXPECT_FALSE(GraspsOpposite(G::kTop, G::kSide));
  EXPECT_FALSE(GraspsOpposite(G::kSide, G::kBottom));
}

TEST(DomainTest, SequenceLinesUseTheLanguageSpelling) {
  const Scene scene = LoadScene(DataDir() / "scenes" / "regrasp.yaml");
  EXPECT_EQ(SequenceLine("pick", {"left_hand", "top", "oz1", "cup1", "table"}, scene),
            "pick left_hand top Oz1 cup1");
  EXPECT_EQ(SequenceLine("place", {"right_hand", "bottom", "tray", "oz2", "cup1"}, scene),
            "place right_hand bottom tray Oz2 cup1");
  EXPECT_EQ(SequenceLine("pick_regrasp",
                         {"right_hand", "bottom", "oy1", "cup1", "left_hand", "top"}, scene),
            "pick_regrasp right_hand bottom Oy1 cup1");
  EXPECT_EQ(SequenceLine("cook", {"cup1"}, scene), std::nullopt);
  EXPECT_TRUE(IsGeometricAction("move_away"));
  EXPECT_FALSE(IsGeometricAction("cook"));
}

TEST(DomainTest, GroundedRegraspProblemHoldsFig3AndNotTheImpossiblePlace) {
  const Scene scene = LoadScene(DataDir() / "scenes" / "regrasp.yaml");
  const Goal goal =
      ParseGoal("goal:\n  - {object: cup1, on: tray, orientation: Oz2}\n", "g.yaml", scene);
  const pddl::GroundTask task = pddl::Ground(MakeDomain(), MakeProblem(scene, goal));
  std::set<std::string> actions;
  for (const pddl::GroundAction& a : task.actions) actions.insert(pddl::PlanText(a));
  // Fig. 3, with pick's support and pick_regrasp's giving hand as trailing arguments.
  EXPECT_TRUE(actions.contains("(pick left_hand top oz1 cup1 table)"));
  EXPECT_TRUE(actions.contains("(place_regrasp left_hand top oy1 cup1)"));
  EXPECT_TRUE(actions.contains("(pick_regrasp right_hand bottom oy1 cup1 left_hand top)"));
  EXPECT_TRUE(actions.contains("(place right_hand bottom tray oz2 cup1)"));
  // A top grasp cannot put the cup down upside down; a top grasp cannot take over a top grasp.
  EXPECT_FALSE(actions.contains("(place right_hand top tray oz2 cup1)"));
  EXPECT_FALSE(actions.contains("(pick_regrasp right_hand top oy1 cup1 left_hand top)"));
  EXPECT_FALSE(actions.contains("(pick left_hand bottom oz1 cup1 table)"));
}

TEST(DomainTest, DomainTextRoundTrips) {
  const pddl::Domain again = pddl::ParseDomain(pddl::WriteDomain(MakeDomain()), "again.pddl");
  EXPECT_EQ(again.actions.size(), MakeDomain().actions.size());
  EXPECT_EQ(again.predicates.size(), MakeDomain().predicates.size());
}

TEST(DomainTest, RefusesNamesThePlannerCannotHold) {
  std::string yaml =
      "locations: {table: {position: [0.8, 0.0, 0.8], size: [0.6, 1.5]}}\n"
      "objects:\n"
      "  NAME: {kind: cup, radius: 0.04, height: 0.09, grasps: {top: {delta: 0.08, epsilon: "
      "0.01}}, location: table, orientation: Oz1, pose: {x: 0.6, y: 0.0, yaw_deg: 0}}\n";
  const auto with = [&](const std::string& name) {
    std::string y = yaml;
    y.replace(y.find("NAME"), 4, name);
    return ParseScene(y, "names.yaml");
  };
  const Goal none;
  EXPECT_NO_THROW(MakeProblem(with("Cup_1"), none));
  EXPECT_THROW(MakeProblem(with("top"), none), InputError);       // a domain constant
  EXPECT_THROW(MakeProblem(with("Table"), none), InputError);     // the location, up to case
  EXPECT_THROW(MakeProblem(with("\"1cup\""), none), InputError);  // not a PDDL name
}

TEST(DomainTest, PlanStepsBecomeASequenceWithThePlanLines) {
  const Scene scene = LoadScene(DataDir() / "scenes" / "regrasp.yaml");
  const std::vector<pddl::PlanStep> steps = {
      {.name = "pick", .args = {"left_hand", "top", "oz1", "cup1"}, .line = 1},
      {.name = "cook", .args = {"cup1"}, .line = 2},
      {.name = "place", .args = {"left_hand", "top", "table", "oz1", "cup1"}, .line = 3}};
  const Sequence s = SequenceFromPlan(steps, scene, "plan.txt");
  ASSERT_EQ(s.actions.size(), 2u);
  EXPECT_EQ(s.actions[1].line, 3);
  const std::vector<pddl::PlanStep> bad = {
      {.name = "pick", .args = {"left_hand", "top", "oz1", "cup1"}, .line = 1},
      {.name = "pick", .args = {"left_hand", "side", "oz1", "cup1"}, .line = 4}};
  try {
    (void)SequenceFromPlan(bad, scene, "plan.txt");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.file(), "plan.txt");
  }
}

}  // namespace
}  // namespace ctamp::task
