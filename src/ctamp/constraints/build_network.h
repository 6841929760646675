#pragma once

// Builds the constraint network of §V from a symbolic sequence and a scene (§V-G: "all the
// constraints are generated automatically"). Rows, names and counts: docs/constraints.md.

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/constraints/network.h"
#include "ctamp/geometry/orientation.h"
#include "ctamp/scene/scene.h"

namespace ctamp {

struct Sequence;

/// Options of BuildNetwork.
struct NetworkOptions {
  /// Initial bounds [-position_bound, position_bound] of every free position variable, metres
  /// (§VI-A uses ±10: "arbitrarily large intervals").
  double position_bound = 10.0;
  /// Half-width of the initial domain of every free angle variable, radians. A TCP's angle
  /// starts in [-angle_bound, angle_bound] (the kinematic maps hold it unwrapped about 0); an
  /// object's angle in [gamma_0 - angle_bound, gamma_0 + angle_bound] about its initial angle
  /// gamma_0, which the scene holds in (-π, π]: how far a solution may turn the object. The
  /// default covers the one extra turn of §VI-D (3π) and the maps' unwrapping.
  double angle_bound = 10.0;
  /// Add the final-orientation constraints of `final` lines (§VI-D).
  bool include_finals = true;
  /// With include_finals, add only the first num_finals `final` goals (in file order; -1:
  /// all), for the culprit search among the goals.
  int num_finals = -1;
  /// Refuse sequences with more periodic variables than this (stacks with equal orientation
  /// plus finals): the domain list has 3^n members (§VII-B).
  int max_periodic = 8;

  /// @throws InputError for a non-positive or non-finite bound, a negative max_periodic or a
  ///         num_finals below -1.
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
