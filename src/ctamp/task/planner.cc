#include "ctamp/task/planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "ctamp/common/cpu_time.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"

namespace ctamp::task {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

bool Intersects(const std::vector<int>& a, const std::vector<int>& b) {
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (*i == *j) return true;
    if (*i < *j) {
      ++i;
    } else {
      ++j;
    }
  }
  return false;
}

std::vector<int> Sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// A state: one bit per atom.
using State = std::vector<std::uint64_t>;

struct StateKeyHash {
  std::size_t operator()(const std::pair<State, int>& key) const {
    std::uint64_t h = 1469598103934665603ull ^ static_cast<std::uint64_t>(key.second + 1);
    for (std::uint64_t w : key.first) h = (h ^ w) * 1099511628211ull + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};

/// A ground action with sorted, duplicate-free atom lists.
struct Op {
  std::vector<int> pre, pre_neg, add, del;
};

/// The outcome of visiting a subtree.
struct Visit {
  bool found = false;       ///< an executable plan: unwind
  bool stop = false;        ///< time limit or interrupt: unwind
  bool goal_seen = false;   ///< some goal state lies in the subtree (symbolically)
  bool geo_pruned = false;  ///< part of the subtree was cut by the geometry
  /// Adaptive prefix filtering: the prefix path_[0..cut + 1) was found inconsistent below
  /// its last action, so the nodes under it unwind up to it; -1 for none.
  int cut = -1;
};

class Searcher {
 public:
  Searcher(const pddl::GroundTask& task, GeometricChecker* checker, const PlanOptions& options)
      : task_(task), checker_(checker), options_(options), words_((task.atoms.size() + 63) / 64) {
    ops_.reserve(task.actions.size());
    uses_.resize(task.atoms.size());
    for (std::size_t a = 0; a < task.actions.size(); ++a) {
      const pddl::GroundAction& g = task.actions[a];
      Op op{Sorted(g.pre), Sorted(g.pre_neg), Sorted(g.add), Sorted(g.del)};
      // STRIPS semantics: an atom both deleted and added ends true.
      std::vector<int> del;
      std::set_difference(op.del.begin(), op.del.end(), op.add.begin(), op.add.end(),
                          std::back_inserter(del));
      op.del = std::move(del);
      for (int p : op.pre) uses_[p].push_back(static_cast<int>(a));
      ops_.push_back(std::move(op));
      geometric_.push_back(checker != nullptr && checker->IsGeometric(static_cast<int>(a)));
    }
    cost_.resize(task.atoms.size());
    counter_.resize(task.actions.size());
  }

  int InitialHmax() {
    State init(words_, 0);
    for (int atom : task_.init) Set(&init, atom);
    return Hmax(init);
  }

  PlanResult Run() {
    start_ = Clock::now();
    start_cpu_s_ = ThreadCpuSeconds();
    PlanSummary& s = result_.summary;
    s.bound = options_.max_length;
    State init(words_, 0);
    for (int atom : task_.init) Set(&init, atom);
    const int h0 = options_.hmax_pruning ? Hmax(init) : 0;
    if (h0 < 0 || h0 > options_.max_length) {
      s.status = PlanStatus::kInfeasible;
      s.searched_length = options_.max_length;
      s.message = h0 < 0 ? "the goal is unreachable even ignoring deletes"
                         : fmt::format(
                               "every plan needs at least {} actions (h^max), more than "
                               "the bound {}",
                               h0, options_.max_length);
      return Finish();
    }
    for (int length = options_.hmax_pruning ? h0 : 0; length <= options_.max_length; ++length) {
      const Clock::time_point layer_start = Clock::now();
      const double layer_charged = Charged();
      LayerStats layer{.length = length};
      const long expanded_before = s.nodes_expanded;
      const int candidates_before = s.candidates;
      layer_ = length;
      path_.clear();
      projection_.clear();
      checked_.clear();
      Visit v = Dfs(init, 0, length, -1);
      // The plans deferred so far, with doubled budgets, for as long as the layer took (the
      // deeper layers, and the deferred plans, each get about half of the time), and after
      // the last layer until every one is decided.
      if (!v.found && !v.stop) {
        v = RetryDeferred(length == options_.max_length ? std::numeric_limits<double>::infinity()
                                                        : Charged() - layer_charged);
      }
      layer.nodes_expanded = s.nodes_expanded - expanded_before;
      layer.candidates = s.candidates - candidates_before;
      layer.time_s = Seconds(layer_start);
      s.layers.push_back(layer);
      Report();
      if (v.found) {
        s.status = PlanStatus::kSolved;
        s.searched_length = SearchedLength(static_cast<int>(result_.plan.size()) - 1);
        s.message = fmt::format("a plan of {} actions", result_.plan.size());
        return Finish();
      }
      if (v.stop) {
        s.status = stop_status_;
        s.searched_length = SearchedLength(length - 1);
        s.message = stop_status_ == PlanStatus::kTimeout
                        ? fmt::format("time limit of {} s reached in the layer of {} actions",
                                      options_.time_limit_s, length)
                        : fmt::format("interrupted in the layer of {} actions", length);
        return Finish();
      }
      s.searched_length = SearchedLength(length);
    }
    s.status = undecided_ ? PlanStatus::kUndecided : PlanStatus::kInfeasible;
    s.message = undecided_
                    ? fmt::format(
                          "no plan up to {} actions was executable, but the search of "
                          "{} candidate(s) stopped at a limit",
                          options_.max_length, s.plans_undecided)
                    : fmt::format("no executable plan of up to {} actions", options_.max_length);
    return Finish();
  }

 private:
  static bool Test(const State& s, int atom) { return (s[atom >> 6] >> (atom & 63)) & 1u; }
  static void Set(State* s, int atom) { (*s)[atom >> 6] |= std::uint64_t{1} << (atom & 63); }
  static void Clear(State* s, int atom) { (*s)[atom >> 6] &= ~(std::uint64_t{1} << (atom & 63)); }

  bool Applicable(const State& s, const Op& op) const {
    for (int p : op.pre) {
      if (!Test(s, p)) return false;
    }
    for (int p : op.pre_neg) {
      if (Test(s, p)) return false;
    }
    return true;
  }

  State Apply(const State& s, const Op& op) const {
    State next = s;
    for (int d : op.del) Clear(&next, d);
    for (int a : op.add) Set(&next, a);
    return next;
  }

  bool IsGoal(const State& s) const {
    for (const pddl::GroundGoal& g : task_.goal) {
      bool ok = true;
      for (int p : g.pos) ok = ok && Test(s, p);
      for (int p : g.neg) ok = ok && !Test(s, p);
      if (ok) return true;
    }
    return false;
  }

  /// h^max (Bonet and Geffner): the delete relaxation's cost of the goal where a conjunction
  /// costs its most expensive atom; negative preconditions and goals are ignored (a further
  /// relaxation), so the estimate never exceeds the true distance. -1: unreachable.
  int Hmax(const State& s) {
    constexpr int kUnreached = std::numeric_limits<int>::max();
    std::fill(cost_.begin(), cost_.end(), kUnreached);
    std::vector<int> layer;
    for (std::size_t atom = 0; atom < cost_.size(); ++atom) {
      if (Test(s, static_cast<int>(atom))) {
        cost_[atom] = 0;
        layer.push_back(static_cast<int>(atom));
      }
    }
    std::vector<int> next;
    const auto fire = [&](const Op& op, int c) {
      for (int a : op.add) {
        if (cost_[a] == kUnreached) {
          cost_[a] = c + 1;
          next.push_back(a);
        }
      }
    };
    for (std::size_t a = 0; a < ops_.size(); ++a) {
      counter_[a] = static_cast<int>(ops_[a].pre.size());
      if (counter_[a] == 0) fire(ops_[a], 0);
    }
    for (int c = 0; !layer.empty(); ++c) {
      for (int atom : layer) {
        for (int a : uses_[atom]) {
          if (--counter_[a] == 0) fire(ops_[a], c);
        }
      }
      layer.swap(next);
      next.clear();
    }
    int best = kUnreached;
    for (const pddl::GroundGoal& g : task_.goal) {
      int worst = 0;
      for (int p : g.pos) worst = std::max(worst, cost_[p]);
      best = std::min(best, worst);
    }
    return best == kUnreached ? -1 : best;
  }

  /// a and b commute from every state where a then b applies: neither touches the other's
  /// preconditions, and their effects do not conflict.
  bool Independent(int a, int b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    if (const auto it = independent_.find(key); it != independent_.end()) return it->second;
    const auto touches = [&](const Op& x, const Op& y) {
      return Intersects(x.pre, y.add) || Intersects(x.pre, y.del) || Intersects(x.pre_neg, y.add) ||
             Intersects(x.pre_neg, y.del) || Intersects(x.add, y.del);
    };
    const bool result = !touches(ops_[a], ops_[b]) && !touches(ops_[b], ops_[a]) &&
                        (checker_ == nullptr || checker_->Commute(a, b));
    independent_[key] = result;
    return result;
  }

  bool OutOfTime() {
    if (Interrupted(options_.interrupt)) {
      stop_status_ = PlanStatus::kInterrupted;
      return true;
    }
    if (options_.time_limit_s > 0 && Seconds(start_) >= options_.time_limit_s) {
      stop_status_ = PlanStatus::kTimeout;
      return true;
    }
    return false;
  }

  double PlanTimeLimit() const {
    double limit = options_.plan_time_limit_s;
    if (options_.time_limit_s > 0) {
      const double left = std::max(1e-3, options_.time_limit_s - Seconds(start_));
      limit = limit > 0 ? std::min(limit, left) : left;
    }
    return limit;
  }

  void Report() {
    if (!options_.progress) return;
    const PlanSummary& s = result_.summary;
    options_.progress(PlanProgress{.length = layer_,
                                   .nodes_expanded = s.nodes_expanded,
                                   .prefixes_filtered = s.prefixes_filtered,
                                   .plans_searched = s.plans_searched});
  }

  void Trace(const char* what, std::span<const int> actions, const std::string& verdict,
             bool filtered, double time_s) {
    if (options_.trace) {
      options_.trace(PlanTraceEvent{.what = what,
                                    .actions = {actions.begin(), actions.end()},
                                    .verdict = verdict,
                                    .filtered = filtered,
                                    .time_s = time_s});
    }
  }

  /// Seconds since the start, where a search stopped by its limit counts as the whole limit
  /// (the time the loop balances between deeper layers and deferred plans).
  double Charged() const { return Seconds(start_) + charged_extra_s_; }

  /// Every plan up to `length` actions decided, given the deferred plans still undecided.
  int SearchedLength(int length) const {
    for (const Deferred& d : deferred_) {
      length = std::min(length, static_cast<int>(d.plan.size()) - 1);
    }
    return length;
  }

  /// The time limit of one search with the given budget (0: none), and whether the budget
  /// (rather than plan_time_limit_s or the loop's time left) is what binds it.
  std::pair<double, bool> SearchLimit(double budget) const {
    double limit = PlanTimeLimit();
    if (budget > 0 && (limit == 0 || budget < limit)) return {budget, true};
    return {limit, false};
  }

  /// One geometric search of `plan` (geometric actions `projection`) with `budget`, recorded
  /// in the summary, the trace and the verdicts; a search its budget stopped is deferred.
  /// Returns the visit's found/stop flags.
  Visit SearchPlan(const std::vector<int>& plan, const std::vector<int>& projection,
                   double budget) {
    PlanSummary& s = result_.summary;
    Visit v;
    const auto [limit, budget_binds] = SearchLimit(budget);
    const Clock::time_point t = Clock::now();
    const PlanVerdict verdict = checker_->CheckPlan(plan, limit);
    const double dt = Seconds(t);
    s.search_time_s += dt;
    // A search its limit stopped is charged the whole limit, also when it returned early.
    if (verdict == PlanVerdict::kOutOfTime) charged_extra_s_ += std::max(0.0, limit - dt);
    const auto trace = [&](const char* verdict_text) {
      if (options_.trace) {
        options_.trace(
            PlanTraceEvent{.what = "plan", .actions = plan, .verdict = verdict_text, .time_s = dt});
      }
    };
    switch (verdict) {
      case PlanVerdict::kSolved:
        trace("solved");
        v.found = true;
        result_.plan = plan;
        break;
      case PlanVerdict::kRejected:
        plan_verdicts_[projection] = verdict;
        // (Validate: by-search filtering implies the adaptive prefix filter.)
        if (const int culprit = checker_->RejectedPrefix();
            options_.prefix_filter_by_search && culprit > 0) {
          // The plan's filtering was inconsistent: a prefix refutation, found by the search.
          trace("inconsistent");
          ++s.prefixes_pruned;
          v.cut = culprit - 1;
          break;
        }
        trace("rejected");
        ++s.plans_rejected;
        break;
      case PlanVerdict::kOutOfTime:
        if (budget_binds) {
          trace("deferred");
          ++s.plans_deferred;
          plan_verdicts_[projection] = verdict;
          deferred_.push_back(Deferred{.plan = plan, .projection = projection, .budget = limit});
          break;
        }
        // Stopped by plan_time_limit_s or the loop's own limit: undecided for good.
        [[fallthrough]];
      case PlanVerdict::kUndecided:
        trace("undecided");
        ++s.plans_undecided;
        undecided_ = true;
        plan_verdicts_[projection] = PlanVerdict::kUndecided;
        break;
      case PlanVerdict::kInterrupted:
        trace("interrupted");
        stop_status_ = PlanStatus::kInterrupted;
        v.stop = true;
        break;
    }
    Report();
    return v;
  }

  /// Searches the deferred plans again, each with twice its last budget, in passes over them
  /// in the order they were deferred, until none is left or `allowance_s` seconds were spent
  /// (checked between searches; infinite: until every one is decided).
  Visit RetryDeferred(double allowance_s) {
    Visit v;
    const double start = Charged();
    const auto spent = [&] { return Charged() - start; };
    while (!deferred_.empty() && !v.found && !v.stop) {
      // SearchPlan appends the plans deferred again to deferred_: they wait for the next pass.
      std::deque<Deferred> queue = std::move(deferred_);
      deferred_.clear();
      while (!queue.empty()) {
        if (OutOfTime()) {
          v.stop = true;
          break;
        }
        if (spent() >= allowance_s) break;
        const Deferred d = std::move(queue.front());
        queue.pop_front();
        ++result_.summary.plan_retries;
        v = SearchPlan(d.plan, d.projection, 2 * d.budget);
        if (v.found || v.stop) break;
      }
      // The plans not retried in this pass first, in their order, then those deferred again.
      for (Deferred& d : deferred_) queue.push_back(std::move(d));
      deferred_ = std::move(queue);
      if (spent() >= allowance_s) break;
    }
    return v;
  }

  /// A complete plan of the layer's length: the geometric search decides, unless a no-good or
  /// an earlier verdict on the same geometric actions already did.
  Visit Candidate() {
    PlanSummary& s = result_.summary;
    ++s.candidates;
    Visit v;
    v.goal_seen = true;
    if (checker_ == nullptr) {
      v.found = true;
      result_.plan = path_;
      return v;
    }
    if (const auto it = plan_verdicts_.find(projection_); it != plan_verdicts_.end()) {
      ++s.plans_known;
      v.geo_pruned = true;
      return v;
    }
    if (options_.prefix_filter && options_.adaptive_prefix_filter &&
        !options_.prefix_filter_by_search) {
      // On demand: the prefixes of this plan not filtered yet, shortest first (the first
      // inconsistent one prunes the most).
      for (std::size_t i = 0; i < path_.size(); ++i) {
        if (checked_[i]) continue;
        checked_[i] = true;
        if (FilterCuts(i + 1)) {
          v.geo_pruned = true;
          v.cut = static_cast<int>(i);
          return v;
        }
      }
    }
    ++s.plans_searched;
    const Visit searched = SearchPlan(path_, projection_, options_.plan_budget_s);
    v.found = searched.found;
    v.stop = searched.stop;
    v.cut = searched.cut;
    v.geo_pruned = !v.found && !v.stop;
    return v;
  }

  /// Whether the geometry cuts the prefix path_ (whose last action is geometric) as soon as
  /// it is built: a refuted plan is a prefix of it, or its filtering is inconsistent. With
  /// adaptive prefix filtering only the checker's memory is asked; a prefix it does not know
  /// is left unchecked (checked_.back() false) until a candidate below it is met.
  bool GeometryCuts() {
    PlanSummary& s = result_.summary;
    if (const auto it = plan_verdicts_.find(projection_);
        it != plan_verdicts_.end() && it->second == PlanVerdict::kRejected) {
      ++s.plans_known;
      return true;
    }
    if (!options_.prefix_filter) return false;
    if (options_.adaptive_prefix_filter) {
      const std::optional<PrefixVerdict> known = checker_->KnownPrefix(path_);
      if (!known) {
        checked_.back() = false;
        return false;
      }
      ++s.prefixes_checked;
      const bool cut = *known == PrefixVerdict::kInconsistent;
      if (cut) ++s.prefixes_pruned;
      Trace("prefix", path_, cut ? "inconsistent" : "consistent", false, 0);
      return cut;
    }
    return FilterCuts(path_.size());
  }

  /// Asks the checker about the prefix of path_ of `length` actions (its last one geometric);
  /// true when it is inconsistent.
  bool FilterCuts(std::size_t length) {
    PlanSummary& s = result_.summary;
    const std::span<const int> prefix(path_.data(), length);
    const Clock::time_point t = Clock::now();
    bool filtered = false;
    ++s.prefixes_checked;
    const PrefixVerdict verdict = checker_->CheckPrefix(prefix, &filtered);
    const double dt = Seconds(t);
    s.filter_time_s += dt;
    if (filtered) ++s.prefixes_filtered;
    const bool cut = verdict == PrefixVerdict::kInconsistent;
    if (cut) ++s.prefixes_pruned;
    Trace("prefix", prefix, cut ? "inconsistent" : "consistent", filtered, dt);
    if (filtered) Report();
    return cut;
  }

  Visit Dfs(const State& state, int depth, int bound, int last) {
    PlanSummary& s = result_.summary;
    Visit v;
    if (OutOfTime()) {
      v.stop = true;
      return v;
    }
    const bool goal = IsGoal(state);
    if (depth == bound) {
      if (goal) return Candidate();
      return v;
    }
    v.goal_seen = goal;
    // With the geometry: a plan below a goal state extends the shorter plan that ends here,
    // a candidate of an earlier layer, which has no instantiation if the longer one has none
    // (the longer one instantiates it first). That plan was solved (the loop would have
    // stopped), refuted (so is every extension), or deferred, to be decided by its retries: if
    // it is executable it is the shorter answer. Nothing below needs a search.
    if (goal && checker_ != nullptr) {
      ++s.pruned_goal;
      return v;
    }
    const int remaining = bound - depth;
    std::pair<State, int> key;
    if (options_.dead_end_memory) {
      key = {state, options_.partial_order_reduction ? last : -1};
      if (const auto it = dead_.find(key); it != dead_.end() && it->second >= remaining) {
        ++s.pruned_dead_end;
        return v;
      }
    }
    ++s.nodes_expanded;
    for (std::size_t i = 0; i < ops_.size(); ++i) {
      const int a = static_cast<int>(i);
      const Op& op = ops_[i];
      if (!Applicable(state, op)) continue;
      if (options_.partial_order_reduction && last >= 0 && a < last && Independent(last, a)) {
        ++s.pruned_order;
        continue;
      }
      ++s.nodes_generated;
      State next = Apply(state, op);
      if (options_.hmax_pruning) {
        const int h = Hmax(next);
        if (h < 0 || depth + 1 + h > bound) {
          ++s.pruned_hmax;
          continue;
        }
      }
      path_.push_back(a);
      checked_.push_back(true);  // a symbolic action has nothing to filter
      bool cut = false;
      if (geometric_[i]) {
        projection_.push_back(a);
        cut = GeometryCuts();
      }
      Visit child;
      if (cut) {
        child.geo_pruned = true;
      } else {
        child = Dfs(next, depth + 1, bound, a);
      }
      path_.pop_back();
      checked_.pop_back();
      if (geometric_[i]) projection_.pop_back();
      if (child.found || child.stop) return child;
      if (child.cut >= 0 && child.cut < depth) {
        // An inconsistent prefix above this node: unwind to it.
        v.geo_pruned = true;
        v.cut = child.cut;
        return v;
      }
      v.goal_seen = v.goal_seen || child.goal_seen;
      v.geo_pruned = v.geo_pruned || child.geo_pruned;
    }
    // A subtree the geometry did not touch and with no goal state in it is a symbolic dead
    // end within `remaining` steps; a later visit with no more steps left can skip it.
    if (options_.dead_end_memory && !v.goal_seen && !v.geo_pruned) {
      int& known = dead_[key];
      known = std::max(known, remaining);
    }
    return v;
  }

  PlanResult Finish() {
    PlanSummary& s = result_.summary;
    s.time_s = Seconds(start_);
    s.task_time_s = std::max(0.0, s.time_s - s.filter_time_s - s.search_time_s);
    s.cpu_time_s = ThreadCpuSeconds() - start_cpu_s_;
    return std::move(result_);
  }

  const pddl::GroundTask& task_;
  GeometricChecker* checker_;
  const PlanOptions& options_;
  std::size_t words_;
  std::vector<Op> ops_;
  std::vector<std::vector<int>> uses_;  // atom -> actions with it as a precondition
  std::vector<bool> geometric_;
  std::vector<int> cost_;
  std::vector<int> counter_;
  std::map<std::pair<int, int>, bool> independent_;
  std::unordered_map<std::pair<State, int>, int, StateKeyHash> dead_;
  std::map<std::vector<int>, PlanVerdict> plan_verdicts_;  // by geometric projection
  /// A plan whose search its time budget stopped, to be searched again.
  struct Deferred {
    std::vector<int> plan;
    std::vector<int> projection;
    double budget = 0;  ///< the last budget it was given
  };
  std::deque<Deferred> deferred_;
  double charged_extra_s_ = 0;  // see Charged()
  std::vector<int> path_;
  std::vector<int> projection_;  // the geometric actions of path_
  /// Parallel to path_: false for a geometric action whose prefix has not been asked about
  /// yet (adaptive prefix filtering).
  std::vector<bool> checked_;
  int layer_ = 0;
  bool undecided_ = false;
  PlanStatus stop_status_ = PlanStatus::kTimeout;
  Clock::time_point start_;
  double start_cpu_s_ = 0;
  PlanResult result_;
};

}  // namespace

std::string_view ToString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kInfeasible:
      return "infeasible";
    case PlanStatus::kUndecided:
      return "undecided";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

void PlanOptions::Validate() const {
  if (max_length < 0) throw InputError("PlanOptions", 0, "max_length", "must be >= 0");
  if (!(time_limit_s >= 0)) throw InputError("PlanOptions", 0, "time_limit_s", "must be >= 0");
  if (!(plan_time_limit_s >= 0)) {
    throw InputError("PlanOptions", 0, "plan_time_limit_s", "must be >= 0");
  }
  if (!(plan_budget_s >= 0)) throw InputError("PlanOptions", 0, "plan_budget_s", "must be >= 0");
  if (prefix_filter_by_search && !(prefix_filter && adaptive_prefix_filter)) {
    throw InputError("PlanOptions", 0, "prefix_filter_by_search",
                     "needs the adaptive prefix filter: not with no_prefix_filter or "
                     "eager_prefix_filter");
  }
}

double PlanSummary::RejectedWithoutSearch() const {
  const int total = prefixes_pruned + plans_rejected + plans_undecided;
  return total == 0 ? 0.0 : static_cast<double>(prefixes_pruned) / total;
}

std::string PlanSummary::BriefReport() const {
  std::string out = fmt::format("{}: {}\n", ToString(status), message);
  out += fmt::format(
      "  task: {} nodes expanded, {} generated (pruned: {} by h^max, {} by the canonical order, "
      "{} dead ends, {} below a goal state)\n",
      nodes_expanded, nodes_generated, pruned_hmax, pruned_order, pruned_dead_end, pruned_goal);
  out += fmt::format(
      "  geometry: {} prefixes checked, {} filtered, {} pruned; {} candidate plans, {} searched "
      "({} rejected, {} undecided), {} answered by no-goods; {} searches deferred by their "
      "budget, {} retried; {:.0f}% rejected without search\n",
      prefixes_checked, prefixes_filtered, prefixes_pruned, candidates, plans_searched,
      plans_rejected, plans_undecided, plans_known, plans_deferred, plan_retries,
      100 * RejectedWithoutSearch());
  out += fmt::format(
      "  time: {:.3f} s (task {:.3f} s, filtering {:.3f} s, search {:.3f} s; CPU {:.3f} s)\n",
      time_s, task_time_s, filter_time_s, search_time_s, cpu_time_s);
  for (const LayerStats& l : layers) {
    out += fmt::format("  length {}: {} nodes, {} candidates, {:.3f} s\n", l.length,
                       l.nodes_expanded, l.candidates, l.time_s);
  }
  out.pop_back();
  return out;
}

PlanResult Plan(const pddl::GroundTask& task, GeometricChecker* checker,
                const PlanOptions& options) {
  options.Validate();
  return Searcher(task, checker, options).Run();
}

int InitialHmax(const pddl::GroundTask& task) {
  const PlanOptions options;
  return Searcher(task, nullptr, options).InitialHmax();
}

}  // namespace ctamp::task
