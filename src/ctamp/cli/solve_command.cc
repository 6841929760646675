// `ctamp solve`: instantiate a sequence with DFS or SAF (docs/cli/solve.md).

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/inputs.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/io/solution.h"
#include "ctamp/reasoner/reasoner.h"

namespace ctamp::cli {
namespace {

struct SolveArgs {
  RobotFiles robot;
  std::string scene;
  std::string sequence;
  std::vector<std::string> objects;
  std::string maps;
  std::string algorithm = "saf";
  std::string planner = "rrtconnect";
  std::string out;
  std::string trace;
  bool json = false;
  bool no_smooth = false;
  SearchOptions search;
};

nlohmann::json ReportJson(const SolveReport& report) {
  const SearchSummary& s = report.result.summary;
  nlohmann::json out = SummaryCountsToJson(s);
  out["time_s"] = s.time_s;
  out["overhead_s"] = s.overhead_s;
  out["filter_time_s"] = s.filter_time_s;
  out["ik_time_s"] = s.ik_time_s;
  out["collision_time_s"] = s.collision_time_s;
  out["path_time_s"] = s.path_time_s;
  out["smoothing_time_s"] = s.smoothing_time_s;
  out["network_time_s"] = report.network_time_s;
  out["num_variables"] = report.num_variables;
  out["num_constraints"] = report.num_constraints;
  return out;
}

int RunSolve(SolveArgs& args) {
  const std::optional<Algorithm> algorithm = ParseAlgorithm(args.algorithm);
  if (!algorithm) {
    throw InputError("--algorithm", 0, "", "expected saf or dfs, got '" + args.algorithm + "'");
  }
  args.search.algorithm = *algorithm;
  args.search.smooth = !args.no_smooth;
  args.search.Validate();
  // Ctrl-C from here on stops the map build or the search; the summary is still printed.
  InstallInterruptHandler();
  args.search.interrupt = &InterruptFlag();

  const Scene scene = LoadSceneArg(args.scene, args.objects);
  const Sequence sequence =
      LoadSequence(ResolveDataFile(args.sequence, "sequences", ".txt"), scene);
  const RobotFiles files = args.robot.urdf.empty() && args.robot.profile.empty()
                               ? RobotFiles{}
                               : ResolveRobotFiles(args.robot);
  KinmapOptions kinmap;
  kinmap.interrupt = &InterruptFlag();
  const std::unique_ptr<RobotSetup> setup =
      LoadRobotSetup(files.urdf, files.profile, args.maps, kinmap);

  std::ofstream trace_file;
  TraceSink trace;
  if (!args.trace.empty()) {
    trace_file.open(args.trace);
    if (!trace_file) throw InputError(args.trace, 0, "--trace", "cannot open for writing");
    trace = [&trace_file](const TraceEvent& e) {
      const nlohmann::json line = {{"action", e.action + 1}, {"instance", e.instance},
                                   {"sampled", e.sampled},   {"stage", e.stage},
                                   {"reason", e.reason},     {"path_time_s", e.path_time_s}};
      trace_file << line.dump() << '\n';
    };
  }

  SolveOptions options;
  options.search = args.search;
  if (args.planner == "rrtconnect") {
    options.planner.algorithm = PlannerAlgorithm::kRrtConnect;
  } else if (args.planner == "rrt") {
    options.planner.algorithm = PlannerAlgorithm::kRrt;
  } else {
    throw InputError("--planner", 0, "", "expected rrtconnect or rrt, got '" + args.planner + "'");
  }
  const SolveReport report = SolveSequence(*setup, scene, sequence, options, trace);
  const SearchSummary& summary = report.result.summary;

  if (!args.out.empty()) {
    const SolutionContext context{
        .robot = &setup->robot, .scene = &scene, .sequence = &sequence, .options = &options.search};
    WriteJsonFile(args.out, SolutionToJson(context, report.result));
  }
  if (args.json) {
    std::cout << ReportJson(report).dump(2) << '\n';
  } else {
    std::cout << fmt::format("{} ({}, seed {})\n", ToString(args.search.algorithm),
                             sequence.file.filename().string(), args.search.seed)
              << summary.BriefReport() << '\n';
    if (summary.culprit_action > 0) {
      const Action& culprit = sequence.actions[summary.culprit_action - 1];
      std::cout << fmt::format("  culprit: action {} (line {}): {}\n", summary.culprit_action,
                               culprit.line, culprit.text);
    }
    if (summary.culprit_finals) {
      std::cout << fmt::format(
          "  culprit: the final goal on line {}; every prefix of the actions is consistent\n",
          summary.culprit_final_line);
    }
    if (!args.out.empty()) std::cout << "  solution written to " << args.out << '\n';
    if (!args.trace.empty()) std::cout << "  trace written to " << args.trace << '\n';
  }
  if (summary.outcome == SearchOutcome::kInterrupted) return kExitInterrupted;
  return summary.outcome == SearchOutcome::kSolved ? kExitOk : kExitNegative;
}

}  // namespace

void AddSolveCommand(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* sub = app.add_subcommand(
      "solve", "Instantiate a sequence: grasps, placements, configurations and paths");
  sub->add_option("--scene", args->scene, "scene YAML, or a shipped scene name")->required();
  sub->add_option("--sequence", args->sequence, "sequence file, or a shipped sequence name")
      ->required();
  sub->add_option("--algorithm", args->algorithm, "saf (SearchAndFilter) or dfs")
      ->capture_default_str();
  sub->add_option("--planner", args->planner, "rrtconnect (OMPL RRTConnect) or rrt (OMPL RRT)")
      ->capture_default_str();
  sub->add_option("--seed", args->search.seed, "seed of path planning and smoothing")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  sub->add_option("--max-configs", args->search.max_configs,
                  "cutoff on configurations explored (0: none)")
      ->capture_default_str();
  sub->add_option("--time-limit", args->search.time_limit_s, "seconds for the search (0: none)")
      ->capture_default_str();
  sub->add_option("--path-time-limit", args->search.path_time_limit_s,
                  "seconds for one path-planning call")
      ->capture_default_str();
  sub->add_option("--pick-samples", args->search.pick_samples, "grasp angles per pick")
      ->capture_default_str();
  sub->add_option("--place-samples", args->search.place_samples, "(x, y, θ) per place")
      ->capture_default_str();
  sub->add_option("--regrasp-samples", args->search.regrasp_samples,
                  "(x, y, z, θ) per place_regrasp")
      ->capture_default_str();
  sub->add_option("--instance-seed", args->search.instance_seed,
                  "seeds the order of every action's instances (0: the unshifted order; an "
                  "experiment's run uses its seed)")
      ->capture_default_str();
  sub->add_option("--ik-alternatives", args->search.ik_alternatives,
                  "further IK solutions (other arm angles) tried when the closest collides "
                  "(0: the paper's greedy choice)")
      ->capture_default_str();
  sub->add_flag("--no-lookahead{false}", args->search.lookahead,
                "saf: the paper's Algorithm 2 exactly, without pruning an instance whose next "
                "action has no instance inside the domains");
  sub->add_option("--object", args->objects,
                  "NAME=x,y,z,yaw: replace an object's initial pose (repeatable)");
  sub->add_option("--maps", args->maps,
                  "kinematic map file (default: the cache, built if missing)");
  sub->add_flag("--no-smooth", args->no_smooth, "keep the raw paths of the solution");
  sub->add_option("--out", args->out, "write the solution JSON (docs/formats/solution.md)");
  sub->add_option("--trace", args->trace, "write every sample of the search as a JSON line");
  sub->add_flag("--json", args->json, "print the summary as JSON");
  AddRobotOptions(sub, &args->robot);
  SetAction(sub, [args] { return RunSolve(*args); });
}

}  // namespace ctamp::cli
