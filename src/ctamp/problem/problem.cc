#include "ctamp/problem/problem.h"

#include <charconv>
#include <cmath>
#include <string_view>

#include "ctamp/collision/self_collision.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"

namespace ctamp {

namespace fs = std::filesystem;

namespace {

constexpr const char* kObjectsField = "ProblemSpec.objects";

// The shipped default robot, in DataDir()/robots.
constexpr const char* kDefaultUrdf = "justin_torso.urdf";
constexpr const char* kDefaultProfile = "justin_torso.profile.yaml";

}  // namespace

fs::path ResolveDataFile(const std::string& name_or_path, DataKind kind) {
  const fs::path path(name_or_path);
  std::error_code ec;
  if (fs::exists(path, ec) || name_or_path.find('/') != std::string::npos) return path;
  const fs::path shipped =
      kind == DataKind::kScene      ? DataDir() / "scenes" / (name_or_path + ".yaml")
      : kind == DataKind::kSequence ? DataDir() / "sequences" / (name_or_path + ".txt")
                                    : DataDir() / "problems" / (name_or_path + ".yaml");
  if (fs::exists(shipped, ec)) return shipped;
  if (kind == DataKind::kScene) {
    // A shipped problem is a scene with a goal: `solve`, `filter` and `view` take it too.
    const fs::path problem = DataDir() / "problems" / (name_or_path + ".yaml");
    if (fs::exists(problem, ec)) return problem;
  }
  return path;
}

RobotFiles ResolveRobotFiles(const RobotFiles& files) {
  const fs::path dir = DataDir() / "robots";
  RobotFiles out = files;  // the package paths and the SRDF as given
  if (files.IsDefault()) {
    out.urdf = dir / kDefaultUrdf;
    out.profile = dir / kDefaultProfile;
    return out;
  }
  if (files.urdf.empty()) {
    throw InputError("RobotFiles.urdf", 0, "urdf",
                     "a profile (" + files.profile.string() + ") needs the robot's URDF too");
  }
  if (!files.profile.empty()) return files;
  // foo.urdf -> foo.profile.yaml beside it.
  fs::path beside = files.urdf;
  beside.replace_extension(".profile.yaml");
  std::error_code ec;
  if (!fs::exists(beside, ec)) {
    throw InputError(
        "RobotFiles.profile", 0, "profile",
        "not given, and no " + beside.string() + " beside the URDF " + files.urdf.string());
  }
  out.profile = beside;
  return out;
}

RobotModel LoadRobot(const RobotFiles& files) {
  const RobotFiles resolved = ResolveRobotFiles(files);
  return WithSelfCollisionPairs(
      RobotModel::Load(resolved.urdf, resolved.profile,
                       {.mesh_paths = {.package_paths = files.package_paths}, .srdf = files.srdf}));
}

ObjectOverride ParseObjectOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(kObjectsField, 0, "object", "expected NAME=x,y,z,yaw, got '" + text + "'");
  }
  ObjectOverride out{.object = text.substr(0, eq)};
  std::string_view rest = std::string_view(text).substr(eq + 1);
  for (int i = 0; i < 4; ++i) {
    const auto comma = rest.find(',');
    const std::string_view token = rest.substr(0, comma);
    double value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) {
      throw InputError(kObjectsField, 0, out.object,
                       "expected NAME=x,y,z,yaw with four finite numbers, got '" + text + "'");
    }
    out.xyz_yaw[i] = value;
    if ((i < 3) != (comma != std::string_view::npos)) {
      throw InputError(kObjectsField, 0, out.object,
                       "expected NAME=x,y,z,yaw with four numbers, got '" + text + "'");
    }
    if (comma != std::string_view::npos) rest = rest.substr(comma + 1);
  }
  return out;
}

namespace {

void ApplyOverrides(const std::vector<std::string>& overrides, Scene* scene) {
  for (const std::string& text : overrides) {
    const ObjectOverride o = ParseObjectOverride(text);
    if (scene->FindObject(o.object) == nullptr) {
      std::string known;
      for (const MovableObject& m : scene->objects) known += (known.empty() ? "" : ", ") + m.name;
      throw InputError(kObjectsField, 0, o.object, "unknown object (the scene has: " + known + ")");
    }
    OverrideObjectPose(scene, o.object, o.xyz_yaw);
  }
}

}  // namespace

Scene LoadSceneWithOverrides(const std::string& scene_arg,
                             const std::vector<std::string>& overrides) {
  Scene scene = LoadScene(ResolveDataFile(scene_arg, DataKind::kScene));
  ApplyOverrides(overrides, &scene);
  return scene;
}

Scene SceneFromYaml(const std::string& yaml, const std::string& file,
                    const std::vector<std::string>& overrides) {
  Scene scene = ParseScene(yaml, file);
  ApplyOverrides(overrides, &scene);
  return scene;
}

Problem LoadProblem(const ProblemSpec& spec) {
  if (spec.scene.empty()) throw InputError("ProblemSpec.scene", 0, "scene", "no scene named");
  Problem problem;
  problem.scene = LoadSceneWithOverrides(spec.scene, spec.objects);
  problem.scene_file = problem.scene.file;
  for (const std::string& text : spec.objects) {
    problem.overrides.push_back(ParseObjectOverride(text));
  }
  if (!spec.sequence.empty()) {
    problem.sequence_file = ResolveDataFile(spec.sequence, DataKind::kSequence);
    problem.sequence = LoadSequence(problem.sequence_file, problem.scene);
  }
  return problem;
}

}  // namespace ctamp
