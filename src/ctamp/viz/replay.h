#pragma once

// Replays a solution (docs/formats/solution.md, written by `ctamp solve --out`) through the
// world states it passes: the arm of each step moves along its joint path, interpolated for
// an animation, and a held object moves with its hand (X_WO = X_WT * X_TO). The viewer turns
// each frame into shape poses (FclCollisionWorld::ShapePoses).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/collision/world_state.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"

namespace ctamp {

/// Options of ReplaySolution. Aggregate with defaults; checked by Validate().
struct ReplayOptions {
  /// Largest joint-space distance between consecutive frames of a motion (InterpolatePath),
  /// radians. > 0 and finite.
  double max_joint_step = 0.04;
  /// Animation speed: joint-space distance covered per second of animation, radians per
  /// second. > 0 and finite.
  double joint_speed = 1.0;
  /// Seconds the animation rests in the initial state and after each action (grasp,
  /// release), >= 0 and finite.
  double pause_s = 0.4;

  /// @throws InputError naming the `ctamp view` option (--max-step, --speed, --pause) out of
  ///         range.
  void Validate() const;
};

/// One step of a solution as the viewer needs it.
struct ReplayStep {
  int action = 0;  ///< 1-based action number in the sequence
  int line = 0;    ///< its line in the sequence file
  std::string text;
  std::string kind;  ///< "pick", "place", ... (ActionKind names)
  Arm arm = Arm::kLeft;
  std::string object;  ///< empty for move_away
};

/// One animation frame: the time, the step being executed (index into ReplayResult::steps,
/// -1 before the first) and the whole world.
struct ReplayFrame {
  double t = 0;
  int step = -1;
  WorldState world;
};

/// What ReplaySolution produced.
struct ReplayResult {
  std::string outcome;     ///< the solution's "outcome" ("solved", "rejected", ...)
  std::string message;     ///< summary.message
  int culprit_action = 0;  ///< summary.culprit_action, 0 when none
  std::vector<ReplayStep> steps;
  /// At least one frame (the initial state at t = 0), sorted by time; the last one is the
  /// final state.
  std::vector<ReplayFrame> frames;
  double duration_s = 0;  ///< time of the last frame
};

/// Replays `solution` (a parsed solution document) in `scene` with `robot`.
///
/// Frames: the initial state, then per step the interpolated path of its arm (the step's
/// object moving with the hand while it is held), then the state after the step (after a pick
/// the hand holds the object with the grasp X_TO = X_WT^-1 X_WO; after a place or stack the
/// object stands at the step's object_pose; a pick_regrasp takes it from the other hand), each
/// followed by a pause. A solution without steps (rejected, cut off) gives the initial frame.
/// @param file the solution's file name, for messages.
/// @throws InputError naming the file and the field when the document is not a ctamp
///         solution, was computed for another robot (joint names differ), names an object the
///         scene lacks, misses an initial object, has a path that is not 7 finite numbers per
///         waypoint, or when `options` are invalid.
ReplayResult ReplaySolution(const nlohmann::json& solution, const std::string& file,
                            const RobotModel& robot, const Scene& scene,
                            const ReplayOptions& options = {});

}  // namespace ctamp
