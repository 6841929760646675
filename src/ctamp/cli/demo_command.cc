// `ctamp demo`: the tour in one command (docs/cli/demo.md). Loads the default robot and its
// kinematic maps (building them into the cache the first time), solves the stacking task with
// DFS and with SAF on one seed, prints the two summaries side by side, and writes the SAF
// solution, its 3-D viewer and a plot of the comparison.

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/io/results.h"
#include "ctamp/io/solution.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/viz/viewer.h"

namespace ctamp::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  RobotFiles robot;
  std::string out = "out/demo";
  std::string maps;
  std::uint64_t seed = 0;
  bool json = false;
};

std::string Row(const std::string& name, const std::string& dfs, const std::string& saf) {
  return fmt::format("  {:<22} {:>12} {:>12}\n", name, dfs, saf);
}

// A bar chart of the two runs, drawn by matplotlib from a CSV (the same interpreter choice as
// `ctamp kinmap plot`: $CTAMP_PYTHON, else Debian's /usr/bin/python3).
bool PlotComparison(const fs::path& csv, const fs::path& png) {
  const char* env = std::getenv("CTAMP_PYTHON");
  const std::string python = env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
  const std::string script = R"PY(
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = list(csv.DictReader(open(sys.argv[1])))
names = [r["algorithm"].upper() for r in rows]
fig, axes = plt.subplots(1, 3, figsize=(9, 3))
for ax, key, label in zip(axes, ["configs", "samples", "time_s"],
                          ["configurations explored", "instances sampled", "search time (s)"]):
    ax.bar(names, [float(r[key]) for r in rows], color=["#888888", "#3a7bd5"])
    ax.set_title(label, fontsize=10)
fig.suptitle("stacking, DFS vs SearchAndFilter (ctamp demo)", fontsize=11)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=100)
)PY";
  const fs::path script_file = png.parent_path() / "plot_demo.py";
  std::ofstream(script_file) << script;
  const std::string command = fmt::format("'{}' '{}' '{}' '{}' >/dev/null 2>&1", python,
                                          script_file.string(), csv.string(), png.string());
  const bool ok = std::system(command.c_str()) == 0 && fs::exists(png);
  fs::remove(script_file);
  return ok;
}

int RunDemo(const DemoArgs& args) {
  const fs::path out(args.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(args.out, 0, "--out", "cannot create the folder: " + ec.message());

  // --json: the same run, its results as JSON on standard output instead of the table.
  std::ostringstream discard;
  std::ostream& text = args.json ? discard : std::cout;
  text << "ctamp demo: stacking three cups (paper §VIII, experiment 2) with DFS and SAF\n";
  const RobotFiles robot = ResolveRobotFiles(args.robot);
  const std::unique_ptr<RobotSetup> setup = LoadRobotSetup(robot.urdf, robot.profile, args.maps);
  const Problem problem = LoadProblem({.scene = "stacking", .sequence = "stacking", .objects = {}});
  const Scene& scene = problem.scene;
  const Sequence& sequence = *problem.sequence;

  SolveOptions options;
  options.search.seed = args.seed;
  options.search.time_limit_s = 60;
  options.search.algorithm = Algorithm::kDfs;
  const SolveReport dfs = SolveSequence(*setup, scene, sequence, options);
  SolveOptions saf_options = options;
  saf_options.search.algorithm = Algorithm::kSaf;
  const SolveReport saf = SolveSequence(*setup, scene, sequence, saf_options);

  const SearchSummary& d = dfs.result.summary;
  const SearchSummary& s = saf.result.summary;
  text << fmt::format("\n  {:<22} {:>12} {:>12}\n", "", "DFS", "SAF")
       << Row("outcome", std::string(ToString(d.outcome)), std::string(ToString(s.outcome)))
       << Row("configs explored", std::to_string(d.configs), std::to_string(s.configs))
       << Row("instances sampled", std::to_string(d.samples), std::to_string(s.samples))
       << Row("pruned by domain", std::to_string(d.rejected_domain),
              std::to_string(s.rejected_domain))
       << Row("pruned by filter", std::to_string(d.rejected_filter),
              std::to_string(s.rejected_filter))
       << Row("rejected by IK", std::to_string(d.rejected_ik), std::to_string(s.rejected_ik))
       << Row("rejected: collision", std::to_string(d.rejected_collision),
              std::to_string(s.rejected_collision))
       << Row("rejected: path", std::to_string(d.rejected_path), std::to_string(s.rejected_path))
       << Row("backtracks", std::to_string(d.backtracks), std::to_string(s.backtracks))
       << Row("domains kept/created", "-", fmt::format("{}/{}", s.domains_kept, s.domains_created))
       << Row("LPs solved", "-", std::to_string(s.lp_solves))
       << Row("time (s)", fmt::format("{:.3f}", d.time_s), fmt::format("{:.3f}", s.time_s))
       << Row("  overhead (s)", fmt::format("{:.3f}", d.overhead_s),
              fmt::format("{:.3f}", s.overhead_s))
       << Row("  filtering (s)", fmt::format("{:.3f}", d.filter_time_s),
              fmt::format("{:.3f}", s.filter_time_s))
       << Row("  paths (s)", fmt::format("{:.3f}", d.path_time_s),
              fmt::format("{:.3f}", s.path_time_s))
       << '\n';

  const SolutionContext context{.robot = &setup->robot,
                                .scene = &scene,
                                .sequence = &sequence,
                                .options = &saf_options.search};
  const nlohmann::json solution = SolutionToJson(context, saf.result);
  WriteJsonFile(out / "solution.json", solution);

  ViewerInputs inputs;
  inputs.robot = &setup->robot;
  inputs.scene = &scene;
  inputs.solution = &solution;
  inputs.solution_file = "solution.json";
  inputs.sequence = &sequence;
  inputs.tcp_boxes = FilteredTcpBoxes(scene, sequence, setup->maps, s.culprit_action);
  inputs.tcp_boxes_note = "TCP position intervals after the initial filtering (SAF)";
  const ViewerSummary viewer = WriteViewer(out / "plan.html", inputs);

  const fs::path csv = out / "comparison.csv";
  {
    std::ofstream f(csv);
    f << "algorithm,outcome,configs,samples,time_s\n";
    for (const auto* r : {&dfs, &saf}) {
      const SearchSummary& x = r->result.summary;
      f << fmt::format("{},{},{},{},{}\n", r == &dfs ? "dfs" : "saf", ToString(x.outcome),
                       x.configs, x.samples, x.time_s);
    }
  }
  const bool plotted = PlotComparison(csv, out / "comparison.png");

  text << "  wrote " << (out / "solution.json").string() << "  (the SAF solution)\n"
       << "  wrote " << (out / "plan.html").string()
       << "  (open it in a browser: " << viewer.BriefReport() << ")\n"
       << "  wrote " << csv.string() << "\n";
  if (plotted) {
    text << "  wrote " << (out / "comparison.png").string() << "\n";
  } else {
    text << "  (no plot: matplotlib not found; install python3-matplotlib)\n";
  }
  if (args.json) {
    nlohmann::ordered_json j = {{"format", "ctamp-demo-result"}, {"version", kResultsVersion}};
    j["dfs"] = SolveReportToJson(dfs, scene, sequence, options.search);
    j["saf"] = SolveReportToJson(saf, scene, sequence, saf_options.search);
    j["solution"] = (out / "solution.json").string();
    j["viewer"] = (out / "plan.html").string();
    j["comparison_csv"] = csv.string();
    j["comparison_png"] = plotted ? nlohmann::ordered_json((out / "comparison.png").string())
                                  : nlohmann::ordered_json(nullptr);
    PrintJson(j);
  }
  const bool ok = d.outcome == SearchOutcome::kSolved && s.outcome == SearchOutcome::kSolved;
  return ok ? kExitOk : kExitNegative;
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand(
      "demo", "Solve the stacking task with DFS and SAF, compare, and write a 3-D viewer");
  sub->add_option("--out", args->out, "output folder")->capture_default_str();
  AddMapsOption(sub, &args->maps);
  sub->add_option("--seed", args->seed, "seed of path planning")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  AddJsonOption(sub, &args->json);
  AddRobotOptions(sub, &args->robot);
  SetAction(sub, [args] { return RunDemo(*args); });
}

}  // namespace ctamp::cli
