// `ctamp robot info|fk|ik|check`: inspect the robot model, its forward and inverse kinematics.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/io/robot_info.h"
#include "ctamp/io/solution.h"
#include "ctamp/problem/problem.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/robot/srs_ik.h"
#include "ctamp/robot/ur_ik.h"

namespace ctamp::cli {

namespace {

// The solver's name in text output: "analytic (SRS)", "analytic (UR-like, all branches)",
// "semi-analytic" or "numeric".
std::string IkLabel(const IkSolver& ik) {
  if (ik.Name() == "analytic_srs") return "analytic (SRS)";
  if (ik.Name() == "analytic_ur") return "analytic (UR-like, all branches)";
  std::string name(ik.Name());
  std::replace(name.begin(), name.end(), '_', '-');
  return name;
}

using nlohmann::json;

// Parses exactly `n` comma-separated finite numbers.
std::vector<double> ParseNumbers(const std::string& text, int n, const std::string& option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string token =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    // Trailing blanks are fine; anything else is not a number.
    while (used < token.size() && token[used] == ' ') ++used;
    if (token.empty() || used != token.size()) {
      throw InputError(option, 0, "", "'" + token + "' is not a number");
    }
    if (!std::isfinite(v)) throw InputError(option, 0, "", "'" + token + "' is not finite");
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (static_cast<int>(out.size()) != n) {
    throw InputError(option, 0, "",
                     fmt::format("expected {} comma-separated numbers, got {}", n, out.size()));
  }
  return out;
}

// The arm's dofs angles (6 or 7); the unused entry stays 0 (robot/arm.h).
JointVector ParseJoints(const std::string& text, const std::string& option, int dofs) {
  const std::vector<double> v = ParseNumbers(text, dofs, option);
  JointVector q = JointVector::Zero();
  for (int i = 0; i < dofs; ++i) q[i] = v[i];
  return q;
}

Eigen::Isometry3d ParsePose(const std::string& text) {
  const std::vector<double> v = ParseNumbers(text, 7, "--pose");
  Eigen::Quaterniond quat(v[3], v[4], v[5], v[6]);
  if (std::abs(quat.norm() - 1.0) > 1e-3) {
    throw InputError(
        "--pose", 0, "",
        fmt::format("the quaternion (w,x,y,z) has norm {:.6g}, expected 1", quat.norm()));
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  X.linear() = quat.normalized().toRotationMatrix();
  return X;
}

std::string PoseText(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return fmt::format(
      "position {:.6f} {:.6f} {:.6f}  quaternion(w,x,y,z) {:.6f} {:.6f} {:.6f} {:.6f}",
      X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(), q.z());
}

std::vector<double> ToStd(const JointVector& q, int dofs) { return {q.data(), q.data() + dofs}; }

std::string JointsText(const JointVector& q, int dofs) {
  std::string s;
  for (int i = 0; i < dofs; ++i) s += fmt::format("{}{:.6f}", i ? "," : "", q[i]);
  return s;
}

JointVector MidRange(const ArmChain& c) { return 0.5 * (c.LowerLimits() + c.UpperLimits()); }

int RunInfo(const RobotFiles& files, bool as_json) {
  const RobotModel robot = LoadRobot(files);
  const RobotFiles r = ResolveRobotFiles(files);
  if (as_json) {
    std::cout << RobotInfoToJson(robot, r).dump(2) << "\n";
    return kExitOk;
  }
  std::string text =
      fmt::format("robot {} (identity {})\n  urdf    {}\n  profile {}\n  {} links\n", robot.name(),
                  robot.identity(), r.urdf.string(), r.profile.string(), robot.links().size());
  for (Arm a : kBothArms) {
    const ArmChain& c = robot.arm(a);
    const std::unique_ptr<IkSolver> ik = MakeIkSolver(robot, a);
    text += fmt::format("arm {}: {} -> {}, IK {}, reach {:.3f} m\n", ToString(a), c.base_link,
                        c.tip_link, IkLabel(*ik), c.reach);
    if (const std::optional<SrsGeometry> g = DetectSrsGeometry(robot, a)) {
      text += fmt::format(
          "  SRS: shoulder {:.3f} {:.3f} {:.3f}, upper arm {:.3f} m, forearm {:.3f} m, wrist to "
          "TCP {:.3f} m\n",
          g->X_WC.translation().x(), g->X_WC.translation().y(), g->X_WC.translation().z(), g->d_se,
          g->d_ew, g->X_7T.translation().norm());
    }
    for (const ArmJoint& jt : c.ActiveJoints()) {
      text += fmt::format("  {:<20} [{:8.2f}, {:8.2f}] deg\n", jt.name, jt.lower * 180 / M_PI,
                          jt.upper * 180 / M_PI);
    }
  }
  // Collision model: shapes, meshes and the link pairs never checked (SRDF or sampled).
  const RobotCollisionSummary collision = SummarizeRobotCollision(robot);
  text += fmt::format("collision: {} shapes ({} meshes, checked as convex hulls)\n",
                      collision.shapes, collision.meshes);
  text += fmt::format("  disabled link pairs ({}{}):\n", robot.disabled_link_pairs().size(),
                      robot.has_srdf() ? ", from the SRDF"
                      : collision.sampled.samples > 0
                          ? fmt::format(", sampled in {} configurations", collision.sampled.samples)
                          : "");
  for (const DisabledLinkPair& p : robot.disabled_link_pairs()) {
    text += fmt::format("    {} / {} ({})\n", p.link1, p.link2, p.reason);
  }
  if (collision.sampled.samples > 0) {
    text += fmt::format("  {} pairs never collided in the samples; they are still checked\n",
                        collision.sampled.never.size());
  }
  std::cout << text;
  return kExitOk;
}

int RunFk(const RobotFiles& files, const std::string& arm_text, const std::string& q_text,
          bool as_json) {
  const Arm a = ParseArmOption(arm_text);
  const RobotModel robot = LoadRobot(files);
  const ArmChain& c = robot.arm(a);
  const JointVector q = ParseJoints(q_text, "--q", c.dofs);
  std::vector<std::string> names;
  for (const ArmJoint& jt : c.ActiveJoints()) names.push_back(jt.name);
  const Eigen::Isometry3d X_WT = robot.TcpPose(a, q);
  const Eigen::Isometry3d X_WF = robot.FlangePose(a, q);
  if (as_json) {
    const json j{{"arm", ToString(a)},      {"joint_names", names},
                 {"q", ToStd(q, c.dofs)},   {"within_limits", c.WithinLimits(q)},
                 {"tcp", PoseToJson(X_WT)}, {"flange", PoseToJson(X_WF)}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("arm {} q {}{}\n  joints {}\n  TCP    {}\n  flange {}\n", ToString(a),
                             JointsText(q, c.dofs),
                             c.WithinLimits(q) ? "" : " (outside the joint limits)",
                             fmt::join(names, ","), PoseText(X_WT), PoseText(X_WF));
  }
  return kExitOk;
}

int RunIk(const RobotFiles& files, const std::string& arm_text, const std::string& pose_text,
          const std::string& near_text, bool all, int samples, bool as_json) {
  const Arm a = ParseArmOption(arm_text);
  const Eigen::Isometry3d X_WT = ParsePose(pose_text);
  if (samples <= 0) throw InputError("--samples", 0, "", "must be positive");
  const RobotModel robot = LoadRobot(files);
  const ArmChain& c = robot.arm(a);
  const JointVector q_near =
      near_text.empty() ? MidRange(c) : ParseJoints(near_text, "--near", c.dofs);
  const std::unique_ptr<IkSolver> ik = MakeIkSolver(robot, a);
  const bool exists = ik->HasSolution(X_WT);
  const std::optional<JointVector> q = ik->SolveClosest(X_WT, q_near);
  const auto* srs = dynamic_cast<const AnalyticSrsIk*>(ik.get());
  json j{{"arm", ToString(a)},
         {"solver", ik->Name()},
         {"exists", exists || q.has_value()},
         {"near", ToStd(q_near, c.dofs)},
         {"solution", q ? json(ToStd(*q, c.dofs)) : json(nullptr)}};
  std::string text = fmt::format("arm {} ({} IK): {}\n", ToString(a), IkLabel(*ik),
                                 exists || q ? "solution exists" : "no solution");
  if (q) {
    text += fmt::format("  closest to {}\n  q {}\n  TCP {}\n", JointsText(q_near, c.dofs),
                        JointsText(*q, c.dofs), PoseText(robot.TcpPose(a, *q)));
  }
  if (srs) {
    json arcs = json::array();
    for (const ArmAngleInterval& r : srs->FeasibleIntervals(X_WT)) {
      arcs.push_back({{"elbow", r.elbow},
                      {"shoulder", r.shoulder},
                      {"wrist", r.wrist},
                      {"psi_lo", r.lo},
                      {"psi_hi", r.hi}});
      text +=
          fmt::format("  arm angle arc [{:+.4f}, {:+.4f}] elbow {:+d} shoulder {:+d} wrist {:+d}\n",
                      r.lo, r.hi, r.elbow, r.shoulder, r.wrist);
    }
    j["feasible_arm_angles"] = arcs;
  }
  const auto* ur = dynamic_cast<const AnalyticUrIk*>(ik.get());
  if (all && ur) {
    // A UR-like arm has no self-motion: its solutions are its (at most 8) branches.
    json sols = json::array();
    const std::vector<JointVector> found = ur->Branches(X_WT, q_near);
    for (const JointVector& b : found) {
      sols.push_back({{"q", ToStd(b, c.dofs)}});
      text += fmt::format("  branch  q {}\n", JointsText(b, c.dofs));
    }
    j["solutions"] = sols;
    text += fmt::format("  {} branches within the joint limits\n", found.size());
  } else if (all) {
    if (!srs) {
      throw InputError("--all", 0, "", "needs the analytic IK; this arm uses the numeric solver");
    }
    json sols = json::array();
    const std::vector<ArmAngleSolution> found = srs->SampledSolutions(X_WT, samples);
    for (const ArmAngleSolution& s : found) {
      sols.push_back({{"psi", s.psi},
                      {"elbow", s.elbow},
                      {"shoulder", s.shoulder},
                      {"wrist", s.wrist},
                      {"q", ToStd(s.q, c.dofs)}});
      text += fmt::format("  psi {:+.4f} e{:+d} s{:+d} w{:+d}  q {}\n", s.psi, s.elbow, s.shoulder,
                          s.wrist, JointsText(s.q, c.dofs));
    }
    j["samples"] = samples;
    j["solutions"] = sols;
    text += fmt::format("  {} solutions on {} arm angles\n", found.size(), samples);
  }
  std::cout << (as_json ? j.dump(2) + "\n" : text);
  return exists || q ? kExitOk : kExitNegative;
}

int RunCheck(const RobotFiles& files, int samples, unsigned seed, bool as_json) {
  if (samples <= 0) throw InputError("--samples", 0, "", "must be positive");
  const RobotModel robot = LoadRobot(files);
  json j{{"robot", robot.name()}, {"seed", seed}, {"arms", json::array()}};
  std::string text;
  bool all_ok = true;
  for (Arm a : kBothArms) {
    const ArmChain& c = robot.arm(a);
    const std::unique_ptr<IkSolver> ik = MakeIkSolver(robot, a);
    const JointVector near = MidRange(c);
    std::mt19937 rng(seed + 1000003u * Index(a));
    int solved = 0, exists = 0;
    double max_p = 0, max_r = 0, ik_s = 0, exists_s = 0;
    for (int k = 0; k < samples; ++k) {
      const JointVector q = c.RandomWithinLimits(&rng);
      const Eigen::Isometry3d X = robot.TcpPose(a, q);
      const auto t0 = std::chrono::steady_clock::now();
      const bool has = ik->HasSolution(X);
      const auto t1 = std::chrono::steady_clock::now();
      const std::optional<JointVector> sol = ik->SolveClosest(X, near);
      const auto t2 = std::chrono::steady_clock::now();
      exists_s += std::chrono::duration<double>(t1 - t0).count();
      ik_s += std::chrono::duration<double>(t2 - t1).count();
      exists += has;
      if (!sol || !c.WithinLimits(*sol)) continue;
      ++solved;
      const Eigen::Isometry3d Y = robot.TcpPose(a, *sol);
      max_p = std::max(max_p, (Y.translation() - X.translation()).norm());
      max_r = std::max(max_r, Eigen::AngleAxisd(Y.linear().transpose() * X.linear()).angle());
    }
    const double rate = static_cast<double>(solved) / samples;
    const bool ok = solved == samples && exists == samples && max_p < 1e-6 && max_r < 1e-6;
    all_ok = all_ok && ok;
    j["arms"].push_back({{"arm", ToString(a)},
                         {"solver", ik->Name()},
                         {"samples", samples},
                         {"success_rate", rate},
                         {"exists_rate", static_cast<double>(exists) / samples},
                         {"max_position_error_m", max_p},
                         {"max_orientation_error_rad", max_r},
                         {"mean_ik_us", 1e6 * ik_s / samples},
                         {"mean_exists_us", 1e6 * exists_s / samples}});
    text += fmt::format(
        "arm {:<5} ({} IK): {} samples, success rate {:.4f}, exists rate {:.4f}, max position "
        "error {:.3g} m, max orientation error {:.3g} rad, mean IK {:.2f} us (closest to "
        "mid-range), mean existence test {:.2f} us\n",
        ToString(a), IkLabel(*ik), samples, rate, static_cast<double>(exists) / samples, max_p,
        max_r, 1e6 * ik_s / samples, 1e6 * exists_s / samples);
  }
  j["ok"] = all_ok;
  std::cout << (as_json ? j.dump(2) + "\n" : text);
  return all_ok ? kExitOk : kExitNegative;
}

}  // namespace

void AddRobotCommand(CLI::App& app) {
  CLI::App* robot = app.add_subcommand("robot", "Inspect the robot: arms, FK, IK, IK self-check");
  robot->require_subcommand(1);

  {
    CLI::App* sub = robot->add_subcommand("info", "Arms, joints, limits, IK solver and reach");
    auto files = std::make_shared<RobotFiles>();
    auto as_json = std::make_shared<bool>(false);
    AddRobotOptions(sub, files.get());
    AddJsonOption(sub, as_json.get());
    SetAction(sub, [=] { return RunInfo(*files, *as_json); });
  }
  {
    CLI::App* sub = robot->add_subcommand("fk", "TCP and flange poses of one arm configuration");
    auto files = std::make_shared<RobotFiles>();
    auto arm = std::make_shared<std::string>();
    auto q = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    AddRobotOptions(sub, files.get());
    sub->add_option("--arm", *arm, "left or right")->required();
    sub->add_option("--q", *q, "the arm's 7 (or 6) angles q1,...,q7 in radians, URDF joint order")
        ->required();
    AddJsonOption(sub, as_json.get());
    SetAction(sub, [=] { return RunFk(*files, *arm, *q, *as_json); });
  }
  {
    CLI::App* sub = robot->add_subcommand(
        "ik",
        "Does a TCP pose have an IK solution? The closest one, or all on an arm-angle grid.\n"
        "Exit 0 when a solution exists, 1 when none does");
    auto files = std::make_shared<RobotFiles>();
    auto arm = std::make_shared<std::string>();
    auto pose = std::make_shared<std::string>();
    auto near = std::make_shared<std::string>();
    auto all = std::make_shared<bool>(false);
    auto samples = std::make_shared<int>(36);
    auto as_json = std::make_shared<bool>(false);
    AddRobotOptions(sub, files.get());
    sub->add_option("--arm", *arm, "left or right")->required();
    sub->add_option("--pose", *pose,
                    "x,y,z,qw,qx,qy,qz: TCP pose in the world (metres, unit quaternion)")
        ->required();
    sub->add_option(
        "--near", *near,
        "q1,...,q7 (6 for a 6-DoF arm): return the solution closest to this (default: mid-range)");
    sub->add_flag("--all", *all, "all analytic solutions on an arm-angle grid");
    sub->add_option("--samples", *samples, "arm angles in the --all grid (default 36)");
    AddJsonOption(sub, as_json.get());
    SetAction(sub, [=] { return RunIk(*files, *arm, *pose, *near, *all, *samples, *as_json); });
  }
  {
    CLI::App* sub = robot->add_subcommand(
        "check", "Random configurations -> FK -> IK -> FK on both arms. Exit 1 on any failure");
    auto files = std::make_shared<RobotFiles>();
    auto samples = std::make_shared<int>(1000);
    auto seed = std::make_shared<unsigned>(1);
    auto as_json = std::make_shared<bool>(false);
    AddRobotOptions(sub, files.get());
    sub->add_option("--samples", *samples, "configurations per arm (default 1000)");
    sub->add_option("--seed", *seed, "random seed (default 1)")->check(kNonNegativeInteger);
    AddJsonOption(sub, as_json.get());
    SetAction(sub, [=] { return RunCheck(*files, *samples, *seed, *as_json); });
  }
}

}  // namespace ctamp::cli
