#pragma once

// The inputs of `ctamp plan`, resolved the same way for every front end (the command line, the
// service's `plan` method, the Python module's `plan`): a scene or problem YAML (a path, a
// shipped problem or scene name, or inline text), its goal (the scene's `goal:` section, a goal
// file, or inline text), or a PDDL domain and problem (files or inline text) with or without a
// scene; then the run of the loop on them, with or without geometry. docs/cli/plan.md.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/pddl/pddl.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/scene/scene.h"
#include "ctamp/task/loop.h"

namespace ctamp::task {

/// What a plan problem is made of, as a user names it. Each input is a file (a path or a
/// shipped name) or inline text (named `<scene_yaml>`, `<goal_yaml>`, `<domain_text>`,
/// `<problem_text>` in errors), not both. Either a scene (with its goal), or a PDDL domain and
/// problem (optionally with a scene whose geometry checks the ctamp actions).
struct PlanProblemSpec {
  /// A scene or problem YAML path, or a shipped name: data/problems/ first, then data/scenes/.
  std::string scene;
  /// Or the scene's YAML text.
  std::optional<std::string> scene_yaml;
  /// "NAME=x,y,z,yaw" overrides of initial poses, applied to the scene in order.
  std::vector<std::string> objects;
  /// A goal YAML (only the key `goal:`) path or shipped problem name; empty and no goal_yaml:
  /// the scene's `goal:` section.
  std::string goal;
  /// Or the goal YAML text.
  std::optional<std::string> goal_yaml;
  /// A PDDL domain file, or its text; goes with a problem.
  std::string domain;
  std::optional<std::string> domain_text;
  /// A PDDL problem file, or its text; goes with a domain.
  std::string problem;
  std::optional<std::string> problem_text;
  /// Called with each file (as resolved) and the field naming it ("scene", "goal", "domain",
  /// "problem") before the file is read; it may throw to refuse it (the service's allowed
  /// roots). Empty: every file is read.
  std::function<void(const std::filesystem::path& file, std::string_view field)> check_file;
};

/// A loaded plan problem.
struct PlanProblem {
  /// The scene, whose geometry checks the plans; nullopt: plan purely symbolically.
  std::optional<Scene> scene;
  /// The resolved scene file ("<scene_yaml>" for inline text; empty: no scene).
  std::filesystem::path scene_file;
  /// The domain and problem: the built-in domain (MakeDomain) and the scene's problem
  /// (MakeProblem), or the PDDL inputs'.
  pddl::Domain domain;
  pddl::Problem problem;
  /// `problem` grounded.
  pddl::GroundTask task;
};

/// A scene or problem YAML named by a path or a shipped name: data/problems/NAME.yaml first,
/// then data/scenes/NAME.yaml (ResolveDataFile).
std::filesystem::path ResolveSceneOrProblem(const std::string& name_or_path);

/// Loads a plan problem: checks which inputs go together, reads the scene with its overrides,
/// then the goal against it (MakeDomain, MakeProblem), or the PDDL domain and problem, and
/// grounds the task.
/// @throws InputError ("PlanProblemSpec", 0, field, what) for a file given with its text, a
///         domain without a problem or the reverse, a goal with a PDDL problem (whose goal is
///         in the problem), no scene and no PDDL; (scene file, 0, "goal") for a scene without
///         a goal section and no goal given; as LoadScene, ParseScene, ParseObjectOverride,
///         OverrideObjectPose, ParseGoal, MakeProblem, ParseDomain and ParseProblem; whatever
///         check_file throws.
PlanProblem LoadPlanProblem(const PlanProblemSpec& spec);

/// Runs the loop on a loaded problem: RunPlanningLoop with the scene and `setup`, or Plan
/// without a checker when the problem has no scene (`setup` may then be null; it must not be
/// otherwise). With
/// Algorithm::kDfs (the baseline: the loop without constraints) no prefix is filtered.
/// The search's interrupt flag is the planner's when it has none of its own.
/// @throws InputError for invalid options (PlanOptions::Validate, SearchOptions::Validate);
///         as RunPlanningLoop.
LoopResult RunPlanProblem(const PlanProblem& problem, const RobotSetup* setup, LoopOptions options,
                          const TraceSink& search_trace = {});

}  // namespace ctamp::task
