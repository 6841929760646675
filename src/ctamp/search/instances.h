#pragma once

// Geometric instances of symbolic actions (§III-A, §IV-B, Table I) and the world transitions
// they cause. The search (search.h) draws instance k of an action with MakeInstance, checks it
// and, when it succeeds, moves on to Apply(...).after.
//
// Poses follow the conventions of geometry/orientation.h: an object in coarse orientation o at
// angle gamma has rotation Rot(u_k(o), gamma) * O_p(o); a grasp is rigid once taken, so a
// place or stack computes the TCP pose from the object pose and the grasp recorded at the
// pick: X_WT = X_WO * X_OT.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "ctamp/collision/world_state.h"
#include "ctamp/constraints/network.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

struct SearchOptions;

/// The geometric state between two actions: the world plus what the search needs to derive
/// the next instances (coarse orientation and angle of every object, the angle of each grasp)
/// and, for SAF, which network variables hold each object's current pose and each grasp.
struct SymbolicGeometricState {
  WorldState world;                         ///< X_WO of held objects is kept up to date too
  std::vector<Orientation> orientation;     ///< per object
  std::vector<double> angle;                ///< per object: gamma about its reference axis
  std::vector<std::string> object_names;    ///< per object, as in the scene
  std::array<double, 2> grasp_angle{0, 0};  ///< per arm: theta of the current grasp

  /// SAF bookkeeping: per object the indices of (x, y, z, gamma) of its current pose.
  std::vector<std::array<int, 4>> object_vars;
  /// Per arm: the TCP's gamma variable at the grasp and the object's gamma variable then.
  std::array<int, 2> grasp_tcp_gamma{-1, -1};
  std::array<int, 2> grasp_object_gamma{-1, -1};

  /// Finds the initial-pose variables ("<object>.x@0", ...) of every object.
  void AttachVariables(const ConstraintNetwork& network);
  /// Updates the variable bookkeeping once `action`'s instance, whose variables are `vars`,
  /// has been assigned.
  void RecordAssignment(const ActionVariables& vars, const Action& action);
};

/// The initial state of a scene with the arms at q_start.
SymbolicGeometricState InitialState(const Scene& scene, const std::array<JointVector, 2>& q_start);

/// One geometric instance a_k of an action.
struct Instance {
  ActionKind kind = ActionKind::kPick;
  int index = 0;                ///< k
  int object = -1;              ///< the manipulated object's index in the scene
  std::vector<double> sampled;  ///< θ | x, y, θ | x, y, z, θ | x, y, z | nothing
  /// The TCP pose to reach (unused when to_home).
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  /// move_away: the arm goes to its home configuration.
  bool to_home = false;
  /// Place-like actions and pouring move the object to X_WO.
  bool moves_object = false;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double object_angle = 0;  ///< gamma of the new object pose, when it has a coarse orientation
  double grasp_angle = 0;   ///< pick-like: θ of the new grasp
  double tcp_angle = 0;     ///< pouring: the TCP's angle about its pair's axis
};

/// The `final OBJ ANGLE` goals (§VI-D) as the search meets them: an object's angle after its
/// last move (place, stack or place_regrasp) is not sampled but set to the goal, so that DFS
/// and SAF draw the same instances and every solution meets the goal.
struct FinalAngles {
  /// Per action: the angle its object must take, when the action is the last move of an
  /// object with a `final` line.
  std::vector<std::optional<double>> at_action;
  /// The goals of objects the sequence never moves whose initial angle differs from the goal
  /// (no instantiation can meet them), as "OBJ (line N): ..." for the message.
  std::vector<std::string> unmet;
};
FinalAngles ResolveFinalAngles(const Scene& scene, const Sequence& sequence);

/// How many instances the action has (Table I, from the options); one for a stack whose angle
/// is fixed by the object below or by a final goal.
int InstanceCount(const Scene& scene, const SymbolicGeometricState& state, const Action& action,
                  const SearchOptions& options, std::optional<double> final_angle = std::nullopt);

/// The Cranley–Patterson shift of one action's instance sequence: each of the (up to four)
/// Halton coordinates is moved by this offset modulo 1, which keeps the points' low
/// discrepancy but changes which come first. Derived from `seed` and the action's position in
/// the sequence only, so DFS and SAF draw the same instances; seed 0 gives no shift (the
/// unshifted sequences start at the centre of every range).
using InstanceShift = std::array<double, 4>;
InstanceShift MakeInstanceShift(std::uint64_t seed, int action_index);

/// Instance k of the action, deterministic (low-discrepancy sampling, shifted by `shift`);
/// nullopt when instance k does not exist geometrically (it then counts as no sample).
/// `final_angle` (FinalAngles::at_action) replaces the sampled angle of a place-like action;
/// a stack whose angle the object below fixes has no instance when that angle misses it.
std::optional<Instance> MakeInstance(const Scene& scene, const SymbolicGeometricState& state,
                                     const Action& action, int k, const SearchOptions& options,
                                     const InstanceShift& shift = {},
                                     std::optional<double> final_angle = std::nullopt);

/// The worlds of one step: during the motion towards the instance, at its goal configuration
/// (what the collision test checks) and once the action is done.
struct Transition {
  WorldState during;
  WorldState at_goal;
  SymbolicGeometricState after;
};

/// The world in which a place or stack instance has put its object down (Apply's at_goal but
/// for the arm's configuration, which the object's pose does not depend on): the object at
/// X_WO, released, on the object below for a stack.
WorldState PlacedWorld(const Scene& scene, const WorldState& world, const Action& action,
                       const Instance& instance);

/// Applies an instance reached with arm configuration q.
Transition Apply(const Scene& scene, const SymbolicGeometricState& state, const Action& action,
                 const Instance& instance, const JointVector& q);

/// True when the action's instance assigns network variables (every action but move_away).
bool HasAssignedVariables(const ActionVariables& vars);

/// The values an instance assigns to the network's variables (Alg. 2, line 7), with the
/// angles lifted by `turns` full turns relative to the lifted values already fixed in
/// `domain` (§VI-D: the network's angles are not wrapped). False when the bookkeeping needed
/// is missing.
bool AssignedValues(const SymbolicGeometricState& state, const Instance& instance,
                    const ActionVariables& vars, const Domain& domain, int turns,
                    std::vector<std::pair<int, double>>* values);

}  // namespace ctamp
