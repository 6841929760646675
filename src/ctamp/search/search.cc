#include "ctamp/search/search.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>

#include "ctamp/common/cpu_time.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/kinmap/memoized_bounds.h"
#include "ctamp/search/depth_set.h"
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
  // SAF: whether `domains` were filtered after the last assignment (adaptive_filter).
  bool filtered = true;
  // Backjumping: the actions whose choices determine each arm's configuration, each arm's
  // grasp, and each object's pose while it stands (docs/search.md). Empty: the initial state.
  std::array<DepthSet, 2> arm_deps;
  std::array<DepthSet, 2> grasp_deps;
  std::vector<DepthSet> object_deps;
};

class SearchRun {
 public:
  SearchRun(const SearchProblem& problem, const SearchOptions& options, const TraceSink& trace)
      : problem_(problem),
        options_(options),
        trace_(trace),
        saf_(UsesNetwork(options.algorithm)),
        improved_(options.algorithm == Algorithm::kSaf),
        lookahead_(improved_ && options.lookahead),
        filter_late_(improved_ && options.filter_after_checks),
        adaptive_(improved_ && options.adaptive_filter),
        backjump_(improved_ && options.backjump),
        lazy_(improved_ && options.lazy_domain_list),
        memo_(problem.bounds != nullptr && improved_ && options.linearize_memory
                  ? std::make_unique<MemoizedBounds>(*problem.bounds)
                  : nullptr),
        finals_(ResolveFinalAngles(*problem.scene, *problem.sequence)),
        last_assigning_(LastAssigningAction()),
        filter_below_(-1),
        start_(Clock::now()),
        start_cpu_s_(ThreadCpuSeconds()) {
    if (options_.time_limit_s > 0) {
      deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(options_.time_limit_s));
    }
  }

  SearchResult Run() {
    SearchResult result;
    Node root;
    root.state = InitialState(*problem_.scene, problem_.q_start);
    root.object_deps.resize(problem_.scene->objects.size());
    // A final goal of an object that never moves is decided by the initial state alone, for
    // both algorithms: no filtering, no search.
    const bool finals_unmet = !finals_.unmet.empty();
    if (saf_ && !finals_unmet) {
      ScopedTimer timer(&summary_.overhead_s);
      root.state.AttachVariables(*problem_.network);
      root.domains = InitialDomains(*problem_.network);
      summary_.domains_created = static_cast<int>(root.domains.size());
      const FilterSummary filtered = FilterList(&root.domains);
      summary_.lp_solves += filtered.lp_solves;
      summary_.domains_kept = static_cast<int>(root.domains.size());
      if (backjump_) root_domains_ = root.domains;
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
      DepthSet conflict;
      solved = Expand(0, root, &conflict);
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
    summary_.cpu_time_s = ThreadCpuSeconds() - start_cpu_s_;
    if (solved && options_.smooth) Smooth();
    result.summary = summary_;
    if (solved) result.steps = std::move(steps_);
    return result;
  }

 private:
  enum class Stop { kNone, kCutoff, kTimeout, kInterrupted };

  FilterCache* Cache() { return options_.filter_cache ? &filter_cache_ : nullptr; }
  // The maps' linear bounds, through the memory of this search when linearize_memory is on.
  const KinematicBounds& Bounds() const { return memo_ ? *memo_ : *problem_.bounds; }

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

  // What moves the colliding bodies of a state (timed as collision checking).
  CollisionMovers NameCollision(const WorldState& state) {
    ScopedTimer timer(&summary_.collision_time_s);
    return problem_.collision->CollidingMovers(state);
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
                     const ActionVariables& vars, const DomainList& domains, DomainList* inside) {
    bool any = false;
    std::vector<std::pair<int, double>>& values = values_;  // reused: no allocation per test
    for (const Domain& domain : domains) {
      for (int turns = -kMaxTurns; turns <= kMaxTurns; ++turns) {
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

  // Line 6 of Algorithm 2: the domain check of the instance's values; `next` (when given)
  // receives the domains that hold them, with the values assigned. Returns false when the
  // instance is pruned. Without `next` only the check is made: SAF with filter_after_checks
  // makes the assigned domains (AssignedDomains) once the instance has passed IK and
  // collision, so the many instances those tests reject copy no domain.
  bool DomainCheck(int depth, const Node& node, const Instance& instance, DomainList* next) {
    const ActionVariables& vars = problem_.network->actions[depth];
    if (!HasAssignedVariables(vars)) {  // move_away: nothing to check or propagate
      if (next != nullptr) *next = node.domains;
      return true;
    }
    if (next != nullptr) next->clear();
    if (!InsideDomains(node.state, instance, vars, node.domains, next)) {
      ++summary_.rejected_domain;
      Trace(depth, instance, "domain", "a sampled value lies outside every domain");
      return false;
    }
    return true;
  }

  // The domains of `node` that hold the values of `instance`, which passed DomainCheck,
  // with the values assigned: what DomainCheck with `next` gives.
  void AssignedDomains(int depth, const Node& node, const Instance& instance, DomainList* next) {
    const ActionVariables& vars = problem_.network->actions[depth];
    if (!HasAssignedVariables(vars)) {
      *next = node.domains;
      return;
    }
    next->clear();
    InsideDomains(node.state, instance, vars, node.domains, next);
  }

  // Line 9 of Algorithm 2: FilterDomainList after the assignment, unless adaptive filtering
  // skips it (SearchOptions::adaptive_filter). Returns false when the instance is pruned.
  bool Filter(int depth, const Instance& instance, Node* child) {
    if (!HasAssignedVariables(problem_.network->actions[depth])) return true;
    if (adaptive_ && (depth >= last_assigning_ || depth > filter_below_)) {
      ++summary_.filters_skipped;
      child->filtered = false;
      return true;
    }
    ++summary_.filter_calls;
    FilterSummary filtered;
    {
      ScopedTimer timer(&summary_.filter_time_s);
      filtered = FilterList(&child->domains);
    }
    summary_.lp_solves += filtered.lp_solves;
    if (child->domains.empty()) {
      ++summary_.rejected_filter;
      Trace(depth, instance, "filter", "filtering after the assignment left every domain empty");
      return false;
    }
    child->filtered = true;
    return true;
  }

  // FilterDomainList (Alg. 3), or with lazy_domain_list only until a domain stays consistent.
  FilterSummary FilterList(DomainList* domains) {
    if (!lazy_) {
      return FilterDomainList(*problem_.network, Bounds(), options_.filter, domains, Cache());
    }
    FilterSummary total;
    total.status = FilterSummary::Status::kInconsistent;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < domains->size(); ++i) {
      Domain& d = (*domains)[i];
      const FilterSummary one =
          FilterDomain(*problem_.network, Bounds(), options_.filter, &d, Cache());
      total.lp_solves += one.lp_solves;
      if (!one.consistent()) continue;
      // Keep this one filtered and every later one as it was.
      if (kept != i) (*domains)[kept] = std::move(d);
      ++kept;
      for (std::size_t j = i + 1; j < domains->size(); ++j, ++kept) {
        if (kept != j) (*domains)[kept] = std::move((*domains)[j]);
      }
      total.status = FilterSummary::Status::kConsistent;
      break;
    }
    domains->resize(kept);
    return total;
  }

  // The last action that assigns network variables (adaptive filtering filters none after it).
  int LastAssigningAction() const {
    if (!UsesNetwork(options_.algorithm) || problem_.network == nullptr) return -1;
    int last = -1;
    for (std::size_t d = 0; d < problem_.network->actions.size(); ++d) {
      if (HasAssignedVariables(problem_.network->actions[d])) last = static_cast<int>(d);
    }
    return last;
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
  bool HasInstanceInside(int depth, const Node& node) {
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

  // --- Backjumping (docs/search.md): which earlier choices a part of the world depends on.

  // Where object `o` is in `node`: a held object moves with its arm and grasp.
  DepthSet ObjectDeps(const Node& node, int o) const {
    for (Arm arm : kBothArms) {
      if (node.state.world.held[Index(arm)] == o) {
        DepthSet d = node.arm_deps[Index(arm)];
        d.Merge(node.grasp_deps[Index(arm)]);
        return d;
      }
    }
    return node.object_deps[static_cast<std::size_t>(o)];
  }

  // G_k: the choices that determine action `depth`'s instances in `node` (their number and
  // values: MakeInstance reads the manipulated object's pose, the grasp, the object below or
  // the target, and for a pour the TCP pose).
  DepthSet InstanceDeps(int depth, const Node& node) const {
    const Action& action = problem_.sequence->actions[depth];
    const int a = Index(action.arm);
    const Scene& scene = *problem_.scene;
    DepthSet d;
    switch (action.kind) {
      case ActionKind::kPick:
      case ActionKind::kPickRegrasp:
        d = ObjectDeps(node, scene.FindObjectIndex(action.object));
        break;
      case ActionKind::kPlace:
      case ActionKind::kPlaceRegrasp:
        d = node.grasp_deps[a];
        break;
      case ActionKind::kStack:
        d = node.grasp_deps[a];
        d.Merge(ObjectDeps(node, scene.FindObjectIndex(action.below)));
        break;
      case ActionKind::kPourPrepare:
        d = node.grasp_deps[a];
        d.Merge(ObjectDeps(node, scene.FindObjectIndex(action.target)));
        break;
      case ActionKind::kPour:
        d = node.grasp_deps[a];
        d.Merge(node.arm_deps[a]);
        d.Merge(ObjectDeps(node, scene.FindObjectIndex(action.object)));
        break;
      case ActionKind::kMoveAway:
        break;
    }
    return d;
  }

  // Where action `depth`'s instance puts its object (place, stack): from its sampled values
  // and, for a stack, the pose of the object below.
  DepthSet PlacementDeps(int depth, const Node& node) const {
    const Action& action = problem_.sequence->actions[depth];
    if (action.kind != ActionKind::kStack) return {};
    return ObjectDeps(node, problem_.scene->FindObjectIndex(action.below));
  }

  static bool PlacesObject(ActionKind kind) {
    return kind == ActionKind::kPlace || kind == ActionKind::kStack;
  }

  // The early test of a place or stack (backjumping): when the object where the instance puts
  // it meets a fixed body or another object (ObjectCollides), the choices that failure depends
  // on; nullopt when it meets neither or the checker cannot tell. The full collision test
  // would reject the instance too: only the stage and the blame differ.
  std::optional<DepthSet> PlacementConflict(int depth, const Node& node, const Instance& instance) {
    const Action& action = problem_.sequence->actions[depth];
    ObjectCollision hit;
    {
      ScopedTimer timer(&summary_.collision_time_s);
      ++summary_.collision_checks;
      hit = problem_.collision->ObjectCollides(
          PlacedWorld(*problem_.scene, node.state.world, action, instance), instance.object);
    }
    if (!hit.known || !hit.collides) return std::nullopt;
    ++summary_.rejected_collision;
    if (trace_) {
      Trace(
          depth, instance, "collision",
          "the placed object meets " +
              (hit.other < 0 ? std::string("a fixed body")
                             : problem_.scene->objects[static_cast<std::size_t>(hit.other)].name));
    }
    DepthSet d = PlacementDeps(depth, node);
    if (hit.other >= 0) d.Merge(ObjectDeps(node, hit.other));
    return d;
  }

  // Every choice the world of `node` depends on: both arms, both grasps, every object.
  DepthSet WorldDeps(const Node& node) const {
    DepthSet d;
    for (int a = 0; a < 2; ++a) {
      d.Merge(node.arm_deps[a]);
      d.Merge(node.grasp_deps[a]);
    }
    for (const DepthSet& o : node.object_deps) d.Merge(o);
    return d;
  }

  // The choices a collision of the arm's candidate configuration for `instance` depends on:
  // the candidate itself (the instance and the arm's previous configuration, `own`) and what
  // moved the other bodies in the colliding pairs, `movers` (known).
  DepthSet CollisionDeps(const Node& node, const Action& action, const Instance& instance,
                         const WorldState& at_goal, const CollisionMovers& movers,
                         const DepthSet& own) const {
    const int a = Index(action.arm);
    DepthSet d = own;
    if (movers.arms[1 - a]) d.Merge(node.arm_deps[1 - a]);
    for (const int o : movers.objects) {
      if (o == instance.object || at_goal.held[a] == o) {
        d.Merge(node.grasp_deps[a]);  // the manipulated object is where the instance puts it
      } else {
        d.Merge(ObjectDeps(node, o));
      }
    }
    return d;
  }

  // Named collisions per action visit before the conflict analysis falls back to every body
  // of the world (a superset, so still sound): naming costs about one more collision check.
  static constexpr int kMaxNamedCollisions = 128;

  // Expands action `depth` from `node`. On failure, `conflict` (backjumping only) receives
  // the earlier actions whose choices the failure depends on; the caller jumps over those
  // actions after its own that are not in it.
  bool Expand(int depth, const Node& node, DepthSet* conflict) {
    const Sequence& sequence = *problem_.sequence;
    if (depth == static_cast<int>(sequence.actions.size())) return true;
    const Action& action = sequence.actions[depth];
    const Arm arm = action.arm;
    const int a = Index(arm);
    // Backjumping: the conflict set of this action, `blame_all` once it holds every earlier
    // action (no jump possible: the rest of the bookkeeping is skipped).
    DepthSet local;
    bool blame_all = !backjump_;
    DepthSet gen;  // InstanceDeps
    DepthSet own;  // gen and the arm's configuration: a candidate configuration's choices
    if (backjump_) {
      gen = InstanceDeps(depth, node);
      own = gen;
      own.Merge(node.arm_deps[a]);
    }
    int named = 0;
    const auto blame = [&](const DepthSet& d) {
      if (blame_all) return;
      local.Merge(d);
      // Every earlier action blamed: no jump possible, the rest of the bookkeeping is skipped.
      blame_all = local.HoldsAllBelow(depth);
    };
    const auto blame_everything = [&] {
      if (blame_all) return;
      blame_all = true;
      local = DepthSet::Below(depth);
    };

    const int count = CountInstances(depth, node.state);
    for (int k = 0; k < count; ++k) {
      if (OutOfTime()) return false;
      const std::optional<Instance> instance = DrawInstance(depth, node.state, k);
      if (!instance) {
        blame(gen);
        continue;
      }
      ++summary_.samples;

      // Backjumping: a placed object that meets a fixed body or a standing object fails
      // whatever the arm does; tested first, such a failure blames only what put the bodies
      // there (PlacementDeps), not the grasp, the arm's configuration or the domains.
      if (backjump_ && PlacesObject(action.kind)) {
        const std::optional<DepthSet> placed = PlacementConflict(depth, node, *instance);
        if (placed) {
          blame(*placed);
          continue;
        }
      }

      Node child;
      child.filtered = node.filtered;  // move_away keeps its parent's domains
      // Backjumping: the instance lies outside the domains, which depend on every earlier
      // choice; it still goes through IK and collision, which blame less when they reject it
      // too, and is blamed on the domains only if it passes them.
      bool outside = false;
      if (saf_) {
        if (!DomainCheck(depth, node, *instance, filter_late_ ? nullptr : &child.domains)) {
          if (!backjump_ || blame_all || instance->to_home) {
            blame_everything();
            continue;
          }
          // Outside the initial filtering's domains too, with values that depend on no
          // choice: no earlier choice is to blame.
          if (gen.Empty() && !InsideDomains(node.state, *instance, problem_.network->actions[depth],
                                            root_domains_, nullptr)) {
            continue;
          }
          outside = true;
        } else if (!filter_late_ && !Filter(depth, *instance, &child)) {
          blame_everything();
          continue;
        }
      }

      JointVector q_goal = problem_.q_home[a];
      if (!instance->to_home) {
        std::optional<JointVector> q;
        {
          ScopedTimer timer(&summary_.ik_time_s);
          ++summary_.ik_calls;
          q = problem_.ik[a]->SolveClosest(instance->X_WT, node.state.world.q[a]);
        }
        if (!q) {
          if (!outside) {
            ++summary_.rejected_ik;
            Trace(depth, *instance, "ik", "no IK solution within the joint limits");
          }
          // Whether a solution exists depends on the TCP pose alone for an exact solver.
          blame(problem_.ik[a]->IsAnalytic() ? gen : own);
          continue;
        }
        q_goal = *q;
      }

      // The collision test of each candidate configuration (the closest, then the
      // alternatives); `blame_collision` records a colliding one for backjumping, with the
      // bodies the checker names when it has them (`movers`).
      const auto blame_collision = [&](const WorldState& at_goal,
                                       std::optional<CollisionMovers> movers) {
        if (blame_all) return;
        if (!movers && named < kMaxNamedCollisions) {
          ++named;
          movers = NameCollision(at_goal);
        }
        if (movers && movers->known) {
          blame(CollisionDeps(node, action, *instance, at_goal, *movers, own));
        } else {
          DepthSet d = WorldDeps(node);
          d.Merge(own);
          blame(d);
        }
      };
      Transition transition = Apply(*problem_.scene, node.state, action, *instance, q_goal);
      bool collides = InCollision(transition);
      bool alternative = false;
      if (collides && !instance->to_home && options_.ik_alternatives > 0) {
        // Another arm angle or branch moves only the arm's links: when none of them collides,
        // every alternative meets the same collision (the hand and what it holds stay where
        // the TCP puts them), so none is tried.
        const CollisionMovers movers = NameCollision(transition.at_goal);
        blame_collision(transition.at_goal, movers);
        if (!movers.known || movers.arm_links[a]) {
          // Other arm angles for the same TCP pose, nearest first, before giving the sample up.
          std::vector<JointVector> others;
          {
            ScopedTimer timer(&summary_.ik_time_s);
            others = problem_.ik[a]->AlternativeSolutions(instance->X_WT, node.state.world.q[a],
                                                          q_goal, options_.ik_alternatives);
          }
          for (const JointVector& q : others) {
            Transition other = Apply(*problem_.scene, node.state, action, *instance, q);
            if (InCollision(other)) {
              blame_collision(other.at_goal, std::nullopt);
              continue;
            }
            q_goal = q;
            transition = std::move(other);
            collides = false;
            alternative = true;
            break;
          }
        }
      } else if (collides) {
        blame_collision(transition.at_goal, std::nullopt);
      }
      if (collides) {
        if (outside) continue;
        ++summary_.rejected_collision;
        if (trace_) {
          const std::string pairs = problem_.collision->DescribeCollisions(transition.at_goal);
          Trace(depth, *instance, "collision",
                "the configuration is in collision" + (pairs.empty() ? "" : ": " + pairs));
        }
        continue;
      }

      if (outside) {
        blame_everything();
        continue;
      }
      if (saf_ && filter_late_) {
        AssignedDomains(depth, node, *instance, &child.domains);
        if (!Filter(depth, *instance, &child)) {
          blame_everything();
          continue;
        }
      }

      child.state = std::move(transition.after);
      if (saf_) child.state.RecordAssignment(problem_.network->actions[depth], action);
      if (lookahead_ && child.filtered && !HasInstanceInside(depth + 1, child)) {
        ++summary_.rejected_filter;
        Trace(depth, *instance, "filter",
              "look-ahead: no instance of the next action lies inside the domains");
        blame_everything();
        continue;
      }

      if (options_.max_configs > 0 && summary_.configs >= options_.max_configs) {
        stop_ = Stop::kCutoff;
        return false;
      }
      ++summary_.configs;
      PathRequest request{.arm = arm,
                          .q_start = node.state.world.q[a],
                          .q_goal = q_goal,
                          .world = transition.during,
                          .lower = problem_.lower[a],
                          .upper = problem_.upper[a],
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
        blame_everything();
        continue;
      }
      Trace(depth, *instance, "accepted", "", path.planning_time_s);

      if (backjump_)
        RecordDeps(depth, node, *instance, alternative || options_.ik_alternatives > 0, own,
                   &child);
      steps_.push_back(PlanStep{.action = depth,
                                .arm = arm,
                                .instance = instance->index,
                                .sampled = instance->sampled,
                                .X_WT = instance->X_WT,
                                .q = q_goal,
                                .path = std::move(path.waypoints),
                                .after = child.state.world});
      during_.push_back(transition.during);
      DepthSet below;
      if (Expand(depth + 1, child, &below)) return true;
      steps_.pop_back();
      during_.pop_back();
      if (stop_ != Stop::kNone) return false;
      ++summary_.backtracks;
      filter_below_ = std::max(filter_below_, depth);
      if (backjump_) {
        if (!below.Contains(depth)) {
          // The failure below does not depend on this action's choice: no other instance of
          // it can help, and the search goes back to the latest action in the conflict set.
          ++summary_.backjumped_actions;
          *conflict = std::move(below);
          return false;
        }
        below.Erase(depth);
        blame(below);
      }
    }
    if (backjump_) *conflict = std::move(local);
    return false;
  }

  // Backjumping: the choices that determine the world after the accepted instance of action
  // `depth` (docs/search.md). `world_choice`: the configuration was chosen among several by
  // their collisions, so it depends on every body of the world.
  void RecordDeps(int depth, const Node& node, const Instance& instance, bool world_choice,
                  const DepthSet& own, Node* child) const {
    const Action& action = problem_.sequence->actions[depth];
    const int a = Index(action.arm);
    child->arm_deps = node.arm_deps;
    child->grasp_deps = node.grasp_deps;
    child->object_deps = node.object_deps;
    if (instance.to_home) {
      child->arm_deps[a] = DepthSet();  // the home configuration: no choice
      return;
    }
    DepthSet q = own;  // the closest solution to the previous configuration
    q.Insert(depth);
    if (world_choice) q.Merge(WorldDeps(node));
    child->arm_deps[a] = q;
    if (action.kind == ActionKind::kPick || action.kind == ActionKind::kPickRegrasp) {
      DepthSet grasp = ObjectDeps(node, instance.object);
      grasp.Insert(depth);
      child->grasp_deps[a] = std::move(grasp);
    }
    if (instance.moves_object) {
      // The pose comes from the instance alone (X_WT = X_WO * X_OT, not from q).
      DepthSet pose = InstanceDeps(depth, node);
      pose.Insert(depth);
      child->object_deps[static_cast<std::size_t>(instance.object)] = std::move(pose);
    }
  }

  const SearchProblem& problem_;
  const SearchOptions& options_;
  const TraceSink& trace_;
  const bool saf_;       // filters: saf-paper or saf
  const bool improved_;  // saf: our improvements, each by its switch
  const bool lookahead_;
  const bool filter_late_;
  const bool adaptive_;
  const bool backjump_;
  const bool lazy_;
  const std::unique_ptr<MemoizedBounds> memo_;
  const FinalAngles finals_;
  const int last_assigning_;
  // Adaptive filtering: the deepest action the search has backtracked out of; assignments of
  // actions up to it are filtered.
  int filter_below_;
  const Clock::time_point start_;
  const double start_cpu_s_;
  Clock::time_point deadline_ = Clock::time_point::max();
  Stop stop_ = Stop::kNone;
  SearchSummary summary_;
  std::vector<PlanStep> steps_;
  std::vector<WorldState> during_;
  FilterCache filter_cache_;
  // Backjumping: the domains of the initial filtering, which depend on no choice.
  DomainList root_domains_;
  std::vector<std::pair<int, double>> values_;  // InsideDomains' buffer
};

}  // namespace

std::string_view ToString(Algorithm a) {
  switch (a) {
    case Algorithm::kDfs:
      return "dfs";
    case Algorithm::kSafPaper:
      return "saf-paper";
    case Algorithm::kSaf:
      return "saf";
  }
  CTAMP_DEMAND(false);
}

std::optional<Algorithm> ParseAlgorithm(std::string_view text) {
  for (const Algorithm a : {Algorithm::kDfs, Algorithm::kSafPaper, Algorithm::kSaf}) {
    if (text == ToString(a)) return a;
  }
  return std::nullopt;
}

bool UsesNetwork(Algorithm a) { return a != Algorithm::kDfs; }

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
  if (UsesNetwork(options.algorithm) && (problem.network == nullptr || problem.bounds == nullptr)) {
    throw InputError("--algorithm", 0, "",
                     fmt::format("{} needs the constraint network and kinematic maps",
                                 ToString(options.algorithm)));
  }
  SearchRun run(problem, options, trace);
  return run.Run();
}

}  // namespace ctamp
