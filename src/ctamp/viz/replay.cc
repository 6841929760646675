#include "ctamp/viz/replay.h"

#include <fmt/format.h>

#include <cmath>

#include "ctamp/collision/fcl_world.h"
#include "ctamp/common/error.h"
#include "ctamp/motion/smoothing.h"

namespace ctamp {
namespace {

using nlohmann::json;

// Reads the fields of one solution document; every failure names the file and the field.
class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(file_, 0, field, what);
  }

  const json& Member(const json& j, const std::string& key, const std::string& field) const {
    if (!j.is_object()) Fail(field, "expected an object");
    const auto it = j.find(key);
    if (it == j.end()) Fail(field + "." + key, "missing");
    return *it;
  }

  std::string String(const json& j, const std::string& field) const {
    if (!j.is_string()) Fail(field, "expected a string");
    return j.get<std::string>();
  }

  int Int(const json& j, const std::string& field) const {
    if (!j.is_number_integer()) Fail(field, "expected an integer");
    return j.get<int>();
  }

  double Number(const json& j, const std::string& field) const {
    if (!j.is_number()) Fail(field, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(field, "not finite");
    return v;
  }

  /// The arm's `dofs` angles; the unused entry of a 6-DoF arm stays 0 (robot/arm.h).
  JointVector Joints(const json& j, const std::string& field, int dofs) const {
    if (!j.is_array() || j.size() != static_cast<std::size_t>(dofs)) {
      Fail(field, fmt::format("expected {} joint angles", dofs));
    }
    JointVector q = JointVector::Zero();
    for (int i = 0; i < dofs; ++i) q[i] = Number(j[i], fmt::format("{}[{}]", field, i));
    return q;
  }

  Eigen::Isometry3d Pose(const json& j, const std::string& field) const {
    const json& p = Member(j, "position", field);
    const json& q = Member(j, "quaternion", field);
    if (!p.is_array() || p.size() != 3) Fail(field + ".position", "expected [x, y, z]");
    if (!q.is_array() || q.size() != 4) Fail(field + ".quaternion", "expected [w, x, y, z]");
    Eigen::Quaterniond rotation(
        Number(q[0], field + ".quaternion"), Number(q[1], field + ".quaternion"),
        Number(q[2], field + ".quaternion"), Number(q[3], field + ".quaternion"));
    if (!(rotation.norm() > 1e-6)) Fail(field + ".quaternion", "zero quaternion");
    rotation.normalize();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = rotation.toRotationMatrix();
    X.translation() =
        Eigen::Vector3d(Number(p[0], field + ".position"), Number(p[1], field + ".position"),
                        Number(p[2], field + ".position"));
    return X;
  }

  Arm ArmOf(const json& j, const std::string& field) const {
    const std::optional<Arm> arm = ParseArm(String(j, field));
    if (!arm) Fail(field, "expected left or right, got '" + j.get<std::string>() + "'");
    return *arm;
  }

 private:
  std::string file_;
};

// The world pose of object i in `world`, held or not.
Eigen::Isometry3d ObjectPoseIn(const RobotModel& robot, const WorldState& world, int i) {
  for (Arm arm : kBothArms) {
    const int a = Index(arm);
    if (world.held[a] == i) return robot.TcpPose(arm, world.q[a]) * world.X_TO[a];
  }
  return world.X_WO[i];
}

}  // namespace

void ReplayOptions::Validate() const {
  // Named by the `ctamp view` options that set them, as SearchOptions::Validate does.
  const auto check = [](bool ok, const char* option, const char* what, double value) {
    if (!ok) throw InputError(option, 0, "", fmt::format("must be {}, got {}", what, value));
  };
  check(max_joint_step > 0 && std::isfinite(max_joint_step), "--max-step", "a finite number > 0",
        max_joint_step);
  check(joint_speed > 0 && std::isfinite(joint_speed), "--speed", "a finite number > 0",
        joint_speed);
  check(pause_s >= 0 && std::isfinite(pause_s), "--pause", "a finite number >= 0", pause_s);
}

ReplayResult ReplaySolution(const json& solution, const std::string& file, const RobotModel& robot,
                            const Scene& scene, const ReplayOptions& options) {
  options.Validate();
  const Reader r(file);
  if (!solution.is_object() || solution.value("format", "") != "ctamp-solution") {
    r.Fail("format", "not a ctamp solution (expected \"format\": \"ctamp-solution\")");
  }

  // The joint names say which robot the configurations are for.
  const json& joint_names = r.Member(solution, "joint_names", "");
  for (Arm arm : kBothArms) {
    const std::string side(ToString(arm));
    const json& names = r.Member(joint_names, side, "joint_names");
    const auto joints = robot.arm(arm).ActiveJoints();
    bool same = names.is_array() && names.size() == joints.size();
    for (std::size_t i = 0; same && i < joints.size(); ++i) {
      same = names[i].is_string() && names[i].get<std::string>() == joints[i].name;
    }
    if (!same) {
      r.Fail("joint_names." + side,
             fmt::format("the solution's {} arm joints differ from robot '{}' (pass its --robot "
                         "and --profile)",
                         side, robot.name()));
    }
  }

  ReplayResult out;
  out.outcome = r.String(r.Member(solution, "outcome", ""), "outcome");
  if (const auto it = solution.find("summary"); it != solution.end() && it->is_object()) {
    if (it->contains("message")) out.message = r.String((*it)["message"], "summary.message");
    if (it->contains("culprit_action")) {
      out.culprit_action = r.Int((*it)["culprit_action"], "summary.culprit_action");
    }
  }

  // The initial state: the solution's configurations and object poses.
  WorldState world = InitialWorldState(scene);
  const json& initial = r.Member(solution, "initial", "");
  const json& initial_q = r.Member(initial, "q", "initial");
  for (Arm arm : kBothArms) {
    const std::string side(ToString(arm));
    world.q[Index(arm)] =
        r.Joints(r.Member(initial_q, side, "initial.q"), "initial.q." + side, robot.arm(arm).dofs);
  }
  const json& objects = r.Member(initial, "objects", "initial");
  if (!objects.is_object()) r.Fail("initial.objects", "expected an object");
  for (const auto& [name, pose] : objects.items()) {
    const int i = scene.FindObjectIndex(name);
    if (i < 0) r.Fail("initial.objects." + name, "no such object in scene '" + scene.name + "'");
    world.X_WO[i] = r.Pose(pose, "initial.objects." + name);
  }
  for (const MovableObject& object : scene.objects) {
    if (!objects.contains(object.name)) {
      r.Fail("initial.objects", "missing scene object '" + object.name + "'");
    }
  }

  double t = 0;
  out.frames.push_back({.t = t, .step = -1, .world = world});
  const json& steps = r.Member(solution, "steps", "");
  if (!steps.is_array()) r.Fail("steps", "expected an array");
  if (!steps.empty()) {
    t += options.pause_s;
    out.frames.push_back({.t = t, .step = -1, .world = world});
  }
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const json& js = steps[s];
    const std::string field = fmt::format("steps[{}]", s);
    ReplayStep step;
    step.action = r.Int(r.Member(js, "action", field), field + ".action");
    step.line = r.Int(r.Member(js, "line", field), field + ".line");
    step.text = r.String(r.Member(js, "text", field), field + ".text");
    step.kind = r.String(r.Member(js, "kind", field), field + ".kind");
    step.arm = r.ArmOf(r.Member(js, "arm", field), field + ".arm");
    int object = -1;
    if (js.contains("object")) {
      step.object = r.String(js["object"], field + ".object");
      object = scene.FindObjectIndex(step.object);
      if (object < 0) r.Fail(field + ".object", "no such object '" + step.object + "'");
    }
    const int a = Index(step.arm);
    const int dofs = robot.arm(step.arm).dofs;
    const JointVector q = r.Joints(r.Member(js, "q", field), field + ".q", dofs);
    JointPath path;
    const json& jpath = r.Member(js, "path", field);
    if (!jpath.is_array()) r.Fail(field + ".path", "expected an array of waypoints");
    for (std::size_t k = 0; k < jpath.size(); ++k) {
      path.push_back(r.Joints(jpath[k], fmt::format("{}.path[{}]", field, k), dofs));
    }
    if (path.empty()) path.push_back(q);
    out.steps.push_back(step);
    const int step_index = static_cast<int>(out.steps.size()) - 1;

    // The motion: the arm from its current configuration along the path.
    path.insert(path.begin(), world.q[a]);
    const JointPath frames = InterpolatePath(path, options.max_joint_step);
    for (std::size_t k = 1; k < frames.size(); ++k) {
      t += (frames[k] - frames[k - 1]).norm() / options.joint_speed;
      world.q[a] = frames[k];
      out.frames.push_back({.t = t, .step = step_index, .world = world});
    }
    world.q[a] = q;

    // The action's effect on what is held and where objects stand.
    const bool pick_like = step.kind == "pick" || step.kind == "pick_regrasp";
    const bool put_down = step.kind == "place" || step.kind == "stack";
    if ((pick_like || put_down) && object < 0) r.Fail(field + ".object", "missing");
    if (pick_like) {
      const int other = 1 - a;
      if (world.held[other] == object) {
        world.X_WO[object] = ObjectPoseIn(robot, world, object);
        world.held[other] = -1;
      }
      world.held[a] = object;
      world.X_TO[a] = robot.TcpPose(step.arm, q).inverse() * world.X_WO[object];
    } else if (put_down) {
      world.X_WO[object] = r.Pose(r.Member(js, "object_pose", field), field + ".object_pose");
      if (world.held[a] == object) world.held[a] = -1;
    } else if (object >= 0 && js.contains("object_pose")) {
      // place_regrasp, pour_prepare, pour: the object stays in the hand.
      world.X_WO[object] = r.Pose(js["object_pose"], field + ".object_pose");
    }
    t += options.pause_s;
    out.frames.push_back({.t = t, .step = step_index, .world = world});
  }
  out.duration_s = t;
  return out;
}

}  // namespace ctamp
