// `ctamp scene check`: loads a robot and a scene, lists the scene, checks the initial state for
// collisions and which objects each arm can reach in their initial pose. docs/cli/scene.md.

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/collision/fcl_world.h"
#include "ctamp/common/error.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/grasp.h"
#include "ctamp/scene/scene.h"

namespace ctamp::cli {
namespace {

constexpr double kPi = std::numbers::pi;

struct SceneCheckArgs {
  std::string scene;
  RobotFiles robot;
  bool json = false;
  int angles = 36;
  std::vector<std::string> object_poses;
};

/// Per object, arm and grasp type: how many of the sampled grasp angles the arm can reach (an
/// IK solution exists), and for how many of those the IK solution closest to the arm's initial
/// configuration is collision free (the hand touching the object, the rest as initially).
struct Reach {
  int reachable = 0;
  int collision_free = 0;
};

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double YawOf(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

int RunSceneCheck(const SceneCheckArgs& args) {
  if (args.angles < 1 || args.angles > 3600) {
    throw InputError("--angles", 0, "angles", "must be between 1 and 3600");
  }
  const RobotModel robot = LoadRobot(args.robot);
  const Scene scene = LoadSceneWithOverrides(args.scene, args.object_poses);

  const FclCollisionWorld world(robot, scene);
  const WorldState initial = InitialWorldState(scene);
  const auto pairs = InitialStateCollisions(world, scene);
  const bool free = pairs.empty();

  const std::unique_ptr<IkSolver> ik[2] = {MakeIkSolver(robot, Arm::kLeft),
                                           MakeIkSolver(robot, Arm::kRight)};
  // reach[object][arm][grasp]
  std::vector<std::array<std::array<std::optional<Reach>, 3>, 2>> reach(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const MovableObject& obj = scene.objects[o];
    for (Arm a : kBothArms) {
      for (GraspType g : kAllGraspTypes) {
        if (!obj.grasp(g)) continue;
        Reach r;
        for (int k = 0; k < args.angles; ++k) {
          const double theta = -kPi + 2 * kPi * k / args.angles;
          const Eigen::Isometry3d X_WT = obj.X_WO * GraspTransform(obj, g, theta);
          if (!ik[Index(a)]->HasSolution(X_WT)) continue;
          ++r.reachable;
          const auto q = ik[Index(a)]->SolveClosest(X_WT, initial.q[Index(a)]);
          if (!q) continue;
          WorldState s = initial;
          s.q[Index(a)] = *q;
          s.touching[Index(a)] = static_cast<int>(o);
          if (!world.InCollision(s)) ++r.collision_free;
        }
        reach[o][Index(a)][static_cast<int>(g)] = r;
      }
    }
  }

  if (args.json) {
    nlohmann::json j;
    j["scene"] = scene.name;
    j["file"] = scene.file.string();
    j["robot"] = robot.name();
    j["bodies"] = nlohmann::json::array();
    for (const FixedBody& b : scene.bodies) {
      j["bodies"].push_back({{"name", b.name},
                             {"size", Vec(b.size)},
                             {"position", Vec(b.X_WB.translation())},
                             {"yaw", YawOf(b.X_WB)}});
    }
    j["locations"] = nlohmann::json::array();
    for (const Location& l : scene.locations) {
      j["locations"].push_back({{"name", l.name},
                                {"body", l.body},
                                {"position", Vec(l.X_WL.translation())},
                                {"size", {2 * l.half_size.x(), 2 * l.half_size.y()}},
                                {"yaw", YawOf(l.X_WL)}});
    }
    j["objects"] = nlohmann::json::array();
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      const MovableObject& obj = scene.objects[o];
      nlohmann::json grasps = nlohmann::json::object();
      for (GraspType g : kAllGraspTypes) {
        if (obj.grasp(g)) {
          grasps[std::string(ToString(g))] = {{"delta", obj.grasp(g)->delta},
                                              {"epsilon", obj.grasp(g)->epsilon}};
        }
      }
      nlohmann::json r = nlohmann::json::object();
      for (Arm a : kBothArms) {
        nlohmann::json per_arm = nlohmann::json::object();
        for (GraspType g : kAllGraspTypes) {
          if (const auto& v = reach[o][Index(a)][static_cast<int>(g)]) {
            per_arm[std::string(ToString(g))] = {{"reachable", v->reachable},
                                                 {"collision_free", v->collision_free}};
          }
        }
        r[std::string(ToString(a))] = per_arm;
      }
      nlohmann::json jo = {{"name", obj.name},
                           {"kind", obj.kind},
                           {"radius", obj.radius},
                           {"height", obj.height},
                           {"location", obj.initial_location},
                           {"orientation", std::string(ToString(obj.initial_orientation))},
                           {"position", Vec(obj.X_WO.translation())},
                           {"angle", obj.initial_angle},
                           {"stackable", obj.stackable},
                           {"grasps", grasps},
                           {"reach", r}};
      if (obj.pour) {
        jo["pour"] = {{"tcp_offset_min", Vec(obj.pour->tcp_offset.lo)},
                      {"tcp_offset_max", Vec(obj.pour->tcp_offset.hi)}};
      }
      j["objects"].push_back(jo);
    }
    j["angles"] = args.angles;
    j["collision_free"] = free;
    j["colliding_pairs"] = nlohmann::json::array();
    for (const auto& [a, b] : pairs) j["colliding_pairs"].push_back({a, b});
    std::printf("%s\n", j.dump(2).c_str());
    return free ? kExitOk : kExitNegative;
  }

  std::string out =
      fmt::format("scene {} ({}), robot {}\n", scene.name, scene.file.string(), robot.name());
  out += "bodies:\n";
  for (const FixedBody& b : scene.bodies) {
    const Eigen::Vector3d p = b.X_WB.translation();
    out += fmt::format(
        "  {:<10} box {:.3f} x {:.3f} x {:.3f} at ({:.3f}, {:.3f}, {:.3f}) yaw {:.1f} deg\n",
        b.name, b.size.x(), b.size.y(), b.size.z(), p.x(), p.y(), p.z(), YawOf(b.X_WB) * 180 / kPi);
  }
  out += "locations:\n";
  for (const Location& l : scene.locations) {
    const Eigen::Vector3d p = l.X_WL.translation();
    out += fmt::format("  {:<10} {:.3f} x {:.3f} at ({:.3f}, {:.3f}, {:.3f}) yaw {:.1f} deg{}\n",
                       l.name, 2 * l.half_size.x(), 2 * l.half_size.y(), p.x(), p.y(), p.z(),
                       YawOf(l.X_WL) * 180 / kPi, l.body.empty() ? "" : " on " + l.body);
  }
  out += "objects:\n";
  for (const MovableObject& obj : scene.objects) {
    const Eigen::Vector3d p = obj.X_WO.translation();
    std::string grasps;
    for (GraspType g : kAllGraspTypes) {
      if (obj.grasp(g)) grasps += " " + std::string(ToString(g));
    }
    out += fmt::format(
        "  {:<10} {:<7} r {:.3f} h {:.3f} on {} {} at ({:.3f}, {:.3f}, {:.3f}) angle {:.1f} deg, "
        "grasps{}{}{}\n",
        obj.name, obj.kind, obj.radius, obj.height, obj.initial_location,
        ToString(obj.initial_orientation), p.x(), p.y(), p.z(), obj.initial_angle * 180 / kPi,
        grasps, obj.stackable ? ", stackable" : "", obj.pour ? ", pours" : "");
  }
  if (free) {
    out += "initial state: collision free\n";
  } else {
    out += "initial state: IN COLLISION:";
    for (const auto& [a, b] : pairs) out += " " + a + "/" + b;
    out += "\n";
  }
  out += fmt::format(
      "reach in the initial pose ({} grasp angles per type; reachable = an IK solution exists, "
      "free = the solution closest to the initial arm configuration is collision free):\n",
      args.angles);
  out += fmt::format("  {:<10} {:<6}", "object", "arm");
  for (GraspType g : kAllGraspTypes) out += fmt::format(" {:>14}", ToString(g));
  out += "\n";
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    for (Arm a : kBothArms) {
      out += fmt::format("  {:<10} {:<6}", a == Arm::kLeft ? scene.objects[o].name : "",
                         std::string(ToString(a)));
      for (GraspType g : kAllGraspTypes) {
        const auto& v = reach[o][Index(a)][static_cast<int>(g)];
        out += v ? fmt::format(" {:>14}", fmt::format("{}/{} free {}", v->reachable, args.angles,
                                                      v->collision_free))
                 : fmt::format(" {:>14}", "-");
      }
      out += "\n";
    }
  }
  std::fputs(out.c_str(), stdout);
  return free ? kExitOk : kExitNegative;
}

}  // namespace

void AddSceneCommand(CLI::App& app) {
  CLI::App* scene = app.add_subcommand("scene", "Scenes: inspect and check scene files");
  scene->require_subcommand(1);
  auto args = std::make_shared<SceneCheckArgs>();
  CLI::App* check = scene->add_subcommand(
      "check",
      "Load a robot and a scene, list the scene, check the initial state for collisions and\n"
      "which objects each arm reaches in their initial pose. Exit 0 when the initial state is\n"
      "collision free, 1 when it is not, 2 on bad input.");
  check
      ->add_option("scene", args->scene,
                   "scene YAML (docs/formats/scene.md), or a shipped scene name")
      ->required();
  AddRobotOptions(check, &args->robot);
  AddJsonOption(check, &args->json);
  check->add_option("--angles", args->angles, "grasp angles sampled per grasp type (default 36)");
  check->add_option("--object", args->object_poses,
                    "override an object's initial pose: NAME=x,y,z,yaw (repeatable)");
  SetAction(check, [args] { return RunSceneCheck(*args); });
}

}  // namespace ctamp::cli
