#pragma once

// Kinematic maps of a loaded robot: the build inputs taken from a RobotModel, and the map cache
// (docs/formats/kinmap.md "Cache").

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string_view>

#include "ctamp/kinmap/build_maps.h"
#include "ctamp/kinmap/kinematic_maps.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// D when the right arm is the mirror image of the left about the world xz-plane: joint
/// origins and axes mirrored at q = 0, q_right = s .* q_left + c (s = ±1 from the axes, c from
/// the limits) mapping the joint limits onto each other, and FK agreeing at random
/// configurations: TcpPose(right, s .* q + c) =
/// (M p, M R D) with (p, R) = TcpPose(left, q), M = diag(1, -1, 1). nullopt otherwise.
std::optional<Eigen::Matrix3d> MirrorSymmetry(const RobotModel& robot);

/// The build inputs of arm `a`: IK from MakeIkSolver (one solver per thread). For an SRS arm
/// (DetectSrsGeometry) the reach ball is centred on the shoulder centre S with radius
/// max |SW| + |WT| and the wrist filter is on, with [d_min, d_max] the range of |SW| over the
/// elbow joint's limits. For a semi-analytic arm (DetectSemiAnalyticGeometry) the ball is
/// centred on S with radius max |SW| + max |WT|, and the wrist filter tests |SC|, C the foot of
/// W on axis 7 (fixed in the TCP frame), against that range widened by |WC|. Otherwise the
/// ball is the chain's first joint origin and ArmChain::reach, without a wrist filter. For the
/// right arm, mirror_D = MirrorSymmetry(robot). `robot` must outlive the setup.
ArmSetup MakeArmSetup(const RobotModel& robot, Arm a);

/// BuildKinematicMaps for both arms of `robot`.
/// @throws InputError when the options are invalid.
KinematicMaps BuildKinematicMaps(const RobotModel& robot, const KinmapOptions& options,
                                 KinmapSummary* summary = nullptr);

/// The cache file of the full maps of `robot` at the options' resolution and angle step:
/// CacheDir() / "kinmap-<robot name>-<identity>-r<resolution>-a<angle step>-v<format>.ctkm",
/// format = kKinmapFormatVersion, so that ctamp builds of other format versions sharing one
/// cache each keep their own file.
std::filesystem::path MapCachePath(const RobotModel& robot, const KinmapOptions& options);

/// The name MapCachePath gave before format version 4, without "-v<format>" (files of version
/// 2 or 3, which older ctamp builds read and write).
std::filesystem::path LegacyMapCachePath(const RobotModel& robot, const KinmapOptions& options);

/// Loads a cache file (KinematicMaps::Load with `identity`). A file of an older format version
/// (it loads by copying its arrays) is saved again in the current one, atomically, so that the
/// next process maps it in place; when that save fails (a read-only cache) the file stays.
/// @throws InputError as KinematicMaps::Load.
KinematicMaps LoadCachedMaps(const std::filesystem::path& path, std::string_view identity);

/// The maps a command needs. With a non-empty `path_or_empty` (--maps FILE): loads that file,
/// which must be for this robot. Otherwise loads MapCachePath(robot, options) (LoadCachedMaps,
/// which upgrades a file of an older format version); when that file is missing, loads
/// LegacyMapCachePath's file and saves it under MapCachePath (the old file stays, for older
/// ctamp builds); when neither is there or usable, builds every pair (the
/// options' pair list is ignored), says so on stderr, and saves the maps to the cache.
/// @throws InputError when the given file is bad or the options are invalid.
KinematicMaps LoadOrBuildMaps(const RobotModel& robot, const KinmapOptions& options,
                              const std::filesystem::path& path_or_empty);

}  // namespace ctamp
