#include "ctamp/search/search.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>

#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/search/instances.h"

namespace ctamp {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kTwoPi = 2 * std::numbers::pi;
// Lifts tried when a sampled angle is matched against the domains (§VI-D): the network's
// angles live in [-3π, 3π] plus the maps' unwrapping, so ±2 turns cover every domain.
constexpr int kMaxTurns = 2;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Adds the time of a scope to an accumulator.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* total) : total_(total), start_(Clock::now()) {}
  ~ScopedTimer() { *total_ += SecondsSince(start_); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* total_;
  Clock::time_point start_;
};

// The search state after some prefix of the actions.
struct Node {
  SymbolicGeometricState state;
  // SAF: the domains narrowed by every assignment so far (empty for DFS).
  DomainList domains;
};

class SearchRun {
 public:
  SearchRun(const SearchProblem& problem, const SearchOptions& options, const TraceSink& trace)
      : problem_(problem),
        options_(options),
        trace_(trace),
        saf_(options.algorithm == Algorithm::kSaf),
        finals_(ResolveFinalAngles(*problem.scene, *problem.sequence)),
        start_(Clock::now()) {
    if (options_.time_limit_s > 0) {
      deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(options_.time_limit_s));
    }
  }

  SearchResult Run() {
    SearchResult result;
    Node root{.state = InitialState(*problem_.scene, problem_.q_start), .domains = {}};
    // A final goal of an object that never moves is decided by the initial state alone, for
    // both algorithms: no filtering, no search.
    const bool finals_unmet = !finals_.unmet.empty();
    if (saf_ && !finals_unmet) {
      ScopedTimer timer(&summary_.overhead_s);
      root.state.AttachVariables(*problem_.network);
      root.domains = InitialDomains(*problem_.network);
      summary_.domains_created = static_cast<int>(root.domains.size());
      const FilterSummary filtered = FilterDomainList(*problem_.network, *problem_.bounds,
                                                      options_.filter, &root.domains, Cache());
      summary_.lp_solves += filtered.lp_solves;
      summary_.domains_kept = static_cast<int>(root.domains.size());
    }
    result.initial = root.state.world;
    bool solved = false;
    if (finals_unmet) {
      summary_.outcome = SearchOutcome::kRejected;
      summary_.message = "final goal of " + finals_.unmet.front() + ": rejected without search";
    } else if (saf_ && root.domains.empty()) {
      summary_.outcome = SearchOutcome::kRejected;
      summary_.message = "the initial filtering is inconsistent: rejected without search";
    } else {
      solved = Expand(0, root);
      if (solved) {
        summary_.outcome = SearchOutcome::kSolved;
        summary_.message =
            fmt::format("{} action{} instantiated", steps_.size(), steps_.size() == 1 ? "" : "s");
      } else if (stop_ == Stop::kCutoff) {
        summary_.outcome = SearchOutcome::kCutoff;
        summary_.message = fmt::format("cut off after {} configurations", summary_.configs);
      } else if (stop_ == Stop::kTimeout) {
        summary_.outcome = SearchOutcome::kTimeout;
        summary_.message = fmt::format("time limit of {} s reached", options_.time_limit_s);
      } else if (stop_ == Stop::kInterrupted) {
        summary_.outcome = SearchOutcome::kInterrupted;
        summary_.message = fmt::format("interrupted after {} configurations", summary_.configs);
      } else {
        summary_.outcome = SearchOutcome::kRejected;
        summary_.message = "search space exhausted: no instantiation at this resolution";
      }
    }
    summary_.time_s = SecondsSince(start_);
    if (solved && options_.smooth) Smooth();
    result.summary = summary_;
    if (solved) result.steps = std::move(steps_);
    return result;
  }

 private:
  enum class Stop { kNone, kCutoff, kTimeout, kInterrupted };

  FilterCache* Cache() { return options_.filter_cache ? &filter_cache_ : nullptr; }

  // §VIII-B: each raw path of the solution is shortcut in the world it was planned in.
  void Smooth() {
    ScopedTimer timer(&summary_.smoothing_time_s);
    for (std::size_t i = 0; i < steps_.size(); ++i) {
      PlanStep& step = steps_[i];
      if (step.path.size() < 3) continue;
      SmoothingOptions smoothing = options_.smoothing;
      smoothing.seed = PathSeed(options_.seed, step.arm, step.path.front(), step.path.back());
      const SmoothingSummary smoothed =
          SmoothPath(step.path, MakeArmValidity(*problem_.collision, during_[i], step.arm),
                     problem_.lower[Index(step.arm)], problem_.upper[Index(step.arm)], smoothing);
      step.path = smoothed.waypoints;
    }
  }

  // The time limit and the interrupt flag, polled before every sample and after every path.
  bool OutOfTime() {
    if (stop_ != Stop::kNone) return true;
    if (Interrupted(options_.interrupt)) {
      stop_ = Stop::kInterrupted;
    } else if (Clock::now() >= deadline_) {
      stop_ = Stop::kTimeout;
    }
    return stop_ != Stop::kNone;
  }

  void Trace(int action, const Instance& instance, std::string_view stage, std::string reason,
             double path_time_s = 0) {
    if (!trace_) return;
    trace_(TraceEvent{.action = action,
                      .instance = instance.index,
                      .sampled = instance.sampled,
                      .stage = std::string(stage),
                      .reason = std::move(reason),
                      .path_time_s = path_time_s});
  }

  // The collision test of a step's goal configuration.
  bool InCollision(const Transition& transition) {
    ScopedTimer timer(&summary_.collision_time_s);
    ++summary_.collision_checks;
    return problem_.collision->InCollision(transition.at_goal);
  }

  // Line 6 of Algorithm 2 for one instance: appends to `inside` (when given) each domain of
  // `domains`, lifted by the turns that fit, with the instance's values assigned. Returns
  // whether the instance lies in at least one domain.
  bool InsideDomains(const SymbolicGeometricState& state, const Instance& instance,
                     const ActionVariables& vars, const DomainList& domains,
                     DomainList* inside) const {
    bool any = false;
    for (const Domain& domain : domains) {
      for (int turns = -kMaxTurns; turns <= kMaxTurns; ++turns) {
        std::vector<std::pair<int, double>> values;
        if (!AssignedValues(state, instance, vars, domain, turns, &values)) continue;
        const bool fits = std::all_of(values.begin(), values.end(), [&](const auto& value) {
          return value.second >= domain.lo[value.first] - options_.domain_tolerance &&
                 value.second <= domain.hi[value.first] + options_.domain_tolerance;
        });
        if (!fits) continue;
        any = true;
        if (inside == nullptr) return true;
        Domain assigned = domain;
        for (const auto& [var, value] : values) assigned.lo[var] = assigned.hi[var] = value;
        inside->push_back(std::move(assigned));
      }
    }
    return any;
  }

  // Lines 6-9 of Algorithm 2: the domain check of the instance's values and FilterDomainList
  // after assigning them. Returns false when the instance is pruned.
  bool CheckAndFilter(int depth, const Node& node, const Instance& instance, DomainList* next) {
    const ActionVariables& vars = problem_.network->actions[depth];
    if (!HasAssignedVariables(vars)) {  // move_away: nothing to check or propagate
      *next = node.domains;
      return true;
    }
    next->clear();
    InsideDomains(node.state, instance, vars, node.domains, next);
    if (next->empty()) {
      ++summary_.rejected_domain;
      Trace(depth, instance, "domain", "a sampled value lies outside every domain");
      return false;
    }
    ++summary_.filter_calls;
    FilterSummary filtered;
    {
      ScopedTimer timer(&summary_.filter_time_s);
      filtered =
          FilterDomainList(*problem_.network, *problem_.bounds, options_.filter, next, Cache());
    }
    summary_.lp_solves += filtered.lp_solves;
    if (next->empty()) {
      ++summary_.rejected_filter;
      Trace(depth, instance, "filter", "filtering after the assignment left every domain empty");
      return false;
    }
    return true;
  }

  // The instances of action `depth` drawn from `state` (Table I's counts, the run's order;
  // nullopt where instance k does not exist), for the search and its look-ahead alike.
  int CountInstances(int depth, const SymbolicGeometricState& state) const {
    return InstanceCount(*problem_.scene, state, problem_.sequence->actions[depth], options_,
                         finals_.at_action[depth]);
  }
  std::optional<Instance> DrawInstance(int depth, const SymbolicGeometricState& state,
                                       int k) const {
    return MakeInstance(*problem_.scene, state, problem_.sequence->actions[depth], k, options_,
                        MakeInstanceShift(options_.instance_seed, depth), finals_.at_action[depth]);
  }

  // The look-ahead of SAF (ours, not the paper's; SearchOptions::lookahead): whether some
  // instance of action `depth` lies inside the domains of the node reached before it. Its
  // instances are a finite set fixed by the state (Table I's resolution), so when none lies
  // inside, line 6 of Algorithm 2 would reject every one of them there: the branch is dead
  // whatever IK, collisions or paths say, and pruning it now saves its configuration and path.
  bool HasInstanceInside(int depth, const Node& node) const {
    if (depth == static_cast<int>(problem_.sequence->actions.size())) return true;
    const ActionVariables& vars = problem_.network->actions[depth];
    if (!HasAssignedVariables(vars)) return true;
    const int count = CountInstances(depth, node.state);
    for (int k = 0; k < count; ++k) {
      const std::optional<Instance> instance = DrawInstance(depth, node.state, k);
      if (instance && InsideDomains(node.state, *instance, vars, node.domains, nullptr)) {
        return true;
      }
    }
    return false;
  }

  bool Expand(int depth, const Node& node) {
    const Sequence& sequence = *problem_.sequence;
    if (depth == static_cast<int>(sequence.actions.size())) return true;
    const Action& action = sequence.actions[depth];
    const Arm arm = action.arm;
    const int count = CountInstances(depth, node.state);
    for (int k = 0; k < count; ++k) {
      if (OutOfTime()) return false;
      const std::optional<Instance> instance = DrawInstance(depth, node.state, k);
      if (!instance) continue;
      ++summary_.samples;

      Node child;
      if (saf_ && !CheckAndFilter(depth, node, *instance, &child.domains)) continue;

      JointVector q_goal = problem_.q_home[Index(arm)];
      if (!instance->to_home) {
        std::optional<JointVector> q;
        {
          ScopedTimer timer(&summary_.ik_time_s);
          ++summary_.ik_calls;
          q = problem_.ik[Index(arm)]->SolveClosest(instance->X_WT, node.state.world.q[Index(arm)]);
        }
        if (!q) {
          ++summary_.rejected_ik;
          Trace(depth, *instance, "ik", "no IK solution within the joint limits");
          continue;
        }
        q_goal = *q;
      }

      Transition transition = Apply(*problem_.scene, node.state, action, *instance, q_goal);
      bool collides = InCollision(transition);
      if (collides && !instance->to_home && options_.ik_alternatives > 0) {
        // Other arm angles for the same TCP pose, nearest first, before giving the sample up.
        std::vector<JointVector> others;
        {
          ScopedTimer timer(&summary_.ik_time_s);
          others = problem_.ik[Index(arm)]->AlternativeSolutions(
              instance->X_WT, node.state.world.q[Index(arm)], q_goal, options_.ik_alternatives);
        }
        for (const JointVector& q : others) {
          Transition other = Apply(*problem_.scene, node.state, action, *instance, q);
          if (InCollision(other)) continue;
          q_goal = q;
          transition = std::move(other);
          collides = false;
          break;
        }
      }
      if (collides) {
        ++summary_.rejected_collision;
        if (trace_) {
          const std::string pairs = problem_.collision->DescribeCollisions(transition.at_goal);
          Trace(depth, *instance, "collision",
                "the configuration is in collision" + (pairs.empty() ? "" : ": " + pairs));
        }
        continue;
      }

      child.state = std::move(transition.after);
      if (saf_) child.state.RecordAssignment(problem_.network->actions[depth], action);
      if (saf_ && options_.lookahead && !HasInstanceInside(depth + 1, child)) {
        ++summary_.rejected_filter;
        Trace(depth, *instance, "filter",
              "look-ahead: no instance of the next action lies inside the domains");
        continue;
      }

      if (options_.max_configs > 0 && summary_.configs >= options_.max_configs) {
        stop_ = Stop::kCutoff;
        return false;
      }
      ++summary_.configs;
      PathRequest request{.arm = arm,
                          .q_start = node.state.world.q[Index(arm)],
                          .q_goal = q_goal,
                          .world = transition.during,
                          .lower = problem_.lower[Index(arm)],
                          .upper = problem_.upper[Index(arm)],
                          .time_limit_s = options_.path_time_limit_s,
                          .deadline = deadline_,
                          .interrupt = options_.interrupt,
                          .seed = options_.seed};
      PathResult path;
      {
        ScopedTimer timer(&summary_.path_time_s);
        path = problem_.planner->PlanPath(request);
      }
      if (!path.solved()) {
        ++summary_.rejected_path;
        Trace(depth, *instance, "path", path.message, path.planning_time_s);
        OutOfTime();
        continue;
      }
      Trace(depth, *instance, "accepted", "", path.planning_time_s);

      steps_.push_back(PlanStep{.action = depth,
                                .arm = arm,
                                .instance = instance->index,
                                .sampled = instance->sampled,
                                .X_WT = instance->X_WT,
                                .q = q_goal,
                                .path = std::move(path.waypoints),
                                .after = child.state.world});
      during_.push_back(transition.during);
      if (Expand(depth + 1, child)) return true;
      steps_.pop_back();
      during_.pop_back();
      if (stop_ != Stop::kNone) return false;
      ++summary_.backtracks;
    }
    return false;
  }

  const SearchProblem& problem_;
  const SearchOptions& options_;
  const TraceSink& trace_;
  const bool saf_;
  const FinalAngles finals_;
  const Clock::time_point start_;
  Clock::time_point deadline_ = Clock::time_point::max();
  Stop stop_ = Stop::kNone;
  SearchSummary summary_;
  std::vector<PlanStep> steps_;
  std::vector<WorldState> during_;
  FilterCache filter_cache_;
};

}  // namespace

std::string_view ToString(Algorithm a) { return a == Algorithm::kDfs ? "dfs" : "saf"; }

std::optional<Algorithm> ParseAlgorithm(std::string_view text) {
  if (text == "dfs") return Algorithm::kDfs;
  if (text == "saf") return Algorithm::kSaf;
  return std::nullopt;
}

std::string_view ToString(SearchOutcome o) {
  switch (o) {
    case SearchOutcome::kSolved:
      return "solved";
    case SearchOutcome::kRejected:
      return "rejected";
    case SearchOutcome::kCutoff:
      return "cutoff";
    case SearchOutcome::kTimeout:
      return "timeout";
    case SearchOutcome::kInterrupted:
      return "interrupted";
  }
  CTAMP_DEMAND(false);
}

void SearchOptions::Validate() const {
  const auto positive = [](int value, const char* name) {
    if (value < 1)
      throw InputError(std::string("--") + name, 0, "",
                       fmt::format("must be at least 1, got {}", value));
  };
  positive(pick_samples, "pick-samples");
  positive(stack_samples, "stack-samples");
  positive(place_samples, "place-samples");
  positive(regrasp_samples, "regrasp-samples");
  positive(pour_samples, "pour-samples");
  if (ik_alternatives < 0) {
    throw InputError("--ik-alternatives", 0, "",
                     fmt::format("must be >= 0, got {}", ik_alternatives));
  }
  if (max_configs < 0) {
    throw InputError("--max-configs", 0, "",
                     fmt::format("must be >= 0 (0: no cutoff), got {}", max_configs));
  }
  if (!(time_limit_s >= 0) || !std::isfinite(time_limit_s)) {
    throw InputError("--time-limit", 0, "",
                     fmt::format("must be a finite number >= 0 (0: none), got {}", time_limit_s));
  }
  if (!(path_time_limit_s > 0) || !std::isfinite(path_time_limit_s)) {
    throw InputError("--path-time-limit", 0, "",
                     fmt::format("must be a finite number > 0, got {}", path_time_limit_s));
  }
  if (!(domain_tolerance >= 0)) {
    throw InputError("domain_tolerance", 0, "", "must be >= 0");
  }
  if (!(regrasp_region.lo.array() <= regrasp_region.hi.array()).all()) {
    throw InputError("regrasp_region", 0, "", "lo must not exceed hi");
  }
  filter.Validate();
  smoothing.Validate();
}

std::string SearchSummary::BriefReport() const {
  return fmt::format(
      "{}: {}\n"
      "  configs {}  samples {}  rejected: domain {} filter {} ik {} collision {} path {}  "
      "backtracks {}\n"
      "  time {:.3f} s (overhead {:.3f}, filter {:.3f}, ik {:.3f}, collision {:.3f}, paths {:.3f})"
      "  LPs {}  domains {}/{}  smoothing {:.3f} s",
      ToString(outcome), message, configs, samples, rejected_domain, rejected_filter, rejected_ik,
      rejected_collision, rejected_path, backtracks, time_s, overhead_s, filter_time_s, ik_time_s,
      collision_time_s, path_time_s, lp_solves, domains_kept, domains_created, smoothing_time_s);
}

SearchResult Search(const SearchProblem& problem, const SearchOptions& options,
                    const TraceSink& trace) {
  options.Validate();
  CTAMP_DEMAND(problem.scene != nullptr && problem.sequence != nullptr);
  CTAMP_DEMAND(problem.collision != nullptr && problem.planner != nullptr);
  for (Arm arm : kBothArms) CTAMP_DEMAND(problem.ik[Index(arm)] != nullptr);
  if (options.algorithm == Algorithm::kSaf &&
      (problem.network == nullptr || problem.bounds == nullptr)) {
    throw InputError("--algorithm", 0, "", "saf needs the constraint network and kinematic maps");
  }
  SearchRun run(problem, options, trace);
  return run.Run();
}

}  // namespace ctamp
