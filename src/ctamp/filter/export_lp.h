#pragma once

// The LP of one domain in CPLEX LP format, so that a user can solve it with another solver
// (GLPK: `glpsol --lp file.lp`, CLP: `clp file.lp`) and compare with the filter.

#include <ostream>

#include "ctamp/constraints/network.h"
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
/// suffix "_<index>". Comments (`\`) map every LP name back to the original name.
/// @throws InputError when `domain` is empty or does not match the network.
void ExportLp(const ConstraintNetwork& network, const Domain& domain, const KinematicBounds& bounds,
              std::ostream& out);

}  // namespace ctamp
