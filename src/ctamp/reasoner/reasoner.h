#pragma once

// The geometric reasoner end to end: what `ctamp solve`, `ctamp filter`, the experiments and
// the demo share. A RobotSetup (robot, kinematic maps, IK) is loaded once per robot; each
// solve builds the scene's collision world and path planner, the sequence's constraint network
// (SAF), and runs Search.

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/collision/fcl_world.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/kinmap/robot_maps.h"
#include "ctamp/motion/ompl_path_planner.h"
#include "ctamp/problem/problem.h"
#include "ctamp/robot/ik.h"
#include "ctamp/search/search.h"

namespace ctamp {

/// A robot ready to reason with: its model, its kinematic maps and one IK solver per arm.
/// Immutable once loaded; safe to share between threads (IkSolver and KinematicMaps are const).
struct RobotSetup {
  RobotModel robot;
  KinematicMaps maps;
  std::array<std::unique_ptr<IkSolver>, 2> ik;
};

/// Loads a robot (LoadRobot: meshes, SRDF, sampled self-collision pairs) and its maps
/// (LoadOrBuildMaps: `maps_file`, or the cache, building when missing).
/// @throws InputError for a bad robot, profile, mesh, SRDF or map file.
std::unique_ptr<RobotSetup> LoadRobotSetup(const RobotFiles& files,
                                           const std::filesystem::path& maps_file,
                                           const KinmapOptions& kinmap_options = {});

/// LoadRobotSetup of a URDF and profile alone; both empty: the shipped default robot.
std::unique_ptr<RobotSetup> LoadRobotSetup(const std::filesystem::path& urdf,
                                           const std::filesystem::path& profile,
                                           const std::filesystem::path& maps_file,
                                           const KinmapOptions& kinmap_options = {});

/// Options of one end-to-end solve.
struct SolveOptions {
  SearchOptions search;
  NetworkOptions network;
  OmplPlannerOptions planner;
  FclWorldOptions collision;
  /// When SAF rejects in the initial filtering, find the culprit action
  /// (FirstInconsistentPrefix); costs about log2(n) + 1 more filterings.
  bool explain_rejection = true;
};

/// The result of SolveSequence.
struct SolveReport {
  SearchResult result;
  /// The network's size (SAF; 0 for DFS).
  int num_variables = 0;
  int num_constraints = 0;
  /// Seconds building the network, included in result.summary.overhead_s and time_s.
  double network_time_s = 0;
};

/// Solves one sequence in one scene with DFS or SAF. The summary's overhead_s covers building
/// the network and the initial filtering (§VIII-B's "overhead"), and time_s includes it. Each
/// step's X_WT is the TCP pose reached, move_away's too (the forward kinematics of its goal
/// configuration).
/// @throws InputError when the scene's initial state is in collision
///         (RequireCollisionFreeInitialState), the scene and sequence disagree or the options
///         are invalid.
SolveReport SolveSequence(const RobotSetup& setup, const Scene& scene, const Sequence& sequence,
                          const SolveOptions& options, const TraceSink& trace = {});

/// What makes a sequence's constraint network inconsistent (call it when the whole is).
struct Culprit {
  int action = 0;       ///< the first action (1-based) whose prefix is inconsistent; 0: none
  bool finals = false;  ///< every prefix of actions is consistent: the `final` goals are to blame
  /// With `finals`: the file line of the first `final` goal that, with the actions and the
  /// goals before it, makes the network inconsistent (the one to blame).
  int final_line = 0;
  /// Networks FindCulprit filtered to find it.
  int filterings = 0;
};

/// The culprit of an inconsistent network: FirstInconsistentPrefix over the actions (about
/// log2(n) + 1 filterings) and, when only the whole sequence is inconsistent and it has
/// `final` lines, one filtering without them and FirstInconsistentPrefix over the goals.
Culprit FindCulprit(const Scene& scene, const Sequence& sequence, const KinematicBounds& bounds,
                    const NetworkOptions& network_options, const FilterOptions& filter_options);

/// The pairs of bodies that collide in the scene's initial state (InitialWorldState: the
/// objects in their initial poses, the arms at the scene's initial configuration), named and
/// sorted as FclCollisionWorld::CollidingPairs; empty when it is collision free.
/// @throws InputError naming the scene's line when its initial_q gives an arm a number of
///         angles other than the arm's dofs.
std::vector<std::pair<std::string, std::string>> InitialStateCollisions(
    const FclCollisionWorld& world, const Scene& scene);

/// Refuses a scene whose initial state is in collision (objects with each other or with fixed
/// bodies, the robot at its initial configuration with itself or the scene): no instantiation
/// can start there. SolveSequence calls it; so must every command that reasons on a scene.
/// @throws InputError naming the scene file and the colliding pairs, or as
///         InitialStateCollisions.
void RequireCollisionFreeInitialState(const FclCollisionWorld& world, const Scene& scene);
/// The same with a collision world built for the check (default FclWorldOptions).
void RequireCollisionFreeInitialState(const RobotModel& robot, const Scene& scene);

/// The arm's start configuration in `scene`: its initial_q, except that an arm the scene leaves
/// at zero (the format's default) where zero lies outside the joint limits starts at zero
/// clamped into them (a Panda's joint 4 lies within [-3.07, -0.07]).
JointVector StartConfiguration(const RobotModel& robot, const Scene& scene, Arm arm);

/// The search problem's arm data from a robot and a scene: start = home = StartConfiguration,
/// joint limits from the robot.

void FillArmData(const RobotModel& robot, const Scene& scene, SearchProblem* problem);

}  // namespace ctamp
