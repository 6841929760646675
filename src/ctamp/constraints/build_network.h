#pragma once

// Builds the constraint network of §V from a symbolic sequence and a scene (§V-G: "all the
// constraints are generated automatically"). Rows, names and counts: docs/constraints.md.

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/constraints/network.h"
#include "ctamp/geometry/orientation.h"

namespace ctamp {

struct Scene;
struct Sequence;
struct Location;
struct MovableObject;
struct PourParams;

/// Options of BuildNetwork.
struct NetworkOptions {
  /// Initial bounds [-position_bound, position_bound] of every free position variable, metres
  /// (§VI-A uses ±10: "arbitrarily large intervals").
  double position_bound = 10.0;
  /// Initial bounds [-angle_bound, angle_bound] of every free angle variable, radians. The
  /// default covers the one extra turn of §VI-D ([-3π, 3π]).
  double angle_bound = 10.0;
  /// Add the final-orientation constraints of `final` lines (§VI-D).
  bool include_finals = true;
  /// Refuse sequences with more periodic variables than this (stacks with equal orientation
  /// plus finals): the domain list has 3^n members (§VII-B).
  int max_periodic = 8;

  /// @throws InputError for a non-positive or non-finite bound or a negative max_periodic.
  void Validate() const;
};

/// The network of the whole sequence: variables for every object's initial pose (fixed),
/// for each action the active TCP (x, y, z, gamma) and, for place-like actions, the object's
/// new pose; the rows C_G, C_T, C_P, C_S, pour, final orientation; one kinematic constraint
/// C_K per TCP variable set; the periodic k variables of §VI-D.
/// @throws InputError when options are invalid, the scene and sequence disagree (an object or
///         location missing, a pour without pour parameters on the object), or the sequence
///         needs more than options.max_periodic periodic variables.
ConstraintNetwork BuildNetwork(const Scene& scene, const Sequence& sequence,
                               const NetworkOptions& options = {});

/// The network of the first `num_actions` actions only, for the culprit search of
/// FirstInconsistentPrefix. Final orientations are included only when num_actions is the
/// whole sequence (they refer to each object's last state in the whole sequence), so the
/// rows of a prefix are a subset of the rows of every longer prefix.
/// @throws InputError as BuildNetwork, or when num_actions is outside [0, actions].
ConstraintNetwork BuildNetworkPrefix(const Scene& scene, const Sequence& sequence, int num_actions,
                                     const NetworkOptions& options = {});

/// Where an object may stand on a location in a coarse orientation (§V-C): its origin in the
/// location frame L lies in [x_lo, x_hi] x [y_lo, y_hi] at height z_L. This is the location's
/// rectangle shrunk by the object's footprint (a circle of its radius when upright or upside
/// down, the rectangle around the lying cylinder otherwise), so the whole footprint lies on the
/// rectangle. When the object does not fit, lo > hi on that axis (no placement exists). The
/// search samples placements in this same region.
struct PlacementRegion {
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  double z_L = 0;  ///< RestingHeight(object, orientation)

  bool Fits() const { return x_lo <= x_hi && y_lo <= y_hi; }
};
PlacementRegion PlacementRegionFor(const Location& location, const MovableObject& object,
                                   Orientation orientation);

/// The TCP angle about the pour axis (+x) at the end of a pour (C_Pour3, Fig. 13): a quarter
/// turn that tips the bottle's mouth towards the target, +π/2 when the TCP stands on the +y
/// side of the target before pouring (pour.tcp_offset), -π/2 when on the -y side.
double PourEndAngle(const PourParams& pour);

/// The constraint instance a row belongs to: its label up to the first space, e.g. "C_G(1)".
std::string_view ConstraintInstanceName(const LinearRow& row);
/// "C_K(i)" for the kinematic constraint of action i.
std::string ConstraintInstanceName(const KinematicConstraint& k);

/// The constraint instances of the network in order of appearance: the groups of rows with the
/// same ConstraintInstanceName and one "C_K(i)" per kinematic constraint (§V-G counts six for
/// a pick-place).
std::vector<std::string> ConstraintInstances(const ConstraintNetwork& network);

/// The number of rows as the paper writes them (§V, §VIII-A): the six one-sided rows of each
/// grasp box A O_p^T (r - p) <= b and placement box A R^T (p - t) <= c, one row per equation
/// (transfer (2), stack (3), pour, final orientation) and two rows per kinematic constraint.
/// A sequence of five pick-places has 115 (§VIII-A).
int CountPaperRows(const ConstraintNetwork& network);

}  // namespace ctamp
