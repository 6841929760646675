#pragma once

// The task planner of the loop (§III, Fig. 2): forward search over a grounded STRIPS task,
// complete up to a plan-length bound, that asks a geometric checker about every prefix ending
// in a geometric action (filtering partial plans, §III: "this technique can be applied on
// partial plans as well") and about every complete plan (the geometric search). Iterative
// deepening on the plan length, so the first executable plan found is a shortest one among
// those the geometry accepts; h^max pruning (admissible); a canonical order of independent
// actions (partial-order reduction); a memory of symbolic dead ends (duplicate detection).
// docs/planning.md explains each part and what it assumes.

#include <atomic>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctamp/pddl/pddl.h"

namespace ctamp::task {

/// What the geometry says about a prefix of a plan.
enum class PrefixVerdict {
  kConsistent,    ///< its constraint network filters to a non-empty domain list
  kInconsistent,  ///< proved infeasible: every extension is pruned
};

/// What the geometry says about a complete plan.
enum class PlanVerdict {
  kSolved,       ///< instantiated: the plan is executable
  kRejected,     ///< proved infeasible at the sampling resolution (a no-good)
  kUndecided,    ///< the search stopped at a limit that more time does not lift (cutoff)
  kOutOfTime,    ///< the search stopped at the time limit it was given: more time may decide
  kInterrupted,  ///< the interrupt flag was set
};

/// The geometric layer as the planner sees it. Prefixes and plans are indices into
/// GroundTask::actions. Implementations: the reasoner (task/loop.h) and fakes in the tests.
class GeometricChecker {
 public:
  virtual ~GeometricChecker() = default;
  /// Whether an action carries geometry (a ctamp action kind); others are skipped.
  virtual bool IsGeometric(int action) const = 0;
  /// Filters the prefix, whose last action is geometric. `*filtered` is set to whether a
  /// filtering ran (false: the answer came from memory).
  virtual PrefixVerdict CheckPrefix(std::span<const int> prefix, bool* filtered) = 0;
  /// What CheckPrefix would answer from memory, without filtering; nullopt when it would have
  /// to filter. The default remembers nothing.
  virtual std::optional<PrefixVerdict> KnownPrefix(std::span<const int> /*prefix*/) {
    return std::nullopt;
  }
  /// Searches the complete plan, within `time_limit_s` seconds (0: no limit).
  virtual PlanVerdict CheckPlan(std::span<const int> plan, double time_limit_s) = 0;
  /// When the last CheckPlan was rejected by the filtering of the plan's whole network
  /// (before any sample) and the checker found its culprit: the length of the plan's shortest
  /// inconsistent prefix (its last action the culprit), so that the planner can cut every
  /// plan below that prefix; 0 otherwise. The default never knows.
  virtual int RejectedPrefix() const { return 0; }
  /// Whether two symbolically independent actions may be swapped without changing what the
  /// geometry says (the canonical order visits only one order of a pair that commutes).
  virtual bool Commute(int /*a*/, int /*b*/) const { return true; }
};

/// How Plan ended.
enum class PlanStatus {
  kSolved,       ///< a plan the geometry instantiated (or, without a checker, any plan)
  kInfeasible,   ///< no executable plan up to max_length: every candidate was refuted
  kUndecided,    ///< no plan found, but some candidate's search stopped at a limit
  kTimeout,      ///< time_limit_s ran out
  kInterrupted,  ///< the interrupt flag was set
};
std::string_view ToString(PlanStatus s);

/// Progress of Plan, reported after every layer and every geometric call.
struct PlanProgress {
  int length = 0;  ///< the layer (plan length) being searched
  long nodes_expanded = 0;
  int prefixes_filtered = 0;
  int plans_searched = 0;
};

/// One line of the trace: a prefix or plan and what the geometry said.
struct PlanTraceEvent {
  std::string what;          ///< "prefix" or "plan"
  std::vector<int> actions;  ///< indices into GroundTask::actions
  std::string verdict;       ///< "consistent", "inconsistent", "solved", ...
  bool filtered = false;     ///< prefix: a filtering ran (false: from memory)
  double time_s = 0;
};

/// Options of Plan.
struct PlanOptions {
  /// The bound: plans of at most this many actions are searched, completely. >= 0.
  int max_length = 8;
  /// Ask the checker about every prefix that ends in a geometric action.
  bool prefix_filter = true;
  /// With prefix_filter, ours: filter a prefix only once a candidate plan below it is met
  /// (on demand), its unchecked prefixes shortest first just before the plan is searched; the
  /// first inconsistent one cuts the whole subtree below it at once. Every prefix is still
  /// looked up in the checker's memory as soon as it is built (KnownPrefix), so a known
  /// inconsistent one is cut there. A prefix with no candidate below it is never filtered:
  /// its subtree is only enumerated symbolically, which the planner does anyway without the
  /// filter. Sound and complete (it prunes only inconsistent prefixes; docs/planning.md).
  /// False: every prefix is filtered as soon as it is built (eager).
  bool adaptive_prefix_filter = true;
  /// With adaptive_prefix_filter, ours: the prefixes of a candidate are not filtered before
  /// its search; the search's own filtering of the plan's whole network (SAF's set-up) decides,
  /// and when it is inconsistent the checker's culprit (RejectedPrefix) cuts the subtree below
  /// the shortest inconsistent prefix, as an inconsistent prefix would. Saves the filterings of
  /// the prefixes of consistent candidates, which the search filters again anyway. Validate
  /// refuses it without prefix_filter and adaptive_prefix_filter.
  bool prefix_filter_by_search = false;
  /// Visit only one order of adjacent independent actions (docs/planning.md).
  bool partial_order_reduction = true;
  /// Prune a node whose depth plus h^max exceeds the layer's bound (admissible).
  bool hmax_pruning = true;
  /// Remember states (with the last action, for the canonical order) from which no goal state
  /// is reachable within a number of steps, and prune them on later visits.
  bool dead_end_memory = true;
  /// Wall-clock limit of the whole loop, seconds; 0 for none.
  double time_limit_s = 0;
  /// Limit of one geometric search, seconds; 0: what is left of time_limit_s.
  double plan_time_limit_s = 0;
  /// First time budget of one geometric search, seconds (0: none, every search gets
  /// plan_time_limit_s or what is left). A search that its budget stops (kOutOfTime) is
  /// deferred, not decided: after each layer the deferred plans are searched again, each with
  /// twice its last budget, for as long as the layer took, and after the last layer until each
  /// is decided, so that one hard plan does not starve the others and the loop stays complete
  /// (docs/planning.md).
  double plan_budget_s = 0.05;
  /// Optional stop flag (common/interrupt.h); not owned.
  const std::atomic<bool>* interrupt = nullptr;
  /// Optional progress sink (the CLI's progress line).
  std::function<void(const PlanProgress&)> progress;
  /// Optional trace sink.
  std::function<void(const PlanTraceEvent&)> trace;

  /// @throws InputError ("PlanOptions", 0, field, what) for an impossible value.
  void Validate() const;
};

/// The nodes and time of one layer of iterative deepening.
struct LayerStats {
  int length = 0;
  long nodes_expanded = 0;
  int candidates = 0;  ///< goal-reaching plans of this length met (after no-goods)
  double time_s = 0;
};

/// Counts and times of Plan.
struct PlanSummary {
  PlanStatus status = PlanStatus::kInfeasible;
  std::string message;
  int bound = 0;            ///< max_length
  int searched_length = 0;  ///< every plan up to this length was decided (or refuted)
  long nodes_expanded = 0;  ///< task nodes whose successors were generated
  long nodes_generated = 0;
  long pruned_hmax = 0;      ///< successors cut by h^max
  long pruned_order = 0;     ///< successors skipped by the canonical order
  long pruned_dead_end = 0;  ///< successors cut by the dead-end memory
  /// States below which nothing was generated because the path to them already reaches the
  /// goal (with a checker: every plan below extends a shorter candidate)
  long pruned_goal = 0;
  int prefixes_checked = 0;   ///< prefixes given to the checker
  int prefixes_filtered = 0;  ///< of which filtered (the rest answered from memory)
  int prefixes_pruned = 0;    ///< of which inconsistent: their extensions were never built
  int candidates = 0;         ///< goal-reaching plans met
  int plans_searched = 0;     ///< complete plans given to the geometric search
  int plans_rejected = 0;     ///< of which refuted (no-goods)
  int plans_undecided = 0;    ///< of which stopped at a limit
  int plans_known = 0;        ///< candidates answered by a no-good or an earlier verdict
  int plans_deferred = 0;     ///< searches stopped by their time budget (to be retried)
  int plan_retries = 0;       ///< searches of a deferred plan again, with a doubled budget
  std::vector<LayerStats> layers;
  double time_s = 0;
  double task_time_s = 0;    ///< in the symbolic search itself
  double filter_time_s = 0;  ///< in CheckPrefix
  double search_time_s = 0;  ///< in CheckPlan
  /// CPU seconds of the planner's thread over time_s (ThreadCpuSeconds): on a shared machine
  /// it leaves out the time the thread waited for a core.
  double cpu_time_s = 0;

  /// Share of the geometric refutations that needed no geometric search:
  /// prefixes_pruned / (prefixes_pruned + plans_rejected + plans_undecided), where a plan
  /// deferred and then decided counts once; 0 when none.
  double RejectedWithoutSearch() const;
  /// A few lines for a terminal.
  std::string BriefReport() const;
};

/// The result of Plan.
struct PlanResult {
  PlanSummary summary;
  std::vector<int> plan;  ///< indices into GroundTask::actions when solved
};

/// Plans from the task's initial state to its goal. With `checker` null the planning is purely
/// symbolic (a classical planner: the first plan found is of optimal length).
/// @throws InputError for invalid options; whatever the checker throws.
PlanResult Plan(const pddl::GroundTask& task, GeometricChecker* checker,
                const PlanOptions& options);

/// h^max of the initial state (admissible estimate of the plan length), for tests and reports;
/// -1 when the goal is unreachable even without deletes.
int InitialHmax(const pddl::GroundTask& task);

}  // namespace ctamp::task
