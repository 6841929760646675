// `ctamp experiment`: the experiments of §VIII-B and the filtering-time study of §VIII-A
// (docs/cli/experiment.md).

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/common/progress.h"
#include "ctamp/experiments/experiment.h"
#include "ctamp/experiments/filter_scaling.h"
#include "ctamp/reasoner/reasoner.h"

namespace ctamp::cli {
namespace {

struct ExperimentArgs {
  RobotFiles robot;
  std::string maps;
  std::string name;
  std::string out;
  std::string algorithms = "dfs,saf";
  bool no_plot = false;
  bool quiet = false;
  ExperimentOptions options;
  FilterScalingOptions scaling;
};

std::vector<Algorithm> ParseAlgorithms(const std::string& text) {
  std::vector<Algorithm> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::optional<Algorithm> a = ParseAlgorithm(item);
    if (!a)
      throw InputError("--algorithms", 0, "",
                       "expected dfs, saf-paper and/or saf, got '" + item + "'");
    out.push_back(*a);
  }
  return out;
}

// The plotting script (matplotlib): $CTAMP_PLOT_SCRIPT, else scripts/ beside the data folder.
std::filesystem::path PlotScript() {
  if (const char* env = std::getenv("CTAMP_PLOT_SCRIPT"); env != nullptr && *env != '\0') {
    return env;
  }
  return DataDir().parent_path() / "scripts" / "plot_experiment.py";
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void Plot(const std::filesystem::path& dir, bool quiet) {
  const std::filesystem::path script = PlotScript();
  if (!std::filesystem::exists(script)) {
    std::fprintf(stderr, "ctamp: warning: no plotting script at %s; plots skipped\n",
                 script.c_str());
    return;
  }
  // Debian's matplotlib belongs to Debian's interpreter; a python3 earlier in PATH (pyenv,
  // venv) may lack it.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " " + Quote(script.string()) + " " + Quote(dir.string());
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "ctamp: warning: plotting failed (%s); CSV and JSON are written\n",
                 command.c_str());
  } else if (!quiet) {
    std::cout << "  plots in " << dir.string() << '\n';
  }
}

void PrintSummary(const nlohmann::json& j) {
  std::cout << fmt::format("experiment {} ({} runs{}, seed {}, max_configs {}, wall {:.1f} s)\n",
                           j["experiment"].get<std::string>(), j["runs"].get<int>(),
                           j["interrupted"].get<bool>()
                               ? fmt::format(" of {}, interrupted", j["runs_requested"].get<int>())
                               : "",
                           j["seed"].get<std::uint64_t>(), j["max_configs"].get<int>(),
                           j["wall_time_s"].get<double>());
  for (const auto& [name, a] : j["algorithms"].items()) {
    const auto& o = a["outcomes"];
    std::cout << fmt::format(
        "  {}: configs mean {:.1f} median {:.1f}, time mean {:.3f} s median {:.3f} s, "
        "overhead {:.3f} s; solved {} rejected {} cutoff {} timeout {}\n",
        name, a["configs"]["mean"].get<double>(), a["configs"]["median"].get<double>(),
        a["time_s"]["mean"].get<double>(), a["time_s"]["median"].get<double>(),
        a["overhead_s_mean"].get<double>(), o["solved"].get<int>(), o["rejected"].get<int>(),
        o["cutoff"].get<int>(), o["timeout"].get<int>());
  }
  if (j.contains("comparison")) {
    const auto& c = j["comparison"];
    std::cout << fmt::format(
        "  false rejections {}, SAF limit where DFS solved {}, same solution {}/{}, "
        "SAF explored more {}\n",
        c["false_rejections"].get<int>(), c["saf_limit_where_dfs_solved"].get<int>(),
        c["same_solution"].get<int>(), c["both_solved"].get<int>(),
        c["saf_more_configs"].get<int>());
  }
}

// Returns false when interrupted (the partial results are written, without plots).
bool RunOne(const RobotSetup& setup, ExperimentKind kind, const ExperimentArgs& args,
            const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  ExperimentOptions options = args.options;
  const int total = options.runs * static_cast<int>(options.algorithms.size());
  Progress progress(std::string("experiment ") + std::string(ToString(kind)),
                    static_cast<std::size_t>(total), !args.quiet);
  options.progress = [&progress](int done, int) {
    progress.Update(static_cast<std::size_t>(done));
  };
  const ExperimentResult result = RunExperiment(setup, kind, options);
  progress.Finish();
  WriteRunsCsv(result, dir / "runs.csv");
  WriteInstancesCsv(result, dir / "instances.csv");
  const nlohmann::json summary = SummaryJson(result);
  std::ofstream(dir / "summary.json") << summary.dump(2) << '\n';
  if (!args.quiet) PrintSummary(summary);
  if (result.interrupted) return false;
  if (!args.no_plot) Plot(dir, args.quiet);
  return true;
}

void RunScaling(const RobotSetup& setup, const ExperimentArgs& args,
                const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::vector<FilterScalingRow> rows = RunFilterScaling(setup.maps, args.scaling);
  WriteFilterScalingCsv(rows, dir / "filter_scaling.csv");
  if (!args.quiet) {
    std::cout << "filter-scaling (median of " << args.scaling.repeats << " repeats)\n";
    for (const FilterScalingRow& r : rows) {
      std::cout << fmt::format(
          "  {:<10} {:>2} actions: {:>3} variables, {:>3} constraints, "
          "{:>2} domains: {:.3f} ms per domain ({:.3f} ms all)\n",
          r.task, r.num_actions, r.num_variables, r.num_constraints, r.num_domains, r.filter_ms,
          r.filter_all_ms);
    }
  }
  if (!args.no_plot) Plot(dir, args.quiet);
}

int RunExperimentCommand(ExperimentArgs& args) {
  const bool all = args.name == "all";
  const bool scaling = args.name == "filter-scaling";
  const std::optional<ExperimentKind> kind = ParseExperimentKind(args.name);
  if (!all && !scaling && !kind) {
    throw InputError("NAME", 0, "",
                     "expected pick-place, stacking, fill-glass, reject-pick-place, "
                     "reject-stacking, reject-fill-glass, filter-scaling or all, got '" +
                         args.name + "'");
  }
  args.options.algorithms = ParseAlgorithms(args.algorithms);
  args.options.Validate();
  args.scaling.Validate();
  // Ctrl-C from here on stops the map build or the runs; the runs done so far are written.
  InstallInterruptHandler();
  args.options.interrupt = &InterruptFlag();
  const RobotFiles files = args.robot.urdf.empty() && args.robot.profile.empty()
                               ? RobotFiles{}
                               : ResolveRobotFiles(args.robot);
  KinmapOptions kinmap;
  kinmap.interrupt = &InterruptFlag();
  const std::unique_ptr<RobotSetup> setup =
      LoadRobotSetup(files.urdf, files.profile, args.maps, kinmap);
  const std::filesystem::path out(args.out);
  if (all) {
    for (ExperimentKind k : kAllExperiments) {
      if (!RunOne(*setup, k, args, out / std::string(ToString(k)))) return kExitInterrupted;
    }
    if (Interrupted(args.options.interrupt)) return kExitInterrupted;
    RunScaling(*setup, args, out / "filter-scaling");
  } else if (scaling) {
    RunScaling(*setup, args, out);
  } else if (!RunOne(*setup, *kind, args, out)) {
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void AddExperimentCommand(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* sub = app.add_subcommand(
      "experiment", "Run the paper's experiments (§VIII): DFS vs SAF on randomised instances");
  sub->add_option("NAME", args->name,
                  "pick-place, stacking, fill-glass, reject-pick-place, reject-stacking, "
                  "reject-fill-glass, filter-scaling or all")
      ->required();
  sub->add_option("--out", args->out, "output folder (runs.csv, summary.json, *.png)")->required();
  sub->add_option("--runs", args->options.runs, "randomised instances")->capture_default_str();
  sub->add_option("--seed", args->options.seed, "run r uses seed + r")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  sub->add_option("--max-configs", args->options.max_configs,
                  "cutoff on configurations (-1: none for 1-3, 500 for the rejections)")
      ->capture_default_str();
  sub->add_option("--algorithms", args->algorithms, "comma-separated: dfs,saf-paper,saf")
      ->capture_default_str();
  sub->add_option("--jobs", args->options.jobs, "instances solved in parallel")
      ->capture_default_str();
  sub->add_option("--time-limit", args->options.time_limit_s, "seconds per solve")
      ->capture_default_str();
  sub->add_option("--path-time-limit", args->options.search.path_time_limit_s,
                  "seconds per path-planning call (a safety net behind --path-checks)")
      ->capture_default_str();
  sub->add_option("--path-checks", args->options.path_checks,
                  "collision checks per path-planning call: a budget independent of the "
                  "machine, so runs are reproducible (0: time limit only)")
      ->capture_default_str();
  sub->add_option("--pick-samples", args->options.search.pick_samples, "grasp angles per pick")
      ->capture_default_str();
  sub->add_option("--place-samples", args->options.search.place_samples, "(x, y, θ) per place")
      ->capture_default_str();
  sub->add_option("--pour-samples", args->options.search.pour_samples,
                  "TCP positions per pour_prepare")
      ->capture_default_str();
  sub->add_option("--ik-alternatives", args->options.search.ik_alternatives,
                  "collision-aware IK choice: further IK solutions (other arm angles) tried when "
                  "the closest collides (0: the paper's greedy choice)")
      ->capture_default_str();
  sub->add_flag("--no-lookahead{false}", args->options.search.lookahead,
                "saf: no look-ahead (prune an instance whose next action has no instance inside "
                "the domains)");
  sub->add_flag("--no-filter-after-checks{false}", args->options.search.filter_after_checks,
                "saf: filter before the IK and collision tests, as Algorithm 2");
  sub->add_flag("--no-adaptive-filter{false}", args->options.search.adaptive_filter,
                "saf: filter every assignment, also where the search has not backtracked");
  sub->add_flag("--lazy-domain-list", args->options.search.lazy_domain_list,
                "saf: a filtering of a domain list stops at the first domain that stays "
                "consistent (off by default: slower as it stands)");
  sub->add_flag("--no-backjump{false}", args->options.search.backjump,
                "saf: chronological backtracking instead of culprit-directed backjumping");
  sub->add_flag("--seeded-order", args->options.shuffle_instances,
                "run r draws every action's instances in an order seeded by seed + r instead of "
                "the paper's fixed (unshifted Van der Corput / Halton) order");
  sub->add_option("--repeats", args->scaling.repeats, "filter-scaling: timed repeats (median)")
      ->capture_default_str();
  sub->add_option("--max-actions", args->scaling.max_actions, "filter-scaling: longest sequence")
      ->capture_default_str();
  sub->add_option("--maps", args->maps,
                  "kinematic map file (default: the cache, built if missing)");
  sub->add_flag("--no-plot", args->no_plot, "write CSV and JSON only");
  sub->add_flag("--quiet", args->quiet, "no progress bar, no summary");
  AddRobotOptions(sub, &args->robot);
  SetAction(sub, [args] { return RunExperimentCommand(*args); });
}

}  // namespace ctamp::cli
