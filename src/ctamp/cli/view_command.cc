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
#include "ctamp/cli/inputs.h"
#include "ctamp/common/error.h"
#include "ctamp/kinmap/robot_maps.h"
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

// A name the solution recorded ("stacking.yaml"), as ResolveDataFile takes it ("stacking").
std::string RecordedName(const nlohmann::json& solution, const std::string& key,
                         const std::string& file) {
  const auto it = solution.find(key);
  if (it == solution.end() || !it->is_string() || it->get<std::string>().empty()) {
    throw InputError(file, 0, key, "missing: pass --" + key);
  }
  const std::string name = it->get<std::string>();
  const fs::path path(name);
  return fs::exists(path) ? name : path.stem().string();
}

int RunView(ViewArgs& args) {
  args.options.title = args.title;
  args.options.Validate();
  const nlohmann::json solution = ReadSolution(args.solution);
  if (!solution.is_object() || solution.value("format", "") != "ctamp-solution") {
    throw InputError(args.solution, 0, "format",
                     "not a ctamp solution (expected \"format\": \"ctamp-solution\")");
  }

  const RobotModel robot =
      args.robot.urdf.empty() && args.robot.profile.empty() ? RobotModel::LoadDefault() : [&] {
        const RobotFiles files = ResolveRobotFiles(args.robot);
        return RobotModel::Load(files.urdf, files.profile);
      }();
  const std::string scene_arg =
      args.scene.empty() ? RecordedName(solution, "scene", args.solution) : args.scene;
  const Scene scene = LoadSceneArg(scene_arg, args.objects);

  // The sequence: given, or the one the solution names when it can be found.
  std::optional<Sequence> sequence;
  if (!args.sequence.empty()) {
    sequence = LoadSequence(ResolveDataFile(args.sequence, "sequences", ".txt"), scene);
  } else {
    const fs::path file =
        ResolveDataFile(RecordedName(solution, "sequence", args.solution), "sequences", ".txt");
    if (fs::exists(file)) {
      sequence = LoadSequence(file, scene);
    } else {
      std::cerr << fmt::format(
          "ctamp view: sequence '{}' not found, showing the steps only "
          "(pass --sequence)\n",
          file.string());
    }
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
    std::cout << fmt::format("  filter: {} TCP boxes ({})\n", inputs.tcp_boxes.size(),
                             filter_summary.message);
  }

  const ViewerSummary summary = WriteViewer(args.out, inputs, args.options);
  std::cout << fmt::format("viewer written to {}: {}\n", args.out, summary.BriefReport());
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
                  "NAME=x,y,z,yaw: replace an object's initial pose, as given to solve");
  sub->add_flag("--filter", args->filter,
                "run the initial filtering and draw each action's TCP interval box");
  sub->add_option("--maps", args->maps,
                  "kinematic map file for --filter (default: the cache, built if missing)");
  sub->add_option("--title", args->title, "page title (default: '<sequence> in <scene>')");
  sub->add_option("--max-step", args->options.replay.max_joint_step,
                  "largest joint-space step between animation frames, radians")
      ->capture_default_str();
  sub->add_option("--speed", args->options.replay.joint_speed,
                  "animation speed, joint-space radians per second")
      ->capture_default_str();
  sub->add_option("--pause", args->options.replay.pause_s, "seconds of rest after each action")
      ->capture_default_str();
  AddRobotOptions(sub, &args->robot);
  SetAction(sub, [args] { return RunView(*args); });
}

}  // namespace ctamp::cli
