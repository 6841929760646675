#include "ctamp/kinmap/check_maps.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

// True when gamma + 2πk lies within the bounds at p for some integer k.
bool WithinLinearBounds(const LinearBounds& b, const Eigen::Vector3d& p, double gamma) {
  if (!b.feasible) return false;
  return Arc{b.n_lo.dot(p) + b.m_lo, b.n_hi.dot(p) + b.m_hi}.ContainsModulo(gamma);
}

}  // namespace

void CheckOptions::Validate() const {
  if (samples < 1 || samples > 100'000'000) {
    throw InputError("--samples", 0, "samples",
                     fmt::format("must be in [1, 1e8], got {}", samples));
  }
  if (!(box_min > 0 && box_min <= box_max && box_max <= 10)) {
    throw InputError("--box", 0, "box_min/box_max",
                     fmt::format("need 0 < min <= max <= 10, got {}, {}", box_min, box_max));
  }
}

double CheckCounts::CellRate() const {
  return feasible > 0 ? static_cast<double>(violations_cells) / feasible : 0.0;
}
double CheckCounts::LinearRate() const {
  return feasible > 0 ? static_cast<double>(violations_linear) / feasible : 0.0;
}

std::string CheckSummary::BriefReport() const {
  auto line = [](const char* what, const CheckCounts& c) {
    return fmt::format(
        "{}: {} samples, {} feasible, {} outside their cell's arc ({:.4f}%), {} outside the "
        "linear bounds ({:.4f}%)\n",
        what, c.samples, c.feasible, c.violations_cells, 100 * c.CellRate(), c.violations_linear,
        100 * c.LinearRate());
  };
  std::string examples;
  for (const std::string& e : on_grid.examples) examples += "  at a centre: " + e + "\n";
  return line("at cell centres", on_grid) + examples + line("off the centres", off_grid) +
         fmt::format("checked in {:.2f} s\n", time_s);
}

CheckSummary CheckKinematicMaps(const KinematicMaps& maps, const std::array<const IkSolver*, 2>& ik,
                                const CheckOptions& options) {
  options.Validate();
  CTAMP_DEMAND(ik[0] != nullptr && ik[1] != nullptr);
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int num_pairs = static_cast<int>(maps.pairs().size());
  CheckSummary summary;

  auto test = [&](Arm arm, int pair, const Eigen::Vector3d& p, double gamma, CheckCounts* counts) {
    ++counts->samples;
    const MapPair& mp = maps.pairs()[pair];
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    X_WT.linear() = mp.RotationAt(gamma);
    X_WT.translation() = p;
    if (!ik[Index(arm)]->HasSolution(X_WT)) return;
    ++counts->feasible;
    auto note = [&](const char* what) {
      if (counts->examples.size() >= 5) return;
      counts->examples.push_back(fmt::format("{} {} p=({:.4f}, {:.4f}, {:.4f}) gamma={:.6f}: {}",
                                             arm == Arm::kLeft ? "left" : "right", mp.name, p.x(),
                                             p.y(), p.z(), gamma, what));
    };
    if (!maps.MayBeFeasible(arm, mp.name, p, gamma)) {
      ++counts->violations_cells;
      note("outside the cell's arc");
    }
    Box3 box;
    for (int d = 0; d < 3; ++d) {
      const double size = options.box_min + (options.box_max - options.box_min) * unit(rng);
      box.lo[d] = p[d] - size * unit(rng);
      box.hi[d] = box.lo[d] + size;
    }
    if (!WithinLinearBounds(maps.Linearize(arm, mp.name, box), p, gamma)) {
      ++counts->violations_linear;
      note("outside the linear bounds");
    }
  };

  for (std::int64_t s = 0; s < options.samples; ++s) {
    const Arm arm = unit(rng) < 0.5 ? Arm::kLeft : Arm::kRight;
    const int pair = std::min(num_pairs - 1, static_cast<int>(unit(rng) * num_pairs));
    const MapGrid& grid = maps.arm(arm).grid;
    const int cell = std::min(grid.CellCount() - 1, static_cast<int>(unit(rng) * grid.CellCount()));
    const double gamma = -kPi + 2 * kPi * unit(rng);
    test(arm, pair, grid.Centre(cell), gamma, &summary.on_grid);
  }
  for (std::int64_t s = 0; s < options.samples; ++s) {
    const Arm arm = unit(rng) < 0.5 ? Arm::kLeft : Arm::kRight;
    const int pair = std::min(num_pairs - 1, static_cast<int>(unit(rng) * num_pairs));
    const MapGrid& grid = maps.arm(arm).grid;
    Eigen::Vector3d p;
    for (int d = 0; d < 3; ++d) {
      const double lo = grid.resolution * (grid.origin[d] - 0.5);
      p[d] = lo + grid.resolution * grid.size[d] * unit(rng);
    }
    const double gamma = -kPi + 2 * kPi * unit(rng);
    test(arm, pair, p, gamma, &summary.off_grid);
  }
  summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ctamp
