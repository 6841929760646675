#pragma once

// The result of `ctamp plan` as JSON (docs/cli/plan.md): format and version, the outcome, the
// plan in plan-file form, the planner's counts and times per layer; for `--candidates`, one
// entry per candidate plan. The one serialiser of task::PlanSummary, used by every caller.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/task/loop.h"
#include "ctamp/task/planner.h"

namespace ctamp {

/// {"format": "ctamp-plan-result", "version": 1, "outcome", "message", "bound",
/// "searched_length", "plan": [...], "length", the counts of `summary`, "time_s" and the
/// per-phase times, "layers": [{"length", "nodes_expanded", "candidates", "time_s"}]}.
nlohmann::json PlanResultToJson(const task::PlanSummary& summary,
                                const std::vector<std::string>& plan);

/// {"format": "ctamp-candidates-result", "version": 1, "outcome" ("solved", "infeasible" or
/// "undecided"), "solved_index", "filtered", "time_s", "candidates": [{"file", "verdict",
/// "culprit", "time_s"}]}.
nlohmann::json CandidatesResultToJson(const task::CandidatesResult& result);

}  // namespace ctamp
