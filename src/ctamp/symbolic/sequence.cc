#include "ctamp/symbolic/sequence.h"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "ctamp/common/error.h"
#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/scene/scene.h"

namespace ctamp {
namespace {

struct KindRow {
  ActionKind kind;
  std::string_view keyword;
  /// Parameter names in file order, as used in messages (InputError::field).
  std::vector<std::string_view> params;
};

const std::vector<KindRow>& KindTable() {
  static const std::vector<KindRow> table = {
      {ActionKind::kPick, "pick", {"side", "grasp", "orientation", "object"}},
      {ActionKind::kPlace, "place", {"side", "grasp", "location", "orientation", "object"}},
      {ActionKind::kStack, "stack", {"side", "grasp", "below", "orientation", "object"}},
      {ActionKind::kPickRegrasp, "pick_regrasp", {"side", "grasp", "orientation", "object"}},
      {ActionKind::kPlaceRegrasp, "place_regrasp", {"side", "grasp", "orientation", "object"}},
      {ActionKind::kMoveAway, "move_away", {"side"}},
      {ActionKind::kPourPrepare, "pour_prepare", {"side", "grasp", "target", "object"}},
      {ActionKind::kPour, "pour", {"side", "grasp", "target", "object"}},
  };
  return table;
}

const KindRow& RowOf(ActionKind kind) {
  for (const KindRow& row : KindTable()) {
    if (row.kind == kind) return row;
  }
  CTAMP_DEMAND(false);
}

std::string Usage(const KindRow& row) {
  std::string usage(row.keyword);
  for (std::string_view p : row.params) {
    usage += ' ';
    for (char c : p) usage += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return usage;
}

std::string_view HandToken(Arm arm) { return arm == Arm::kLeft ? "left_hand" : "right_hand"; }

// The language names hands left_hand / right_hand (§III-A); arm.h's ParseArm lives in the
// robot library, which the symbolic layer does not otherwise need.
std::optional<Arm> ParseHand(std::string_view token) {
  if (token == "left_hand") return Arm::kLeft;
  if (token == "right_hand") return Arm::kRight;
  return std::nullopt;
}

// The characters Tokens splits on (std::isspace in the C locale), so that a line Trim leaves
// non-empty has a token.
constexpr std::string_view kSpace = " \t\n\v\f\r";

std::string Trim(std::string_view s) {
  const auto first = s.find_first_not_of(kSpace);
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(kSpace);
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  std::string t;
  while (in >> t) tokens.push_back(t);
  return tokens;
}

/// The symbolic state of one object while the sequence is replayed.
struct ObjectState {
  const MovableObject* object = nullptr;
  Orientation orientation = Orientation::kOz1;
  std::optional<Arm> held_by;
  std::string on_location;  ///< standing on this location (empty when held or stacked)
  std::string on_object;    ///< stacked on this object
  std::string carries;      ///< the object stacked on this one, if any
  int moves = 0;            ///< how often it was released somewhere, for pour checks
};

/// The symbolic state of one hand.
struct HandState {
  std::string object;  ///< empty: the hand is free
  GraspType grasp = GraspType::kTop;
  bool offering = false;  ///< holding `object` in the air for the other hand (place_regrasp)
  /// After pour_prepare, until the hand's next action: the recipient and its move count.
  std::string pour_target;
  int pour_target_moves = -1;
};

class Parser {
 public:
  Parser(const std::filesystem::path& file, const Scene& scene) : file_(file), scene_(scene) {
    for (const MovableObject& o : scene.objects) {
      ObjectState s;
      s.object = &o;
      s.orientation = o.initial_orientation;
      s.on_location = o.initial_location;
      objects_.push_back(s);
    }
  }

  Sequence Run(const std::string& text) {
    Sequence sequence;
    sequence.file = file_;
    std::istringstream in(text);
    std::string raw;
    int line = 0;
    while (std::getline(in, raw)) {
      ++line;
      const auto hash = raw.find('#');
      const std::string content = Trim(hash == std::string::npos ? raw : raw.substr(0, hash));
      if (content.empty()) continue;
      const std::vector<std::string> tokens = Tokens(content);
      if (tokens[0] == "final") {
        sequence.finals.push_back(ParseFinal(tokens, line, sequence.finals));
        continue;
      }
      Action action = ParseAction(tokens, line);
      action.text = content;
      Apply(action);
      sequence.actions.push_back(std::move(action));
    }
    for (const FinalOrientation& f : sequence.finals) {
      const ObjectState& s = *FindState(f.object);
      if (s.held_by) {
        Fail(f.line, "object",
             f.object + " is still held by the " + std::string(HandToken(*s.held_by)) +
                 " at the end of the sequence; a final orientation needs it put down");
      }
    }
    return sequence;
  }

 private:
  [[noreturn]] void Fail(int line, std::string_view field, const std::string& what) const {
    throw InputError(file_.string(), line, std::string(field), what);
  }

  ObjectState* FindState(std::string_view name) {
    for (ObjectState& s : objects_) {
      if (s.object->name == name) return &s;
    }
    return nullptr;
  }

  bool IsLocation(std::string_view name) const {
    for (const Location& l : scene_.locations) {
      if (l.name == name) return true;
    }
    return false;
  }

  std::string ObjectList() const {
    std::string list;
    for (const ObjectState& s : objects_) list += (list.empty() ? "" : ", ") + s.object->name;
    return list.empty() ? "(none)" : list;
  }

  std::string LocationList() const {
    std::string list;
    for (const Location& l : scene_.locations) list += (list.empty() ? "" : ", ") + l.name;
    return list.empty() ? "(none)" : list;
  }

  ObjectState& ObjectParam(const std::string& token, int line, std::string_view field) {
    ObjectState* s = FindState(token);
    if (s == nullptr) {
      std::string what = "unknown object '" + token + "'";
      if (IsLocation(token)) what += " (it is a location)";
      Fail(line, field, what + "; the scene's objects are " + ObjectList());
    }
    return *s;
  }

  FinalOrientation ParseFinal(const std::vector<std::string>& tokens, int line,
                              const std::vector<FinalOrientation>& earlier) {
    if (tokens.size() != 3) {
      Fail(line, "parameters",
           "final takes 2 parameters, got " + std::to_string(tokens.size() - 1) +
               "; usage: final OBJECT ANGLE");
    }
    FinalOrientation f;
    f.line = line;
    f.object = ObjectParam(tokens[1], line, "object").object->name;
    for (const FinalOrientation& e : earlier) {
      if (e.object == f.object) {
        Fail(line, "object",
             "a second final orientation for " + f.object + " (first on line " +
                 std::to_string(e.line) + ")");
      }
    }
    const std::string& a = tokens[2];
    double angle = 0;
    const auto [end, ec] = std::from_chars(a.data(), a.data() + a.size(), angle);
    if (ec != std::errc() || end != a.data() + a.size() || !std::isfinite(angle)) {
      Fail(line, "angle", "'" + a + "' is not a finite number (radians)");
    }
    // Wrapped, as every angle is where it enters (the scene's yaws too): the goal holds
    // modulo 2π, and the network's domains are built around (-π, π].
    f.angle = WrapAngle(angle);
    return f;
  }

  Action ParseAction(const std::vector<std::string>& tokens, int line) {
    const KindRow* row = nullptr;
    for (const KindRow& r : KindTable()) {
      if (r.keyword == tokens[0]) row = &r;
    }
    if (row == nullptr) {
      Fail(line, "keyword",
           "unknown action '" + tokens[0] +
               "'; expected pick, place, stack, pick_regrasp, place_regrasp, move_away, "
               "pour_prepare, pour or final");
    }
    const size_t arity = row->params.size();
    if (tokens.size() - 1 != arity) {
      Fail(line, "parameters",
           std::string(row->keyword) + " takes " + std::to_string(arity) + " parameter" +
               (arity == 1 ? "" : "s") + ", got " + std::to_string(tokens.size() - 1) +
               "; usage: " + Usage(*row));
    }
    Action action;
    action.kind = row->kind;
    action.line = line;
    for (size_t i = 0; i < arity; ++i) {
      const std::string_view p = row->params[i];
      const std::string& t = tokens[i + 1];
      if (p == "side") {
        const auto arm = ParseHand(t);
        if (!arm) Fail(line, p, "unknown hand '" + t + "'; expected left_hand or right_hand");
        action.arm = *arm;
      } else if (p == "grasp") {
        const auto g = ParseGraspType(t);
        if (!g) Fail(line, p, "unknown grasp type '" + t + "'; expected top, side or bottom");
        action.grasp = *g;
      } else if (p == "orientation") {
        const auto o = ParseOrientation(t);
        if (!o) {
          Fail(line, p,
               "unknown coarse orientation '" + t + "'; expected Ox1, Ox2, Oy1, Oy2, Oz1 or Oz2" +
                   (IsLocation(t) ? "; usage: " + Usage(*row) : std::string()));
        }
        action.orientation = *o;
      } else if (p == "object") {
        action.object = ObjectParam(t, line, p).object->name;
      } else if (p == "location") {
        if (!IsLocation(t)) {
          std::string what = "unknown location '" + t + "'";
          if (FindState(t) != nullptr)
            what += " (it is an object; to put it on an object use stack)";
          if (ParseOrientation(t)) what += " (an orientation; usage: " + Usage(*row) + ")";
          Fail(line, p, what + "; the scene's locations are " + LocationList());
        }
        action.location = t;
      } else if (p == "below") {
        action.below = ObjectParam(t, line, p).object->name;
      } else if (p == "target") {
        action.target = ObjectParam(t, line, p).object->name;
      }
    }
    return action;
  }

  void CheckGraspAllowed(const Action& a, const MovableObject& o) const {
    if (!o.grasp(a.grasp)) {
      Fail(a.line, "grasp",
           o.name + " does not allow a " + std::string(ToString(a.grasp)) + " grasp");
    }
  }

  /// A place needs the object's footprint to fit on the location's rectangle (§V-C).
  void CheckFits(const Action& a, const MovableObject& o) const {
    const Location& loc = *scene_.FindLocation(a.location);
    const PlacementRegion region = PlacementRegionFor(loc, o, a.orientation);
    if (region.Fits()) return;
    const auto m = [](double v) {
      std::ostringstream out;
      out << v;
      return out.str();
    };
    Fail(a.line, "location",
         "location '" + loc.name + "' (" + m(2 * loc.half_size.x()) + " x " +
             m(2 * loc.half_size.y()) + " m) is too small for " + o.name + " in " +
             std::string(ToString(a.orientation)) + ", whose footprint is " +
             m(region.footprint.x()) + " x " + m(region.footprint.y()) +
             " m along the location's axes: no placement keeps the object on the rectangle");
  }

  /// The hand must hold a.object, with the grasp type named in the action.
  void CheckHolding(const Action& a, const HandState& hand) const {
    if (hand.object != a.object) {
      Fail(a.line, "object",
           "the " + std::string(HandToken(a.arm)) + " does not hold " + a.object +
               (hand.object.empty() ? " (it is empty)" : " (it holds " + hand.object + ")"));
    }
    if (hand.grasp != a.grasp) {
      Fail(a.line, "grasp",
           a.object + " is held with a " + std::string(ToString(hand.grasp)) + " grasp, not " +
               std::string(ToString(a.grasp)));
    }
  }

  void CheckOrientationMatches(const Action& a, const ObjectState& s) const {
    if (s.orientation != a.orientation) {
      Fail(a.line, "orientation",
           a.object + " is in " + std::string(ToString(s.orientation)) + ", not " +
               std::string(ToString(a.orientation)));
    }
  }

  void Release(ObjectState& s) {
    if (!s.on_object.empty()) FindState(s.on_object)->carries.clear();
    s.on_object.clear();
    s.on_location.clear();
  }

  void Apply(const Action& a) {
    HandState& hand = hands_[Index(a.arm)];
    HandState& other = hands_[Index(Other(a.arm))];
    const std::string hand_name(HandToken(a.arm));
    const bool was_pour_prepared = !hand.pour_target.empty();
    const std::string pour_target = hand.pour_target;
    const int pour_target_moves = hand.pour_target_moves;
    hand.pour_target.clear();
    switch (a.kind) {
      case ActionKind::kPick:
      case ActionKind::kPickRegrasp: {
        ObjectState& s = *FindState(a.object);
        if (!hand.object.empty()) {
          Fail(a.line, "side", "the " + hand_name + " already holds " + hand.object);
        }
        if (a.kind == ActionKind::kPick) {
          if (s.held_by) {
            Fail(
                a.line, "object",
                a.object + " is held by the " + std::string(HandToken(*s.held_by)) +
                    (other.offering && other.object == a.object ? "; take it over with pick_regrasp"
                                                                : ""));
          }
        } else if (!s.held_by || *s.held_by == a.arm || !other.offering) {
          Fail(a.line, "object",
               "pick_regrasp takes an object that the other hand offers after place_regrasp; " +
                   a.object +
                   (s.held_by ? " is held by the " + std::string(HandToken(*s.held_by)) +
                                    " without place_regrasp"
                              : " is not held"));
        }
        if (!s.carries.empty()) {
          Fail(a.line, "object", s.carries + " is stacked on " + a.object);
        }
        CheckOrientationMatches(a, s);
        CheckGraspAllowed(a, *s.object);
        if (a.kind == ActionKind::kPickRegrasp) {
          other = HandState{};
        }
        Release(s);
        s.held_by = a.arm;
        hand = HandState{};
        hand.object = a.object;
        hand.grasp = a.grasp;
        break;
      }
      case ActionKind::kPlace:
      case ActionKind::kStack:
      case ActionKind::kPlaceRegrasp: {
        CheckHolding(a, hand);
        ObjectState& s = *FindState(a.object);
        if (a.kind == ActionKind::kStack) {
          ObjectState& below = *FindState(a.below);
          if (a.below == a.object) Fail(a.line, "below", "cannot stack " + a.object + " on itself");
          if (!below.object->stackable) {
            Fail(a.line, "below", a.below + " is not stackable");
          }
          if (below.held_by) {
            Fail(a.line, "below",
                 a.below + " is held by the " + std::string(HandToken(*below.held_by)));
          }
          if (!below.carries.empty()) {
            Fail(a.line, "below", below.carries + " is already stacked on " + a.below);
          }
          if (below.orientation != a.orientation) {
            Fail(a.line, "orientation",
                 "a stacked object takes the orientation of the one below: " + a.below + " is in " +
                     std::string(ToString(below.orientation)));
          }
          below.carries = a.object;
          s.on_object = a.below;
        } else if (a.kind == ActionKind::kPlace) {
          CheckFits(a, *s.object);
          s.on_location = a.location;
        }
        s.orientation = a.orientation;
        if (a.kind == ActionKind::kPlaceRegrasp) {
          hand.offering = true;
        } else {
          s.held_by.reset();
          ++s.moves;
          hand = HandState{};
        }
        break;
      }
      case ActionKind::kMoveAway:
        if (hand.offering) {
          Fail(a.line, "side",
               "the " + hand_name + " offers " + hand.object +
                   " for a regrasp; moving it away would move the object");
        }
        break;
      case ActionKind::kPourPrepare: {
        CheckHolding(a, hand);
        if (a.grasp != GraspType::kSide) {
          Fail(a.line, "grasp",
               "pouring needs a side grasp (the pour kinematic map rotates the side grasp of an "
               "upright object about x)");
        }
        ObjectState& target = *FindState(a.target);
        if (a.target == a.object)
          Fail(a.line, "target", "cannot pour " + a.object + " into itself");
        if (target.held_by) {
          Fail(a.line, "target",
               a.target + " is held by the " + std::string(HandToken(*target.held_by)));
        }
        FindState(a.object)->orientation = Orientation::kOz1;
        hand.offering = false;
        hand.pour_target = a.target;
        hand.pour_target_moves = target.moves;
        break;
      }
      case ActionKind::kPour: {
        CheckHolding(a, hand);
        if (!was_pour_prepared || pour_target != a.target) {
          Fail(a.line, "keyword",
               "pour must follow pour_prepare " + hand_name + " " + std::string(ToString(a.grasp)) +
                   " " + a.target + " " + a.object + " (the hand's previous action)");
        }
        if (FindState(a.target)->moves != pour_target_moves || FindState(a.target)->held_by) {
          Fail(a.line, "target", a.target + " was moved after pour_prepare");
        }
        break;
      }
    }
  }

  const std::filesystem::path& file_;
  const Scene& scene_;
  std::vector<ObjectState> objects_;
  std::array<HandState, 2> hands_;
};

}  // namespace

std::string_view ToString(ActionKind kind) { return RowOf(kind).keyword; }

Sequence ParseSequence(const std::string& text, const std::filesystem::path& file,
                       const Scene& scene) {
  return Parser(file, scene).Run(text);
}

Sequence LoadSequence(const std::filesystem::path& file, const Scene& scene) {
  RequireInputFile(file, "sequence");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "", "cannot read the sequence file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(file.string(), 0, "", "error while reading the sequence file");
  return ParseSequence(buffer.str(), file, scene);
}

std::vector<int> FinalLines(const Sequence& sequence) {
  std::vector<int> lines;
  for (const FinalOrientation& f : sequence.finals) lines.push_back(f.line);
  return lines;
}

}  // namespace ctamp
