#pragma once

// For the unit tests of this folder: a small hand-made scene, a table with two cups.

#include "ctamp/scene/scene.h"

namespace ctamp::testing_scenes {

// A 0.8 x 1.2 m table top at z = 0.8 (centre x = 0.7) with one location over it (half sizes
// 0.3 x 0.5) and two stackable cups of radius 0.04 with top grasps, at (0.6, +-0.2).
inline Scene TwoCupScene() {
  Scene scene;
  scene.name = "two cups";
  scene.file = "two_cups.yaml";
  FixedBody table{.name = "table", .size = {0.8, 1.2, 0.8}};
  table.X_WB.translation() = Eigen::Vector3d(0.7, 0, 0.4);
  scene.bodies.push_back(table);
  Location top{.name = "table", .half_size = {0.3, 0.5}, .body = "table"};
  top.X_WL.translation() = Eigen::Vector3d(0.7, 0, 0.8);
  scene.locations.push_back(top);
  for (const auto& [name, y] : {std::pair{"cup1", 0.2}, std::pair{"cup2", -0.2}}) {
    MovableObject cup;
    cup.name = name;
    cup.kind = "cup";
    cup.radius = 0.04;
    cup.height = 0.1;
    cup.grasps[static_cast<int>(GraspType::kTop)] = GraspParams{.delta = 0.12, .epsilon = 0.01};
    cup.stackable = true;
    cup.stack_height = 0.03;
    cup.initial_location = "table";
    cup.X_WO.translation() = Eigen::Vector3d(0.6, y, 0.8);
    scene.objects.push_back(cup);
  }
  return scene;
}

}  // namespace ctamp::testing_scenes
