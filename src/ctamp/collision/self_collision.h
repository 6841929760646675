#pragma once

// Which robot link pairs need no self-collision check, found by sampling as MoveIt's setup
// assistant does, and cached beside the kinematic maps (docs/formats/robot_profile.md
// "Self-collision pairs").

#include <cstdint>
#include <filesystem>
#include <vector>

#include "ctamp/collision/fcl_world.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {

/// Options of SampleSelfCollisionPairs.
struct SelfCollisionOptions {
  /// Random configurations of both arms drawn uniformly within the joint limits (MoveIt's
  /// default sampling density is 10,000). >= 100.
  int samples = 10000;
  /// A pair colliding in at least this fraction of the samples is "always" in collision
  /// (MoveIt: 95%). In (0, 1].
  double always_fraction = 0.95;
  /// The generator's seed: same seed, same pairs.
  std::uint64_t seed = 1;

  /// @throws InputError ("SelfCollisionOptions") for a value out of range.
  void Validate() const;
};

/// The sampled pairs, by link name, each sorted (link1 < link2) and in order.
struct SelfCollisionPairs {
  /// In collision in at least always_fraction of the samples: meshes of neighbouring links
  /// that overlap whatever the joints do. Never checked (WithSelfCollisionPairs).
  std::vector<DisabledLinkPair> always;
  /// Checked by FclCollisionWorld and never in collision in any sample. MoveIt's setup
  /// assistant disables these too; ctamp keeps checking them, since a sample is no proof.
  std::vector<DisabledLinkPair> never;
  int samples = 0;
};

/// Samples configurations of both arms (the robot alone, no scene) and counts, for every robot
/// link pair FclCollisionWorld checks with `world_options`, how often it collides.
/// @throws InputError when the options are invalid.
SelfCollisionPairs SampleSelfCollisionPairs(const RobotModel& robot,
                                            const SelfCollisionOptions& options = {},
                                            const FclWorldOptions& world_options = {});

/// The cache file of a robot's sampled pairs: CacheDir() / "selfcollision-<robot name>-<identity>-
/// s<samples>.json".
std::filesystem::path SelfCollisionCachePath(const RobotModel& robot,
                                             const SelfCollisionOptions& options);

/// The pairs from the cache when it holds them for this robot identity and sample count, else
/// sampled and written to the cache (atomically; a cache that cannot be written is only
/// skipped). A robot without mesh collision shapes, or whose SRDF gave the pairs, needs no
/// sampling: the result is empty.
SelfCollisionPairs LoadOrSampleSelfCollisionPairs(const RobotModel& robot,
                                                  const SelfCollisionOptions& options = {});

/// The robot as every command uses it: `robot` with LoadOrSampleSelfCollisionPairs' `always`
/// pairs disabled (RobotModel::WithDisabledPairs).
RobotModel WithSelfCollisionPairs(RobotModel robot, const SelfCollisionOptions& options = {});

}  // namespace ctamp
