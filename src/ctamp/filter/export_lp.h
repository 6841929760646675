#pragma once

// The LP of one domain in CPLEX LP format, so that a user can solve it with another solver
// (GLPK: `glpsol --lp file.lp`, CLP: `clp file.lp`) and compare with the filter; and, for a
// domain the filter proves empty, the LP that proves it (FindInfeasibleLp), so that any LP
// solver can confirm the verdict.

#include <ostream>
#include <string>
#include <vector>

#include "ctamp/constraints/network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/kinmap/kinematic_bounds.h"

namespace ctamp {

/// Writes the constraints of `network` restricted to `domain` as an LP in CPLEX LP format:
/// a dummy objective (minimise 0, naming every variable in network order), one row per linear row
/// (ranged rows as two rows
/// `<name>_lo`, `<name>_hi`), the two C_K rows of each kinematic constraint as linearised by
/// `bounds` on the domain's TCP box (an unreachable box gives two contradictory rows, so the
/// LP is infeasible just as the filter finds it), and a Bounds section with the domain.
/// Variable names are the network's, made LP-safe: characters other than letters, digits
/// and '_' become '_', a leading digit or a keyword gets the prefix "v_", duplicates a
/// suffix "_<index>". Comments (`\`) map every LP name back to the original name; each line
/// of `notes` is written as a comment at the top.
/// @throws InputError when `domain` is empty or does not match the network.
void ExportLp(const ConstraintNetwork& network, const Domain& domain, const KinematicBounds& bounds,
              std::ostream& out, const std::vector<std::string>& notes = {});

/// One constraint of the LP that ExportLp writes: a linear row of the network or the C_K
/// pair of rows of one kinematic constraint.
struct LpConstraint {
  std::string label;  ///< the network's label, e.g. "C_G(1) x" or "C_K(3) right top/Oz1"
  std::string rows;   ///< its row names in the LP file, e.g. "r4" or "ck2_min, ck2_max"
};

/// The LP that proves a domain empty.
struct InfeasibleLp {
  /// False when no single LP on the way proves the domain empty (FindInfeasibleLp).
  bool found = false;
  /// The box whose LP (ExportLp(network, domain, ...)) is infeasible.
  Domain domain;
  /// Passes of Alg. 1 (with LPs only, no propagation) from the given domain to `domain`;
  /// 0: the given domain's LP itself is infeasible.
  int passes = 0;
  /// An irreducible infeasible subset of the LP's constraints (with the domain's bounds):
  /// the LP without any one of them is feasible. Empty when the bounds alone contradict.
  std::vector<LpConstraint> constraints;
};

/// For a domain the filter proves empty: narrows `domain` by passes of Alg. 1 with LPs only
/// (each pass: the C_K rows linearised on the current box, then every bound tightened to its
/// LP minimum or maximum, moved outward by options.bound_tolerance) until the LP of the
/// current box is infeasible even with every bound relaxed by 10 x options.bound_tolerance, so
/// that solvers with other tolerances agree; then finds an irreducible infeasible subset of
/// its constraints by deletion (one LP per constraint). found is false when the passes reach
/// a fixpoint (or 10 x options.max_passes passes) without such an LP.
/// @throws InputError for invalid options, a domain that does not match the network, or as
///         bounds.Linearize.
[[nodiscard]] InfeasibleLp FindInfeasibleLp(const ConstraintNetwork& network, const Domain& domain,
                                            const KinematicBounds& bounds,
                                            const FilterOptions& options);

}  // namespace ctamp
