#pragma once

// The inputs of a reasoning problem, resolved the same way for every front end (the `ctamp`
// commands, a service, a Python binding): shipped data names ("stacking") or paths for scenes
// and sequences, the robot's URDF and profile (the profile found beside the URDF), and
// initial-pose overrides of objects ("cup1=0.9,0.3,0.8,0"). Errors name the field of the
// description that is wrong (`RobotFiles.profile`, `ProblemSpec.objects`), never a flag.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

/// The kinds of shipped data file, each in its folder of DataDir() with its extension.
enum class DataKind {
  kScene,     ///< scenes/<name>.yaml
  kSequence,  ///< sequences/<name>.txt
  kProblem,   ///< problems/<name>.yaml (a scene with a goal, `ctamp plan`)
};

/// A file path, or the name of a shipped file: "stacking" means DataDir()/scenes/stacking.yaml
/// (kScene) when no file "stacking" exists and the text holds no '/'. A scene name may also be
/// a shipped problem's (a problem is a scene with a goal): "tower_shelf" is
/// DataDir()/problems/tower_shelf.yaml when no scene has that name. A path that exists is
/// returned as given; otherwise the text itself (the loader then reports the missing file).
std::filesystem::path ResolveDataFile(const std::string& name_or_path, DataKind kind);

/// The files of a robot. URDF and profile both empty: the shipped default robot.
struct RobotFiles {
  std::filesystem::path urdf;     ///< the URDF; empty: the default robot
  std::filesystem::path profile;  ///< the profile; empty: `<urdf stem>.profile.yaml` beside it
  /// Folders where `package://` mesh URIs are looked up, before ROS_PACKAGE_PATH's
  /// (RobotLoadOptions::mesh_paths).
  std::vector<std::filesystem::path> package_paths;
  /// MoveIt's SRDF: its `disable_collisions` pairs; empty: none (sampled pairs instead).
  std::filesystem::path srdf;
  /// True when neither file is named.
  bool IsDefault() const { return urdf.empty() && profile.empty(); }
};

/// The files `files` stands for, both named: the default robot's URDF and profile in
/// DataDir()/robots when neither is given, else the URDF with the profile given or, when it
/// is not, `foo.profile.yaml` beside `foo.urdf`.
/// @throws InputError ("RobotFiles.urdf") for a profile without a URDF, ("RobotFiles.profile")
///         when no profile is given and none lies beside the URDF.
RobotFiles ResolveRobotFiles(const RobotFiles& files);

/// The robot of `files`: ResolveRobotFiles, then RobotModel::Load with the package paths and
/// the SRDF, then WithSelfCollisionPairs (the sampled self-collision pairs of a mesh robot,
/// cached). Every command that loads a robot goes through this.
/// @throws InputError as ResolveRobotFiles and RobotModel::Load.
RobotModel LoadRobot(const RobotFiles& files);

/// One initial-pose override: the object's position (x, y, z) in the world and its angle
/// about its orientation's reference axis (radians), as OverrideObjectPose takes them.
struct ObjectOverride {
  std::string object;
  Eigen::Vector4d xyz_yaw = Eigen::Vector4d::Zero();
};

/// Parses "NAME=x,y,z,yaw" (four finite numbers).
/// @throws InputError ("ProblemSpec.objects", 0, NAME or "object") for any other text.
ObjectOverride ParseObjectOverride(const std::string& text);

/// What a problem is made of, as a user names it.
struct ProblemSpec {
  std::string scene;                 ///< scene YAML path or shipped name (required)
  std::string sequence;              ///< sequence path or shipped name; empty: no sequence
  std::vector<std::string> objects;  ///< "NAME=x,y,z,yaw" overrides, applied in order
};

/// A loaded problem.
struct Problem {
  Scene scene;                            ///< with the overrides applied
  std::optional<Sequence> sequence;       ///< when the spec names one
  std::vector<ObjectOverride> overrides;  ///< as parsed, in order
  std::filesystem::path scene_file;       ///< the resolved scene file
  std::filesystem::path sequence_file;    ///< the resolved sequence file (empty: none)
};

/// Loads the scene of `scene` (ResolveDataFile) and applies `overrides` in order.
/// @throws InputError as LoadScene, ParseObjectOverride and OverrideObjectPose;
///         ("ProblemSpec.objects", 0, name) for an object the scene does not have.
Scene LoadSceneWithOverrides(const std::string& scene, const std::vector<std::string>& overrides);

/// A scene from YAML text (inline, as the service's `scene_yaml`), its file named `file` in
/// errors (e.g. "<scene_yaml>"), with `overrides` applied in order.
/// @throws InputError as ParseScene and LoadSceneWithOverrides.
Scene SceneFromYaml(const std::string& yaml, const std::string& file,
                    const std::vector<std::string>& overrides);

/// Loads a problem: the scene with its overrides, then the sequence against that scene.
/// @throws InputError ("ProblemSpec.scene") when no scene is named; as LoadScene,
///         LoadSequence, ParseObjectOverride and OverrideObjectPose.
Problem LoadProblem(const ProblemSpec& spec);

}  // namespace ctamp
