#pragma once

// The methods of `ctamp serve` (docs/service.md): `filter`, `solve`, `plan` and `robot_info`,
// whose params use the command line's option names (`--max-configs` is "max_configs") and whose
// results are the documents `ctamp filter --json`, `ctamp solve --json`, `ctamp plan --json`
// and `ctamp robot info --json` print (io/results.h, io/plan_result.h). Inputs resolve through the
// library's loader (problem.h), the same as the command line's; the Python module uses the same
// parameter mapping.

#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/scene/scene.h"
#include "ctamp/service/dispatcher.h"
#include "ctamp/service/security.h"
#include "ctamp/symbolic/sequence.h"
#include "ctamp/task/loop.h"
#include "ctamp/task/plan_problem.h"

namespace ctamp::service {

/// What the methods share: the robot loaded once, and where request files may lie.
struct ServiceSetup {
  const RobotSetup* setup = nullptr;  ///< not owned; outlives the methods
  RobotFiles robot_files;             ///< the robot's files (for robot_info)
  /// Request files must lie under these; null: any file (the Python module, in-process).
  const AllowedRoots* roots = nullptr;
};

/// `filter`, `solve`, `plan` and `robot_info` on `setup`.
MethodTable MakeMethods(const ServiceSetup& setup);

/// A scene and a sequence named by a request.
struct RequestProblem {
  Scene scene;
  Sequence sequence;
  std::vector<std::string> objects;  ///< the overrides applied ("NAME=x,y,z,yaw")
};

/// Loads the scene and sequence of `params`: `scene` (a path or a shipped name) or
/// `scene_yaml` (the YAML text), `sequence` or `sequence_text`, and `object` (one override or
/// a list). Named files must lie under `roots` (when given).
/// @throws RpcError(kInvalidParams) for missing, doubled or mistyped params and files
///         outside the roots; InputError for bad inputs, as the command line.
RequestProblem LoadRequestProblem(const Json& params, const AllowedRoots* roots);

/// The solve options of `params` (solve's command-line options without dashes, `-` as `_`:
/// algorithm, planner, seed, max_configs, time_limit, path_time_limit, path_checks,
/// pick_samples, place_samples, regrasp_samples, pour_samples, stack_samples,
/// instance_seed, ik_alternatives, no_lookahead, no_smooth), defaults as the command line's.
/// Other keys are left to the caller.
/// @throws RpcError(kInvalidParams) naming a mistyped param; InputError as
///         SearchOptions::Validate.
SolveOptions SolveOptionsFromParams(const Json& params);

/// The names SolveOptionsFromParams reads.
const std::vector<std::string>& SolveOptionNames();

/// The plan problem of `params`, as `ctamp plan` takes it: `scene` (a path or a shipped
/// problem or scene name) or `scene_yaml`, `goal` or `goal_yaml`, `domain` or `domain_text`,
/// `problem` or `problem_text`, and `object` (one override or a list). Named files must lie
/// under `roots` (when given); they are checked when the library resolves them.
/// @throws RpcError(kInvalidParams) naming a mistyped param.
task::PlanProblemSpec PlanSpecFromParams(const Json& params, const AllowedRoots* roots);

/// The names PlanSpecFromParams reads.
const std::vector<std::string>& PlanInputNames();

/// The loop options of `params` (plan's command-line options without dashes, `-` as `_`:
/// max_length, algorithm, no_prefix_filter, eager_prefix_filter, prefix_filter_by_search,
/// no_reduction, time_limit (the whole loop's), plan_time_limit, max_configs, seed,
/// path_time_limit, pick_samples, place_samples, regrasp_samples), defaults as the command line's.
/// @throws RpcError(kInvalidParams) naming a mistyped param; InputError as
///         PlanOptions::Validate and SearchOptions::Validate.
task::LoopOptions PlanOptionsFromParams(const Json& params);

/// The names PlanOptionsFromParams reads.
const std::vector<std::string>& PlanOptionNames();

}  // namespace ctamp::service
