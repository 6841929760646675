#include "ctamp/io/plan_result.h"

#include "ctamp/io/solution.h"

namespace ctamp {

nlohmann::json PlanResultToJson(const task::PlanSummary& s, const std::vector<std::string>& plan) {
  nlohmann::json layers = nlohmann::json::array();
  for (const task::LayerStats& l : s.layers) {
    layers.push_back({{"length", l.length},
                      {"nodes_expanded", l.nodes_expanded},
                      {"candidates", l.candidates},
                      {"time_s", l.time_s}});
  }
  return {{"format", "ctamp-plan-result"},
          {"version", 1},
          {"outcome", std::string(task::ToString(s.status))},
          {"message", s.message},
          {"bound", s.bound},
          {"searched_length", s.searched_length},
          {"plan", plan},
          {"length", plan.size()},
          {"nodes_expanded", s.nodes_expanded},
          {"nodes_generated", s.nodes_generated},
          {"pruned_hmax", s.pruned_hmax},
          {"pruned_order", s.pruned_order},
          {"pruned_dead_end", s.pruned_dead_end},
          {"pruned_goal", s.pruned_goal},
          {"prefixes_checked", s.prefixes_checked},
          {"prefixes_filtered", s.prefixes_filtered},
          {"prefixes_pruned", s.prefixes_pruned},
          {"candidates", s.candidates},
          {"plans_searched", s.plans_searched},
          {"plans_rejected", s.plans_rejected},
          {"plans_undecided", s.plans_undecided},
          {"plans_known", s.plans_known},
          {"plans_deferred", s.plans_deferred},
          {"plan_retries", s.plan_retries},
          {"rejected_without_search", s.RejectedWithoutSearch()},
          {"time_s", s.time_s},
          {"task_time_s", s.task_time_s},
          {"filter_time_s", s.filter_time_s},
          {"search_time_s", s.search_time_s},
          {"cpu_time_s", s.cpu_time_s},
          {"layers", layers}};
}

std::optional<nlohmann::json> PlanSolutionToJson(const task::LoopResult& result,
                                                 const task::PlanProblem& problem,
                                                 const RobotModel& robot,
                                                 const SearchOptions& search,
                                                 const std::vector<std::string>& overrides,
                                                 const std::filesystem::path& sequence_file) {
  if (!result.sequence || !result.solve || !problem.scene) return std::nullopt;
  Sequence sequence = *result.sequence;
  if (!sequence_file.empty()) sequence.file = sequence_file;
  const SolutionContext context{.robot = &robot,
                                .scene = &*problem.scene,
                                .sequence = &sequence,
                                .options = &search,
                                .overrides = &overrides};
  return SolutionToJson(context, result.solve->result);
}

nlohmann::json CandidatesResultToJson(const task::CandidatesResult& result) {
  nlohmann::json candidates = nlohmann::json::array();
  for (const task::CandidateReport& c : result.candidates) {
    candidates.push_back({{"file", c.file.string()},
                          {"verdict", c.verdict},
                          {"culprit", c.culprit},
                          {"time_s", c.time_s}});
  }
  bool undecided = false;
  for (const task::CandidateReport& c : result.candidates) {
    undecided = undecided || c.verdict == "undecided" || c.verdict == "interrupted";
  }
  const char* outcome = result.solved_index >= 0 ? "solved"
                        : undecided              ? "undecided"
                                                 : "infeasible";
  return {{"format", "ctamp-candidates-result"},
          {"version", 1},
          {"outcome", outcome},
          {"solved_index", result.solved_index},
          {"filtered", result.filtered},
          {"time_s", result.time_s},
          {"candidates", candidates}};
}

}  // namespace ctamp
