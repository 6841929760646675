#pragma once

// The symbolic domain of the task-planning loop (§III-A, §III-B): arms, grasp types, coarse
// orientations, locations and objects; the actions ctamp instantiates (pick, place, stack,
// pick_regrasp, place_regrasp, move_away, pour_prepare, pour) as PDDL schemas; the static facts
// that say which grasp works in which orientation, derived from the grasp geometry of
// docs/CONVENTIONS.md. The rules are written out in docs/planning.md.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/geometry/orientation.h"
#include "ctamp/pddl/pddl.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
struct Scene;
}

namespace ctamp::task {

struct Goal;

/// Whether grasp type `g` can hold an object resting on a horizontal surface in coarse
/// orientation `o`: some grasp angle puts the hand (the side -z_T of the TCP, CONVENTIONS.md) at
/// or above the horizontal, so that the hand does not have to come from below the support.
/// Top works on Oz1 and on lying objects, bottom on Oz2 and on lying objects, side everywhere.
bool GraspAllowed(GraspType g, Orientation o);

/// Whether a hand-over (place_regrasp with `given`, pick_regrasp with `taken`) can be made
/// with the two hands on opposite sides of the object: for some pair of grasp angles the two
/// hands' directions (-z_T in the object frame) point into opposite half-spaces. Top/bottom
/// and side/side are, top/side and two equal axial grasps are not.
bool GraspsOpposite(GraspType given, GraspType taken);

/// The ctamp domain (name "ctamp") as a parsed PDDL domain; its text is
/// pddl::WriteDomain(MakeDomain()). The same for every scene.
const pddl::Domain& MakeDomain();

/// The problem of reaching `goal` from the scene's initial state: objects (the scene's
/// locations and movable objects, lower-cased), the initial facts and the static facts
/// derived from the geometry (GraspAllowed, GraspsOpposite, which object fits on which
/// location in which orientation, stackable, pourer).
/// @throws InputError naming the scene for a name PDDL cannot hold (empty, not starting with
///         a letter, characters other than letters, digits, '-' and '_', or equal to a
///         domain constant), or two names that differ only in case.
pddl::Problem MakeProblem(const Scene& scene, const Goal& goal);

/// The sequence line of a ground action whose name is a ctamp action kind, e.g.
/// "pick left_hand top Oz1 cup1": the first arguments in the kind's order (further arguments,
/// such as pick's support, are symbolic bookkeeping and dropped), orientations written Oz1,
/// names as the scene spells them. nullopt for any other action name (purely symbolic, e.g.
/// `cook`), and for a name or argument the scene does not know (the geometry then fails it
/// through ParseSequence).
std::optional<std::string> SequenceLine(std::string_view name, const std::vector<std::string>& args,
                                        const Scene& scene);

/// Whether `name` is one of ctamp's action kinds ("pick", ..., "pour").
bool IsGeometricAction(std::string_view name);

/// The sequence of the geometric steps of a plan, in order; symbolic steps are skipped. Line
/// i of the sequence text is line i of the plan file, so errors name the plan's lines.
/// @throws InputError (file, line, field) as ParseSequence for a step of a ctamp kind with
///         the wrong arguments or a symbolically invalid step.
Sequence SequenceFromPlan(const std::vector<pddl::PlanStep>& steps, const Scene& scene,
                          const std::filesystem::path& file);

}  // namespace ctamp::task
