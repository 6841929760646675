#pragma once

// The file of one shard of a kinematic-map build (`ctamp kinmap build --shard K/N`; layout in
// docs/formats/kinmap.md, "Shard files"), and the merge of a build's shard files into a map
// file (`ctamp kinmap merge`).

#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/kinmap/build_maps.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// The format version SaveMapShard writes and LoadMapShard reads.
inline constexpr std::uint32_t kMapShardFormatVersion = 1;

/// Writes `shard` to `path` through WriteFileAtomically: a build killed before the end leaves
/// no file.
/// @throws InputError when the file cannot be written.
void SaveMapShard(const KinematicMapShard& shard, const std::filesystem::path& path);

/// Reads a file written by SaveMapShard.
/// @throws InputError naming the file: missing, not a shard file (magic), another format
///         version, truncated, checksum mismatch, or inconsistent counts.
KinematicMapShard LoadMapShard(const std::filesystem::path& path);

/// BuildKinematicMapShard for the arms of `robot`.
/// @throws InputError for invalid options or shard.
KinematicMapShard BuildKinematicMapShard(const RobotModel& robot, const KinmapOptions& options,
                                         const Shard& shard);

/// Loads the shard files of one build of `robot` and merges them (MergeKinematicMapShards):
/// the maps BuildKinematicMaps(robot, options) gives for the shards' options.
/// @throws InputError naming the file that is bad, of another robot or build, or repeated,
///         or the folder of the first when a shard is missing.
KinematicMaps MergeMapShardFiles(const RobotModel& robot,
                                 const std::vector<std::filesystem::path>& files,
                                 KinmapSummary* summary = nullptr);

}  // namespace ctamp
