// `ctamp experiment`: the experiments of §VIII-B and the filtering-time study of §VIII-A
// (docs/cli/experiment.md).

#include <fmt/format.h>

#include <algorithm>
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
#include "ctamp/cli/options.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/common/progress.h"
#include "ctamp/experiments/experiment.h"
#include "ctamp/experiments/filter_scaling.h"
#include "ctamp/experiments/shards.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/reasoner.h"

namespace ctamp::cli {
namespace {

struct ExperimentArgs {
  RobotFiles robot;
  std::string maps;
  std::string name;
  std::string out;
  std::string algorithms = "dfs,saf";
  std::string shard;  ///< --shard K/N; empty: the whole experiment
  bool no_plot = false;
  bool quiet = false;
  bool json = false;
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

// One shard of the runs into the shard folder `dir` (experiments/shards.h): marked running
// first, so that a killed shard never passes for a complete one; `experiment merge` writes
// the summary and the plots. Returns false when interrupted.
bool RunShard(const RobotSetup& setup, ExperimentKind kind, const ExperimentOptions& options,
              const ExperimentArgs& args, const std::filesystem::path& dir, nlohmann::json* json) {
  const ExperimentProvenance provenance = ProvenanceOf(setup);
  WriteShardStarted(kind, options, provenance, dir);
  ExperimentResult result;
  try {
    result = RunExperiment(setup, kind, options);
  } catch (const std::exception& e) {
    WriteShardFailed(kind, options, provenance, e.what(), dir);
    throw;
  }
  WriteShardFolder(result, provenance, dir);
  const Shard& shard = options.shard;
  *json = {{"experiment", std::string(ToString(kind))}, {"shard", shard.ToString()},
           {"first_run", shard.First(options.runs)},    {"last_run", shard.Last(options.runs) - 1},
           {"interrupted", result.interrupted},         {"folder", dir.string()}};
  if (!args.quiet && !args.json) {
    std::cout << fmt::format("experiment {} shard {}: runs {} to {} of {}{} in {}\n",
                             ToString(kind), shard.ToString(), shard.First(options.runs),
                             shard.Last(options.runs) - 1, options.runs,
                             result.interrupted ? " (interrupted)" : "", dir.string());
  }
  return !result.interrupted;
}

// Returns false when interrupted (the partial results are written, without plots). The
// summary (summary.json) goes to `*json`.
bool RunOne(const RobotSetup& setup, ExperimentKind kind, const ExperimentArgs& args,
            const std::filesystem::path& dir, nlohmann::json* json) {
  std::filesystem::create_directories(dir);
  ExperimentOptions options = args.options;
  const int shard_runs = options.shard.Last(options.runs) - options.shard.First(options.runs);
  const int total = shard_runs * static_cast<int>(options.algorithms.size());
  Progress progress(std::string("experiment ") + std::string(ToString(kind)),
                    static_cast<std::size_t>(total), !args.quiet && !args.json);
  options.progress = [&progress](int done, int) {
    progress.Update(static_cast<std::size_t>(done));
  };
  if (!options.shard.whole()) {
    const bool done = RunShard(setup, kind, options, args, dir, json);
    progress.Finish();
    return done;
  }
  const ExperimentResult result = RunExperiment(setup, kind, options);
  progress.Finish();
  WriteExperimentFolder(result, dir);
  const nlohmann::json summary = SummaryJson(result);
  if (!args.quiet && !args.json) PrintSummary(summary);
  *json = summary;
  if (result.interrupted) return false;
  if (!args.no_plot) Plot(dir, args.quiet || args.json);
  return true;
}

// The rows of filter_scaling.csv as JSON (--json).
nlohmann::json ScalingJson(const std::vector<FilterScalingRow>& rows, int repeats) {
  nlohmann::json out = {{"experiment", "filter-scaling"}, {"repeats", repeats}};
  out["rows"] = nlohmann::json::array();
  for (const FilterScalingRow& r : rows) {
    out["rows"].push_back({{"task", r.task},
                           {"num_actions", r.num_actions},
                           {"num_variables", r.num_variables},
                           {"num_constraints", r.num_constraints},
                           {"num_domains", r.num_domains},
                           {"domains_kept", r.domains_kept},
                           {"filter_ms", r.filter_ms},
                           {"filter_all_ms", r.filter_all_ms},
                           {"lp_solves", r.lp_solves}});
  }
  return out;
}

void RunScaling(const RobotSetup& setup, const ExperimentArgs& args,
                const std::filesystem::path& dir, nlohmann::json* json) {
  std::filesystem::create_directories(dir);
  const std::vector<FilterScalingRow> rows = RunFilterScaling(setup.maps, args.scaling);
  WriteFilterScalingCsv(rows, dir / "filter_scaling.csv");
  *json = ScalingJson(rows, args.scaling.repeats);
  if (!args.quiet && !args.json) {
    std::cout << "filter-scaling (median of " << args.scaling.repeats << " repeats)\n";
    for (const FilterScalingRow& r : rows) {
      std::cout << fmt::format(
          "  {:<10} {:>2} {:<8} {:>3} variables, {:>3} constraints, "
          "{:>2} {:<8} {:.3f} ms per domain ({:.3f} ms all)\n",
          r.task, r.num_actions, r.num_actions == 1 ? "action:" : "actions:", r.num_variables,
          r.num_constraints, r.num_domains,
          r.num_domains == 1 ? "domain:" : "domains:", r.filter_ms, r.filter_all_ms);
    }
  }
  if (!args.no_plot) Plot(dir, args.quiet || args.json);
}

// Experiment names are spelt with '-' (pick-place) or, like the shipped scenes, with '_'.
std::string CanonicalName(std::string name) {
  std::replace(name.begin(), name.end(), '_', '-');
  return name;
}

int RunExperimentCommand(ExperimentArgs& args) {
  if (args.name.empty()) throw InputError("NAME", 0, "", "is required (the experiment)");
  if (args.out.empty()) throw InputError("--out", 0, "", "is required (the output folder)");
  const std::string name = CanonicalName(args.name);
  const bool all = name == "all";
  const bool scaling = name == "filter-scaling";
  const std::optional<ExperimentKind> kind = ParseExperimentKind(name);
  if (!all && !scaling && !kind) {
    throw InputError("NAME", 0, "",
                     "expected pick-place, stacking, fill-glass, reject-pick-place, "
                     "reject-stacking, reject-fill-glass, filter-scaling or all ('_' for '-' "
                     "too), got '" +
                         args.name + "'");
  }
  args.options.algorithms = ParseAlgorithms(args.algorithms);
  if (!args.shard.empty()) {
    args.options.shard = ParseShard(args.shard);
    if (all || scaling) {
      throw InputError(
          "--shard", 0, "shard",
          "shards one experiment's runs; give pick-place, stacking, ... (not " + args.name + ")");
    }
  }
  args.options.Validate();
  args.scaling.Validate();
  // Ctrl-C from here on stops the map build or the runs; the runs done so far are written.
  InstallInterruptHandler();
  args.options.interrupt = &InterruptFlag();
  const RobotFiles files = ResolveRobotFiles(args.robot);
  KinmapOptions kinmap;
  kinmap.interrupt = &InterruptFlag();
  const std::unique_ptr<RobotSetup> setup = LoadRobotSetup(files, args.maps, kinmap);
  const std::filesystem::path out(args.out);
  // --json: the summary of one experiment, or for `all` every summary by name.
  nlohmann::json json;
  int code = kExitOk;
  if (all) {
    json = {{"experiments", nlohmann::json::object()}};
    for (ExperimentKind k : kAllExperiments) {
      const std::string k_name(ToString(k));
      if (!RunOne(*setup, k, args, out / k_name, &json["experiments"][k_name])) {
        code = kExitInterrupted;
        break;
      }
    }
    if (code == kExitOk && Interrupted(args.options.interrupt)) code = kExitInterrupted;
    if (code == kExitOk) RunScaling(*setup, args, out / "filter-scaling", &json["filter_scaling"]);
  } else if (scaling) {
    RunScaling(*setup, args, out, &json);
  } else if (!RunOne(*setup, *kind, args, out, &json)) {
    code = kExitInterrupted;
  }
  if (args.json) PrintJson(json);
  return code;
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool no_plot = false;
  bool quiet = false;
  bool json = false;
};

int RunMergeCommand(const MergeArgs& args) {
  const std::vector<std::filesystem::path> dirs(args.dirs.begin(), args.dirs.end());
  const MergedExperiment merged = MergeShards(dirs);
  const std::filesystem::path out(args.out);
  WriteExperimentFolder(merged.result, out);
  const nlohmann::json summary = SummaryJson(merged.result);
  if (args.json) {
    PrintJson(summary);
  } else if (!args.quiet) {
    std::cout << fmt::format("merged {} shards into {}\n", merged.shards.size(), out.string());
    PrintSummary(summary);
  }
  if (!args.no_plot) Plot(out, args.quiet || args.json);
  return kExitOk;
}

}  // namespace

void AddExperimentCommand(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* sub = app.add_subcommand(
      "experiment", "Run the paper's experiments (§VIII): DFS vs SAF on randomised instances");
  sub->add_option("NAME", args->name,
                  "pick-place, stacking, fill-glass, reject-pick-place, reject-stacking, "
                  "reject-fill-glass, filter-scaling or all");
  sub->add_option("--out", args->out, "output folder (runs.csv, summary.json, *.png)");
  sub->add_option("--shard", args->shard,
                  "K/N: run only the K-th (0-based) of N slices of the runs into a shard folder "
                  "for `experiment merge` (docs/cluster.md)");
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
  sub->add_option("--path-checks", args->options.path_checks,
                  "collision checks per path-planning call: a budget independent of the "
                  "machine, so runs are reproducible (0: time limit only)")
      ->capture_default_str();
  AddSearchOptions(sub, &args->options.search);
  sub->add_flag("--seeded-order", args->options.shuffle_instances,
                "run r draws every action's instances in an order seeded by seed + r instead of "
                "the paper's fixed (unshifted Van der Corput / Halton) order");
  sub->add_option("--repeats", args->scaling.repeats, "filter-scaling: timed repeats (median)")
      ->capture_default_str();
  sub->add_option("--max-actions", args->scaling.max_actions, "filter-scaling: longest sequence")
      ->capture_default_str();
  AddMapsOption(sub, &args->maps);
  sub->add_flag("--no-plot", args->no_plot, "write CSV and JSON only");
  sub->add_flag("--quiet", args->quiet, "no progress bar, no summary");
  AddJsonOption(sub, &args->json);
  AddRobotOptions(sub, &args->robot);

  auto merge_args = std::make_shared<MergeArgs>();
  auto merge_code = std::make_shared<int>(kExitOk);
  CLI::App* merge = sub->add_subcommand(
      "merge", "merge the shard folders of one experiment (--shard K/N) into its results");
  merge->add_option("DIR", merge_args->dirs, "the shard folders, every shard once")->required();
  merge->add_option("--out", merge_args->out, "output folder (runs.csv, summary.json, *.png)")
      ->required();
  merge->add_flag("--no-plot", merge_args->no_plot, "write CSV and JSON only");
  merge->add_flag("--quiet", merge_args->quiet, "no summary");
  AddJsonOption(merge, &merge_args->json);
  SetAction(merge, [merge_args, merge_code] { return *merge_code = RunMergeCommand(*merge_args); });
  // The parent's action runs after the subcommand's: then it only keeps the merge's exit code.
  SetAction(sub, [args, merge, merge_code] {
    return merge->parsed() ? *merge_code : RunExperimentCommand(*args);
  });
}

}  // namespace ctamp::cli
