#pragma once

// For the end-to-end tests of this folder: one robot setup with coarse maps (10 cm / 0.2 rad,
// built once per test binary, a few seconds) and the shipped tasks of data/.

#include <memory>
#include <string>

#include "ctamp/common/data_dir.h"
#include "ctamp/reasoner/reasoner.h"

namespace ctamp::e2e {

inline const RobotSetup& SharedSetup() {
  static const std::unique_ptr<RobotSetup> setup = [] {
    RobotModel robot = RobotModel::LoadDefault();
    KinematicMaps maps = BuildKinematicMaps(
        robot, KinmapOptions{.resolution = 0.1, .angle_step = 0.2, .progress = false});
    auto s = std::make_unique<RobotSetup>(
        RobotSetup{.robot = std::move(robot), .maps = std::move(maps), .ik = {}});
    for (Arm arm : kBothArms) s->ik[Index(arm)] = MakeIkSolver(s->robot, arm);
    return s;
  }();
  return *setup;
}

/// A shipped scene and its sequence, by name ("stacking": data/scenes/stacking.yaml and
/// data/sequences/stacking.txt).
struct Task {
  Scene scene;
  Sequence sequence;
};

inline Task LoadTask(const std::string& name) {
  Task task{.scene = LoadScene(DataDir() / "scenes" / (name + ".yaml")), .sequence = {}};
  task.sequence = LoadSequence(DataDir() / "sequences" / (name + ".txt"), task.scene);
  return task;
}

}  // namespace ctamp::e2e
