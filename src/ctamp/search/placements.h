#pragma once

// Placements that no choice can rescue (ours, for the task-planning loop and the evaluation of
// candidate plans; docs/planning.md, "Blocked placements"). Where a place or a stack puts its
// object depends, for a place, on the location and the sample alone, and for a stack onto an
// object that no earlier action moved, on that object's initial pose: no grasp, arm
// configuration or earlier placement changes it. When every such instance meets a fixed body
// (a shelf above the spot, a wall) or an object that stands where it stood at the start, the
// action fails in every instantiation, and so does every sequence that begins with the same
// actions: the kinematic constraints cannot see it, the search finds it only by exhausting the
// choices before it.

#include "ctamp/collision/collision_checker.h"
#include "ctamp/scene/scene.h"
#include "ctamp/search/search.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

/// Whether action `index` (0-based) of `sequence` is a blocked placement: a place, or a stack
/// onto an object that no earlier action of the sequence moves, every instance of which (the
/// search's own instances: SearchOptions' counts and instance_seed, the sequence's `final`
/// goals) puts the object into a fixed body or into an object that no earlier action moves
/// (CollisionChecker::ObjectCollides). False for any other action, and whenever the checker
/// cannot tell. Stops at the first instance that is free: one collision test when the
/// placement is not blocked, all of them when it is.
bool BlockedPlacement(const Scene& scene, const Sequence& sequence, int index,
                      const SearchOptions& options, const CollisionChecker& collision);

/// The first blocked placement (1-based) of `sequence`; 0 when there is none.
int FirstBlockedPlacement(const Scene& scene, const Sequence& sequence,
                          const SearchOptions& options, const CollisionChecker& collision);

}  // namespace ctamp
