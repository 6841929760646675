#pragma once

// The result of `ctamp plan` as JSON (docs/cli/plan.md): format and version, the outcome, the
// plan in plan-file form, the planner's counts and times per layer; for `--candidates`, one
// entry per candidate plan. The one serialiser of task::PlanSummary, used by every caller.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/robot/robot_model.h"
#include "ctamp/search/search.h"
#include "ctamp/task/loop.h"
#include "ctamp/task/plan_problem.h"
#include "ctamp/task/planner.h"

namespace ctamp {

/// {"format": "ctamp-plan-result", "version": 1, "outcome", "message", "bound",
/// "searched_length", "plan": [...], "length", the counts of `summary`, "time_s" and the
/// per-phase times, "layers": [{"length", "nodes_expanded", "candidates", "time_s"}]}.
nlohmann::json PlanResultToJson(const task::PlanSummary& summary,
                                const std::vector<std::string>& plan);

/// The solution document (SolutionToJson, docs/formats/solution.md) of the plan's geometric
/// actions when the loop solved it with a scene (`result.sequence` and `result.solve` set);
/// nullopt otherwise. `search` are the options the loop searched with, `overrides` the
/// initial-pose overrides applied to the scene (ProblemSpec::objects), `sequence_file` the file
/// the plan's sequence was written to, which the document records so that `ctamp view` finds
/// it (empty: the loop's own name for it).
std::optional<nlohmann::json> PlanSolutionToJson(const task::LoopResult& result,
                                                 const task::PlanProblem& problem,
                                                 const RobotModel& robot,
                                                 const SearchOptions& search,
                                                 const std::vector<std::string>& overrides,
                                                 const std::filesystem::path& sequence_file = {});

/// {"format": "ctamp-candidates-result", "version": 1, "outcome" ("solved", "infeasible" or
/// "undecided"), "solved_index", "filtered", "time_s", "candidates": [{"file", "verdict",
/// "culprit", "time_s"}]}.
nlohmann::json CandidatesResultToJson(const task::CandidatesResult& result);

}  // namespace ctamp
