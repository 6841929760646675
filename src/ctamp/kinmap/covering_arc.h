#pragma once

// The covering arc of a cell's feasible angles and the unwrapping of the arcs across the grid
// (§V-E; docs/INTERPRETATIONS.md "Kinematic maps"). Angles are sampled at gamma_k = -π + k * step,
// k = 0 .. n-1, step = 2π / n.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace ctamp {

/// An arc [lo, hi] of the circle, hi >= lo. hi - lo >= 2π means the whole circle.
struct Arc {
  double lo = 0;
  double hi = 0;
  bool IsFull() const;
  /// True when gamma + 2πk lies in [lo, hi] for some integer k.
  bool ContainsModulo(double gamma) const;
};

/// The number of angle samples for a requested step: the smallest n with 2π / n <= step.
int AngleSampleCount(double angle_step);

/// The smallest arc covering every feasible sample, widened by one step on each side, so that
/// it also covers every feasible angle between a feasible and an infeasible sample (the boundary
/// of the feasible set lies within one step of the last feasible sample). `feasible[k]` is the
/// result at gamma_k. Returns nullopt when no sample is feasible. lo lies in [-π - step, π);
/// a full arc is returned as [-π, π].
/// Not covered: a feasible interval narrower than a step that no sample hits and that lies
/// inside the largest gap more than one step away from its ends.
std::optional<Arc> CoveringArc(std::span<const std::uint8_t> feasible);

/// Shifts each reachable cell's arc by a multiple of 2π so that neighbouring cells (6-connected)
/// are continuous. A quality-guided flood fill: each connected component is seeded at its
/// narrowest arc, which keeps its value; then the narrowest arc next to the placed cells is
/// placed next, taking the shift whose midpoint is closest to the mean midpoint of its placed
/// neighbours (full arcs are centred on that mean). Where the angle field winds round a line, no
/// unwrapping is continuous everywhere; this puts the cut where the arcs are widest, or, with
/// `delay` (added to a cell's width in the placement order, when given), where the fronts of
/// the fill meet last: for a robot arm, straight behind its shoulder (build_maps.cc), so that
/// the cut never crosses the workspace in front of it. A cut there would make the transfer
/// constraints, which tie angles at different places, inconsistent by turns the LP's periodic
/// variables cannot absorb (§VI-D).
/// Deterministic. `size` is the grid size, cell index (k * size.y + j) * size.x + i.
void UnwrapArcs(const Eigen::Vector3i& size, std::span<const std::uint8_t> reachable,
                std::vector<Arc>* arcs, std::span<const double> delay = {});

}  // namespace ctamp
