#pragma once

// Deterministic low-discrepancy sequences for the geometric instances the search samples
// (paper §III-A and Table I): Van der Corput in base b, Halton in d dimensions, and the
// instance grids of the actions (grasp angles, placements, regrasp poses). The default counts
// (10, 500, 2000) are the search's options, not this file's.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ctamp/geometry/box.h"

namespace ctamp {

/// Options shared by the sequence generators.
struct SequenceOptions {
  /// Skip the first `offset` points, so that runs with different seeds explore different but
  /// reproducible instances (the search uses a function of its run seed). Point i (0-based)
  /// of a sequence is the sequence element with index offset + i + 1; index 0, which is the
  /// origin in every base, is never used.
  std::uint64_t offset = 0;
};

/// The largest Halton dimension: bases are the first kMaxHaltonDims primes (2, 3, 5, 7, ...).
inline constexpr int kMaxHaltonDims = 16;

/// The Van der Corput radical inverse of `index` in `base`: the base-b digits of index
/// mirrored about the radix point. In [0, 1); index 1, 2, 3 in base 2 give 0.5, 0.25, 0.75.
/// @throws InputError when base < 2.
double RadicalInverse(std::uint64_t index, int base);

/// The first n points of the Van der Corput sequence in `base` (after options.offset).
/// @throws InputError when n < 0, base < 2, or offset + n overflows.
std::vector<double> VanDerCorput(int n, int base = 2, const SequenceOptions& options = {});

/// The Halton point with the given index in [0, 1)^dims: coordinate k is the radical inverse
/// of index in the k-th prime.
/// @throws InputError when dims is not in [1, kMaxHaltonDims].
Eigen::VectorXd HaltonPoint(std::uint64_t index, int dims);

/// The first n Halton points in [0, 1)^dims (after options.offset).
/// @throws InputError when n < 0, dims is not in [1, kMaxHaltonDims], or offset + n overflows.
std::vector<Eigen::VectorXd> Halton(int n, int dims, const SequenceOptions& options = {});

/// n angles in [-pi, pi) in Van der Corput (base 2) order, so that the first few already
/// spread: 0, -pi/2, pi/2, -3pi/4, ... For the θ of pick and stack (Table I: 10; SearchOptions).
/// @throws InputError when n < 0 or offset + n overflows.
std::vector<double> SampleAngles(int n, const SequenceOptions& options = {});

/// n placements (x, y, θ) in a placement rectangle centred on its frame's origin:
/// x in [-half_sizes.x(), half_sizes.x()), y likewise, θ in [-pi, pi); Halton bases 2, 3, 5.
/// For place (Table I: 500).
/// @throws InputError when a half size is negative or not finite, n < 0, or offset + n overflows.
std::vector<Eigen::Vector3d> SamplePlacements(int n, const Eigen::Vector2d& half_sizes,
                                              const SequenceOptions& options = {});

/// n regrasp poses (x, y, z, θ) with the position in `box` (lo inclusive, hi exclusive) and
/// θ in [-pi, pi); Halton bases 2, 3, 5, 7. For pick_regrasp / place_regrasp (Table I: 2000).
/// @throws InputError when box.lo > box.hi on an axis, a bound is not finite, n < 0, or
///         offset + n overflows.
std::vector<Eigen::Vector4d> SampleRegrasp(int n, const Box3& box,
                                           const SequenceOptions& options = {});

}  // namespace ctamp
