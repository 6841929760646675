#pragma once

// Input handling shared by the commands that load robots, scenes, sequences and maps.

#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"

namespace ctamp::cli {

/// A file path, or the name of a shipped file: "stacking" means
/// DataDir()/<folder>/stacking<extension> when no file of that name exists.
std::filesystem::path ResolveDataFile(const std::string& arg, const std::string& folder,
                                      const std::string& extension);

/// Applies one --object NAME=x,y,z,yaw override (four finite numbers, yaw in radians).
/// @throws InputError naming --object and the object for a malformed value or unknown object.
void ApplyObjectOverride(Scene* scene, const std::string& arg);

/// The robot of --robot/--profile: the default robot when both are empty, else both files.
/// @throws InputError when only one of the two is given, or as RobotModel::Load.
RobotModel LoadRobotFiles(const RobotFiles& files);

/// Loads a scene given as a path or a shipped name, then applies the overrides.
Scene LoadSceneArg(const std::string& arg, const std::vector<std::string>& overrides);

}  // namespace ctamp::cli
