#include "ctamp/task/domain.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/scene/scene.h"
#include "ctamp/task/goal.h"

namespace ctamp::task {
namespace {

// Grasp angles tried by the geometric tests: a turn in 10° steps. The tests ask for the
// existence of an angle with a sign condition on a dot product that is a trigonometric
// polynomial of degree one in the angle, so its extrema (multiples of 90° for the axis-aligned
// frames of CONVENTIONS.md) are among the samples.
constexpr int kAngleSamples = 36;
// A dot product counts as zero within this (rounding of the rotations).
constexpr double kDotTolerance = 1e-9;

// The direction from the TCP towards the hand (-z_T), in the object frame, at grasp angle theta.
Eigen::Vector3d HandDirection(GraspType g, double theta) {
  return -(Rotation(Eigen::Vector3d::UnitZ(), theta) * GraspRotation(g)).col(2);
}

double SampleAngle(int i) { return 2 * std::numbers::pi * i / kAngleSamples; }

// The domain, written as the PDDL a user would write; MakeDomain parses it once. Ground actions
// come in the order of the constants, and the planner tries them in that order: upright and
// upside-down orientations first, as most tasks keep objects standing. Rules and their
// reasons: docs/planning.md. Extra trailing parameters of the ctamp kinds (pick's support,
// pick_regrasp's giving arm and grasp) only feed the symbolic effects; SequenceLine drops them.
constexpr std::string_view kDomainText = R"((define (domain ctamp)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types arm grasp orientation support - object
          location movable - support)
  (:constants left_hand right_hand - arm
              top side bottom - grasp
              oz1 oz2 ox1 ox2 oy1 oy2 - orientation)
  (:predicates
    (on ?x - movable ?s - support)
    (oriented ?x - movable ?o - orientation)
    (clear ?s - support)
    (resting ?x - movable)
    (held ?x - movable)
    (empty ?a - arm)
    (holding ?a - arm ?x - movable ?g - grasp)
    (in-air ?x - movable ?o - orientation ?a - arm ?g - grasp)
    (away ?a - arm)
    (poised ?a - arm ?x - movable ?t - movable ?g - grasp)
    (targeted ?t - movable)
    (filled ?t - movable)
    (graspable ?x - movable ?g - grasp)
    (allowed ?g - grasp ?o - orientation)
    (opposite ?g - grasp ?h - grasp)
    (fits ?x - movable ?l - location ?o - orientation)
    (stackable ?x - movable)
    (pourer ?x - movable))
  (:action pick
    :parameters (?a - arm ?g - grasp ?o - orientation ?x - movable ?s - support)
    :precondition (and (empty ?a) (graspable ?x ?g) (allowed ?g ?o) (oriented ?x ?o)
                       (on ?x ?s) (clear ?x) (resting ?x) (not (targeted ?x)))
    :effect (and (not (empty ?a)) (not (away ?a)) (holding ?a ?x ?g) (held ?x)
                 (not (on ?x ?s)) (not (oriented ?x ?o)) (not (resting ?x)) (clear ?s)))
  (:action place
    :parameters (?a - arm ?g - grasp ?l - location ?o - orientation ?x - movable)
    :precondition (and (holding ?a ?x ?g) (allowed ?g ?o) (fits ?x ?l ?o))
    :effect (and (not (holding ?a ?x ?g)) (not (held ?x)) (empty ?a)
                 (on ?x ?l) (oriented ?x ?o) (resting ?x)))
  (:action stack
    :parameters (?a - arm ?g - grasp ?u - movable ?o - orientation ?x - movable)
    :precondition (and (holding ?a ?x ?g) (allowed ?g ?o) (stackable ?u) (clear ?u)
                       (resting ?u) (oriented ?u ?o) (not (targeted ?u)) (not (= ?u ?x)))
    :effect (and (not (holding ?a ?x ?g)) (not (held ?x)) (empty ?a) (not (clear ?u))
                 (on ?x ?u) (oriented ?x ?o) (resting ?x)))
  (:action place_regrasp
    :parameters (?a - arm ?g - grasp ?o - orientation ?x - movable)
    :precondition (holding ?a ?x ?g)
    :effect (and (not (holding ?a ?x ?g)) (not (held ?x)) (in-air ?x ?o ?a ?g)))
  (:action pick_regrasp
    :parameters (?a - arm ?g - grasp ?o - orientation ?x - movable ?b - arm ?h - grasp)
    :precondition (and (empty ?a) (in-air ?x ?o ?b ?h) (graspable ?x ?g) (opposite ?h ?g)
                       (not (= ?a ?b)))
    :effect (and (not (empty ?a)) (not (away ?a)) (holding ?a ?x ?g) (held ?x)
                 (not (in-air ?x ?o ?b ?h)) (empty ?b)))
  (:action move_away
    :parameters (?a - arm)
    :precondition (and (empty ?a) (not (away ?a)))
    :effect (away ?a))
  (:action pour_prepare
    :parameters (?a - arm ?g - grasp ?t - movable ?x - movable)
    :precondition (and (holding ?a ?x ?g) (= ?g side) (pourer ?x) (resting ?t) (oriented ?t oz1)
                       (clear ?t) (not (= ?t ?x)))
    :effect (and (not (holding ?a ?x ?g)) (poised ?a ?x ?t ?g) (targeted ?t)))
  (:action pour
    :parameters (?a - arm ?g - grasp ?t - movable ?x - movable)
    :precondition (poised ?a ?x ?t ?g)
    :effect (and (not (poised ?a ?x ?t ?g)) (holding ?a ?x ?g) (not (targeted ?t))
                 (filled ?t))))
)";

// The arity of each ctamp kind's sequence line, in the order of sequence.h.
struct KindArity {
  std::string_view name;
  int arity;
};
constexpr std::array<KindArity, 8> kKinds{{{"pick", 4},
                                           {"place", 5},
                                           {"stack", 5},
                                           {"pick_regrasp", 4},
                                           {"place_regrasp", 4},
                                           {"move_away", 1},
                                           {"pour_prepare", 4},
                                           {"pour", 4}}};

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool ValidPddlName(std::string_view s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::string PddlOrientation(Orientation o) { return Lower(ToString(o)); }

pddl::Atom MakeAtom(std::string predicate, std::vector<std::string> args) {
  return pddl::Atom{.predicate = std::move(predicate), .args = std::move(args)};
}

// The scene's spelling of a lower-cased name: an object or a location, else the name itself.
std::string SceneName(const std::string& lower, const Scene& scene) {
  for (const MovableObject& o : scene.objects) {
    if (Lower(o.name) == lower) return o.name;
  }
  for (const Location& l : scene.locations) {
    if (Lower(l.name) == lower) return l.name;
  }
  return lower;
}

}  // namespace

bool GraspAllowed(GraspType g, Orientation o) {
  // An object in orientation o at angle gamma has rotation Rot(u_k, gamma) O_p, and
  // Rot(u_k, gamma) O_p = O_p Rot_z(gamma): the object's angle only adds to the grasp angle.
  const Eigen::Matrix3d O_p = ObjectTemplateFrame(o);
  for (int i = 0; i < kAngleSamples; ++i) {
    const Eigen::Vector3d hand_W = O_p * HandDirection(g, SampleAngle(i));
    if (hand_W.z() >= -kDotTolerance) return true;
  }
  return false;
}

bool GraspsOpposite(GraspType given, GraspType taken) {
  for (int i = 0; i < kAngleSamples; ++i) {
    for (int j = 0; j < kAngleSamples; ++j) {
      if (HandDirection(given, SampleAngle(i)).dot(HandDirection(taken, SampleAngle(j))) <
          -kDotTolerance) {
        return true;
      }
    }
  }
  return false;
}

const pddl::Domain& MakeDomain() {
  static const pddl::Domain domain = pddl::ParseDomain(kDomainText, "<ctamp domain>");
  return domain;
}

pddl::Problem MakeProblem(const Scene& scene, const Goal& goal) {
  const std::string file = scene.file.string();
  pddl::Problem problem;
  problem.name = Lower(scene.name.empty() ? "scene" : scene.name);
  if (!ValidPddlName(problem.name)) problem.name = "scene";
  problem.domain = "ctamp";

  std::set<std::string> names;
  for (const pddl::TypedName& c : MakeDomain().constants) names.insert(c.name);
  const auto add_name = [&](const std::string& name, const std::string& type) {
    const std::string lower = Lower(name);
    if (!ValidPddlName(name)) {
      throw InputError(file, 0, name,
                       "a name for the task planner must start with a letter and hold only "
                       "letters, digits, '-' and '_'");
    }
    if (!names.insert(lower).second) {
      throw InputError(file, 0, name,
                       "the task planner's names are case-insensitive and '" + lower +
                           "' is taken (a domain constant, or another object or location)");
    }
    problem.objects.push_back(pddl::TypedName{.name = lower, .type = type});
  };
  for (const Location& l : scene.locations) add_name(l.name, "location");
  for (const MovableObject& o : scene.objects) add_name(o.name, "movable");

  std::vector<pddl::Atom>& init = problem.init;
  for (Arm arm : kBothArms) {
    init.push_back(MakeAtom("empty", {std::string(HandName(arm))}));
    // The arms start at home, where move_away takes them.
    init.push_back(MakeAtom("away", {std::string(HandName(arm))}));
  }
  for (GraspType g : kAllGraspTypes) {
    for (Orientation o : kAllOrientations) {
      if (GraspAllowed(g, o))
        init.push_back(MakeAtom("allowed", {std::string(ToString(g)), PddlOrientation(o)}));
    }
    for (GraspType h : kAllGraspTypes) {
      if (GraspsOpposite(g, h)) {
        init.push_back(MakeAtom("opposite", {std::string(ToString(g)), std::string(ToString(h))}));
      }
    }
  }
  for (const Location& l : scene.locations) init.push_back(MakeAtom("clear", {Lower(l.name)}));
  for (const MovableObject& o : scene.objects) {
    const std::string x = Lower(o.name);
    init.push_back(MakeAtom("on", {x, Lower(o.initial_location)}));
    init.push_back(MakeAtom("oriented", {x, PddlOrientation(o.initial_orientation)}));
    init.push_back(MakeAtom("clear", {x}));
    init.push_back(MakeAtom("resting", {x}));
    for (GraspType g : kAllGraspTypes) {
      if (o.grasp(g)) init.push_back(MakeAtom("graspable", {x, std::string(ToString(g))}));
    }
    for (const Location& l : scene.locations) {
      for (Orientation orient : kAllOrientations) {
        if (PlacementRegionFor(l, o, orient).Fits()) {
          init.push_back(MakeAtom("fits", {x, Lower(l.name), PddlOrientation(orient)}));
        }
      }
    }
    if (o.stackable) init.push_back(MakeAtom("stackable", {x}));
    if (o.pour) init.push_back(MakeAtom("pourer", {x}));
  }

  pddl::Conjunction conjunction;
  const auto add_goal = [&](std::string predicate, std::vector<std::string> args, int line) {
    pddl::Literal literal{.atom = MakeAtom(std::move(predicate), std::move(args))};
    literal.atom.line = line;
    conjunction.push_back(std::move(literal));
  };
  std::set<std::string> held;
  for (const GoalAtom& a : goal.atoms) {
    if (a.kind == GoalAtom::Kind::kHeld) held.insert(a.object);
  }
  for (const GoalAtom& a : goal.atoms) {
    switch (a.kind) {
      case GoalAtom::Kind::kOn:
        add_goal("on", {Lower(a.object), Lower(a.support)}, a.line);
        if (a.orientation)
          add_goal("oriented", {Lower(a.object), PddlOrientation(*a.orientation)}, a.line);
        break;
      case GoalAtom::Kind::kFilled:
        add_goal("filled", {Lower(a.object)}, a.line);
        break;
      case GoalAtom::Kind::kAway:
        add_goal("away", {std::string(HandName(a.arm))}, a.line);
        break;
      case GoalAtom::Kind::kHeld:
        add_goal("held", {Lower(a.object)}, a.line);
        break;
    }
  }
  // A plan ends with every object at rest unless the goal lets it stay in a hand.
  for (const MovableObject& o : scene.objects) {
    if (!held.contains(o.name)) add_goal("resting", {Lower(o.name)}, 0);
  }
  problem.goal = {conjunction};
  return problem;
}

bool IsGeometricAction(std::string_view name) {
  return std::any_of(kKinds.begin(), kKinds.end(),
                     [&](const KindArity& k) { return k.name == name; });
}

std::optional<std::string> SequenceLine(std::string_view name, const std::vector<std::string>& args,
                                        const Scene& scene) {
  const auto kind = std::find_if(kKinds.begin(), kKinds.end(),
                                 [&](const KindArity& k) { return k.name == name; });
  if (kind == kKinds.end()) return std::nullopt;
  std::string line(name);
  const int n = std::min<int>(kind->arity, static_cast<int>(args.size()));
  for (int i = 0; i < n; ++i) {
    const std::string& arg = args[i];
    line += ' ';
    if (const auto o = ParseOrientation(
            arg.size() == 3 ? std::string(1, static_cast<char>(std::toupper(
                                                 static_cast<unsigned char>(arg[0])))) +
                                  arg.substr(1)
                            : arg)) {
      line += ToString(*o);
    } else {
      line += SceneName(Lower(arg), scene);
    }
  }
  return line;
}

Sequence SequenceFromPlan(const std::vector<pddl::PlanStep>& steps, const Scene& scene,
                          const std::filesystem::path& file) {
  std::ostringstream text;
  int line = 1;
  for (const pddl::PlanStep& step : steps) {
    const std::optional<std::string> s = SequenceLine(step.name, step.args, scene);
    if (!s) continue;
    // Pad with empty lines so that the sequence's line numbers are the plan file's.
    for (; line < step.line; ++line) text << '\n';
    text << *s << '\n';
    ++line;
  }
  return ParseSequence(text.str(), file, scene);
}

}  // namespace ctamp::task
