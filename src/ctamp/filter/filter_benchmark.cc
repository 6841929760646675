// FilterDomain on networks shaped like §VIII-A (Fig. 15): 7 objects x 4 initial variables,
// +4 variables per pick, +8 per place, +9 per stack; grasp boxes with a height equality,
// transfer rows (2), placement boxes, stack equalities (3) with their k, one C_K per TCP from a
// fake map of planes (constant bounds over boxes wider than 0.1 m, planes through the box
// centre otherwise; reachable within [-2.5, 2.5]^3). Each speed-up off against all on, initial
// filtering against one search step (action 1's variables fixed, the rest as the initial filtering
// left them), with and without the FilterCache of the initial filtering.
//
//   build-filter/bench/filter_benchmark --benchmark_filter=Scaling
//   build-filter/bench/filter_benchmark --benchmark_filter=Tricks
//   build-filter/bench/filter_benchmark --benchmark_filter=StackingSequence

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/constraints/build_network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

class PlaneMap final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    LinearBounds b;
    b.feasible = (box.hi.array() >= -2.5).all() && (box.lo.array() <= 2.5).all();
    if (!b.feasible) return b;
    if (!box.lo.allFinite() || !box.hi.allFinite() || box.Size().maxCoeff() > 0.1) {
      b.m_lo = -2 * kPi;
      b.m_hi = 2 * kPi;
      return b;
    }
    const Eigen::Vector3d c = 0.5 * (box.lo + box.hi);
    b.n_lo = {1.1, -0.6, 0.4};
    b.m_lo = 0.5 * c.x() - 1.0 - b.n_lo.dot(c);
    b.n_hi = {0.7, 0.9, -0.3};
    b.m_hi = 0.5 * c.x() + 1.5 - b.n_hi.dot(c);
    return b;
  }
};

struct Synthetic {
  ConstraintNetwork net;
};

class Builder {
 public:
  int Var(const std::string& name, double lo, double hi, int action) {
    net.variables.push_back({.name = name, .lo = lo, .hi = hi, .action = action});
    return static_cast<int>(net.variables.size()) - 1;
  }
  void Row(std::vector<LinearRow::Term> t, double lo, double hi, ConstraintKind kind, int action,
           std::string label) {
    net.rows.push_back({.terms = std::move(t),
                        .lo = lo,
                        .hi = hi,
                        .kind = kind,
                        .action = action,
                        .label = std::move(label)});
  }
  std::array<int, 4> Pose(const std::string& who, int action) {
    std::array<int, 4> v;
    const char* axes[] = {"x", "y", "z", "gamma"};
    for (int c = 0; c < 4; ++c) {
      v[c] = Var(who + "." + axes[c] + "@" + std::to_string(action), -10, 10, action);
    }
    return v;
  }
  void Grasp(const std::array<int, 4>& tcp, const std::array<int, 4>& obj, int action) {
    for (int c = 0; c < 3; ++c) {
      const double lo = c < 2 ? -0.02 : 0.1, hi = c < 2 ? 0.02 : 0.1;
      Row({{tcp[c], 1}, {obj[c], -1}}, lo, hi, ConstraintKind::kGrasp, action, "C_G");
    }
    net.kinematic.push_back({.arm = Arm::kLeft,
                             .pair = "top/Oz1",
                             .vars = {tcp[0], tcp[1], tcp[2], tcp[3]},
                             .action = action});
    net.actions.push_back({.arm = Arm::kLeft, .tcp = tcp, .object = {-1, -1, -1, -1}});
  }

  ConstraintNetwork net;
};

// `stacking` false: pick-place of objects 0, 1, 2, ... (re-picking after the 7th);
// true: pick-place object 0, then pick object i and stack it on object i - 1.
ConstraintNetwork MakeNetwork(int num_actions, bool stacking) {
  Builder b;
  std::vector<std::array<int, 4>> pose;
  for (int i = 0; i < 7; ++i) {
    const double p[4] = {0.5 + 0.1 * (i % 3), -0.3 + 0.1 * i, 0.8, 0.3 * i};
    std::array<int, 4> v;
    for (int c = 0; c < 4; ++c) v[c] = b.Var("o" + std::to_string(i) + ".v@0", p[c], p[c], 0);
    pose.push_back(v);
  }
  std::array<int, 4> grasp_tcp{};
  std::array<int, 4> grasp_obj{};
  for (int a = 1; a <= num_actions; ++a) {
    const bool pick = a % 2 == 1;
    const int pair = (a - 1) / 2;
    const int o = stacking ? pair % 7 : pair % 7;
    const auto tcp = b.Pose("tcp", a);
    if (pick) {
      b.Grasp(tcp, pose[o], a);
      grasp_tcp = tcp;
      grasp_obj = pose[o];
      continue;
    }
    const auto obj = b.Pose("o" + std::to_string(o), a);
    b.Grasp(tcp, obj, a);
    b.Row({{tcp[3], 1}, {grasp_tcp[3], -1}, {obj[3], -1}, {grasp_obj[3], 1}}, 0, 0,
          ConstraintKind::kTransfer, a, "C_T");
    if (stacking && pair > 0) {
      const auto& below = pose[(pair - 1) % 7];
      for (int c = 0; c < 3; ++c) {
        const double off = c == 2 ? 0.08 : 0.0;
        b.Row({{obj[c], 1}, {below[c], -1}}, off, off, ConstraintKind::kStack, a, "C_S");
      }
      const int k = b.Var("k@" + std::to_string(a), 0, 0, a);  // one copy of §VI-D
      b.Row({{obj[3], 1}, {below[3], -1}, {k, -2 * kPi}}, 0, 0, ConstraintKind::kStack, a,
            "C_S gamma");
    } else {
      b.Row({{obj[0], 1}}, 0.4, 0.8, ConstraintKind::kPlacement, a, "C_P x");
      b.Row({{obj[1], 1}}, -0.5, 0.5, ConstraintKind::kPlacement, a, "C_P y");
      b.Row({{obj[2], 1}}, 0.8, 0.8, ConstraintKind::kPlacement, a, "C_P z");
    }
    b.net.actions.back().object = obj;
    pose[o] = obj;
  }
  return std::move(b.net);
}

FilterOptions Variant(int v) {
  switch (v) {
    case 0:
      return {};
    case 1:
      return {.propagate = false};
    case 2:
      return {.eliminate_fixed = false};
    case 3:
      return {.substitute_equalities = false};
    case 4:
      return {.split_components = false};
    case 5:
      return {.warm_start = false};
    case 6:
      return {.skip_certified = false};
    case 7:
      return {.stop_when_kinematics_unchanged = false};
    default:
      return {.propagate = false,
              .eliminate_fixed = false,
              .substitute_equalities = false,
              .split_components = false,
              .warm_start = false,
              .skip_certified = false,
              .stop_when_kinematics_unchanged = false};
  }
}
const char* VariantName(int v) {
  static const char* const kNames[] = {"all_on",          "no_propagation", "no_fixed_elim",
                                       "no_equalities",   "no_components",  "no_warm_start",
                                       "no_certificates", "no_early_stop",  "plain_obbt"};
  return kNames[v];
}

// A search step: action 1's TCP (a pick) fixed at a point of its filtered box, by default the
// centre (`at` 0.5 of each interval).
Domain SearchStep(const ConstraintNetwork& net, const Domain& filtered, double at = 0.5) {
  Domain d = filtered;
  for (int v : net.actions.at(0).tcp) {
    const double point = d.lo[v] + at * (d.hi[v] - d.lo[v]);
    d.lo[v] = d.hi[v] = point;
  }
  return d;
}

void Report(benchmark::State& state, const ConstraintNetwork& net, const FilterSummary& s) {
  state.counters["N"] = static_cast<double>(net.variables.size());
  state.counters["rows"] = static_cast<double>(net.rows.size() + 2 * net.kinematic.size());
  state.counters["LPs"] = s.lp_solves;
  state.counters["passes"] = s.passes;
  state.counters["consistent"] = s.consistent();
}

const char* PhaseName(int phase) {
  return phase == 0 ? " initial" : phase == 1 ? " search" : " search+cache";
}

// Args: actions, stacking (0/1), variant, phase (0 initial, 1 search step, 2 search step with
// the FilterCache that the initial filtering filled).
void Run(benchmark::State& state) {
  const int actions = static_cast<int>(state.range(0));
  const bool stacking = state.range(1) != 0;
  const FilterOptions options = Variant(static_cast<int>(state.range(2)));
  const int phase = static_cast<int>(state.range(3));
  const ConstraintNetwork net = MakeNetwork(actions, stacking);
  PlaneMap map;
  FilterCache cache;
  Domain start = InitialDomain(net);
  if (phase > 0) {
    Domain filtered = start;
    if (!FilterDomain(net, map, options, &filtered, phase == 2 ? &cache : nullptr).consistent()) {
      state.SkipWithError("initial filtering inconsistent");
      return;
    }
    start = SearchStep(net, filtered);
  }
  FilterSummary last;
  for (auto _ : state) {
    if (phase == 2) {
      // A first search step: the cache holds exactly what the initial filtering left
      // (repeating the same step would find its own result in the cache).
      state.PauseTiming();
      cache.Clear();
      Domain filtered = InitialDomain(net);
      (void)FilterDomain(net, map, options, &filtered, &cache);
      state.ResumeTiming();
    }
    Domain d = start;
    last = FilterDomain(net, map, options, &d, phase == 2 ? &cache : nullptr);
    benchmark::DoNotOptimize(d.lo.data());
  }
  Report(state, net, last);
  state.SetLabel(std::string(stacking ? "stacking " : "pick_place ") +
                 VariantName(static_cast<int>(state.range(2))) + PhaseName(phase));
}

void ScalingArgs(benchmark::internal::Benchmark* b) {
  for (int stacking : {0, 1}) {
    for (int actions : {2, 4, 6, 8, 10, 14, 20}) {
      for (int variant : {0, 8}) {
        for (int phase : {0, 1}) b->Args({actions, stacking, variant, phase});
      }
      b->Args({actions, stacking, 0, 2});
    }
  }
}
void TricksArgs(benchmark::internal::Benchmark* b) {
  for (int stacking : {0, 1}) {
    for (int variant = 0; variant <= 8; ++variant) {
      for (int phase : {0, 1}) b->Args({10, stacking, variant, phase});
    }
  }
}

void Scaling(benchmark::State& state) { Run(state); }
void Tricks(benchmark::State& state) { Run(state); }
BENCHMARK(Scaling)->Apply(ScalingArgs)->Unit(benchmark::kMillisecond);
BENCHMARK(Tricks)->Apply(TricksArgs)->Unit(benchmark::kMillisecond);

// The shipped stacking sequence (data/sequences/stacking.txt, 6 actions, 2 stacks: 9
// domains) built by BuildNetwork, with the plane map: FilterDomainList over all domains,
// then one search step on the first surviving domain. Args: variant, phase.
void StackingSequence(benchmark::State& state) {
  const Scene scene = LoadScene(std::string(CTAMP_DATA_DIR) + "/scenes/stacking.yaml");
  const Sequence seq = LoadSequence(std::string(CTAMP_DATA_DIR) + "/sequences/stacking.txt", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  const FilterOptions options = Variant(static_cast<int>(state.range(0)));
  const int phase = static_cast<int>(state.range(1));
  PlaneMap map;
  FilterCache cache;
  FilterCache* memory = phase == 2 ? &cache : nullptr;
  DomainList start = InitialDomains(net);
  if (phase > 0) {
    if (!FilterDomainList(net, map, options, &start, memory).consistent()) {
      state.SkipWithError("initial filtering inconsistent");
      return;
    }
    // The first step that is consistent (a search step that fails at once would time only
    // the inconsistency exit): the centre of the first surviving domain's box, else a
    // quarter or three quarters along it, else the next domain.
    const auto first_consistent_step = [&]() -> std::optional<Domain> {
      for (const Domain& d : start) {
        for (const double at : {0.5, 0.25, 0.75}) {
          const Domain step = SearchStep(net, d, at);
          DomainList probe{step};
          if (FilterDomainList(net, map, options, &probe).consistent()) return step;
        }
      }
      return std::nullopt;
    };
    const std::optional<Domain> step = first_consistent_step();
    if (!step) {
      state.SkipWithError("no consistent search step");
      return;
    }
    start = {*step};
  }
  FilterSummary last;
  for (auto _ : state) {
    if (phase == 2) {  // as in Run: the cache of the initial filtering only
      state.PauseTiming();
      cache.Clear();
      DomainList initial = InitialDomains(net);
      (void)FilterDomainList(net, map, options, &initial, &cache);
      state.ResumeTiming();
    }
    DomainList list = start;
    last = FilterDomainList(net, map, options, &list, memory);
    benchmark::DoNotOptimize(list.data());
  }
  Report(state, net, last);
  state.counters["domains"] = static_cast<double>(start.size());
  state.counters["kept"] = last.domains_kept;
  state.SetLabel(std::string(VariantName(static_cast<int>(state.range(0)))) + PhaseName(phase));
}
BENCHMARK(StackingSequence)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7, 8}, {0, 1}})
    ->Args({0, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctamp
