// `ctamp solve`: instantiate a sequence with DFS or SAF (docs/cli/solve.md).

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/io/results.h"
#include "ctamp/io/solution.h"
#include "ctamp/pddl/pddl.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/task/domain.h"

namespace ctamp::cli {
namespace {

struct SolveArgs {
  RobotFiles robot;
  ProblemSpec problem;
  std::string plan;  ///< a plan file instead of problem.sequence
  std::string maps;
  std::string algorithm = "saf";
  std::string planner = "rrtconnect";
  std::string out;
  std::string trace;
  bool json = false;
  bool no_smooth = false;
  std::int64_t path_checks = 0;
  SearchOptions search;
};

int RunSolve(SolveArgs& args) {
  const std::optional<Algorithm> algorithm = ParseAlgorithm(args.algorithm);
  if (!algorithm) {
    throw InputError("--algorithm", 0, "",
                     "expected dfs, saf-paper or saf, got '" + args.algorithm + "'");
  }
  args.search.algorithm = *algorithm;
  args.search.smooth = !args.no_smooth;
  args.search.Validate();
  // Ctrl-C from here on stops the map build or the search; the summary is still printed.
  InstallInterruptHandler();
  args.search.interrupt = &InterruptFlag();

  if (args.path_checks < 0) {
    throw InputError("--path-checks", 0, "path_checks",
                     fmt::format("must be >= 0, got {}", args.path_checks));
  }
  if (args.problem.sequence.empty() == args.plan.empty()) {
    throw InputError("--sequence", 0, "", "give exactly one of --sequence and --plan");
  }
  const Problem problem = LoadProblem(args.problem);
  const Scene& scene = problem.scene;
  const Sequence sequence =
      args.plan.empty() ? *problem.sequence
                        : task::SequenceFromPlan(pddl::LoadPlan(args.plan), scene, args.plan);
  const RobotFiles files = ResolveRobotFiles(args.robot);
  KinmapOptions kinmap;
  kinmap.interrupt = &InterruptFlag();
  const std::unique_ptr<RobotSetup> setup = LoadRobotSetup(files, args.maps, kinmap);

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
  options.planner.max_validity_checks = args.path_checks;
  const SolveReport report = SolveSequence(*setup, scene, sequence, options, trace);
  const SearchSummary& summary = report.result.summary;

  if (!args.out.empty()) {
    const SolutionContext context{.robot = &setup->robot,
                                  .scene = &scene,
                                  .sequence = &sequence,
                                  .options = &options.search,
                                  .overrides = &args.problem.objects};
    WriteJsonFile(args.out, SolutionToJson(context, report.result));
  }
  if (args.json) {
    PrintJson(SolveReportToJson(report, scene, sequence, options.search));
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
  AddProblemOptions(sub, &args->problem, /*with_sequence=*/true, /*required=*/false);
  sub->get_option("--scene")->required();
  sub->add_option("--plan", args->plan,
                  "instead of --sequence: a plan file in planner output form, "
                  "`(pick left_hand top oz1 cup1)` per line (docs/planning.md)");
  sub->add_option(
         "--algorithm", args->algorithm,
         "saf (SearchAndFilter with our improvements), saf-paper (Algorithm 2 exactly) or dfs")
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
  sub->add_option("--path-checks", args->path_checks,
                  "collision checks per path-planning call: a budget independent of the "
                  "machine, so runs are reproducible (0: time limit only)")
      ->capture_default_str();
  sub->add_option("--instance-seed", args->search.instance_seed,
                  "seeds the order of every action's instances (0: the unshifted order; an "
                  "experiment's run uses its seed)")
      ->capture_default_str();
  AddSearchOptions(sub, &args->search);
  AddMapsOption(sub, &args->maps);
  sub->add_flag("--no-smooth", args->no_smooth, "keep the raw paths of the solution");
  sub->add_option("--out", args->out, "write the solution JSON (docs/formats/solution.md)");
  sub->add_option("--trace", args->trace, "write every sample of the search as a JSON line");
  AddJsonOption(sub, &args->json);
  AddRobotOptions(sub, &args->robot);
  SetAction(sub, [args] { return RunSolve(*args); });
}

}  // namespace ctamp::cli
