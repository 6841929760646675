#pragma once

// Symbolic action sequences (§III-A): one action per line, parameters in the paper's order,
// `#` comments. Parsing tracks the symbolic state (which hand holds what, what stands where)
// and refuses sequences that are not symbolically valid. Grammar: docs/formats/sequence.md.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/geometry/orientation.h"
#include "ctamp/robot/arm.h"

namespace ctamp {

struct Scene;

/// The action kinds of the language.
enum class ActionKind {
  kPick,          ///< pick SIDE GRASP ORIENT OBJ
  kPlace,         ///< place SIDE GRASP LOCATION ORIENT OBJ
  kStack,         ///< stack SIDE GRASP BELOW ORIENT OBJ
  kPickRegrasp,   ///< pick_regrasp SIDE GRASP ORIENT OBJ   (take an object held by the other hand)
  kPlaceRegrasp,  ///< place_regrasp SIDE GRASP ORIENT OBJ  (hold it in the air for a hand-over)
  kMoveAway,      ///< move_away SIDE
  kPourPrepare,   ///< pour_prepare SIDE GRASP TARGET OBJ  (held OBJ upright at TARGET's pouring
                  ///< pose)
  kPour,          ///< pour SIDE GRASP TARGET OBJ          (rotate 90° about the pour axis)
};

/// "pick", "place", ..., as written in sequence files.
std::string_view ToString(ActionKind kind);

/// One action. Fields that a kind does not use are empty.
struct Action {
  ActionKind kind = ActionKind::kPick;
  Arm arm = Arm::kLeft;
  GraspType grasp = GraspType::kTop;
  /// The object's coarse orientation: current for pick-like actions, target for place-like.
  Orientation orientation = Orientation::kOz1;
  std::string object;    ///< the manipulated object (empty for move_away)
  std::string location;  ///< place: the target location
  std::string below;     ///< stack: the object stacked onto
  std::string target;    ///< pour_prepare / pour: the recipient
  int line = 0;          ///< 1-based line in the file
  std::string text;      ///< the line as written, without comment
};

/// A final-orientation goal (§VI-D): `final OBJ ANGLE` fixes the object's angle about its
/// reference axis after its last move, modulo 2π.
struct FinalOrientation {
  std::string object;
  double angle = 0;  ///< radians, wrapped into (-π, π] when read
  int line = 0;
};

/// A parsed, symbolically valid sequence.
struct Sequence {
  std::filesystem::path file;
  std::vector<Action> actions;
  std::vector<FinalOrientation> finals;
};

/// The file lines of the sequence's `final` goals, in order (for messages naming them).
std::vector<int> FinalLines(const Sequence& sequence);

/// Parses sequence text against a scene (its objects, locations and initial state).
/// @throws InputError naming the file, the line and the parameter for a malformed line, an
///         unknown object or location, a place on a location too small for the object's
///         footprint (PlacementRegionFor), or a symbolically invalid step (picking with a full
///         hand, placing what is not held, stacking on a non-stackable object, ...).
Sequence ParseSequence(const std::string& text, const std::filesystem::path& file,
                       const Scene& scene);

/// Reads and parses a sequence file. @throws InputError as ParseSequence, or when unreadable.
Sequence LoadSequence(const std::filesystem::path& file, const Scene& scene);

}  // namespace ctamp
