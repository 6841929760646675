#include "ctamp/cli/inputs.h"

#include <charconv>
#include <cmath>
#include <string_view>

#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"

namespace ctamp::cli {

namespace fs = std::filesystem;

fs::path ResolveDataFile(const std::string& arg, const std::string& folder,
                         const std::string& extension) {
  const fs::path path(arg);
  if (fs::exists(path) || arg.find('/') != std::string::npos) return path;
  const fs::path shipped = DataDir() / folder / (arg + extension);
  return fs::exists(shipped) ? shipped : path;
}

void ApplyObjectOverride(Scene* scene, const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--object", 0, "object", "expected NAME=x,y,z,yaw, got '" + arg + "'");
  }
  const std::string name = arg.substr(0, eq);
  Eigen::Vector4d v;
  std::string_view rest = std::string_view(arg).substr(eq + 1);
  for (int i = 0; i < 4; ++i) {
    const auto comma = rest.find(',');
    const std::string_view token = rest.substr(0, comma);
    double value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) {
      throw InputError("--object", 0, name,
                       "expected NAME=x,y,z,yaw with four finite numbers, got '" + arg + "'");
    }
    v[i] = value;
    if ((i < 3) != (comma != std::string_view::npos)) {
      throw InputError("--object", 0, name,
                       "expected NAME=x,y,z,yaw with four numbers, got '" + arg + "'");
    }
    if (comma != std::string_view::npos) rest = rest.substr(comma + 1);
  }
  OverrideObjectPose(scene, name, v);
}

RobotModel LoadRobotFiles(const RobotFiles& files) {
  if (files.urdf.empty() && files.profile.empty()) return RobotModel::LoadDefault();
  if (files.urdf.empty()) throw InputError("--robot", 0, "robot", "--profile needs --robot");
  if (files.profile.empty()) throw InputError("--profile", 0, "profile", "--robot needs --profile");
  return RobotModel::Load(files.urdf, files.profile);
}

Scene LoadSceneArg(const std::string& arg, const std::vector<std::string>& overrides) {
  Scene scene = LoadScene(ResolveDataFile(arg, "scenes", ".yaml"));
  for (const std::string& o : overrides) ApplyObjectOverride(&scene, o);
  return scene;
}

}  // namespace ctamp::cli
