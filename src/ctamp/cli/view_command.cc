// `ctamp view`: writes the self-contained HTML viewer of a solution (docs/cli/view.md).

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/error.h"
#include "ctamp/kinmap/robot_maps.h"
#include "ctamp/problem/problem.h"
#include "ctamp/viz/viewer.h"

namespace ctamp::cli {
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  std::string solution;
  RobotFiles robot;
  std::string scene;
  std::string sequence;
  std::vector<std::string> objects;
  std::string out;
  bool filter = false;
  std::string maps;
  std::string title;
  bool json = false;
  ViewerOptions options;
};

nlohmann::json ReadSolution(const std::string& file) {
  RequireInputFile(file, "solution");
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open the solution");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, 0, "", std::string("not valid JSON: ") + e.what());
  }
}

// The scene or sequence file the solution recorded under `key`: an absolute path, or in older
// solutions a bare file name such as "stacking.yaml", taken as the shipped "stacking".
// nullopt when the solution records none or it is not found.
std::optional<fs::path> FindRecordedFile(const nlohmann::json& solution, const std::string& key,
                                         DataKind kind) {
  const auto it = solution.find(key);
  if (it == solution.end() || !it->is_string() || it->get<std::string>().empty()) return {};
  const fs::path recorded(it->get<std::string>());
  std::error_code ec;
  if (fs::is_regular_file(recorded, ec)) return recorded;
  const fs::path shipped = ResolveDataFile(recorded.stem().string(), kind);
  if (fs::is_regular_file(shipped, ec)) return shipped;
  return {};
}

// What the solution says about `key`, for a message.
std::string Recorded(const nlohmann::json& solution, const std::string& key) {
  const auto it = solution.find(key);
  return it != solution.end() && it->is_string() ? "'" + it->get<std::string>() + "'"
                                                 : "(none recorded)";
}

// Refuses a robot other than the one the solution was made for (its identity hashes the URDF
// and the profile, as in map files).
void CheckRobot(const nlohmann::json& solution, const RobotModel& robot, const std::string& file) {
  const auto it = solution.find("robot");
  if (it == solution.end() || !it->is_object()) return;  // written before robots were recorded
  const std::string identity = it->value("identity", "");
  if (identity.empty() || identity == robot.identity()) return;
  throw InputError(file, 0, "robot.identity",
                   fmt::format("the solution was made for robot {} (identity {}), not for {} "
                               "(identity {}): pass that robot's --robot and --profile",
                               it->value("name", "?"), identity, robot.name(), robot.identity()));
}

// The --object overrides: given, or those the solution was made with.
std::vector<std::string> Overrides(const ViewArgs& args, const nlohmann::json& solution) {
  if (!args.objects.empty()) return args.objects;
  std::vector<std::string> out;
  if (const auto it = solution.find("object_overrides"); it != solution.end() && it->is_array()) {
    for (const auto& o : *it) {
      if (!o.is_string()) throw InputError(args.solution, 0, "object_overrides", "not a string");
      out.push_back(o.get<std::string>());
    }
  }
  return out;
}

int RunView(ViewArgs& args) {
  args.options.title = args.title;
  args.options.Validate();
  const nlohmann::json solution = ReadSolution(args.solution);
  if (!solution.is_object() || solution.value("format", "") != "ctamp-solution") {
    throw InputError(args.solution, 0, "format",
                     "not a ctamp solution (expected \"format\": \"ctamp-solution\")");
  }

  const RobotModel robot = LoadRobot(args.robot);
  CheckRobot(solution, robot, args.solution);
  fs::path scene_file;
  if (!args.scene.empty()) {
    scene_file = ResolveDataFile(args.scene, DataKind::kScene);
  } else if (const auto found = FindRecordedFile(solution, "scene", DataKind::kScene)) {
    scene_file = *found;
  } else {
    throw InputError(args.solution, 0, "scene",
                     "the scene file it was made with, " + Recorded(solution, "scene") +
                         ", is not found: pass --scene FILE");
  }
  const Scene scene = LoadSceneWithOverrides(scene_file.string(), Overrides(args, solution));

  // The sequence: given, or the one the solution names when it can be found.
  std::optional<Sequence> sequence;
  if (!args.sequence.empty()) {
    sequence = LoadSequence(ResolveDataFile(args.sequence, DataKind::kSequence), scene);
  } else if (const auto found = FindRecordedFile(solution, "sequence", DataKind::kSequence)) {
    sequence = LoadSequence(*found, scene);
  } else {
    std::cerr << fmt::format(
        "ctamp view: the sequence {} is not found, showing the steps only (pass --sequence)\n",
        Recorded(solution, "sequence"));
  }

  ViewerInputs inputs;
  inputs.robot = &robot;
  inputs.scene = &scene;
  inputs.solution = &solution;
  inputs.solution_file = args.solution;
  inputs.sequence = sequence ? &*sequence : nullptr;
  if (args.filter) {
    if (!sequence) throw InputError("--filter", 0, "filter", "needs the sequence: pass --sequence");
    const KinematicMaps maps = LoadOrBuildMaps(robot, {}, args.maps);
    int culprit = 0;
    if (const auto s = solution.find("summary"); s != solution.end() && s->is_object()) {
      culprit = s->value("culprit_action", 0);
    }
    FilterSummary filter_summary;
    inputs.tcp_boxes = FilteredTcpBoxes(scene, *sequence, maps, culprit, {}, {}, &filter_summary);
    inputs.tcp_boxes_note =
        fmt::format("TCP (x, y, z) intervals after the initial filtering of {} ({})",
                    culprit > 1 ? fmt::format("actions 1 to {}, the consistent prefix", culprit - 1)
                                : std::string("the whole sequence"),
                    filter_summary.message);
    if (!args.json) {
      std::cout << fmt::format("  filter: {} TCP boxes ({})\n", inputs.tcp_boxes.size(),
                               filter_summary.message);
    }
  }

  const ViewerSummary summary = WriteViewer(args.out, inputs, args.options);
  if (args.json) {
    PrintJson(nlohmann::ordered_json{{"format", "ctamp-view-result"},
                                     {"version", 1},
                                     {"out", args.out},
                                     {"solution", args.solution},
                                     {"scene", scene.file.string()},
                                     {"outcome", summary.outcome},
                                     {"frames", summary.frames},
                                     {"shapes", summary.shapes},
                                     {"moving_shapes", summary.moving_shapes},
                                     {"robot_shapes", summary.robot_shapes},
                                     {"tcp_boxes", inputs.tcp_boxes.size()},
                                     {"duration_s", summary.duration_s},
                                     {"html_bytes", summary.html_bytes}});
  } else {
    std::cout << fmt::format("viewer written to {}: {}\n", args.out, summary.BriefReport());
  }
  return kExitOk;
}

}  // namespace

void AddViewCommand(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* sub = app.add_subcommand(
      "view", "Write a self-contained HTML page showing a solution in 3-D (three.js)");
  sub->add_option("solution", args->solution, "solution JSON written by `ctamp solve --out`")
      ->required();
  sub->add_option("--out", args->out, "the HTML file to write")->required();
  sub->add_option("--scene", args->scene,
                  "scene YAML or shipped name (default: the scene named in the solution)");
  sub->add_option("--sequence", args->sequence,
                  "sequence file or shipped name (default: the one named in the solution)");
  sub->add_option("--object", args->objects,
                  "NAME=x,y,z,yaw: replace an object's initial pose (default: the overrides the "
                  "solution was made with)");
  sub->add_flag("--filter", args->filter,
                "run the initial filtering and draw each action's TCP interval box");
  AddMapsOption(sub, &args->maps);
  sub->add_option("--title", args->title, "page title (default: '<sequence> in <scene>')");
  sub->add_option("--max-step", args->options.replay.max_joint_step,
                  "largest joint-space step between animation frames, radians")
      ->capture_default_str();
  sub->add_option("--speed", args->options.replay.joint_speed,
                  "animation speed, joint-space radians per second")
      ->capture_default_str();
  sub->add_option("--pause", args->options.replay.pause_s, "seconds of rest after each action")
      ->capture_default_str();
  AddJsonOption(sub, &args->json);
  AddRobotOptions(sub, &args->robot);
  SetAction(sub, [args] { return RunView(*args); });
}

}  // namespace ctamp::cli
