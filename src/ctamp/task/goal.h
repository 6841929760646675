#pragma once

// Goals of `ctamp plan` (docs/planning.md): a conjunction of resting relations (an object on a
// location or on another object, optionally in a coarse orientation), filled recipients, arms
// moved away (at home), and objects that may stay held. Written as a `goal:` list in the scene
// YAML or in a separate goal file.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/geometry/orientation.h"
#include "ctamp/robot/arm.h"

namespace ctamp {
struct Scene;
}

namespace ctamp::task {

/// One conjunct of a goal.
struct GoalAtom {
  enum class Kind {
    kOn,      ///< `{object: O, on: S[, orientation: Oz2]}`: O rests on location or object S
    kFilled,  ///< `{filled: T}`: something was poured into T
    kAway,    ///< `{away: left_hand}`: the arm ends at home (move_away, or never used)
    kHeld,    ///< `{held: O}`: O ends in a hand (otherwise every object must end resting)
  };
  Kind kind = Kind::kOn;
  std::string object;                      ///< kOn, kFilled (the recipient), kHeld
  std::string support;                     ///< kOn: a location or an object of the scene
  std::optional<Orientation> orientation;  ///< kOn; nullopt: any
  Arm arm = Arm::kLeft;                    ///< kAway
  int line = 0;                            ///< 1-based line in the file
};

/// A conjunction of goal atoms, checked against a scene.
struct Goal {
  std::filesystem::path file;
  std::vector<GoalAtom> atoms;
};

/// Parses the `goal` list of a YAML document (a scene with a `goal:` section, or a goal file
/// holding only that key) against a scene.
/// @throws InputError(file, line, field) for a missing or malformed `goal`, an unknown key,
///         object, location or arm, and contradictions: two resting places for one object,
///         an object on itself, two objects on one, a stack cycle, stacked orientations that
///         differ, an object both held and resting, a support that is not stackable.
Goal ParseGoal(const std::string& yaml, const std::filesystem::path& file, const Scene& scene);

/// Reads and parses a goal file or a scene file with a goal section.
/// @throws InputError as ParseGoal, or when the file cannot be read.
Goal LoadGoal(const std::filesystem::path& file, const Scene& scene);

/// Whether the YAML file has a top-level `goal` key (false when unreadable or malformed).
bool HasGoalSection(const std::filesystem::path& file);

}  // namespace ctamp::task
