#pragma once

// Geometric backtrack search (§VI-B): plain depth-first search (DFS, the paper's baseline),
// SearchAndFilter exactly as the paper's Algorithm 2 (saf-paper: the domain check of each
// sampled instance and FilterDomainList after assigning it), and our SAF, Algorithm 2 with
// six improvements that each have a switch (docs/search.md): the look-ahead, filtering after
// the geometric tests, adaptive filtering, the lazy domain list, culprit-directed
// backjumping and the memory of the maps' linearisations. All share one
// implementation and the same IK choice, so that the differences measured come from the
// search alone (§VIII-B).

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/collision/collision_checker.h"
#include "ctamp/constraints/network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/geometry/box.h"
#include "ctamp/kinmap/kinematic_bounds.h"
#include "ctamp/motion/path_planner.h"
#include "ctamp/motion/smoothing.h"
#include "ctamp/robot/ik.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

/// Which search: DFS; the paper's Algorithm 2 exactly; Algorithm 2 with our improvements
/// (SearchOptions::lookahead, filter_after_checks, adaptive_filter, lazy_domain_list,
/// backjump, linearize_memory).
enum class Algorithm { kDfs, kSafPaper, kSaf };
/// "dfs", "saf-paper" or "saf".
std::string_view ToString(Algorithm a);
/// "dfs", "saf-paper" or "saf"; nullopt otherwise.
std::optional<Algorithm> ParseAlgorithm(std::string_view text);
/// True for the algorithms that filter (saf-paper and saf): they need the constraint network
/// and the kinematic maps.
bool UsesNetwork(Algorithm a);

/// How a search ended. Hitting a limit is an outcome, not an error.
enum class SearchOutcome {
  kSolved,       ///< every action instantiated, with paths
  kRejected,     ///< proved infeasible at this resolution: the search space is exhausted or,
                 ///< for SAF, the initial filtering is inconsistent
  kCutoff,       ///< max_configs configurations explored without a solution
  kTimeout,      ///< time_limit_s spent without a solution
  kInterrupted,  ///< the interrupt flag was set (Ctrl-C) before a solution was found
};
std::string_view ToString(SearchOutcome o);

/// Options of one search. Defaults are the paper's (Table I).
struct SearchOptions {
  /// DFS, SAF-paper or SAF.
  Algorithm algorithm = Algorithm::kSaf;
  /// Instances of pick and pick_regrasp: grasp angles θ. Table I gives 10 as an order of
  /// magnitude; 36 (about 10° apart, near the maps' 0.1 rad) because 10 loses solutions on
  /// side grasps, whose feasible angles at a stack span less than 36° (docs/RESULTS.md).
  int pick_samples = 36;
  /// Instances of stack when orientations need not match: θ (Table I: 10). With
  /// stack_same_orientation the pose is determined and there is one instance.
  int stack_samples = 10;
  /// Instances of place: (x, y, θ) on the location's rectangle (Table I: 500).
  int place_samples = 500;
  /// Instances of place_regrasp: (x, y, z, θ) in regrasp_region (Table I: 2000).
  int regrasp_samples = 2000;
  /// Instances of pour_prepare: TCP positions (x, y, z) in the bottle's pouring box.
  int pour_samples = 500;
  /// The collision-aware IK choice (ours, the default): further IK solutions (other arm angles
  /// of the redundant arm and other branches, IkSolver::AlternativeSolutions, nearest first)
  /// tried when the one closest to the current configuration is in collision, before the
  /// sample is rejected. 0 is the paper's greedy choice (§VI-B: "we do not backtrack on this
  /// choice"). Every algorithm treats it alike, so comparisons stay about the search alone.
  int ik_alternatives = 8;
  /// The paper's cutoff: stop after this many configurations explored; 0 for none.
  int max_configs = 0;
  /// Wall-clock limit of the whole search, seconds; 0 for none.
  double time_limit_s = 0;
  /// Budget of one path-planning call, seconds.
  double path_time_limit_s = 1.0;
  /// Optional stop flag (InterruptFlag() in common/interrupt.h), polled like the time limit:
  /// once set, the search stops with outcome kInterrupted. Not owned.
  const std::atomic<bool>* interrupt = nullptr;
  /// Seeds every path-planning call (history-independent: each call's seed derives from this
  /// and the two configurations it connects) and the smoothing.
  std::uint64_t seed = 0;
  /// Seeds the order of every action's instances (MakeInstanceShift: a Cranley–Patterson
  /// shift of the Halton points), so that randomised runs differ in which grasps and
  /// placements come first, as with the paper's random sampling. 0: the unshifted sequences,
  /// whose first instance is the centre of every range.
  std::uint64_t instance_seed = 0;
  /// Where hand-overs (place_regrasp) may happen, world frame.
  Box3 regrasp_region{Eigen::Vector3d(0.35, -0.25, 0.95), Eigen::Vector3d(0.7, 0.25, 1.3)};
  /// Slack of the domain check of a sampled value (line 6 of Alg. 2).
  double domain_tolerance = 1e-6;
  /// SAF only (saf-paper ignores it), ours: after an instance passes IK and collision, prune
  /// it when no instance of the next action lies inside the filtered domains, instead of
  /// exploring it (a configuration and a path) and then rejecting all of those instances at
  /// line 6. Never changes the solution found, only the configurations spent. With
  /// adaptive_filter it runs only after a filtering (it reads the filtered domains).
  bool lookahead = true;
  /// SAF only, ours: FilterDomainList (Alg. 2, line 9) after the IK and collision tests of the
  /// instance instead of before them. The domain check (line 6, cheap) stays first. An
  /// instance passes all tests or not whatever their order, so the configurations and the
  /// solution are the same; only instances that the cheap tests keep are filtered.
  bool filter_after_checks = true;
  /// SAF only, ours: filter an assignment only where filtering can pay: not after the last
  /// action that assigns variables (nothing is left to prune), and at action d only once the
  /// search has backtracked out of an action at d or deeper (before that, the search has met
  /// no dead end that filtering could have avoided). A skipped filtering keeps the domains
  /// with the instance's values assigned; skipping never rejects a solution (sound) and never
  /// changes the solution found.
  bool adaptive_filter = true;
  /// SAF only, ours, off by default: a filtering of a domain list (the initial one and each
  /// during the search) stops at the first domain that stays consistent and keeps the rest as
  /// they were (supersets of their filtered selves, so sound): a list is rejected, as in
  /// Alg. 3, only when every domain filters to empty. Same rejections and solutions. Off
  /// because it is slower as it stands: the unfiltered domains are never pruned, so the lists
  /// grow with every assignment and the domain checks and look-aheads on them cost more than
  /// the filterings saved (docs/RESULTS.md, "Beyond the paper").
  bool lazy_domain_list = false;
  /// SAF only, ours: culprit-directed backjumping (docs/search.md). When every instance of an
  /// action fails, the search returns to the latest earlier action whose choice the failures
  /// depend on (the conflict set: the actions that placed the colliding bodies, gave the
  /// object or the grasp its pose, set the arm's configuration), not to the previous one.
  /// Complete: it skips only choices that cannot lead to a solution.
  bool backjump = true;
  /// SAF only, ours: answer a Linearize of the kinematic maps that this search asked before
  /// from memory (MemoizedBounds): the initial filtering linearises each kinematic constraint
  /// once per domain on the same boxes, and each filtering during the search re-linearises
  /// the constraints whose boxes the last assignment did not change. Same bounds bit for bit,
  /// so the same search; time only.
  bool linearize_memory = true;
  /// Options of FilterDomainList at every step (SAF only).
  FilterOptions filter;
  /// Let each filtering skip the LP components an earlier one of this search left at their
  /// fixpoint (FilterCache, docs/filtering.md); never changes the bounds, only the time.
  bool filter_cache = true;
  /// Shortcut-smooth every path once a whole solution is found (§VIII-B); raw paths during
  /// the search. Smoothing time is reported apart from time_s, as in the paper.
  bool smooth = true;
  /// Options of the smoothing; its seed is derived from `seed` and the step.
  SmoothingOptions smoothing;

  /// @throws InputError naming the option for impossible values.
  void Validate() const;
};

/// Counts and times of one search (the CLI prints BriefReport; experiments write the fields).
struct SearchSummary {
  SearchOutcome outcome = SearchOutcome::kRejected;
  std::string message;
  /// Configurations explored: motion planning attempted towards them
  /// (docs/INTERPRETATIONS.md "Configuration count").
  int configs = 0;
  /// Geometric instances drawn.
  int samples = 0;
  /// Rejections by stage, in test order (Table II).
  int rejected_domain = 0;
  int rejected_filter = 0;
  int rejected_ik = 0;
  int rejected_collision = 0;
  int rejected_path = 0;
  /// Times a subtree failed and the search went on with the next instance of its parent.
  int backtracks = 0;
  /// Backjumping: actions the search left without trying their remaining instances, because
  /// the failure below did not depend on their choice.
  int backjumped_actions = 0;
  /// Adaptive filtering: assignments not filtered.
  int filters_skipped = 0;
  int ik_calls = 0;
  int collision_checks = 0;
  int filter_calls = 0;
  long lp_solves = 0;
  /// Domain lists: created before the initial filtering, kept after it (SAF).
  int domains_created = 0;
  int domains_kept = 0;
  /// The action (1-based) whose constraints first made the network empty; 0 if not rejected
  /// by the initial filtering. Filled by callers that run the culprit analysis.
  int culprit_action = 0;
  /// Rejected by the initial filtering although every prefix of actions is consistent: the
  /// `final` goals are to blame (culprit_action is then 0).
  bool culprit_finals = false;
  /// With culprit_finals: the file line of the `final` goal to blame (Culprit::final_line).
  int culprit_final_line = 0;
  /// Seconds: the whole search, set-up (building the network and the initial filtering),
  /// filtering during search, IK, collision checks, path planning.
  double time_s = 0;
  double overhead_s = 0;
  /// CPU seconds of the search's thread over what time_s covers (ThreadCpuSeconds): on a
  /// machine shared with other work it leaves out the time the thread waited for a core.
  double cpu_time_s = 0;
  double filter_time_s = 0;
  double ik_time_s = 0;
  double collision_time_s = 0;
  double path_time_s = 0;
  /// Seconds spent smoothing the solution's paths (not part of time_s).
  double smoothing_time_s = 0;

  /// Two or three lines for a terminal.
  std::string BriefReport() const;
};

/// One instantiated action of a solution.
struct PlanStep {
  int action = 0;  ///< index into Sequence::actions
  Arm arm = Arm::kLeft;
  int instance = 0;             ///< k, the index of the geometric instance a_k
  std::vector<double> sampled;  ///< its sampled values (θ | x, y, θ | x, y, z, θ | x, y, z)
  /// The TCP pose reached. Search leaves move_away's identity (it has no robot model);
  /// SolveSequence sets it to the forward kinematics of q.
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  JointVector q = JointVector::Zero();  ///< the arm's configuration
  std::vector<JointVector> path;        ///< from the arm's previous configuration to q
  WorldState after;                     ///< the world once the action is done
};

/// The result of Search.
struct SearchResult {
  SearchSummary summary;
  std::vector<PlanStep> steps;  ///< one per action when solved
  WorldState initial;
};

/// Everything a search needs. Pointers are borrowed and must outlive the call.
struct SearchProblem {
  const Scene* scene = nullptr;
  const Sequence* sequence = nullptr;
  std::array<const IkSolver*, 2> ik{nullptr, nullptr};  ///< by Index(arm)
  const CollisionChecker* collision = nullptr;
  const PathPlanner* planner = nullptr;
  std::array<JointVector, 2> q_start{JointVector::Zero(), JointVector::Zero()};
  /// Where move_away takes an arm.
  std::array<JointVector, 2> q_home{JointVector::Zero(), JointVector::Zero()};
  std::array<JointVector, 2> lower{JointVector::Zero(), JointVector::Zero()};
  std::array<JointVector, 2> upper{JointVector::Zero(), JointVector::Zero()};
  /// SAF and SAF-paper only: the network of the sequence and the maps' linear bounds.
  const ConstraintNetwork* network = nullptr;
  const KinematicBounds* bounds = nullptr;
};

/// One line of the search trace: a sample and what became of it.
struct TraceEvent {
  int action = 0;    ///< index into Sequence::actions
  int instance = 0;  ///< k
  std::vector<double> sampled;
  /// "domain", "filter", "ik", "collision", "path" (rejected there) or "accepted".
  std::string stage;
  std::string reason;
  double path_time_s = 0;
};
using TraceSink = std::function<void(const TraceEvent&)>;

/// Runs DFS, SAF-paper or SAF on one problem. Deterministic: the same problem, options and seed
/// give the same search tree and the same solution.
/// @throws InputError when the options are invalid or SAF(-paper) is asked for without a
/// network.
SearchResult Search(const SearchProblem& problem, const SearchOptions& options,
                    const TraceSink& trace = {});

}  // namespace ctamp
