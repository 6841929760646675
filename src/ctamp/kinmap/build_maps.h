#pragma once

// The offline build of the kinematic maps (§V-E): for every arm, map pair, grid cell and angle
// sample, the exact IK existence test; per cell the covering arc of the feasible angles, then
// the arcs unwrapped across the grid. Cells are scheduled dynamically across threads and each
// result goes to its own slot, so the maps do not depend on thread timing.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/common/shard.h"
#include "ctamp/kinmap/kinematic_maps.h"
#include "ctamp/robot/ik.h"

namespace ctamp {

/// A necessary condition for IK on an arm whose shoulder and wrist are spherical: the distance
/// from the shoulder centre to the wrist centre must lie in [d_min, d_max] (it depends only on
/// the elbow joint). The wrist centre of a TCP pose X_WT is X_WT * p_TW.
struct WristFilter {
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();  ///< shoulder centre, world
  Eigen::Vector3d p_TW = Eigen::Vector3d::Zero();  ///< wrist centre in the TCP frame
  double d_min = 0;
  double d_max = 0;
};

/// What the build needs to know of one arm.
struct ArmSetup {
  /// Centre of the ball that bounds the TCP positions (the shoulder) and its radius.
  Eigen::Vector3d p_W_shoulder = Eigen::Vector3d::Zero();
  double reach = 0;
  /// Makes one IK solver; called once per thread, so solvers need not be thread-safe.
  std::function<std::unique_ptr<IkSolver>()> make_ik;
  /// Applied before each IK call when present. Must be a necessary condition for IK.
  std::optional<WristFilter> wrist;
  /// Right arm only, set by a caller that has checked that the robot is mirror-symmetric about
  /// the world xz-plane (MirrorSymmetry in robot_maps.h): this arm has an IK solution at (p, R)
  /// exactly when the left arm has one at (M p, M R D), M = diag(1, -1, 1). The build then
  /// derives this arm's maps from the left arm's, when the two grids mirror each other and
  /// every pair's mirror image is a pair of the build; otherwise it tests this arm as well.
  std::optional<Eigen::Matrix3d> mirror_D;
};

/// Options of BuildKinematicMaps.
struct KinmapOptions {
  /// Edge of a grid cell, metres. In [0.005, 1].
  double resolution = 0.05;
  /// Requested angle step, radians; the build uses 2π / n with n = AngleSampleCount(step).
  /// In [0.001, π].
  double angle_step = 0.1;
  /// Names of the pairs to build (see AllMapPairs); empty for all of them.
  std::vector<std::string> pairs;
  /// Worker threads; 0 for std::thread::hardware_concurrency().
  int threads = 0;
  /// A progress bar on stderr (only drawn when stderr is a terminal).
  bool progress = true;
  /// Optional stop flag (InterruptFlag() in common/interrupt.h), polled per block of cells:
  /// once set, the build stops and throws InterruptedError. Not owned.
  const std::atomic<bool>* interrupt = nullptr;
  /// @throws InputError naming the option when a value is out of range or a pair unknown.
  void Validate() const;
};

/// What a build did.
struct KinmapSummary {
  double build_time_s = 0;
  int threads = 0;
  int pairs = 0;
  /// Pairs tested with IK; the others describe the same orientations as a tested pair.
  int tested_pairs = 0;
  std::int64_t cells = 0;            ///< grid cells of both arms (per pair counted once)
  std::int64_t cells_in_reach = 0;   ///< cells whose centre lies in the reach ball
  std::int64_t cell_tests = 0;       ///< (cell in reach, tested pair) combinations
  std::int64_t angle_tests = 0;      ///< (cell, pair, angle) samples
  std::int64_t ik_calls = 0;         ///< of those, the samples that passed the wrist filter
  std::int64_t reachable_cells = 0;  ///< (cell, pair) combinations with a feasible angle
  std::array<bool, 2> wrist_filter{false, false};
  /// True when some of the right arm's maps were derived from the left arm's by mirror
  /// symmetry; mirrored_pairs of the tested pairs were (the others were tested).
  bool mirrored = false;
  int mirrored_pairs = 0;
  /// Cells (per pair) tested per second of wall time.
  double CellsPerSecond() const;
  /// A few lines for the command line.
  std::string BriefReport() const;
};

/// Builds the maps of both arms.
/// @param arms     the left and the right arm.
/// @param robot_name, robot_identity  stored in the maps (RobotModel::name(), identity()).
/// @throws InputError when the options are invalid; InterruptedError when options.interrupt
///         was set during the build (once every worker thread has stopped).
KinematicMaps BuildKinematicMaps(const std::array<ArmSetup, 2>& arms, std::string robot_name,
                                 std::string robot_identity, const KinmapOptions& options,
                                 KinmapSummary* summary = nullptr);

/// One unit of a build's IK work: the grid of arm `arm` (0 left, 1 right) tested on pair
/// `pair` (an index into the build's pairs). Pairs derived from another pair, and the right
/// arm's pairs derived by mirror symmetry, are no units: the merge derives them.
struct MapBuildUnit {
  int arm = 0;
  int pair = 0;
  bool operator==(const MapBuildUnit&) const = default;
};

/// The units of a build of `options` on `arms`, in the order shards take them: the left
/// arm's tested pairs, then the right arm's (default robot: 12 + 6).
/// @throws InputError when the options are invalid.
std::vector<MapBuildUnit> MapBuildUnits(const std::array<ArmSetup, 2>& arms,
                                        const KinmapOptions& options);

/// What shard K of N of a build holds (BuildKinematicMapShard; file format in
/// docs/formats/kinmap.md, SaveMapShard): for units [shard.First(U), shard.Last(U)) of
/// MapBuildUnits, per cell the reachable flag and the covering arc in double precision, before
/// the merge derives, unwraps and rounds them.
struct KinematicMapShard {
  std::string robot_name;
  std::string robot_identity;
  std::string commit;              ///< BuildCommit() of the build that made it
  double resolution = 0;           ///< KinmapOptions::resolution
  double angle_step = 0;           ///< KinmapOptions::angle_step, as requested
  std::vector<std::string> pairs;  ///< the names of the build's pairs, in order
  Shard shard;
  std::array<MapGrid, 2> grids;
  std::vector<MapBuildUnit> units;
  std::vector<std::vector<std::uint8_t>> reachable;  ///< per unit, per cell of its arm's grid
  std::vector<std::vector<Arc>> arcs;                ///< per unit, per cell (0, 0 unreachable)
  std::int64_t cell_tests = 0;
  std::int64_t angle_tests = 0;
  std::int64_t ik_calls = 0;
  int threads = 0;
  double build_time_s = 0;
};

/// The IK tests of one shard of the build BuildKinematicMaps(arms, ..., options) would do;
/// options.threads threads, options.progress and options.interrupt as there.
/// @throws InputError for invalid options or shard; InterruptedError as BuildKinematicMaps.
KinematicMapShard BuildKinematicMapShard(const std::array<ArmSetup, 2>& arms,
                                         std::string robot_name, std::string robot_identity,
                                         const KinmapOptions& options, const Shard& shard);

/// The maps from every shard of one build: equal to BuildKinematicMaps's (the same cells,
/// flags and arcs; build_time_s the sum of the shards' times, summary counts summed).
/// `files[i]` names shards[i] in messages.
/// @throws InputError naming the file: shards of another robot (identity), resolution, angle
///         step, pair list, commit or shard count than the first; a shard given twice; units
///         or grids that are not this robot's; and, naming the first file's folder, a missing
///         shard.
KinematicMaps MergeKinematicMapShards(const std::array<ArmSetup, 2>& arms,
                                      std::string_view robot_identity,
                                      const std::vector<KinematicMapShard>& shards,
                                      const std::vector<std::string>& files,
                                      KinmapSummary* summary = nullptr);

}  // namespace ctamp
