#pragma once

// The conservativeness check of the kinematic maps (docs/INTERPRETATIONS.md
// "Conservative means conservative"): random TCP poses tested with the exact IK; every feasible
// pose must lie inside its cell's arc and inside the planes Linearize returns for a box containing
// it.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ctamp/kinmap/kinematic_maps.h"
#include "ctamp/robot/ik.h"

namespace ctamp {

/// Options of CheckKinematicMaps.
struct CheckOptions {
  /// Random poses at cell centres, and as many again at uniform positions off the centres.
  std::int64_t samples = 10000;
  /// Seed of the random generator (std::mt19937_64).
  std::uint64_t seed = 1;
  /// Edge range of the random boxes handed to Linearize, metres (about a grasp region).
  double box_min = 0.02;
  double box_max = 0.10;
  /// @throws InputError when a value is out of range.
  void Validate() const;
};

/// Counts over one family of samples.
struct CheckCounts {
  std::int64_t samples = 0;
  std::int64_t feasible = 0;           ///< samples with an IK solution
  std::int64_t violations_cells = 0;   ///< feasible, but gamma outside its cell's arc
  std::int64_t violations_linear = 0;  ///< feasible, but outside Linearize's planes
  /// The first few violations, readable: "left top/Oz1 p=(x, y, z) gamma=g: cell|linear".
  std::vector<std::string> examples;
  double CellRate() const;    ///< violations_cells / feasible (0 without feasible)
  double LinearRate() const;  ///< violations_linear / feasible
};

/// What CheckKinematicMaps found.
struct CheckSummary {
  /// TCP at a cell centre, gamma uniform on the circle, arm / pair / cell uniform. Must be 0
  /// violations for conservative maps.
  CheckCounts on_grid;
  /// TCP uniform in the grid's bounding box: the paper's smoothness assumption at work.
  CheckCounts off_grid;
  double time_s = 0;
  std::string BriefReport() const;
};

/// Draws random poses, runs the exact IK (`ik[Index(arm)]`) and counts violations.
/// @throws InputError when the options are invalid.
CheckSummary CheckKinematicMaps(const KinematicMaps& maps, const std::array<const IkSolver*, 2>& ik,
                                const CheckOptions& options);

}  // namespace ctamp
