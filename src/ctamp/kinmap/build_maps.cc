#include "ctamp/kinmap/build_maps.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <span>
#include <thread>

#include "ctamp/common/build_info.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/common/progress.h"
#include "ctamp/geometry/orientation.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
// Cells per work item: small enough to balance the very uneven cost of cells (unreachable
// cells that fail only on joint limits cost far more than the rest), large enough to keep the
// shared counter cold.
constexpr int kCellsPerItem = 4;

float RoundDown(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

float RoundUp(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

struct WorkCell {
  int arm;
  int cell;
};

// How a pair's arcs follow from an earlier pair's: Rot(a_p, gamma) R_p = Rot(a_q, gamma') R_q
// with gamma' = gamma + delta (same axis) or gamma' = delta - gamma (reversed axis).
struct PairSource {
  int pair = -1;  // -1: tested itself
  bool reversed = false;
  double delta = 0;
};

std::optional<PairSource> RelatePairs(const MapPair& p, const MapPair& q) {
  const double dot = p.axis.dot(q.axis);
  if (std::abs(std::abs(dot) - 1) > 1e-12) return std::nullopt;
  // R_p R_q^T must be a rotation about a_q: Rot(a_q, delta).
  const Eigen::Matrix3d D = p.R_p * q.R_p.transpose();
  const Eigen::Vector3d u = q.axis;
  if ((D * u - u).norm() > 1e-12) return std::nullopt;
  const Eigen::Vector3d e = u.unitOrthogonal();
  const Eigen::Vector3d De = D * e;
  const double delta = std::atan2(u.cross(e).dot(De), e.dot(De));
  if ((Rotation(u, delta) - D).cwiseAbs().maxCoeff() > 1e-12) return std::nullopt;
  // gamma' for q: Rot(a_p, gamma) Rot(a_q, delta) = Rot(a_q, ±gamma + delta).
  return PairSource{.pair = -1, .reversed = dot < 0, .delta = delta};
}

struct Counters {
  std::int64_t angle_tests = 0;
  std::int64_t ik_calls = 0;
};

}  // namespace

void KinmapOptions::Validate() const {
  if (!(resolution >= 0.005 && resolution <= 1.0)) {
    throw InputError("--resolution", 0, "resolution",
                     fmt::format("must be in [0.005, 1] metres, got {}", resolution));
  }
  if (!(angle_step >= 0.001 && angle_step <= kPi)) {
    throw InputError("--angle-step", 0, "angle_step",
                     fmt::format("must be in [0.001, π] radians, got {}", angle_step));
  }
  if (threads < 0 || threads > 256) {
    throw InputError("--threads", 0, "threads",
                     fmt::format("must be in [0, 256], got {}", threads));
  }
  std::set<std::string> seen;
  for (const std::string& name : pairs) {
    if (!FindMapPair(name)) {
      throw InputError("--pair", 0, "pairs", "unknown map pair '" + name + "'");
    }
    if (!seen.insert(name).second) {
      throw InputError("--pair", 0, "pairs", "map pair '" + name + "' given twice");
    }
  }
}

double KinmapSummary::CellsPerSecond() const {
  return build_time_s > 0 ? static_cast<double>(cell_tests) / build_time_s : 0.0;
}

std::string KinmapSummary::BriefReport() const {
  return fmt::format(
      "built {} pairs x 2 arms ({} tested, the rest equivalent) in {:.2f} s on {} threads: {} "
      "cells in reach of {} per pair, {} cell tests ({:.0f} cells/s), {} angle samples, {} IK "
      "calls ({} skipped by the wrist filter; filter left {}, right {}), {} reachable cells{}",
      pairs, tested_pairs, build_time_s, threads, cells_in_reach, cells, cell_tests,
      CellsPerSecond(), angle_tests, ik_calls, angle_tests - ik_calls,
      wrist_filter[0] ? "on" : "off", wrist_filter[1] ? "on" : "off", reachable_cells,
      mirrored
          ? fmt::format("; {} of the right arm's pairs derived from the left by mirror symmetry",
                        mirrored_pairs)
          : "");
}

namespace {

// What a build of `options` on `arms` does, before any IK call: the pairs and which of them
// are tested (per arm), the grids, the cells in reach, the angle samples.
struct BuildPlan {
  std::vector<MapPair> pairs;
  int num_pairs = 0;
  std::vector<PairSource> source;  // per pair: tested itself, or derived from an earlier pair
  std::vector<int> tested;
  int samples = 0;
  double step = 0;
  std::vector<Eigen::Matrix3d> rotations;  // per (pair, sample)
  std::array<std::vector<Eigen::Vector3d>, 2> wrist_offsets;
  std::array<MapGrid, 2> grids;
  std::array<std::vector<int>, 2> cells_in_reach;
  std::vector<PairSource> mirror_source;  // per pair: the right arm's from the left's
  std::array<std::vector<int>, 2> tested_on;
  bool mirrored = false;
  std::vector<MapBuildUnit> units;
};

BuildPlan MakePlan(const std::array<ArmSetup, 2>& arms, const KinmapOptions& options) {
  BuildPlan plan;
  for (MapPair& p : AllMapPairs()) {
    if (options.pairs.empty() ||
        std::find(options.pairs.begin(), options.pairs.end(), p.name) != options.pairs.end()) {
      plan.pairs.push_back(std::move(p));
    }
  }
  const int num_pairs = plan.num_pairs = static_cast<int>(plan.pairs.size());
  // Pairs that describe the same set of TCP orientations as an earlier pair (same axis up to
  // sign, template frames differing by a rotation about it) are not tested again: their arcs
  // follow exactly from the earlier pair's (e.g. top/Oz1 and bottom/Oz2 are one family).
  plan.source.resize(num_pairs);
  for (int p = 0; p < num_pairs; ++p) {
    for (int q = 0; q < p && plan.source[p].pair < 0; ++q) {
      if (plan.source[q].pair >= 0) continue;
      if (const auto relation = RelatePairs(plan.pairs[p], plan.pairs[q])) {
        plan.source[p] = *relation;
        plan.source[p].pair = q;
      }
    }
  }
  for (int p = 0; p < num_pairs; ++p) {
    if (plan.source[p].pair < 0) plan.tested.push_back(p);
  }
  plan.samples = AngleSampleCount(options.angle_step);
  plan.step = 2 * kPi / plan.samples;

  // Rotations per (pair, sample), and per arm the wrist-centre offsets R * p_TW.
  plan.rotations.resize(static_cast<std::size_t>(num_pairs) * plan.samples);
  for (int p = 0; p < num_pairs; ++p) {
    for (int k = 0; k < plan.samples; ++k)
      plan.rotations[p * plan.samples + k] = plan.pairs[p].RotationAt(-kPi + k * plan.step);
  }
  for (int a = 0; a < 2; ++a) {
    CTAMP_DEMAND(arms[a].make_ik != nullptr);
    CTAMP_DEMAND(arms[a].reach > 0);
    plan.grids[a] = MapGrid::Covering(arms[a].p_W_shoulder, arms[a].reach, options.resolution);
    for (int c = 0; c < plan.grids[a].CellCount(); ++c) {
      if ((plan.grids[a].Centre(c) - arms[a].p_W_shoulder).norm() <= arms[a].reach)
        plan.cells_in_reach[a].push_back(c);
    }
    if (arms[a].wrist) {
      plan.wrist_offsets[a].resize(plan.rotations.size());
      for (std::size_t r = 0; r < plan.rotations.size(); ++r) {
        plan.wrist_offsets[a][r] = plan.rotations[r] * arms[a].wrist->p_TW;
      }
    }
  }
  // Mirror symmetry: right pair P at gamma in cell (i, j, k) is the left pose M R D at the
  // mirrored cell (i, size_y - 1 - j, k), which is mirror pair V of P at -gamma; V must be a
  // tested pair up to RelatePairs.
  const std::array<MapGrid, 2>& grids = plan.grids;
  plan.mirror_source.resize(num_pairs);
  plan.tested_on = {plan.tested, plan.tested};
  if (arms[1].mirror_D && grids[1].size == grids[0].size &&
      grids[1].origin == Eigen::Vector3i(grids[0].origin.x(),
                                         -(grids[0].origin.y() + grids[0].size.y() - 1),
                                         grids[0].origin.z())) {
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    plan.tested_on[1].clear();
    for (int pr : plan.tested) {
      const MapPair image{.name = "",
                          .R_p = M * plan.pairs[pr].R_p * *arms[1].mirror_D,
                          .axis = M * plan.pairs[pr].axis};
      for (int q : plan.tested) {
        if (const auto relation = RelatePairs(image, plan.pairs[q])) {
          plan.mirror_source[pr] = *relation;
          plan.mirror_source[pr].pair = q;
          plan.mirrored = true;
          break;
        }
      }
      // Pairs whose mirror image is no pair of the build are tested on the right arm too.
      if (plan.mirror_source[pr].pair < 0) plan.tested_on[1].push_back(pr);
    }
  }
  for (int a = 0; a < 2; ++a) {
    for (int pr : plan.tested_on[a]) plan.units.push_back({.arm = a, .pair = pr});
  }
  return plan;
}

// Raw (not yet unwrapped) arcs, one slot per (arm, pair, cell).
struct RawArcs {
  std::array<std::vector<Arc>, 2> arcs;
  std::array<std::vector<std::uint8_t>, 2> reachable;

  explicit RawArcs(const BuildPlan& plan) {
    for (int a = 0; a < 2; ++a) {
      const auto n = static_cast<std::size_t>(plan.grids[a].CellCount()) * plan.num_pairs;
      arcs[a].assign(n, Arc{});
      reachable[a].assign(n, 0);
    }
  }
  std::size_t Slot(const BuildPlan& plan, int a, int pr, int cell) const {
    return static_cast<std::size_t>(pr) * plan.grids[a].CellCount() + cell;
  }
};

struct TestSummary {
  std::int64_t cell_tests = 0;
  std::int64_t angle_tests = 0;
  std::int64_t ik_calls = 0;
  int threads = 0;
};

// The exact IK test of `units` (of plan.units) at every cell in reach, into `raw`.
// @throws InterruptedError when options.interrupt is set.
TestSummary TestUnits(const BuildPlan& plan, const std::array<ArmSetup, 2>& arms,
                      const KinmapOptions& options, std::span<const MapBuildUnit> units,
                      RawArcs* raw) {
  std::array<std::vector<int>, 2> pairs_on;
  for (const MapBuildUnit& u : units) pairs_on[u.arm].push_back(u.pair);
  std::vector<WorkCell> work;
  TestSummary summary;
  for (int a = 0; a < 2; ++a) {
    if (pairs_on[a].empty()) continue;
    for (int c : plan.cells_in_reach[a]) work.push_back({a, c});
    summary.cell_tests += static_cast<std::int64_t>(plan.cells_in_reach[a].size()) *
                          static_cast<std::int64_t>(pairs_on[a].size());
  }
  int threads = options.threads;
  if (threads == 0) threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  summary.threads = threads;
  const int samples = plan.samples;

  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::vector<Counters> counters(threads);
  auto worker = [&](int t) {
    std::array<std::unique_ptr<IkSolver>, 2> ik{arms[0].make_ik(), arms[1].make_ik()};
    CTAMP_DEMAND(ik[0] != nullptr && ik[1] != nullptr);
    std::vector<std::uint8_t> feasible(samples);
    Counters& count = counters[t];
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    for (;;) {
      if (Interrupted(options.interrupt)) break;
      const std::size_t first = next.fetch_add(kCellsPerItem, std::memory_order_relaxed);
      if (first >= work.size()) break;
      const std::size_t last = std::min(work.size(), first + kCellsPerItem);
      for (std::size_t w = first; w < last; ++w) {
        const int a = work[w].arm;
        const int cell = work[w].cell;
        const Eigen::Vector3d p = plan.grids[a].Centre(cell);
        X_WT.translation() = p;
        const WristFilter* wrist = arms[a].wrist ? &*arms[a].wrist : nullptr;
        for (int pr : pairs_on[a]) {
          for (int k = 0; k < samples; ++k) {
            const std::size_t r = static_cast<std::size_t>(pr) * samples + k;
            if (wrist != nullptr) {
              const double d = (p + plan.wrist_offsets[a][r] - wrist->p_WS).norm();
              if (d < wrist->d_min || d > wrist->d_max) {
                feasible[k] = 0;
                continue;
              }
            }
            X_WT.linear() = plan.rotations[r];
            ++count.ik_calls;
            feasible[k] = ik[a]->HasSolution(X_WT) ? 1 : 0;
          }
          count.angle_tests += samples;
          const std::optional<Arc> arc = CoveringArc(feasible);
          if (arc) {
            const std::size_t slot = raw->Slot(plan, a, pr, cell);
            raw->arcs[a][slot] = *arc;
            raw->reachable[a][slot] = 1;
          }
        }
      }
      finished.fetch_add(last - first, std::memory_order_relaxed);
    }
  };

  Progress progress(fmt::format("kinmap {} pairs x 2 arms", plan.num_pairs), work.size(),
                    options.progress);
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker, t);
  while (finished.load(std::memory_order_relaxed) < work.size() &&
         !Interrupted(options.interrupt)) {
    progress.Update(finished.load(std::memory_order_relaxed));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (std::thread& t : pool) t.join();
  if (Interrupted(options.interrupt)) {
    throw InterruptedError(
        fmt::format("map build interrupted after {} of {} cells; nothing written", finished.load(),
                    work.size()));
  }
  progress.Update(work.size());
  progress.Finish();
  for (const Counters& c : counters) {
    summary.angle_tests += c.angle_tests;
    summary.ik_calls += c.ik_calls;
  }
  return summary;
}

// The maps from the raw arcs of every unit: the right arm's mirrored pairs and the derived
// pairs filled in, every map unwrapped and rounded outwards to float.
KinematicMaps Assemble(const BuildPlan& plan, const std::array<ArmSetup, 2>& arms, RawArcs raw,
                       std::string robot_name, std::string robot_identity,
                       const KinmapOptions& options, double build_time_s, const TestSummary& tests,
                       KinmapSummary* summary) {
  const std::array<MapGrid, 2>& grids = plan.grids;
  std::array<std::vector<Arc>, 2>& arcs = raw.arcs;
  std::array<std::vector<std::uint8_t>, 2>& reachable = raw.reachable;
  const int num_pairs = plan.num_pairs;
  if (plan.mirrored) {
    const MapGrid& g = grids[1];
    const std::size_t n = g.CellCount();
    for (int pr : plan.tested) {
      const PairSource& src = plan.mirror_source[pr];
      if (src.pair < 0) continue;
      for (std::size_t c = 0; c < n; ++c) {
        const Eigen::Vector3i ijk = g.Coords(static_cast<int>(c));
        const std::size_t from = src.pair * n + g.Index(ijk.x(), g.size.y() - 1 - ijk.y(), ijk.z());
        const std::size_t to = pr * n + c;
        reachable[1][to] = reachable[0][from];
        if (!reachable[0][from]) continue;
        const Arc& arc = arcs[0][from];
        // Left gamma' = delta - gamma (same axis) or delta + gamma (reversed), gamma' = ...
        arcs[1][to] = src.reversed ? Arc{arc.lo - src.delta, arc.hi - src.delta}
                                   : Arc{src.delta - arc.hi, src.delta - arc.lo};
      }
    }
  }

  // Arcs of the pairs not tested, from their source pair's raw arcs.
  for (int a = 0; a < 2; ++a) {
    const std::size_t n = grids[a].CellCount();
    for (int pr = 0; pr < num_pairs; ++pr) {
      const PairSource& src = plan.source[pr];
      if (src.pair < 0) continue;
      for (std::size_t c = 0; c < n; ++c) {
        const std::size_t from = src.pair * n + c, to = pr * n + c;
        reachable[a][to] = reachable[a][from];
        if (!reachable[a][from]) continue;
        const Arc& arc = arcs[a][from];
        arcs[a][to] = src.reversed ? Arc{src.delta - arc.hi, src.delta - arc.lo}
                                   : Arc{arc.lo - src.delta, arc.hi - src.delta};
      }
    }
  }

  // The unwrapping's cut straight behind each shoulder (the robot faces +x, REP 103): the
  // cells behind it are placed after all others (arc widths are below 16), in order of their
  // azimuth about the shoulder's vertical (40 per radian outweighs the widths of neighbouring
  // cells), so the two fronts of the fill that flow round the shoulder meet straight behind it.
  std::array<std::vector<double>, 2> delay;
  for (int a = 0; a < 2; ++a) {
    const int n = grids[a].CellCount();
    delay[a].resize(n);
    for (int c = 0; c < n; ++c) {
      const Eigen::Vector3d d = grids[a].Centre(c) - arms[a].p_W_shoulder;
      const double azimuth = std::abs(std::atan2(d.y(), d.x()));
      delay[a][c] = azimuth > 0.5 * M_PI ? 16.0 + 40.0 * azimuth : 0.0;
    }
  }

  KinmapSummary s;
  std::array<ArmMaps, 2> arm_maps;
  for (int a = 0; a < 2; ++a) {
    ArmMaps& am = arm_maps[a];
    am.grid = grids[a];
    am.p_W_shoulder = arms[a].p_W_shoulder;
    am.reach = arms[a].reach;
    const int n = grids[a].CellCount();
    am.maps.resize(num_pairs);
    for (int pr = 0; pr < num_pairs; ++pr) {
      std::vector<Arc> map_arcs(arcs[a].begin() + static_cast<std::ptrdiff_t>(pr) * n,
                                arcs[a].begin() + static_cast<std::ptrdiff_t>(pr + 1) * n);
      KinematicMap& m = am.maps[pr];
      m.reachable.assign(reachable[a].begin() + static_cast<std::ptrdiff_t>(pr) * n,
                         reachable[a].begin() + static_cast<std::ptrdiff_t>(pr + 1) * n);
      UnwrapArcs(grids[a].size, m.reachable, &map_arcs, delay[a]);
      m.gamma_min.assign(n, 0.0f);
      m.gamma_max.assign(n, 0.0f);
      for (int c = 0; c < n; ++c) {
        if (!m.reachable[c]) continue;
        m.gamma_min[c] = RoundDown(map_arcs[c].lo);
        m.gamma_max[c] = RoundUp(map_arcs[c].hi);
      }
      s.reachable_cells += m.ReachableCount();
    }
    s.cells += grids[a].CellCount();
    s.cells_in_reach += static_cast<std::int64_t>(plan.cells_in_reach[a].size());
    s.wrist_filter[a] = arms[a].wrist.has_value();
  }
  s.angle_tests = tests.angle_tests;
  s.ik_calls = tests.ik_calls;
  s.cell_tests = tests.cell_tests;
  s.threads = tests.threads;
  s.pairs = num_pairs;
  s.tested_pairs = static_cast<int>(plan.tested.size());
  s.mirrored = plan.mirrored;
  s.mirrored_pairs =
      plan.mirrored ? s.tested_pairs - static_cast<int>(plan.tested_on[1].size()) : 0;
  s.build_time_s = build_time_s;
  if (summary != nullptr) *summary = s;
  return KinematicMaps(std::move(robot_name), std::move(robot_identity), options.resolution,
                       plan.step, plan.pairs, std::move(arm_maps), build_time_s);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

KinematicMaps BuildKinematicMaps(const std::array<ArmSetup, 2>& arms, std::string robot_name,
                                 std::string robot_identity, const KinmapOptions& options,
                                 KinmapSummary* summary) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  const BuildPlan plan = MakePlan(arms, options);
  RawArcs raw(plan);
  const TestSummary tests = TestUnits(plan, arms, options, plan.units, &raw);
  return Assemble(plan, arms, std::move(raw), std::move(robot_name), std::move(robot_identity),
                  options, SecondsSince(start), tests, summary);
}

std::vector<MapBuildUnit> MapBuildUnits(const std::array<ArmSetup, 2>& arms,
                                        const KinmapOptions& options) {
  options.Validate();
  return MakePlan(arms, options).units;
}

KinematicMapShard BuildKinematicMapShard(const std::array<ArmSetup, 2>& arms,
                                         std::string robot_name, std::string robot_identity,
                                         const KinmapOptions& options, const Shard& shard) {
  options.Validate();
  shard.Validate();
  const auto start = std::chrono::steady_clock::now();
  const BuildPlan plan = MakePlan(arms, options);
  const int num_units = static_cast<int>(plan.units.size());
  const std::span<const MapBuildUnit> units(plan.units.data() + shard.First(num_units),
                                            plan.units.data() + shard.Last(num_units));
  RawArcs raw(plan);
  const TestSummary tests = TestUnits(plan, arms, options, units, &raw);
  KinematicMapShard out;
  out.robot_name = std::move(robot_name);
  out.robot_identity = std::move(robot_identity);
  out.commit = std::string(BuildCommit());
  out.resolution = options.resolution;
  out.angle_step = options.angle_step;
  for (const MapPair& p : plan.pairs) out.pairs.push_back(p.name);
  out.shard = shard;
  out.grids = plan.grids;
  for (const MapBuildUnit& u : units) {
    const std::size_t first = raw.Slot(plan, u.arm, u.pair, 0);
    const std::size_t n = plan.grids[u.arm].CellCount();
    out.units.push_back(u);
    out.reachable.emplace_back(raw.reachable[u.arm].begin() + first,
                               raw.reachable[u.arm].begin() + first + n);
    out.arcs.emplace_back(raw.arcs[u.arm].begin() + first, raw.arcs[u.arm].begin() + first + n);
  }
  out.cell_tests = tests.cell_tests;
  out.angle_tests = tests.angle_tests;
  out.ik_calls = tests.ik_calls;
  out.threads = tests.threads;
  out.build_time_s = SecondsSince(start);
  return out;
}

KinematicMaps MergeKinematicMapShards(const std::array<ArmSetup, 2>& arms,
                                      std::string_view robot_identity,
                                      const std::vector<KinematicMapShard>& shards,
                                      const std::vector<std::string>& files,
                                      KinmapSummary* summary) {
  CTAMP_DEMAND(files.size() == shards.size());
  if (shards.empty()) throw InputError("FILE", 0, "", "no map shards given");
  const KinematicMapShard& first = shards.front();
  const KinmapOptions options{.resolution = first.resolution,
                              .angle_step = first.angle_step,
                              .pairs = first.pairs,
                              .progress = false};
  try {
    options.Validate();
  } catch (const InputError& e) {
    throw InputError(files[0], 0, e.field(), e.what());
  }
  const BuildPlan plan = MakePlan(arms, options);
  const int num_units = static_cast<int>(plan.units.size());
  std::vector<int> given(first.shard.count, -1);
  RawArcs raw(plan);
  TestSummary tests{.threads = 0};
  double build_time_s = 0;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const KinematicMapShard& s = shards[i];
    const auto mismatch = [&](const char* field, const std::string& here,
                              const std::string& there) {
      throw InputError(files[i], 0, field,
                       fmt::format("belongs to another map build than {}: {} here, {} there",
                                   files[0], here, there));
    };
    if (s.robot_identity != robot_identity) {
      throw InputError(files[i], 0, "robot_identity",
                       fmt::format("built for robot hash {} but the robot is {}", s.robot_identity,
                                   robot_identity));
    }
    if (s.resolution != first.resolution) {
      mismatch("resolution", fmt::format("{}", s.resolution), fmt::format("{}", first.resolution));
    }
    if (s.angle_step != first.angle_step) {
      mismatch("angle_step", fmt::format("{}", s.angle_step), fmt::format("{}", first.angle_step));
    }
    if (s.pairs != first.pairs) mismatch("pairs", "other pairs", "these");
    if (s.commit != first.commit) mismatch("commit", s.commit, first.commit);
    if (s.shard.count != first.shard.count) {
      mismatch("shard.count", s.shard.ToString(), first.shard.ToString());
    }
    if (given[s.shard.index] >= 0) {
      throw InputError(
          files[i], 0, "shard.index",
          fmt::format("shard {} is also {}", s.shard.ToString(), files[given[s.shard.index]]));
    }
    given[s.shard.index] = static_cast<int>(i);
    const std::vector<MapBuildUnit> expected(plan.units.begin() + s.shard.First(num_units),
                                             plan.units.begin() + s.shard.Last(num_units));
    if (s.units != expected || s.grids[0].size != plan.grids[0].size ||
        s.grids[0].origin != plan.grids[0].origin || s.grids[1].size != plan.grids[1].size ||
        s.grids[1].origin != plan.grids[1].origin) {
      throw InputError(files[i], 0, "units",
                       fmt::format("shard {} does not hold the arms, pairs or grids of shard {} "
                                   "of this robot's build",
                                   s.shard.ToString(), s.shard.ToString()));
    }
    for (std::size_t u = 0; u < s.units.size(); ++u) {
      const MapBuildUnit& unit = s.units[u];
      const std::size_t at = raw.Slot(plan, unit.arm, unit.pair, 0);
      std::copy(s.reachable[u].begin(), s.reachable[u].end(), raw.reachable[unit.arm].begin() + at);
      std::copy(s.arcs[u].begin(), s.arcs[u].end(), raw.arcs[unit.arm].begin() + at);
    }
    tests.cell_tests += s.cell_tests;
    tests.angle_tests += s.angle_tests;
    tests.ik_calls += s.ik_calls;
    tests.threads = std::max(tests.threads, s.threads);
    build_time_s += s.build_time_s;
  }
  for (int k = 0; k < first.shard.count; ++k) {
    if (given[k] < 0) {
      throw InputError(std::filesystem::path(files[0]).parent_path().string(), 0, "shard.index",
                       fmt::format("shard {}/{} is missing (given {} of {} shards); build it and "
                                   "merge again",
                                   k, first.shard.count, shards.size(), first.shard.count));
    }
  }
  return Assemble(plan, arms, std::move(raw), first.robot_name, first.robot_identity, options,
                  build_time_s, tests, summary);
}

}  // namespace ctamp
