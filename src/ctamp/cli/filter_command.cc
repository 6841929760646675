// `ctamp filter`: builds the constraint network of a sequence (§V) and filters its domain list
// (Alg. 3): is the sequence geometrically consistent, and if not, which action makes it
// inconsistent. docs/cli/filter.md.

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/inputs.h"
#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/constraints/dual_graph.h"
#include "ctamp/filter/export_lp.h"
#include "ctamp/filter/filter.h"
#include "ctamp/kinmap/robot_maps.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

extern char** environ;

namespace ctamp::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct FilterArgs {
  RobotFiles robot;
  std::string scene;
  std::string sequence;
  std::vector<std::string> objects;
  std::string maps;
  std::string export_lp;
  std::string graph;
  bool json = false;
};

/// The union over domains of each variable's interval.
Domain UnionOf(const DomainList& domains, size_t n) {
  Domain u;
  u.lo.assign(n, std::numeric_limits<double>::infinity());
  u.hi.assign(n, -std::numeric_limits<double>::infinity());
  for (const Domain& d : domains) {
    for (size_t i = 0; i < n; ++i) {
      u.lo[i] = std::min(u.lo[i], d.lo[i]);
      u.hi[i] = std::max(u.hi[i], d.hi[i]);
    }
  }
  return u;
}

/// The first executable called `name` on $PATH, empty when there is none.
fs::path FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string_view rest(path);
  while (!rest.empty()) {
    const auto colon = rest.find(':');
    const fs::path candidate = fs::path(std::string(rest.substr(0, colon))) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string_view::npos) break;
    rest = rest.substr(colon + 1);
  }
  return {};
}

/// Runs `dot -Tsvg in -o out`; true on success. Not through a shell, so file names need no
/// quoting.
bool RenderSvg(const fs::path& dot, const fs::path& in, const fs::path& out) {
  std::vector<std::string> args = {dot.string(), "-Tsvg", in.string(), "-o", out.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, dot.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::ofstream OpenOutput(const std::string& file, const std::string& option) {
  std::ofstream out(file);
  if (!out) throw InputError(option, 0, option.substr(2), "cannot write '" + file + "'");
  return out;
}

int RunFilter(const FilterArgs& args) {
  const fs::path scene_file = ResolveDataFile(args.scene, "scenes", ".yaml");
  const fs::path sequence_file = ResolveDataFile(args.sequence, "sequences", ".txt");
  const Scene scene = LoadSceneArg(scene_file.string(), args.objects);
  const Sequence sequence = LoadSequence(sequence_file, scene);
  const RobotFiles robot_files = ResolveRobotFiles(args.robot);
  const RobotModel robot = RobotModel::Load(robot_files.urdf, robot_files.profile);
  RequireCollisionFreeInitialState(robot, scene);

  auto t0 = Clock::now();
  const KinematicMaps maps = LoadOrBuildMaps(robot, KinmapOptions{}, args.maps);
  const double maps_ms = MsSince(t0);

  const auto start = Clock::now();
  const NetworkOptions network_options;
  const ConstraintNetwork network = BuildNetwork(scene, sequence, network_options);
  const double build_ms = MsSince(start);

  t0 = Clock::now();
  const FilterOptions filter_options;
  DomainList domains = InitialDomains(network);
  const FilterSummary summary = FilterDomainList(network, maps, filter_options, &domains);
  const double filter_ms = MsSince(t0);

  // The culprit (Alg. 3 on growing prefixes). When every prefix of actions is consistent but
  // the whole is not, the final-orientation goals are to blame.
  t0 = Clock::now();
  const int n = static_cast<int>(sequence.actions.size());
  int culprit = 0;
  bool culprit_finals = false;
  int culprit_final_line = 0;
  if (!summary.consistent()) {
    const Culprit c = FindCulprit(scene, sequence, maps, network_options, filter_options);
    culprit = c.action;
    culprit_finals = c.finals;
    culprit_final_line = c.final_line;
  }
  const double culprit_ms = MsSince(t0);
  const double time_ms = MsSince(start);

  if (!args.export_lp.empty()) {
    std::ofstream out = OpenOutput(args.export_lp, "--export-lp");
    ExportLp(network, domains.empty() ? InitialDomains(network).front() : domains.front(), maps,
             out);
  }
  bool svg_written = false;
  fs::path svg;
  if (!args.graph.empty()) {
    {
      std::ofstream out = OpenOutput(args.graph, "--graph");
      WriteDualGraphDot(network, out);
    }
    const fs::path dot = FindOnPath("dot");
    if (!dot.empty()) {
      svg = fs::path(args.graph).replace_extension(".svg");
      svg_written = RenderSvg(dot, args.graph, svg);
    }
  }

  const Domain intervals = UnionOf(domains, network.variables.size());
  const int num_constraints = CountPaperRows(network);
  if (args.json) {
    nlohmann::ordered_json j;
    j["scene"] = scene_file.string();
    j["sequence"] = sequence_file.string();
    j["consistent"] = summary.consistent();
    j["num_actions"] = n;
    j["num_variables"] = network.variables.size();
    j["num_constraints"] = num_constraints;
    j["num_constraint_instances"] = ConstraintInstances(network).size();
    j["num_rows"] = network.rows.size();
    j["num_kinematic"] = network.kinematic.size();
    j["num_periodic"] = network.periodic.size();
    j["domains_created"] = summary.domains_created;
    j["domains_kept"] = summary.domains_kept;
    j["lp_solves"] = summary.lp_solves;
    j["culprit_action"] = culprit > 0 ? nlohmann::ordered_json(culprit) : nullptr;
    if (culprit > 0) {
      j["culprit_line"] = sequence.actions[culprit - 1].line;
      j["culprit_text"] = sequence.actions[culprit - 1].text;
    }
    if (culprit_finals) j["culprit_final_lines"] = {culprit_final_line};
    j["message"] = summary.message;
    j["time_ms"] = time_ms;
    j["build_ms"] = build_ms;
    j["filter_ms"] = filter_ms;
    j["culprit_ms"] = culprit_ms;
    j["maps_ms"] = maps_ms;
    nlohmann::ordered_json iv = nlohmann::ordered_json::object();
    if (!domains.empty()) {
      for (size_t i = 0; i < network.variables.size(); ++i) {
        iv[network.variables[i].name] = {intervals.lo[i], intervals.hi[i]};
      }
    }
    j["intervals"] = iv;
    if (!args.export_lp.empty()) j["export_lp"] = args.export_lp;
    if (!args.graph.empty()) {
      j["graph"] = args.graph;
      j["graph_svg"] = svg_written ? nlohmann::ordered_json(svg.string()) : nullptr;
    }
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("scene     {} ({})\n", scene.name, scene_file.string());
    fmt::print("sequence  {}: {} actions, {} final orientations\n", sequence_file.string(), n,
               sequence.finals.size());
    fmt::print(
        "network   {} variables, {} constraints ({} instances; {} rows, {} kinematic), "
        "{} periodic\n",
        network.variables.size(), num_constraints, ConstraintInstances(network).size(),
        network.rows.size(), network.kinematic.size(), network.periodic.size());
    fmt::print("filter    {}\n", summary.BriefReport());
    fmt::print("result    {}\n", summary.consistent() ? "CONSISTENT" : "INCONSISTENT");
    if (culprit > 0) {
      const Action& a = sequence.actions[culprit - 1];
      fmt::print("culprit   action {} (line {}): {}\n", culprit, a.line, a.text);
    } else if (culprit_finals) {
      fmt::print("culprit   the final orientation on line {}\n", culprit_final_line);
    }
    fmt::print(
        "time      {:.2f} ms (build {:.2f}, filter {:.2f}, culprit {:.2f}; maps {:.0f} ms)\n",
        time_ms, build_ms, filter_ms, culprit_ms, maps_ms);
    if (!domains.empty()) {
      fmt::print("intervals (union over {} kept domains)\n", domains.size());
      size_t width = 0;
      for (const Variable& v : network.variables) width = std::max(width, v.name.size());
      for (size_t i = 0; i < network.variables.size(); ++i) {
        fmt::print("  {:<{}}  [{:9.4f}, {:9.4f}]\n", network.variables[i].name, width,
                   intervals.lo[i], intervals.hi[i]);
      }
    }
    if (!args.export_lp.empty()) fmt::print("wrote     {}\n", args.export_lp);
    if (!args.graph.empty()) {
      fmt::print("wrote     {}{}\n", args.graph, svg_written ? " and " + svg.string() : "");
    }
  }
  return summary.consistent() ? kExitOk : kExitNegative;
}

}  // namespace

void AddFilterCommand(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "filter",
      "check a sequence's geometric consistency: build its constraint network (§V) and filter "
      "the domains (Alg. 3); exit 0 consistent, 1 inconsistent, 2 bad input");
  auto args = std::make_shared<FilterArgs>();
  AddRobotOptions(sub, &args->robot);
  sub->add_option("--scene", args->scene, "scene YAML, or the name of a shipped scene")->required();
  sub->add_option("--sequence", args->sequence,
                  "action sequence file, or the name of a shipped sequence")
      ->required();
  sub->add_option("--object", args->objects,
                  "NAME=x,y,z,yaw: replace an object's initial pose (repeatable)");
  sub->add_option("--maps", args->maps,
                  "kinematic map file (default: the cache, built when missing)");
  sub->add_flag("--json", args->json, "machine-readable output");
  sub->add_option("--export-lp", args->export_lp,
                  "write the LP of the first kept domain (CPLEX LP format) to this file");
  sub->add_option("--graph", args->graph,
                  "write the dual constraint graph (Graphviz DOT) to this file, and an SVG "
                  "beside it when `dot` is on PATH");
  SetAction(sub, [args] { return RunFilter(*args); });
}

}  // namespace ctamp::cli
