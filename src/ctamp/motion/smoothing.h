#pragma once

// Shortcut smoothing of a finished plan (paper §VIII-B: paths are smoothed only once a whole
// solution is found; during search they stay raw) and interpolation for the viewer.

#include <cstdint>
#include <string>

#include "ctamp/motion/path_planner.h"

namespace ctamp {

/// Options of SmoothPath. Aggregate with defaults; checked by Validate().
struct SmoothingOptions {
  /// Rounds of (vertex reduction, shortcutting, collapsing close vertices); smoothing stops
  /// earlier when a round changes nothing. >= 1.
  int max_rounds = 5;
  /// Attempts per method and round (OMPL's maxSteps); 0 lets OMPL choose the waypoint count,
  /// which is far too few for RRTConnect's paths of 3 to 10 waypoints.
  int max_steps = 100;
  /// Consecutive failed attempts after which a method gives up in a round (OMPL's
  /// maxEmptySteps); 0 lets OMPL choose the waypoint count.
  int max_empty_steps = 30;
  /// Largest fraction of the path a single shortcut may span, in (0, 1] (OMPL's rangeRatio).
  double range_ratio = 0.33;
  /// Fraction of the path length within which a shortcut end snaps to an existing waypoint,
  /// in [0, 1) (OMPL's snapToVertex).
  double snap_to_vertex = 0.005;
  /// Collision-checking step along segments, as a fraction of the joint space's maximum
  /// extent, in (0, 1]; use the planner's value.
  double validity_resolution = 0.005;
  /// Seed of the shortcut choices: same path, validity and seed give the same result.
  std::uint64_t seed = 0;

  /// @throws InputError (file "SmoothingOptions") naming the field out of range.
  void Validate() const;
};

/// What SmoothPath did.
struct [[nodiscard]] SmoothingSummary {
  /// The smoothed path: same first and last waypoint, every new segment checked valid.
  JointPath waypoints;
  double length_before = 0;  ///< PathLength of the input
  double length_after = 0;   ///< PathLength of the output, <= length_before
  int rounds = 0;            ///< rounds run
  std::int64_t validity_checks = 0;
  double time_s = 0;
  /// One line: lengths, rounds, checks and time.
  std::string BriefReport() const;
};

/// Shortens a valid joint path by random shortcuts with OMPL's PathSimplifier
/// (reduceVertices, shortcutPath, collapseCloseVertices), whose generator is reseeded from
/// options.seed so that the result is reproducible. Every segment it introduces is checked
/// with `is_valid` at options.validity_resolution and stays within [lower, upper]; segments of
/// the input it keeps are not re-checked (the input is assumed valid). A shortcut is kept only
/// when it shortens the path, so the result is never longer.
/// Thread-safe for different `is_valid` objects.
/// @param path at least one waypoint, finite, within [lower, upper].
/// @throws InputError for an empty path, NaN, a waypoint outside the limits, lower > upper, or
///         invalid options.
SmoothingSummary SmoothPath(const JointPath& path, const JointValidityFn& is_valid,
                            const JointVector& lower, const JointVector& upper,
                            const SmoothingOptions& options = {});

/// Inserts evenly spaced waypoints on every segment so that consecutive waypoints are at most
/// `max_spacing` apart (Euclidean joint-space distance); keeps every input waypoint. For the
/// viewer's animation.
/// @throws InputError when max_spacing is not positive and finite.
JointPath InterpolatePath(const JointPath& path, double max_spacing);

}  // namespace ctamp
