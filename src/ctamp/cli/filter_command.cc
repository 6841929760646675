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
#include <optional>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/constraints/dual_graph.h"
#include "ctamp/filter/export_lp.h"
#include "ctamp/filter/filter.h"
#include "ctamp/io/results.h"
#include "ctamp/kinmap/robot_maps.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/filter_report.h"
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
  ProblemSpec problem;
  std::string maps;
  std::string export_lp;
  std::string graph;
  bool json = false;
};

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

// What --export-lp wrote: the LP of the first kept domain of a consistent sequence, or for an
// inconsistent one the LP that proves the first initial domain empty.
struct LpExport {
  std::string note;  // one line for the text output
  nlohmann::ordered_json json;
};

LpExport ExportLpFile(const std::string& file, const FilterReport& report,
                      const KinematicBounds& maps, const FilterOptions& filter_options) {
  std::ofstream out = OpenOutput(file, "--export-lp");
  const ConstraintNetwork& network = report.network;
  LpExport e;
  e.json = {{"file", file}};
  if (report.summary.consistent()) {
    ExportLp(
        network, report.domains.front(), maps, out,
        {fmt::format("domain 1 of the {} kept after filtering (feasible)", report.domains.size())});
    e.note = "the LP of the first kept domain";
    e.json["domain"] = 1;
    e.json["infeasible"] = false;
    return e;
  }
  const InfeasibleLp lp = FindInfeasibleLp(network, report.initial.front(), maps, filter_options);
  std::vector<std::string> notes = {
      fmt::format("domain 1 of {} (every one is proved empty); ", report.initial.size())};
  if (!lp.found) {
    notes.front() += "no single LP proves it (the initial domain's LP is written)";
    ExportLp(network, report.initial.front(), maps, out, notes);
    e.note = "no single LP proves domain 1 empty; its initial LP is written";
    e.json["domain"] = 1;
    e.json["infeasible"] = false;
    return e;
  }
  notes.front() +=
      fmt::format("INFEASIBLE: the box after {} filter pass{} (LPs only, C_K re-linearised on it)",
                  lp.passes, lp.passes == 1 ? "" : "es");
  std::vector<std::string> labels;
  nlohmann::ordered_json constraints = nlohmann::ordered_json::array();
  for (const LpConstraint& c : lp.constraints) {
    notes.push_back(fmt::format("  infeasible with the bounds: {} (rows {})", c.label, c.rows));
    labels.push_back(c.label);
    constraints.push_back({{"label", c.label}, {"rows", c.rows}});
  }
  if (lp.constraints.empty()) notes.push_back("  the bounds alone contradict");
  ExportLp(network, lp.domain, maps, out, notes);
  e.note = fmt::format("the infeasible LP of domain 1 of {} after {} pass{}: {}",
                       report.initial.size(), lp.passes, lp.passes == 1 ? "" : "es",
                       labels.empty() ? std::string("the bounds alone contradict")
                                      : fmt::format("{}", fmt::join(labels, "; ")));
  e.json["domain"] = 1;
  e.json["infeasible"] = true;
  e.json["passes"] = lp.passes;
  e.json["constraints"] = std::move(constraints);
  return e;
}

int RunFilter(const FilterArgs& args) {
  const Problem problem = LoadProblem(args.problem);
  const Scene& scene = problem.scene;
  const Sequence& sequence = *problem.sequence;
  const RobotModel robot = LoadRobot(args.robot);

  const auto t0 = Clock::now();
  const KinematicMaps maps = LoadOrBuildMaps(robot, KinmapOptions{}, args.maps);
  const double maps_ms = MsSince(t0);

  const FilterSequenceOptions options;
  const FilterReport report = FilterSequence(robot, scene, sequence, maps, options);
  const ConstraintNetwork& network = report.network;
  const FilterSummary& summary = report.summary;

  std::optional<LpExport> lp;
  if (!args.export_lp.empty()) lp = ExportLpFile(args.export_lp, report, maps, options.filter);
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

  if (args.json) {
    nlohmann::ordered_json j = FilterReportToJson(report, scene, sequence);
    if (lp) j["export_lp"] = lp->json;
    if (!args.graph.empty()) {
      j["graph"] = args.graph;
      j["graph_svg"] = svg_written ? nlohmann::ordered_json(svg.string()) : nullptr;
    }
    PrintJson(j);
    return summary.consistent() ? kExitOk : kExitNegative;
  }
  const int n = static_cast<int>(sequence.actions.size());
  fmt::print("scene     {} ({})\n", scene.name, scene.file.string());
  fmt::print("sequence  {}: {} action{}, {} final orientation{}\n", sequence.file.string(), n,
             n == 1 ? "" : "s", sequence.finals.size(), sequence.finals.size() == 1 ? "" : "s");
  fmt::print(
      "network   {} variables, {} constraints ({} instances; {} rows, {} kinematic), "
      "{} periodic\n",
      network.variables.size(), report.num_constraints, ConstraintInstances(network).size(),
      network.rows.size(), network.kinematic.size(), network.periodic.size());
  fmt::print("filter    {}\n", summary.BriefReport());
  fmt::print("result    {}\n", summary.consistent() ? "CONSISTENT" : "INCONSISTENT");
  if (report.culprit.action > 0) {
    const Action& a = sequence.actions[report.culprit.action - 1];
    fmt::print("culprit   action {} (line {}): {}\n", report.culprit.action, a.line, a.text);
  } else if (report.culprit.finals) {
    fmt::print("culprit   the final orientation on line {}\n", report.culprit.final_line);
  }
  fmt::print("time      {:.2f} ms (build {:.2f}, filter {:.2f}, culprit {:.2f}; maps {:.0f} ms)\n",
             1e3 * report.time_s, 1e3 * report.network_time_s, 1e3 * report.filter_time_s,
             1e3 * report.culprit_time_s, maps_ms);
  if (!report.domains.empty()) {
    fmt::print("intervals (union over {} kept domains)\n", report.domains.size());
    size_t width = 0;
    for (const Variable& v : network.variables) width = std::max(width, v.name.size());
    for (size_t i = 0; i < network.variables.size(); ++i) {
      double lo = report.domains.front().lo[i], hi = report.domains.front().hi[i];
      for (const Domain& d : report.domains) {
        lo = std::min(lo, d.lo[i]);
        hi = std::max(hi, d.hi[i]);
      }
      fmt::print("  {:<{}}  [{:9.4f}, {:9.4f}]\n", network.variables[i].name, width, lo, hi);
    }
  }
  if (lp) fmt::print("wrote     {}: {}\n", args.export_lp, lp->note);
  if (!args.graph.empty()) {
    fmt::print("wrote     {}{}\n", args.graph, svg_written ? " and " + svg.string() : "");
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
  AddProblemOptions(sub, &args->problem, /*with_sequence=*/true, /*required=*/true);
  AddMapsOption(sub, &args->maps);
  AddJsonOption(sub, &args->json);
  sub->add_option(
      "--export-lp", args->export_lp,
      "write an LP in CPLEX LP format to this file: of the first kept domain, or for an "
      "inconsistent sequence the infeasible LP that proves it");
  sub->add_option("--graph", args->graph,
                  "write the dual constraint graph (Graphviz DOT) to this file, and an SVG "
                  "beside it when `dot` is on PATH");
  SetAction(sub, [args] { return RunFilter(*args); });
}

}  // namespace ctamp::cli
