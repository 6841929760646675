#pragma once

// Solutions as JSON (docs/formats/solution.md): per action the sampled instance, the TCP and
// object poses, the arm configuration with the joint names in URDF order and the path, then
// the final object poses; positions in metres and unit quaternions (w, x, y, z) in the world
// frame, so that a solution can be re-checked with any kinematics library. The file holds only
// what is deterministic: the same inputs and seed give the same bytes (times are printed by
// the CLI, not stored).

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"
#include "ctamp/search/search.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

/// {"position": [x, y, z], "quaternion": [w, x, y, z]} with w >= 0.
nlohmann::json PoseToJson(const Eigen::Isometry3d& X);

/// The inputs a solution came from, for its header.
struct SolutionContext {
  const RobotModel* robot = nullptr;
  const Scene* scene = nullptr;
  const Sequence* sequence = nullptr;
  const SearchOptions* options = nullptr;
  /// The initial-pose overrides ("NAME=x,y,z,yaw", ProblemSpec::objects) applied to the
  /// scene, so that a viewer can rebuild the same scene; null: none.
  const std::vector<std::string>* overrides = nullptr;
};

/// The deterministic counts of a summary (no times).
nlohmann::json SummaryCountsToJson(const SearchSummary& summary);

/// The whole solution document. For an unsolved result it holds the header, the outcome and
/// the counts, and no steps. The scene and sequence are recorded as absolute paths, so that
/// the solution can be viewed from any folder, and the robot by its name and identity
/// (RobotModel::identity()), so that a viewer can refuse another robot.
nlohmann::json SolutionToJson(const SolutionContext& context, const SearchResult& result);

/// Writes `json` to `file` (pretty-printed, newline-terminated) through a temporary file
/// renamed into place.
/// @throws InputError when the file cannot be written.
void WriteJsonFile(const std::filesystem::path& file, const nlohmann::json& json);

}  // namespace ctamp
