#include "ctamp/io/robot_info.h"

#include <memory>
#include <optional>

#include "ctamp/io/solution.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/srs_ik.h"

namespace ctamp {

using nlohmann::json;

RobotCollisionSummary SummarizeRobotCollision(const RobotModel& robot) {
  RobotCollisionSummary out;
  for (const RobotLink& l : robot.links()) {
    for (const CollisionShape& s : l.shapes) {
      ++out.shapes;
      out.meshes += s.type == CollisionShape::Type::kMesh;
    }
  }
  out.sampled = LoadOrSampleSelfCollisionPairs(robot);
  return out;
}

json RobotInfoToJson(const RobotModel& robot, const RobotFiles& files) {
  json j{{"robot", robot.name()},         {"identity", robot.identity()},
         {"urdf", files.urdf.string()},   {"profile", files.profile.string()},
         {"links", robot.links().size()}, {"arms", json::array()}};
  for (Arm a : kBothArms) {
    const ArmChain& c = robot.arm(a);
    const std::unique_ptr<IkSolver> ik = MakeIkSolver(robot, a);
    json arm{{"arm", ToString(a)},
             {"base_link", c.base_link},
             {"tip_link", c.tip_link},
             {"ik", ik->Name()},
             {"reach_m", c.reach},
             {"base_pose", PoseToJson(robot.ArmBasePose(a))},
             {"tcp_offset", PoseToJson(c.X_FT)},
             {"hand_box_size", {c.hand.size.x(), c.hand.size.y(), c.hand.size.z()}},
             {"joints", json::array()}};
    if (const std::optional<SrsGeometry> g = DetectSrsGeometry(robot, a)) {
      arm["srs"] = {
          {"shoulder_to_elbow_m", g->d_se},
          {"elbow_to_wrist_m", g->d_ew},
          {"wrist_to_tcp_m", g->X_7T.translation().norm()},
          {"shoulder",
           {g->X_WC.translation().x(), g->X_WC.translation().y(), g->X_WC.translation().z()}}};
    }
    for (const ArmJoint& jt : c.ActiveJoints()) {
      arm["joints"].push_back({{"name", jt.name}, {"lower", jt.lower}, {"upper", jt.upper}});
    }
    j["arms"].push_back(arm);
  }
  const RobotCollisionSummary collision = SummarizeRobotCollision(robot);
  json pairs = json::array();
  for (const DisabledLinkPair& p : robot.disabled_link_pairs()) {
    pairs.push_back({{"link1", p.link1}, {"link2", p.link2}, {"reason", p.reason}});
  }
  j["collision"] = {{"shapes", collision.shapes},
                    {"meshes", collision.meshes},
                    {"srdf", files.srdf.string()},
                    {"disabled_pairs", pairs},
                    {"sampled_configurations", collision.sampled.samples},
                    {"never_colliding_pairs", collision.sampled.never.size()}};
  return j;
}

}  // namespace ctamp
