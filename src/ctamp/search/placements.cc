#include "ctamp/search/placements.h"

#include <vector>

#include "ctamp/common/error.h"
#include "ctamp/search/instances.h"

namespace ctamp {

bool BlockedPlacement(const Scene& scene, const Sequence& sequence, int index,
                      const SearchOptions& options, const CollisionChecker& collision) {
  CTAMP_DEMAND(index >= 0 && index < static_cast<int>(sequence.actions.size()));
  const Action& action = sequence.actions[static_cast<std::size_t>(index)];
  if (action.kind != ActionKind::kPlace && action.kind != ActionKind::kStack) return false;
  // The objects that no earlier action moves stand at their initial poses.
  std::vector<char> moved(scene.objects.size(), 0);
  for (int d = 0; d < index; ++d) {
    const Action& earlier = sequence.actions[static_cast<std::size_t>(d)];
    if (!earlier.object.empty())
      moved[static_cast<std::size_t>(scene.FindObjectIndex(earlier.object))] = 1;
  }
  const int object = scene.FindObjectIndex(action.object);
  if (action.kind == ActionKind::kStack &&
      moved[static_cast<std::size_t>(scene.FindObjectIndex(action.below))]) {
    return false;  // the pose below is a choice of the search
  }
  const SymbolicGeometricState initial =
      InitialState(scene, {JointVector::Zero(), JointVector::Zero()});
  const FinalAngles finals = ResolveFinalAngles(scene, sequence);
  const std::optional<double> final_angle = finals.at_action[static_cast<std::size_t>(index)];
  const InstanceShift shift = MakeInstanceShift(options.instance_seed, index);
  const int count = InstanceCount(scene, initial, action, options, final_angle);
  for (int k = 0; k < count; ++k) {
    const std::optional<Instance> instance =
        MakeInstance(scene, initial, action, k, options, shift, final_angle);
    if (!instance) continue;  // no such instance: nothing the search could try
    const ObjectCollision hit =
        collision.ObjectCollides(PlacedWorld(scene, initial.world, action, *instance), object);
    const bool blocked =
        hit.known && hit.collides && (hit.other < 0 || !moved[static_cast<std::size_t>(hit.other)]);
    if (!blocked) return false;
  }
  return true;
}

int FirstBlockedPlacement(const Scene& scene, const Sequence& sequence,
                          const SearchOptions& options, const CollisionChecker& collision) {
  for (int d = 0; d < static_cast<int>(sequence.actions.size()); ++d) {
    if (BlockedPlacement(scene, sequence, d, options, collision)) return d + 1;
  }
  return 0;
}

}  // namespace ctamp
