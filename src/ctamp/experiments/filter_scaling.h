#pragma once

// The filtering-time study of §VIII-A (Fig. 15): networks of sequences of 1 to 10 actions
// (pick, place, pick, ... and the stacking variant pick, place, pick, stack, ...) in a scene
// with the paper's seven objects, filtered from their initial domains.

#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/filter/filter.h"
#include "ctamp/kinmap/kinematic_bounds.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

/// Options of RunFilterScaling.
struct FilterScalingOptions {
  /// Sequences of 1 .. max_actions actions. In [1, 10] (five cups are moved at most).
  int max_actions = 10;
  /// Timed repetitions of each filtering; the median is reported. >= 1.
  int repeats = 21;
  /// Options of FilterDomainList.
  FilterOptions filter;

  /// @throws InputError for values out of range.
  void Validate() const;
};

/// One measured network.
struct FilterScalingRow {
  std::string task;  ///< "pick-place" or "stacking"
  int num_actions = 0;
  int num_variables = 0;
  int num_constraints = 0;  ///< CountPaperRows
  int num_domains = 0;      ///< InitialDomains: 3^(stack actions)
  int domains_kept = 0;
  /// Median over the repeats of FilterDomainList(InitialDomains) divided by num_domains
  /// (the paper's "average filtering time"), and of the whole call, milliseconds.
  double filter_ms = 0;
  double filter_all_ms = 0;
  long lp_solves = 0;
};

/// The generated scene: a table in front of the robot with seven cups on it (four pose
/// variables each, so every network starts at 28 variables as in §VIII-A).
Scene FilterScalingScene();

/// The sequence of the first `num_actions` actions of the task ("pick-place": pick cup_i,
/// place it on the table; "stacking": pick cup1, place it, then pick cup_i and stack it on
/// cup_(i-1)), all with the left arm and top grasps.
/// @throws InputError for an unknown task or num_actions outside [1, 10].
Sequence FilterScalingSequence(const Scene& scene, const std::string& task, int num_actions);

/// Measures both tasks for 1 .. max_actions actions.
/// @throws InputError for invalid options; whatever the filter throws.
std::vector<FilterScalingRow> RunFilterScaling(const KinematicBounds& bounds,
                                               const FilterScalingOptions& options);

/// CSV `task,num_actions,num_variables,num_constraints,filter_ms,num_domains,domains_kept,
/// filter_all_ms,lp_solves`.
void WriteFilterScalingCsv(const std::vector<FilterScalingRow>& rows,
                           const std::filesystem::path& file);

}  // namespace ctamp
