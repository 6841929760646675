#include "ctamp/io/solution.h"

#include <fstream>

#include "ctamp/common/atomic_file.h"
#include "ctamp/common/error.h"

namespace ctamp {
namespace {

// The arm's dofs angles; a 6-DoF arm's unused entry is not written (robot/arm.h).
nlohmann::json Vector(const JointVector& q, int dofs) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < dofs; ++i) out.push_back(q[i]);
  return out;
}

nlohmann::json ObjectPoses(const Scene& scene, const WorldState& world) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    out[scene.objects[i].name] = PoseToJson(world.X_WO[i]);
  }
  return out;
}

nlohmann::json Configurations(const RobotModel& robot, const WorldState& world) {
  return {{"left", Vector(world.q[Index(Arm::kLeft)], robot.arm(Arm::kLeft).dofs)},
          {"right", Vector(world.q[Index(Arm::kRight)], robot.arm(Arm::kRight).dofs)}};
}

// The path as it resolves from any folder ("" stays "").
std::string AbsolutePath(const std::filesystem::path& file) {
  if (file.empty()) return "";
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  return (ec ? file : absolute.lexically_normal()).string();
}

}  // namespace

nlohmann::json PoseToJson(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d p = X.translation();
  return {{"position", {p.x(), p.y(), p.z()}}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json SummaryCountsToJson(const SearchSummary& s) {
  return {{"outcome", std::string(ToString(s.outcome))},
          {"message", s.message},
          {"configs", s.configs},
          {"samples", s.samples},
          {"rejected_domain", s.rejected_domain},
          {"rejected_filter", s.rejected_filter},
          {"rejected_ik", s.rejected_ik},
          {"rejected_collision", s.rejected_collision},
          {"rejected_path", s.rejected_path},
          {"backtracks", s.backtracks},
          {"ik_calls", s.ik_calls},
          {"collision_checks", s.collision_checks},
          {"filter_calls", s.filter_calls},
          {"lp_solves", s.lp_solves},
          {"domains_created", s.domains_created},
          {"domains_kept", s.domains_kept},
          {"culprit_action", s.culprit_action},
          {"culprit_finals", s.culprit_finals}};
}

nlohmann::json SolutionToJson(const SolutionContext& context, const SearchResult& result) {
  CTAMP_DEMAND(context.robot && context.scene && context.sequence && context.options);
  const RobotModel& robot = *context.robot;
  const Scene& scene = *context.scene;
  const Sequence& sequence = *context.sequence;
  nlohmann::json joint_names = nlohmann::json::object();
  for (Arm arm : kBothArms) {
    nlohmann::json names = nlohmann::json::array();
    for (const ArmJoint& joint : robot.arm(arm).ActiveJoints()) names.push_back(joint.name);
    joint_names[std::string(ToString(arm))] = names;
  }
  nlohmann::json doc = {
      {"format", "ctamp-solution"},
      {"version", 1},
      {"robot", {{"name", robot.name()}, {"identity", robot.identity()}}},
      {"scene", AbsolutePath(scene.file)},
      {"sequence", AbsolutePath(sequence.file)},
      {"object_overrides", context.overrides ? *context.overrides : std::vector<std::string>{}},
      {"algorithm", std::string(ToString(context.options->algorithm))},
      {"seed", context.options->seed},
      {"outcome", std::string(ToString(result.summary.outcome))},
      {"summary", SummaryCountsToJson(result.summary)},
      {"joint_names", joint_names},
      {"initial",
       {{"q", Configurations(robot, result.initial)},
        {"objects", ObjectPoses(scene, result.initial)}}},
  };
  nlohmann::json steps = nlohmann::json::array();
  for (const PlanStep& step : result.steps) {
    const Action& action = sequence.actions[step.action];
    nlohmann::json path = nlohmann::json::array();
    const int dofs = robot.arm(step.arm).dofs;
    for (const JointVector& q : step.path) path.push_back(Vector(q, dofs));
    nlohmann::json entry = {{"action", step.action + 1},
                            {"line", action.line},
                            {"text", action.text},
                            {"kind", std::string(ToString(action.kind))},
                            {"arm", std::string(ToString(step.arm))},
                            {"instance", step.instance},
                            {"sampled", step.sampled},
                            {"tcp", PoseToJson(step.X_WT)},
                            {"q", Vector(step.q, dofs)},
                            {"path", path}};
    if (!action.object.empty()) {
      const MovableObject* object = scene.FindObject(action.object);
      CTAMP_DEMAND(object != nullptr);
      entry["object"] = action.object;
      entry["object_pose"] = PoseToJson(step.after.X_WO[object - scene.objects.data()]);
    }
    steps.push_back(std::move(entry));
  }
  doc["steps"] = std::move(steps);
  if (!result.steps.empty()) {
    doc["final"] = {{"q", Configurations(robot, result.steps.back().after)},
                    {"objects", ObjectPoses(scene, result.steps.back().after)}};
  }
  return doc;
}

void WriteJsonFile(const std::filesystem::path& file, const nlohmann::json& json) {
  WriteFileAtomically(file, json.dump(2) + "\n");
}

}  // namespace ctamp
