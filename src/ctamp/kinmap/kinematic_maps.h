#pragma once

// Kinematic maps (§V-E): for each arm and map pair, per cell of a 3-D grid of TCP positions,
// the arc [gamma_min, gamma_max] covering every angle at which the TCP template frame rotated
// about the reference axis has an IK solution, and the linear outer approximations
// h_min / h_max over a box of TCP positions. Built by BuildKinematicMaps (build_maps.h), stored
// in one binary file per robot (docs/formats/kinmap.md).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/geometry/box.h"
#include "ctamp/kinmap/cell_array.h"
#include "ctamp/kinmap/covering_arc.h"
#include "ctamp/kinmap/kinematic_bounds.h"
#include "ctamp/kinmap/map_pair.h"
#include "ctamp/robot/arm.h"

namespace ctamp {

/// The format version Save writes. Load also reads versions 2 and 3 (docs/formats/kinmap.md);
/// 2: the unwrapping cut behind the shoulders; 3: XXH3-64 of the whole file, aligned arrays;
/// 4: an XXH3-64 per chunk of cells, checked when the chunk is first read.
inline constexpr std::uint32_t kKinmapFormatVersion = 4;

class CellChunks;

/// The cell grid of one arm: axis-aligned in the world, cell (i, j, k) centred at
/// resolution * (origin + (i, j, k)) and spanning ± resolution / 2 about its centre, so that the
/// grids of all arms and maps of one resolution share their cell boundaries.
struct MapGrid {
  double resolution = 0.05;
  Eigen::Vector3i origin = Eigen::Vector3i::Zero();  ///< world index of cell (0, 0, 0)
  Eigen::Vector3i size = Eigen::Vector3i::Zero();    ///< cells per axis

  int CellCount() const { return size.x() * size.y() * size.z(); }
  int Index(int i, int j, int k) const { return (k * size.y() + j) * size.x() + i; }
  Eigen::Vector3i Coords(int index) const;
  Eigen::Vector3d Centre(int index) const;
  /// The index of the cell containing p (the nearest centre); nullopt outside the grid.
  std::optional<int> CellOf(const Eigen::Vector3d& p) const;
  /// The grid covering the ball of `radius` around `centre`.
  static MapGrid Covering(const Eigen::Vector3d& centre, double radius, double resolution);
};

/// One map: per cell of its arm's grid, reachable or not, and its arc. gamma values are
/// unwrapped (continuous across neighbouring cells) and may leave [-π, π]; a cell whose
/// gamma_max - gamma_min >= 2π admits every angle. Unreachable cells hold 0, 0.
struct KinematicMap {
  CellArray<std::uint8_t> reachable;
  CellArray<float> gamma_min;  ///< rounded down from the double arc
  CellArray<float> gamma_max;  ///< rounded up from the double arc

  int ReachableCount() const;
  /// The cell's arc; nullopt for an unreachable cell.
  std::optional<Arc> CellArc(int index) const;
};

/// The maps of one arm.
struct ArmMaps {
  MapGrid grid;
  Eigen::Vector3d p_W_shoulder = Eigen::Vector3d::Zero();  ///< the centre of the reach ball
  double reach = 0;                                        ///< its radius
  std::vector<KinematicMap> maps;                          ///< indexed like KinematicMaps::pairs()
};

/// Options of Linearize.
struct LinearizeOptions {
  /// Boxes that touch more cells than this get constant bounds (min gamma_min, max gamma_max of
  /// their reachable cells) instead of fitted planes. At least 1.
  int max_fit_cells = 512;
  /// Cells around the box whose values also bound it (dilation). The maps hold IK tests at
  /// cell centres only; a TCP off a centre, or between two sampled angles, may be feasible
  /// where the nearest centre is not. With one cell of dilation and the angle margin, the
  /// bounds hold for every TCP whose feasible angles vary no faster than the map does over one
  /// cell (measured by `ctamp kinmap check`, off-grid rates). At least 0.
  int dilation_cells = 1;
  /// Added outside both bounds, in angle steps of the map (one step covers angles between two
  /// samples). At least 0.
  double angle_margin_steps = 1.0;
  /// @throws InputError when out of range.
  void Validate() const;
};

/// All kinematic maps of one robot.
class KinematicMaps final : public KinematicBounds {
 public:
  /// Assembles maps; every ArmMaps must hold one map per pair, sized like its grid.
  KinematicMaps(std::string robot_name, std::string robot_identity, double resolution,
                double angle_step, std::vector<MapPair> pairs, std::array<ArmMaps, 2> arms,
                double build_time_s);

  const std::string& robot_name() const { return robot_name_; }
  /// The identity (RobotModel::identity()) of the robot the maps were built for.
  const std::string& robot_identity() const { return robot_identity_; }
  double resolution() const { return resolution_; }
  /// The effective angle step 2π / n, n = AngleSampleCount(requested step).
  double angle_step() const { return angle_step_; }
  const std::vector<MapPair>& pairs() const { return pairs_; }
  /// Index into pairs() of the pair named `name`, -1 when absent.
  int PairIndex(std::string_view name) const;
  /// The grid of arm `a` (no cell is read).
  const MapGrid& grid(Arm a) const { return arms_[Index(a)].grid; }
  /// The maps of arm `a`, every cell of them checked first (maps loaded from a file of version
  /// 4 are checked lazily: see Load).
  /// @throws InputError when a cell of the file is corrupted.
  const ArmMaps& arm(Arm a) const;
  /// One map, every cell of it checked first (as arm()).
  /// @throws InputError when a cell of the file is corrupted.
  const KinematicMap& map(Arm a, int pair_index) const;
  double build_time_s() const { return build_time_s_; }
  /// The format version of the file the maps were loaded from; kKinmapFormatVersion for maps
  /// built or merged in this process (Save always writes that).
  std::uint32_t format_version() const { return format_version_; }

  const LinearizeOptions& linearize_options() const { return linearize_options_; }
  /// @throws InputError when the options are out of range.
  void set_linearize_options(const LinearizeOptions& options);

  /// True when the map says gamma (modulo 2π) may have an IK solution with the TCP in the cell
  /// containing p_WT: the cell is reachable and gamma + 2πk lies in its arc for some k.
  /// @throws InputError when the pair is unknown or the cell's chunk of the file is corrupted.
  bool MayBeFeasible(Arm a, std::string_view pair, const Eigen::Vector3d& p_WT, double gamma) const;

  /// h_min and h_max of §V-E over the box of TCP positions. The cells used are every cell the
  /// box intersects (the cell containing a TCP position may have its centre outside the box).
  /// Over those cells' reachable members, least-squares planes through gamma_max and gamma_min
  /// are shifted up (down) until f_max(r) >= gamma_max(c) and f_min(r) <= gamma_min(c) for every
  /// r in the intersection of cell c with the box: conservative for the map read as constant
  /// over each cell. More than max_fit_cells cells, or too few for a plane: constant bounds.
  /// No reachable cell: feasible = false. An empty box (lo > hi on an axis) is infeasible.
  /// @throws InputError for an unknown pair, a NaN bound, or a corrupted chunk of the file that
  ///         holds the cells read (Load).
  LinearBounds Linearize(Arm arm, std::string_view pair, const Box3& box) const override;

  /// Writes the maps to `path` (docs/formats/kinmap.md, the current version) through
  /// WriteFileAtomically, so that an interrupted write never leaves a loadable file. Checks
  /// every cell first (VerifyAll), so that corrupted cells are never saved with new checksums.
  /// @throws InputError when the file cannot be written or VerifyAll throws.
  void Save(const std::filesystem::path& path) const;

  /// Reads maps written by Save (format version 2, 3 or 4), memory-mapping the file; the cell
  /// arrays of versions 3 and 4 are used where they lie in the mapping. Versions 2 and 3 are
  /// checked whole here (checksum and every cell). Version 4 checks its header here (size,
  /// checksum, every field, the robot identity) and each chunk of cells the first time a call
  /// reads it (Linearize, MayBeFeasible, map, arm, VerifyAll), which then throws for a
  /// corrupted chunk; so a process reading a few maps hashes only those. With a non-empty
  /// `expected_identity`, also demands that they were built for that robot.
  /// @throws InputError naming the file and what is wrong: missing, not a map file (magic),
  ///         version V not supported, truncated at byte N, checksum mismatch, built for robot
  ///         hash H but the robot is H', or an inconsistent header.
  static KinematicMaps Load(const std::filesystem::path& path,
                            std::string_view expected_identity = {});

  /// Reads maps from the bytes of a map file, as Load does after reading it, but copies the
  /// arrays and checks every cell at once; `path` is used in messages only.
  /// @throws InputError as Load and VerifyAll.
  static KinematicMaps Parse(std::string_view data, const std::filesystem::path& path,
                             std::string_view expected_identity = {});

  /// Checks every cell not checked yet of maps loaded from a version-4 file (the chunks'
  /// checksums and cells, the reachable counts, the padding): afterwards no read throws. Does
  /// nothing for other maps (checked when loaded or built).
  /// @throws InputError naming the file and the first corrupted chunk.
  void VerifyAll() const;

 private:
  // Parse, with views of `data` instead of copies when `keeper` (which owns data) is given.
  static KinematicMaps FromBytes(std::string_view data, const std::filesystem::path& path,
                                 std::string_view expected_identity,
                                 std::shared_ptr<const void> keeper);
  int PairIndexOrThrow(std::string_view name) const;

  std::string robot_name_;
  std::string robot_identity_;
  double resolution_;
  double angle_step_;
  std::vector<MapPair> pairs_;
  std::array<ArmMaps, 2> arms_;
  double build_time_s_;
  std::uint32_t format_version_ = kKinmapFormatVersion;
  // The lazy check of a mapped version-4 file; null when every cell was checked.
  std::shared_ptr<const CellChunks> chunks_;
  LinearizeOptions linearize_options_;
};

}  // namespace ctamp
