#include "ctamp/task/goal.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "ctamp/common/error.h"
#include "ctamp/scene/scene.h"

namespace ctamp::task {
namespace {

int Line(const YAML::Node& node) {
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : 0;
}

class GoalReader {
 public:
  GoalReader(const std::filesystem::path& file, const Scene& scene) : file_(file), scene_(scene) {}

  Goal Run(const YAML::Node& root) {
    if (!root.IsMap() || !root["goal"]) {
      throw InputError(file_.string(), root.IsMap() ? Line(root) : 0, "goal",
                       "no goal: add a `goal:` list (docs/planning.md)");
    }
    const YAML::Node list = root["goal"];
    if (!list.IsSequence() || list.size() == 0) {
      Fail(list, "goal", "expected a non-empty list of goal conditions");
    }
    Goal goal;
    goal.file = file_;
    for (std::size_t i = 0; i < list.size(); ++i) {
      goal.atoms.push_back(ParseAtom(list[i], "goal[" + std::to_string(i) + "]"));
    }
    Check(goal);
    return goal;
  }

 private:
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    throw InputError(file_.string(), Line(node), field, what);
  }
  [[noreturn]] void Fail(int line, const std::string& field, const std::string& what) const {
    throw InputError(file_.string(), line, field, what);
  }

  std::string Scalar(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) Fail(node, field, "expected a name");
    return node.Scalar();
  }

  std::string Object(const YAML::Node& node, const std::string& field) const {
    const std::string name = Scalar(node, field);
    if (scene_.FindObject(name) == nullptr) {
      std::string list;
      for (const MovableObject& o : scene_.objects) list += (list.empty() ? "" : ", ") + o.name;
      Fail(node, field,
           "unknown object '" + name + "'" +
               (scene_.FindLocation(name) != nullptr ? " (it is a location)" : "") +
               "; the scene's objects are " + (list.empty() ? "(none)" : list));
    }
    return name;
  }

  GoalAtom ParseAtom(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) {
      Fail(node, path,
           "expected a map: {object: O, on: S, orientation: Oz1}, {filled: T}, "
           "{away: left_hand} or {held: O}");
    }
    std::set<std::string> keys;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (key != "object" && key != "on" && key != "orientation" && key != "filled" &&
          key != "away" && key != "held") {
        Fail(kv.first, path + "." + key,
             "unknown key (allowed: object, on, orientation, filled, away, held)");
      }
      keys.insert(key);
    }
    GoalAtom atom;
    atom.line = Line(node);
    const auto only = [&](std::initializer_list<std::string> allowed, const std::string& what) {
      for (const std::string& k : keys) {
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
          Fail(node[k], path + "." + k, "'" + k + "' does not go with " + what);
        }
      }
    };
    if (keys.contains("filled")) {
      only({"filled"}, "filled");
      atom.kind = GoalAtom::Kind::kFilled;
      atom.object = Object(node["filled"], path + ".filled");
    } else if (keys.contains("away")) {
      only({"away"}, "away");
      atom.kind = GoalAtom::Kind::kAway;
      const std::string arm = Scalar(node["away"], path + ".away");
      const std::optional<Arm> a = arm == "left_hand"    ? std::optional(Arm::kLeft)
                                   : arm == "right_hand" ? std::optional(Arm::kRight)
                                                         : std::nullopt;
      if (!a)
        Fail(node["away"], path + ".away",
             "unknown arm '" + arm + "'; expected left_hand or right_hand");
      atom.arm = *a;
    } else if (keys.contains("held")) {
      only({"held"}, "held");
      atom.kind = GoalAtom::Kind::kHeld;
      atom.object = Object(node["held"], path + ".held");
    } else {
      atom.kind = GoalAtom::Kind::kOn;
      if (!keys.contains("object")) Fail(node, path + ".object", "missing: which object");
      if (!keys.contains("on")) Fail(node, path + ".on", "missing: on which location or object");
      atom.object = Object(node["object"], path + ".object");
      atom.support = Scalar(node["on"], path + ".on");
      if (scene_.FindLocation(atom.support) == nullptr &&
          scene_.FindObject(atom.support) == nullptr) {
        std::string list;
        for (const Location& l : scene_.locations) list += (list.empty() ? "" : ", ") + l.name;
        for (const MovableObject& o : scene_.objects) list += (list.empty() ? "" : ", ") + o.name;
        Fail(node["on"], path + ".on",
             "unknown location or object '" + atom.support + "'; the scene has " +
                 (list.empty() ? "(none)" : list));
      }
      if (keys.contains("orientation")) {
        const std::string o = Scalar(node["orientation"], path + ".orientation");
        atom.orientation = ParseOrientation(o);
        if (!atom.orientation) {
          Fail(node["orientation"], path + ".orientation",
               "unknown coarse orientation '" + o + "'; expected Ox1, Ox2, Oy1, Oy2, Oz1 or Oz2");
        }
      }
    }
    return atom;
  }

  void Check(const Goal& goal) const {
    std::map<std::string, const GoalAtom*> rests;    // object -> its on-atom
    std::map<std::string, const GoalAtom*> carries;  // support object -> the atom on it
    std::map<std::string, const GoalAtom*> held;
    std::set<Arm> away;
    for (const GoalAtom& a : goal.atoms) {
      const std::string at = " (line " + std::to_string(a.line) + ")";
      switch (a.kind) {
        case GoalAtom::Kind::kOn: {
          if (a.support == a.object) Fail(a.line, "on", a.object + " cannot rest on itself");
          if (const auto it = rests.find(a.object); it != rests.end()) {
            Fail(a.line, "object",
                 "a second resting place for " + a.object + " (the first is on line " +
                     std::to_string(it->second->line) + ")");
          }
          rests[a.object] = &a;
          if (const MovableObject* below = scene_.FindObject(a.support)) {
            if (!below->stackable) Fail(a.line, "on", a.support + " is not stackable");
            if (const auto it = carries.find(a.support); it != carries.end()) {
              Fail(a.line, "on",
                   it->second->object + " is already to be on " + a.support + " (line " +
                       std::to_string(it->second->line) + ")");
            }
            carries[a.support] = &a;
          }
          break;
        }
        case GoalAtom::Kind::kHeld:
          if (held.contains(a.object)) Fail(a.line, "held", a.object + " is named twice");
          held[a.object] = &a;
          break;
        case GoalAtom::Kind::kAway:
          if (!away.insert(a.arm).second) Fail(a.line, "away", "the arm is named twice");
          break;
        case GoalAtom::Kind::kFilled:
          break;
      }
    }
    if (held.size() > 2)
      Fail(std::next(held.begin(), 2)->second->line, "held", "two hands hold at most two objects");
    for (const auto& [object, atom] : held) {
      if (rests.contains(object)) {
        Fail(atom->line, "held",
             object + " is to be held and to rest on " + rests[object]->support + " (line " +
                 std::to_string(rests[object]->line) + ")");
      }
    }
    for (const auto& [object, atom] : rests) {
      // Walk down the stack: a cycle returns to the start; orientations must agree
      // (a stacked object takes the orientation of the one below, §V-D).
      std::set<std::string> seen{object};
      const GoalAtom* a = atom;
      std::optional<Orientation> orientation = atom->orientation;
      while (scene_.FindObject(a->support) != nullptr) {
        const auto below = rests.find(a->support);
        if (below == rests.end()) break;
        if (!seen.insert(below->first).second) {
          Fail(atom->line, "on", "the stack goal through " + object + " is a cycle");
        }
        if (orientation && below->second->orientation &&
            *orientation != *below->second->orientation) {
          Fail(atom->line, "orientation",
               "a stacked object takes the orientation of the one below: " + object + " in " +
                   std::string(ToString(*orientation)) + " but " + below->first + " in " +
                   std::string(ToString(*below->second->orientation)) + " (line " +
                   std::to_string(below->second->line) + ")");
        }
        if (!orientation) orientation = below->second->orientation;
        a = below->second;
      }
      if (held.contains(a->support)) {
        Fail(atom->line, "on", a->support + " is to be held, so nothing can rest on it");
      }
    }
  }

  const std::filesystem::path& file_;
  const Scene& scene_;
};

std::string ReadFile(const std::filesystem::path& file) {
  RequireInputFile(file, "goal");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "", "cannot read the goal file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

Goal ParseGoal(const std::string& yaml, const std::filesystem::path& file, const Scene& scene) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), e.mark.line >= 0 ? e.mark.line + 1 : 0, "", e.msg);
  }
  return GoalReader(file, scene).Run(root);
}

Goal LoadGoal(const std::filesystem::path& file, const Scene& scene) {
  return ParseGoal(ReadFile(file), file, scene);
}

bool HasGoalSection(const std::filesystem::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && root["goal"];
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace ctamp::task
