#pragma once

// Sharded experiments (docs/cluster.md): shard K of N runs the runs
// [ExperimentOptions::shard.First(runs), .Last(runs)) into a folder of its own, and MergeShards
// puts N such folders back together into the ExperimentResult of the whole experiment, whose
// runs.csv, instances.csv and summary.json (WriteExperimentFolder) equal those of the
// unsharded run apart from the times. A shard folder holds:
//
//   shard.json    the manifest: experiment, shard K/N and its runs, the options that decide
//                 the rows, robot, maps and ctamp commit, and `status`: running (written
//                 first), complete, interrupted or failed (with `message`);
//   records.json  every record in full (the summary's inputs, solutions included);
//   runs.csv, instances.csv   the shard's rows, as an unsharded run writes them.
//
// Every file is written through WriteFileAtomically (shards may share a file system), and
// shard.json with status complete last of all, so that a shard killed at any point is never
// taken for a complete one.

#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/experiments/experiment.h"
#include "ctamp/reasoner/reasoner.h"

namespace ctamp {

/// What, besides the options, decides an experiment's rows: the robot, its maps and the build.
struct ExperimentProvenance {
  std::string robot_name;
  std::string robot_identity;  ///< RobotModel::identity()
  double maps_resolution = 0;  ///< KinematicMaps::resolution()
  double maps_angle_step = 0;  ///< KinematicMaps::angle_step()
  std::string commit;          ///< BuildCommit()
};

/// The provenance of experiments run on `setup` by this build.
ExperimentProvenance ProvenanceOf(const RobotSetup& setup);

/// The state a shard folder's manifest records.
enum class ShardStatus { kRunning, kComplete, kInterrupted, kFailed };

/// "running", "complete", "interrupted", "failed".
std::string_view ToString(ShardStatus status);

/// Writes shard.json with status running into `dir` (created): call before RunExperiment, so
/// that a shard killed while running leaves a folder that says so.
/// @throws InputError when the folder or the file cannot be written.
void WriteShardStarted(ExperimentKind kind, const ExperimentOptions& options,
                       const ExperimentProvenance& provenance, const std::filesystem::path& dir);

/// Writes the shard's records.json, runs.csv and instances.csv, then shard.json with status
/// complete (or interrupted when result.interrupted).
/// @throws InputError when a file cannot be written.
void WriteShardFolder(const ExperimentResult& result, const ExperimentProvenance& provenance,
                      const std::filesystem::path& dir);

/// Rewrites shard.json with status failed and `message` (the error that stopped the shard).
/// @throws InputError when the file cannot be written.
void WriteShardFailed(ExperimentKind kind, const ExperimentOptions& options,
                      const ExperimentProvenance& provenance, const std::string& message,
                      const std::filesystem::path& dir);

/// What MergeShards read.
struct MergedExperiment {
  /// The whole experiment: records of every shard ordered by run, options.shard whole,
  /// options.jobs those of shard 0, wall_time_s the sum of the shards' wall times.
  ExperimentResult result;
  ExperimentProvenance provenance;
  /// The folders, ordered by shard index.
  std::vector<std::filesystem::path> shards;
};

/// Reads the shard folders of one experiment and merges them. Demands that every folder is a
/// complete shard (shard.json status complete, its records.json whole), that all have the same
/// experiment, shard count, options (all but jobs), robot, maps and commit, and that every
/// shard 0 ... N-1 is given exactly once.
/// @throws InputError naming the folder (file = the folder or its file, field = what differs
///         or is wrong): not a shard folder, a shard not complete (its status; a Slurm exit
///         status from the folder's slurm.exit when present), a mismatch with the first
///         folder, a shard given twice; and, naming the first folder, a missing shard.
MergedExperiment MergeShards(const std::vector<std::filesystem::path>& dirs);

}  // namespace ctamp
