#pragma once

// `ctamp filter` as a library call: build a sequence's constraint network (§V), filter its
// domain list (Alg. 3) and, when it is inconsistent, find the culprit. The CLI, a service and
// Python call FilterSequence and serialise its report with FilterReportToJson (io/results.h).

#include "ctamp/constraints/build_network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/kinmap/kinematic_bounds.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

/// Options of FilterSequence.
struct FilterSequenceOptions {
  NetworkOptions network;
  FilterOptions filter;
  /// When the sequence is inconsistent, find the culprit (FindCulprit: about log2(n) + 1
  /// more filterings).
  bool find_culprit = true;
};

/// What FilterSequence found.
struct FilterReport {
  ConstraintNetwork network;  ///< the sequence's network
  DomainList initial;         ///< its initial domains (InitialDomains)
  DomainList domains;         ///< the domains kept by the filtering (empty: inconsistent)
  FilterSummary summary;      ///< of the filtering of `initial`
  Culprit culprit;            ///< when inconsistent and find_culprit
  int num_constraints = 0;    ///< CountPaperRows(network)
  /// Seconds: building the network, filtering, the culprit search, and all three.
  double network_time_s = 0;
  double filter_time_s = 0;
  double culprit_time_s = 0;
  double time_s = 0;
};

/// Checks that the scene's initial state is collision free for `robot`
/// (RequireCollisionFreeInitialState), builds the network of `sequence` in `scene`, filters its
/// initial domain list with the kinematic `bounds`, and names the culprit of an inconsistent
/// sequence.
/// @throws InputError when the initial state is in collision, the scene and sequence disagree
///         or the options are invalid.
[[nodiscard]] FilterReport FilterSequence(const RobotModel& robot, const Scene& scene,
                                          const Sequence& sequence, const KinematicBounds& bounds,
                                          const FilterSequenceOptions& options = {});

}  // namespace ctamp
