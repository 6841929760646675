#include "ctamp/kinmap/build_maps.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <thread>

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

KinematicMaps BuildKinematicMaps(const std::array<ArmSetup, 2>& arms, std::string robot_name,
                                 std::string robot_identity, const KinmapOptions& options,
                                 KinmapSummary* summary) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  std::vector<MapPair> pairs;
  for (MapPair& p : AllMapPairs()) {
    if (options.pairs.empty() ||
        std::find(options.pairs.begin(), options.pairs.end(), p.name) != options.pairs.end()) {
      pairs.push_back(std::move(p));
    }
  }
  const int num_pairs = static_cast<int>(pairs.size());
  // Pairs that describe the same set of TCP orientations as an earlier pair (same axis up to
  // sign, template frames differing by a rotation about it) are not tested again: their arcs
  // follow exactly from the earlier pair's (e.g. top/Oz1 and bottom/Oz2 are one family).
  std::vector<PairSource> source(num_pairs);
  for (int p = 0; p < num_pairs; ++p) {
    for (int q = 0; q < p && source[p].pair < 0; ++q) {
      if (source[q].pair >= 0) continue;
      if (const auto relation = RelatePairs(pairs[p], pairs[q])) {
        source[p] = *relation;
        source[p].pair = q;
      }
    }
  }
  std::vector<int> tested;
  for (int p = 0; p < num_pairs; ++p) {
    if (source[p].pair < 0) tested.push_back(p);
  }
  const int num_tested = static_cast<int>(tested.size());
  const int samples = AngleSampleCount(options.angle_step);
  const double step = 2 * kPi / samples;
  int threads = options.threads;
  if (threads == 0) threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  // Rotations per (pair, sample), and per arm the wrist-centre offsets R * p_TW.
  std::vector<Eigen::Matrix3d> rotations(static_cast<std::size_t>(num_pairs) * samples);
  for (int p = 0; p < num_pairs; ++p) {
    for (int k = 0; k < samples; ++k)
      rotations[p * samples + k] = pairs[p].RotationAt(-kPi + k * step);
  }
  std::array<std::vector<Eigen::Vector3d>, 2> wrist_offsets;
  std::array<MapGrid, 2> grids;
  std::vector<WorkCell> work;
  KinmapSummary s;
  for (int a = 0; a < 2; ++a) {
    CTAMP_DEMAND(arms[a].make_ik != nullptr);
    CTAMP_DEMAND(arms[a].reach > 0);
    grids[a] = MapGrid::Covering(arms[a].p_W_shoulder, arms[a].reach, options.resolution);
    s.cells += grids[a].CellCount();
    for (int c = 0; c < grids[a].CellCount(); ++c) {
      if ((grids[a].Centre(c) - arms[a].p_W_shoulder).norm() <= arms[a].reach)
        work.push_back({a, c});
    }
    if (arms[a].wrist) {
      s.wrist_filter[a] = true;
      wrist_offsets[a].resize(rotations.size());
      for (std::size_t r = 0; r < rotations.size(); ++r) {
        wrist_offsets[a][r] = rotations[r] * arms[a].wrist->p_TW;
      }
    }
  }
  // Mirror symmetry: right pair P at gamma in cell (i, j, k) is the left pose M R D at the
  // mirrored cell (i, size_y - 1 - j, k), which is mirror pair V of P at -gamma; V must be a
  // tested pair up to RelatePairs.
  std::vector<PairSource> mirror_source(num_pairs);
  std::array<std::vector<int>, 2> tested_on{tested, tested};
  bool mirrored = false;
  if (arms[1].mirror_D && grids[1].size == grids[0].size &&
      grids[1].origin == Eigen::Vector3i(grids[0].origin.x(),
                                         -(grids[0].origin.y() + grids[0].size.y() - 1),
                                         grids[0].origin.z())) {
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    tested_on[1].clear();
    for (int pr : tested) {
      const MapPair image{
          .name = "", .R_p = M * pairs[pr].R_p * *arms[1].mirror_D, .axis = M * pairs[pr].axis};
      for (int q : tested) {
        if (const auto relation = RelatePairs(image, pairs[q])) {
          mirror_source[pr] = *relation;
          mirror_source[pr].pair = q;
          mirrored = true;
          break;
        }
      }
      // Pairs whose mirror image is no pair of the build are tested on the right arm too.
      if (mirror_source[pr].pair < 0) tested_on[1].push_back(pr);
    }
  }
  s.cells_in_reach = static_cast<std::int64_t>(work.size());
  if (tested_on[1].empty()) std::erase_if(work, [](const WorkCell& w) { return w.arm == 1; });
  s.mirrored = mirrored;
  s.mirrored_pairs = mirrored ? num_tested - static_cast<int>(tested_on[1].size()) : 0;

  // Raw (not yet unwrapped) arcs, one slot per (arm, pair, cell).
  std::array<std::vector<Arc>, 2> arcs;
  std::array<std::vector<std::uint8_t>, 2> reachable;
  for (int a = 0; a < 2; ++a) {
    const auto n = static_cast<std::size_t>(grids[a].CellCount()) * num_pairs;
    arcs[a].assign(n, Arc{});
    reachable[a].assign(n, 0);
  }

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
        const Eigen::Vector3d p = grids[a].Centre(cell);
        X_WT.translation() = p;
        const WristFilter* wrist = arms[a].wrist ? &*arms[a].wrist : nullptr;
        for (int pr : tested_on[a]) {
          for (int k = 0; k < samples; ++k) {
            const std::size_t r = static_cast<std::size_t>(pr) * samples + k;
            if (wrist != nullptr) {
              const double d = (p + wrist_offsets[a][r] - wrist->p_WS).norm();
              if (d < wrist->d_min || d > wrist->d_max) {
                feasible[k] = 0;
                continue;
              }
            }
            X_WT.linear() = rotations[r];
            ++count.ik_calls;
            feasible[k] = ik[a]->HasSolution(X_WT) ? 1 : 0;
          }
          count.angle_tests += samples;
          const std::optional<Arc> arc = CoveringArc(feasible);
          if (arc) {
            const std::size_t slot = static_cast<std::size_t>(pr) * grids[a].CellCount() + cell;
            arcs[a][slot] = *arc;
            reachable[a][slot] = 1;
          }
        }
      }
      finished.fetch_add(last - first, std::memory_order_relaxed);
    }
  };

  {
    Progress progress(fmt::format("kinmap {} pairs x 2 arms", num_pairs), work.size(),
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
          fmt::format("map build interrupted after {} of {} cells; nothing written",
                      finished.load(), work.size()));
    }
    progress.Update(work.size());
    progress.Finish();
  }

  if (mirrored) {
    const MapGrid& g = grids[1];
    const std::size_t n = g.CellCount();
    for (int pr : tested) {
      const PairSource& src = mirror_source[pr];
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
      const PairSource& src = source[pr];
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
  }
  for (const Counters& c : counters) {
    s.angle_tests += c.angle_tests;
    s.ik_calls += c.ik_calls;
  }
  s.threads = threads;
  s.pairs = num_pairs;
  s.tested_pairs = num_tested;
  for (const WorkCell& w : work) s.cell_tests += static_cast<std::int64_t>(tested_on[w.arm].size());
  s.build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary != nullptr) *summary = s;
  return KinematicMaps(std::move(robot_name), std::move(robot_identity), options.resolution, step,
                       std::move(pairs), std::move(arm_maps), s.build_time_s);
}

}  // namespace ctamp
