#include "ctamp/task/plan_problem.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp::task {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// The field of the InputError `f` throws; "none" when it throws none.
template <typename F>
std::string RefusedField(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "none";
}

/// The atoms of the goal's first disjunct, "(on cup1 tray)" and "not (...)".
std::vector<std::string> GoalAtoms(const pddl::GroundTask& task) {
  std::vector<std::string> atoms;
  if (task.goal.empty()) return atoms;
  for (int a : task.goal[0].pos) atoms.push_back(task.atoms[a]);
  for (int a : task.goal[0].neg) atoms.push_back("not " + task.atoms[a]);
  return atoms;
}

const fs::path kPddl = fs::path(CTAMP_TEST_DATA_DIR) / "pddl";

TEST(LoadPlanProblemTest, FindsShippedProblemsBeforeScenes) {
  const PlanProblem p = LoadPlanProblem({.scene = "regrasp_reachable"});
  ASSERT_TRUE(p.scene.has_value());
  EXPECT_EQ(p.scene_file, fs::path(CTAMP_DATA_DIR) / "problems" / "regrasp_reachable.yaml");
  EXPECT_EQ(p.domain.name, "ctamp");
  EXPECT_FALSE(p.task.actions.empty());
  EXPECT_FALSE(p.task.goal.empty());
  EXPECT_EQ(ResolveSceneOrProblem("stacking"),
            fs::path(CTAMP_DATA_DIR) / "scenes" / "stacking.yaml");
}

TEST(LoadPlanProblemTest, InlineTextGivesTheTaskOfTheNamedFiles) {
  const fs::path file = fs::path(CTAMP_DATA_DIR) / "problems" / "regrasp_reachable.yaml";
  const PlanProblem named = LoadPlanProblem({.scene = file.string()});
  const PlanProblem text = LoadPlanProblem({.scene_yaml = ReadText(file)});
  EXPECT_EQ(text.scene_file, "<scene_yaml>");
  EXPECT_EQ(text.task.atoms, named.task.atoms);
  EXPECT_EQ(text.task.init, named.task.init);
  EXPECT_EQ(text.task.actions.size(), named.task.actions.size());

  // A goal given inline replaces the scene's goal section.
  const PlanProblem other =
      LoadPlanProblem({.scene = file.string(), .goal_yaml = "goal:\n  - {held: cup1}\n"});
  EXPECT_NE(GoalAtoms(other.task), GoalAtoms(named.task));
  EXPECT_FALSE(GoalAtoms(named.task).empty());

  const PlanProblem pddl =
      LoadPlanProblem({.domain_text = ReadText(kPddl / "blocksworld_domain.pddl"),
                       .problem_text = ReadText(kPddl / "blocksworld_sussman.pddl")});
  EXPECT_FALSE(pddl.scene.has_value());
  EXPECT_EQ(pddl.task.atoms,
            LoadPlanProblem({.domain = (kPddl / "blocksworld_domain.pddl").string(),
                             .problem = (kPddl / "blocksworld_sussman.pddl").string()})
                .task.atoms);
}

TEST(LoadPlanProblemTest, RefusesInputsThatDoNotGoTogether) {
  const std::string domain = (kPddl / "blocksworld_domain.pddl").string();
  const std::string problem = (kPddl / "blocksworld_sussman.pddl").string();
  EXPECT_EQ(RefusedField([] { LoadPlanProblem({}); }), "scene");
  EXPECT_EQ(RefusedField([] { LoadPlanProblem({.scene = "regrasp_tray", .scene_yaml = "x"}); }),
            "scene");
  EXPECT_EQ(RefusedField([&] { LoadPlanProblem({.domain = domain}); }), "problem");
  EXPECT_EQ(RefusedField([&] { LoadPlanProblem({.problem_text = "(define)"}); }), "domain");
  EXPECT_EQ(RefusedField([&] {
              LoadPlanProblem({.goal = "regrasp_tray", .domain = domain, .problem = problem});
            }),
            "goal");
  EXPECT_EQ(
      RefusedField([&] {
        LoadPlanProblem({.objects = {"cup1=0.6,0.1,0.8,0"}, .domain = domain, .problem = problem});
      }),
      "objects");
}

TEST(LoadPlanProblemTest, NamesTheFileLineAndFieldOfABadGoal) {
  try {
    LoadPlanProblem({.scene = "regrasp", .goal_yaml = "goal:\n  - {object: cup7, on: tray}\n"});
    ADD_FAILURE() << "cup7 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "<goal_yaml>");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "goal[0].object");
  }
  try {
    LoadPlanProblem({.scene = "regrasp"});
    ADD_FAILURE() << "a scene without a goal accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (fs::path(CTAMP_DATA_DIR) / "scenes" / "regrasp.yaml").string());
    EXPECT_EQ(e.field(), "goal");
  }
}

TEST(LoadPlanProblemTest, ShowsEveryFileToTheCheckBeforeReadingIt) {
  std::vector<std::pair<std::string, std::string>> seen;
  const auto record = [&](const fs::path& file, std::string_view field) {
    seen.emplace_back(file.filename().string(), std::string(field));
  };
  LoadPlanProblem({.scene = "regrasp", .goal = "regrasp_tray", .check_file = record});
  LoadPlanProblem({.scene = "regrasp_tray",
                   .domain = (kPddl / "blocksworld_domain.pddl").string(),
                   .problem = (kPddl / "blocksworld_sussman.pddl").string(),
                   .check_file = record});
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"regrasp.yaml", "scene"},
      {"regrasp_tray.yaml", "goal"},
      {"regrasp_tray.yaml", "scene"},
      {"blocksworld_domain.pddl", "domain"},
      {"blocksworld_sussman.pddl", "problem"}};
  EXPECT_EQ(seen, expected);
  // A refusal stops the load.
  EXPECT_EQ(RefusedField([] {
              LoadPlanProblem({.scene = "regrasp_tray",
                               .check_file = [](const fs::path&, std::string_view field) {
                                 throw InputError("refused", 0, std::string(field), "no");
                               }});
            }),
            "scene");
}

TEST(RunPlanProblemTest, PlansAProblemWithoutASceneSymbolically) {
  const PlanProblem p = LoadPlanProblem({.domain = (kPddl / "blocksworld_domain.pddl").string(),
                                         .problem = (kPddl / "blocksworld_sussman.pddl").string()});
  const LoopResult r = RunPlanProblem(p, nullptr, {});
  EXPECT_EQ(r.plan.summary.status, PlanStatus::kSolved);
  EXPECT_EQ(r.plan_text.size(), 6u);
  EXPECT_EQ(r.plan.summary.plans_searched, 0);
  EXPECT_FALSE(r.sequence.has_value());
  LoopOptions short_bound;
  short_bound.plan.max_length = 5;
  EXPECT_EQ(RunPlanProblem(p, nullptr, short_bound).plan.summary.status, PlanStatus::kInfeasible);
  LoopOptions bad;
  bad.plan.max_length = -1;
  EXPECT_THROW(RunPlanProblem(p, nullptr, bad), InputError);
}

}  // namespace
}  // namespace ctamp::task
