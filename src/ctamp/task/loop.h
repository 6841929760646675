#pragma once

// The task-planning loop of Fig. 2 with the geometric reasoner of ctamp as its geometric layer:
// the planner (task/planner.h) proposes prefixes and plans; prefixes are filtered
// (FilterDomainList on the network of the prefix's connected component, see
// docs/planning.md), complete plans are searched (SolveSequence: SAF, or DFS as the baseline).
// Also the evaluation of a list of plans written by an external planner.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/pddl/pddl.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/task/planner.h"

namespace ctamp::task {

/// Options of the loop.
struct LoopOptions {
  /// The planner's options (bound, time limit, prefix filtering, ...).
  PlanOptions plan;
  /// The geometric layer's: the search (algorithm, samples, filter options), the network,
  /// the path planner, the collision world. The search's time_limit_s is replaced per plan by
  /// the planner's remaining budget (PlanOptions::plan_time_limit_s).
  SolveOptions solve;
};

/// The geometric layer: GeometricChecker over the reasoner. Keeps the verdict of every
/// component network it filtered, so a prefix whose component was seen before (in another
/// order of other objects' actions, or in an earlier layer) costs a map lookup.
class ReasonerChecker : public GeometricChecker {
 public:
  /// All references are borrowed and must outlive the checker.
  /// With `explain_rejections`, a plan the search rejects in its initial filtering gets its
  /// culprit (SolveOptions::explain_rejection), reported by RejectedPrefix and remembered as
  /// an inconsistent component.
  ReasonerChecker(const pddl::GroundTask& task, const Scene& scene, const RobotSetup& setup,
                  const SolveOptions& options, const TraceSink& search_trace = {},
                  bool explain_rejections = false);

  ~ReasonerChecker() override;

  bool IsGeometric(int action) const override;
  /// Inconsistent when the last action is a blocked placement (search/placements.h), else the
  /// filtering of the prefix's component.
  PrefixVerdict CheckPrefix(std::span<const int> prefix, bool* filtered) override;
  /// Inconsistent when the last action is a blocked placement, else the remembered verdict of
  /// the prefix's component; consistent when the last action touches no object.
  std::optional<PrefixVerdict> KnownPrefix(std::span<const int> prefix) override;
  /// The time limit is for the search proper: the longest set-up so far is added to it.
  PlanVerdict CheckPlan(std::span<const int> plan, double time_limit_s) override;
  int RejectedPrefix() const override { return rejected_prefix_; }
  /// False for a move_away and a geometric action of the other arm: a move_away's only purpose
  /// is to clear the way for what the other arm does next, so its order matters.
  bool Commute(int a, int b) const override;

  /// The sequence line of a geometric action (SequenceLine).
  const std::string& Line(int action) const;
  /// The sequence text of the geometric actions of `actions`, one per line.
  std::string SequenceText(std::span<const int> actions) const;
  /// The lines of the connected component (objects linked by the actions' stacks and pours)
  /// of the last action of `prefix`, in order: the part of the prefix's network that the last
  /// action changed. Empty when the last action touches no object (move_away).
  std::string ComponentText(std::span<const int> prefix) const;

  /// The sequence and search report of the last plan CheckPlan solved.
  const std::optional<Sequence>& solved_sequence() const { return solved_sequence_; }
  const std::optional<SolveReport>& solved_report() const { return solved_report_; }

 private:
  struct ActionInfo {
    bool geometric = false;
    bool move_away = false;
    bool placement = false;  ///< place or stack
    std::string line;
    std::vector<std::string> objects;  ///< the objects whose rows the action touches, the
                                       ///< manipulated one first
  };

  /// Whether the last action of the prefix is a blocked placement (BlockedPlacement), from
  /// memory when the same action at the same position after moves of the same objects was
  /// tested before.
  bool BlockedLast(std::span<const int> prefix);

  const pddl::GroundTask& task_;
  const Scene& scene_;
  const RobotSetup& setup_;
  const SolveOptions& options_;
  const TraceSink& search_trace_;
  bool explain_rejections_;
  int rejected_prefix_ = 0;
  std::vector<ActionInfo> info_;
  std::map<std::string, bool> component_verdicts_;  // component text -> consistent
  std::map<std::string, bool> blocked_;             // BlockedLast's memory
  std::unique_ptr<FclCollisionWorld> collision_;    // built when first needed
  double setup_estimate_s_ = 0;                     // the longest search set-up (overhead_s) so far
  std::optional<Sequence> solved_sequence_;
  std::optional<SolveReport> solved_report_;
};

/// The result of RunPlanningLoop.
struct LoopResult {
  PlanResult plan;
  /// The plan's actions in plan-file form, "(pick left_hand top oz1 cup1 table)".
  std::vector<std::string> plan_text;
  /// When solved: the plan's geometric actions as a sequence, and its search.
  std::optional<Sequence> sequence;
  std::optional<SolveReport> solve;
};

/// Plans with the reasoner as the geometric layer.
/// @throws InputError for invalid options; as SolveSequence.
LoopResult RunPlanningLoop(const pddl::GroundTask& task, const Scene& scene,
                           const RobotSetup& setup, const LoopOptions& options,
                           const TraceSink& search_trace = {});

/// One plan of an external planner, read from a file.
struct Candidate {
  std::filesystem::path file;
  std::vector<pddl::PlanStep> steps;
};

/// What became of one candidate.
struct CandidateReport {
  std::filesystem::path file;
  /// "solved", "rejected-by-filter", "rejected-by-no-good", "rejected-by-search",
  /// "undecided", "interrupted", or "not-evaluated" (after the first solved one).
  std::string verdict;
  /// Rejected by the filter or a no-good: the culprit action (1-based, among the geometric
  /// ones); 0 otherwise.
  int culprit = 0;
  double time_s = 0;
};

/// The result of EvaluateCandidates.
struct CandidatesResult {
  std::vector<CandidateReport> candidates;
  int solved_index = -1;  ///< into candidates; -1 when none
  std::optional<Sequence> sequence;
  std::optional<SolveReport> solve;
  /// Networks filtered: each candidate's whole network and every prefix network FindCulprit
  /// filtered to find a rejected one's culprit.
  int filtered = 0;
  double time_s = 0;
};

/// Evaluates plans in order until one is executable: each is mapped to a sequence
/// (SequenceFromPlan), refused at once when a known no-good (the culprit prefix of an earlier
/// candidate, or an earlier refuted plan) is a prefix of it, else filtered (SAF) with the
/// culprit (FindCulprit) becoming a no-good, else searched.
/// @throws InputError for a plan that does not fit the scene (as SequenceFromPlan).
CandidatesResult EvaluateCandidates(const std::vector<Candidate>& candidates, const Scene& scene,
                                    const RobotSetup& setup, const SolveOptions& options,
                                    double time_limit_s);

}  // namespace ctamp::task
