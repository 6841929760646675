#include "ctamp/task/loop.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <set>
#include <sstream>

#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/search/placements.h"
#include "ctamp/task/domain.h"

namespace ctamp::task {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  std::string t;
  while (in >> t) tokens.push_back(t);
  return tokens;
}

// The objects whose constraint rows an action of the sequence language touches
// (constraints/build_network.cc): the manipulated object, and for stack the object below (C_S),
// for the pours the recipient (C_Pour1). Token positions as in docs/formats/sequence.md.
std::vector<std::string> TouchedObjects(const std::vector<std::string>& t) {
  const std::string& kind = t[0];
  if (kind == "move_away") return {};
  if (kind == "place" && t.size() > 5) return {t[5]};
  if (kind == "stack" && t.size() > 5) return {t[5], t[3]};
  if ((kind == "pour_prepare" || kind == "pour") && t.size() > 4) return {t[4], t[3]};
  if (t.size() > 4) return {t[4]};
  return {};
}

PlanVerdict VerdictOf(SearchOutcome outcome) {
  switch (outcome) {
    case SearchOutcome::kSolved:
      return PlanVerdict::kSolved;
    case SearchOutcome::kRejected:
      return PlanVerdict::kRejected;
    case SearchOutcome::kCutoff:
      return PlanVerdict::kUndecided;
    case SearchOutcome::kTimeout:
      return PlanVerdict::kOutOfTime;
    case SearchOutcome::kInterrupted:
      return PlanVerdict::kInterrupted;
  }
  return PlanVerdict::kUndecided;
}

bool Consistent(const Scene& scene, const Sequence& sequence, const RobotSetup& setup,
                const SolveOptions& options) {
  const ConstraintNetwork network = BuildNetwork(scene, sequence, options.network);
  DomainList domains = InitialDomains(network);
  return FilterDomainList(network, setup.maps, options.search.filter, &domains).consistent();
}

}  // namespace

ReasonerChecker::ReasonerChecker(const pddl::GroundTask& task, const Scene& scene,
                                 const RobotSetup& setup, const SolveOptions& options,
                                 const TraceSink& search_trace, bool explain_rejections)
    : task_(task),
      scene_(scene),
      setup_(setup),
      options_(options),
      search_trace_(search_trace),
      explain_rejections_(explain_rejections) {
  info_.resize(task.actions.size());
  for (std::size_t i = 0; i < task.actions.size(); ++i) {
    const pddl::GroundAction& a = task.actions[i];
    const std::optional<std::string> line = SequenceLine(a.name, a.args, scene);
    if (!line) continue;
    info_[i].geometric = true;
    info_[i].line = *line;
    info_[i].objects = TouchedObjects(Tokens(*line));
    const std::string kind = Tokens(*line).front();
    info_[i].move_away = kind == "move_away";
    info_[i].placement = kind == "place" || kind == "stack";
  }
}

ReasonerChecker::~ReasonerChecker() = default;

bool ReasonerChecker::BlockedLast(std::span<const int> prefix) {
  CTAMP_DEMAND(!prefix.empty());
  const ActionInfo& last = info_.at(prefix.back());
  if (!last.placement) return false;
  // What BlockedPlacement reads: the action, its position among the geometric actions (the
  // instances' shift) and which objects the actions before it moved.
  std::set<std::string> moved;
  int position = 0;
  for (int a : prefix.first(prefix.size() - 1)) {
    const ActionInfo& info = info_.at(a);
    if (!info.geometric) continue;
    ++position;
    if (!info.objects.empty()) moved.insert(info.objects.front());
  }
  std::string key = std::to_string(position) + '|' + last.line;
  for (const std::string& o : moved) key += '|' + o;
  if (const auto it = blocked_.find(key); it != blocked_.end()) return it->second;
  if (!collision_) {
    collision_ = std::make_unique<FclCollisionWorld>(setup_.robot, scene_, options_.collision);
  }
  const Sequence sequence = ParseSequence(SequenceText(prefix), "<plan prefix>", scene_);
  const bool blocked = BlockedPlacement(scene_, sequence, position, options_.search, *collision_);
  blocked_[key] = blocked;
  return blocked;
}

bool ReasonerChecker::Commute(int a, int b) const {
  const ActionInfo& x = info_.at(a);
  const ActionInfo& y = info_.at(b);
  if (!x.geometric || !y.geometric) return true;
  return !x.move_away && !y.move_away;
}

bool ReasonerChecker::IsGeometric(int action) const { return info_.at(action).geometric; }

const std::string& ReasonerChecker::Line(int action) const { return info_.at(action).line; }

std::string ReasonerChecker::SequenceText(std::span<const int> actions) const {
  std::string text;
  for (int a : actions) {
    if (info_.at(a).geometric) text += info_[a].line + '\n';
  }
  return text;
}

std::string ReasonerChecker::ComponentText(std::span<const int> prefix) const {
  CTAMP_DEMAND(!prefix.empty());
  const ActionInfo& last = info_.at(prefix.back());
  if (last.objects.empty()) return {};
  // Union-find over the objects of the prefix: an action's objects share its rows.
  std::map<std::string, std::string> parent;
  const auto find = [&](std::string x) {
    while (parent.contains(x) && parent[x] != x) x = parent[x];
    return x;
  };
  for (int a : prefix) {
    const std::vector<std::string>& objects = info_.at(a).objects;
    for (const std::string& o : objects) {
      if (!parent.contains(o)) parent[o] = o;
    }
    for (std::size_t k = 1; k < objects.size(); ++k) {
      const std::string r0 = find(objects[0]);
      const std::string rk = find(objects[k]);
      if (r0 != rk) parent[rk] = r0;
    }
  }
  const std::string root = find(last.objects[0]);
  std::string text;
  for (int a : prefix) {
    const ActionInfo& info = info_.at(a);
    if (!info.objects.empty() && find(info.objects[0]) == root) text += info.line + '\n';
  }
  return text;
}

// Why filtering the component is enough: the network of a prefix is the disjoint union of the
// networks of its components (no row links two objects that no stack or pour links, and the
// kinematic rows belong to one TCP variable set), so it is consistent iff each component is.
// Every other component is unchanged since its own last action, whose prefix the planner
// checked before extending it.
PrefixVerdict ReasonerChecker::CheckPrefix(std::span<const int> prefix, bool* filtered) {
  *filtered = false;
  if (BlockedLast(prefix)) return PrefixVerdict::kInconsistent;
  const std::string text = ComponentText(prefix);
  if (text.empty()) return PrefixVerdict::kConsistent;
  if (const auto it = component_verdicts_.find(text); it != component_verdicts_.end()) {
    return it->second ? PrefixVerdict::kConsistent : PrefixVerdict::kInconsistent;
  }
  *filtered = true;
  const Sequence sequence = ParseSequence(text, "<plan prefix>", scene_);
  const bool consistent = Consistent(scene_, sequence, setup_, options_);
  component_verdicts_[text] = consistent;
  return consistent ? PrefixVerdict::kConsistent : PrefixVerdict::kInconsistent;
}

std::optional<PrefixVerdict> ReasonerChecker::KnownPrefix(std::span<const int> prefix) {
  if (BlockedLast(prefix)) return PrefixVerdict::kInconsistent;
  const std::string text = ComponentText(prefix);
  if (text.empty()) return PrefixVerdict::kConsistent;
  const auto it = component_verdicts_.find(text);
  if (it == component_verdicts_.end()) return std::nullopt;
  return it->second ? PrefixVerdict::kConsistent : PrefixVerdict::kInconsistent;
}

PlanVerdict ReasonerChecker::CheckPlan(std::span<const int> plan, double time_limit_s) {
  const std::string text = SequenceText(plan);
  Sequence sequence = ParseSequence(text, "plan.txt", scene_);
  SolveOptions options = options_;
  // The limit is for the search proper: the set-up (the network and its initial filtering,
  // which grow with the plan) is added, estimated by the longest one so far.
  options.search.time_limit_s = time_limit_s > 0 ? time_limit_s + setup_estimate_s_ : 0;
  options.explain_rejection = explain_rejections_;
  rejected_prefix_ = 0;
  SolveReport report;
  if (sequence.actions.empty()) {
    // Nothing geometric to do: the plan is executable as it stands.
    report.result.summary.outcome = SearchOutcome::kSolved;
    report.result.summary.message = "no geometric action";
  } else {
    report = SolveSequence(setup_, scene_, sequence, options, search_trace_);
    setup_estimate_s_ = std::max(setup_estimate_s_, report.result.summary.overhead_s);
  }
  const PlanVerdict verdict = VerdictOf(report.result.summary.outcome);
  if (const int culprit = report.result.summary.culprit_action;
      verdict == PlanVerdict::kRejected && culprit > 0) {
    // The culprit-th geometric action of the plan ends its shortest inconsistent prefix; its
    // component is inconsistent (the prefix before it is consistent, so are its components).
    int seen = 0;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      if (info_.at(plan[i]).geometric && ++seen == culprit) {
        rejected_prefix_ = static_cast<int>(i) + 1;
        break;
      }
    }
    const std::string component = ComponentText(plan.first(rejected_prefix_));
    if (!component.empty()) component_verdicts_[component] = false;
  }
  if (verdict == PlanVerdict::kSolved) {
    solved_sequence_ = std::move(sequence);
    solved_report_ = std::move(report);
  }
  return verdict;
}

LoopResult RunPlanningLoop(const pddl::GroundTask& task, const Scene& scene,
                           const RobotSetup& setup, const LoopOptions& options,
                           const TraceSink& search_trace) {
  options.solve.search.Validate();
  options.plan.Validate();
  ReasonerChecker checker(
      task, scene, setup, options.solve, search_trace,
      options.plan.prefix_filter_by_search && UsesNetwork(options.solve.search.algorithm));
  LoopResult result;
  result.plan = Plan(task, &checker, options.plan);
  for (int a : result.plan.plan) result.plan_text.push_back(pddl::PlanText(task.actions[a]));
  if (result.plan.summary.status == PlanStatus::kSolved) {
    result.sequence = checker.solved_sequence();
    result.solve = checker.solved_report();
  }
  return result;
}

CandidatesResult EvaluateCandidates(const std::vector<Candidate>& candidates, const Scene& scene,
                                    const RobotSetup& setup, const SolveOptions& options,
                                    double time_limit_s) {
  const Clock::time_point start = Clock::now();
  CandidatesResult result;
  // Known no-goods: sequence texts (geometric lines) no executable plan starts with.
  std::vector<std::string> no_goods;
  const auto lines_of = [](const Sequence& s, int n) {
    std::string text;
    for (int i = 0; i < n; ++i) text += s.actions[i].text + '\n';
    return text;
  };
  // Map every candidate first, so that a malformed one is reported before any search.
  std::vector<Sequence> sequences;
  for (const Candidate& c : candidates)
    sequences.push_back(SequenceFromPlan(c.steps, scene, c.file));
  const bool saf = options.search.algorithm == Algorithm::kSaf;
  std::unique_ptr<FclCollisionWorld> collision;
  if (saf) collision = std::make_unique<FclCollisionWorld>(setup.robot, scene, options.collision);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Clock::time_point t = Clock::now();
    CandidateReport report;
    report.file = candidates[i].file;
    const Sequence& sequence = sequences[i];
    const int n = static_cast<int>(sequence.actions.size());
    if (result.solved_index >= 0) {
      report.verdict = "not-evaluated";
      result.candidates.push_back(report);
      continue;
    }
    for (int k = 1; k <= n && report.verdict.empty(); ++k) {
      const std::string prefix = lines_of(sequence, k);
      for (const std::string& bad : no_goods) {
        if (bad == prefix) {
          report.verdict = "rejected-by-no-good";
          report.culprit = k;
        }
      }
    }
    if (report.verdict.empty() && saf && n > 0) {
      if (const int blocked = FirstBlockedPlacement(scene, sequence, options.search, *collision);
          blocked > 0) {
        report.verdict = "rejected-by-filter";
        report.culprit = blocked;
        no_goods.push_back(lines_of(sequence, blocked));
      }
    }
    if (report.verdict.empty() && saf && n > 0) {  // not blocked: filtered
      ++result.filtered;
      if (!Consistent(scene, sequence, setup, options)) {
        const Culprit culprit =
            FindCulprit(scene, sequence, setup.maps, options.network, options.search.filter);
        result.filtered += culprit.filterings;
        report.verdict = "rejected-by-filter";
        report.culprit = culprit.action > 0 ? culprit.action : n;
        no_goods.push_back(lines_of(sequence, report.culprit));
      }
    }
    if (report.verdict.empty()) {
      SolveOptions solve = options;
      if (time_limit_s > 0) {
        solve.search.time_limit_s = std::max(1e-3, time_limit_s - Seconds(start));
      }
      SolveReport solved;
      if (n == 0) {
        solved.result.summary.outcome = SearchOutcome::kSolved;
      } else {
        solved = SolveSequence(setup, scene, sequence, solve);
      }
      switch (VerdictOf(solved.result.summary.outcome)) {
        case PlanVerdict::kSolved:
          report.verdict = "solved";
          result.solved_index = static_cast<int>(i);
          result.sequence = sequence;
          result.solve = std::move(solved);
          break;
        case PlanVerdict::kRejected:
          report.verdict = "rejected-by-search";
          no_goods.push_back(lines_of(sequence, n));
          break;
        case PlanVerdict::kUndecided:
        case PlanVerdict::kOutOfTime:
          report.verdict = "undecided";
          break;
        case PlanVerdict::kInterrupted:
          report.verdict = "interrupted";
          break;
      }
    }
    report.time_s = Seconds(t);
    result.candidates.push_back(report);
    if (report.verdict == "interrupted") break;
  }
  result.time_s = Seconds(start);
  return result;
}

}  // namespace ctamp::task
