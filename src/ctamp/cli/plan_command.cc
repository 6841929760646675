// `ctamp plan`: from a goal to an executable plan, the task-planning loop (docs/cli/plan.md);
// `ctamp pddl`: the loop's symbolic domain and problem as PDDL files.

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/io/plan_result.h"
#include "ctamp/io/solution.h"
#include "ctamp/pddl/pddl.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/task/domain.h"
#include "ctamp/task/goal.h"
#include "ctamp/task/loop.h"
#include "ctamp/task/plan_problem.h"
#include "ctamp/task/planner.h"

namespace ctamp::cli {
namespace {

namespace fs = std::filesystem;

struct PlanArgs {
  RobotFiles robot;
  std::string scene;
  std::string goal;
  std::string domain;
  std::string problem;
  std::vector<std::string> objects;
  std::vector<std::string> candidates;
  std::string maps;
  std::string algorithm = "saf";
  std::string out;
  std::string trace;
  bool json = false;
  bool no_prefix_filter = false;
  bool eager_prefix_filter = false;
  bool prefix_filter_by_search = false;
  bool no_reduction = false;
  bool quiet = false;
  task::PlanOptions plan;
  SearchOptions search;
};

void WriteTextFile(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw InputError(file.string(), 0, "--out", "cannot write");
  }
  fs::rename(tmp, file);
}

void MakeOutDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir, 0, "--out", "cannot create the directory: " + ec.message());
  }
}

// The plan in Fast Downward's output form.
std::string PlanFileText(const std::vector<std::string>& plan) {
  std::string text;
  for (const std::string& step : plan) text += step + '\n';
  return text + fmt::format("; cost = {} (unit cost)\n", plan.size());
}

// A progress line on stderr when it is a terminal, at most ten times a second.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : active_(enabled && ::isatty(STDERR_FILENO) != 0) {}
  ~ProgressLine() {
    if (drawn_) std::fputs("\r\033[K", stderr);
  }
  void Update(const task::PlanProgress& p) {
    if (!active_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    std::fprintf(stderr,
                 "\r\033[Kplan: length %d, %ld nodes, %d prefixes filtered, %d plans searched",
                 p.length, p.nodes_expanded, p.prefixes_filtered, p.plans_searched);
    std::fflush(stderr);
  }

 private:
  bool active_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

int ExitCode(task::PlanStatus status) {
  if (status == task::PlanStatus::kSolved) return kExitOk;
  if (status == task::PlanStatus::kInterrupted) return kExitInterrupted;
  return kExitNegative;
}

std::unique_ptr<RobotSetup> LoadSetup(const PlanArgs& args) {
  const RobotFiles files = args.robot.urdf.empty() && args.robot.profile.empty()
                               ? RobotFiles{}
                               : ResolveRobotFiles(args.robot);
  KinmapOptions kinmap;
  kinmap.interrupt = &InterruptFlag();
  return LoadRobotSetup(files.urdf, files.profile, args.maps, kinmap);
}

SolveOptions MakeSolveOptions(PlanArgs& args) {
  const std::optional<Algorithm> algorithm = ParseAlgorithm(args.algorithm);
  if (!algorithm) {
    throw InputError("--algorithm", 0, "", "expected saf or dfs, got '" + args.algorithm + "'");
  }
  SolveOptions options;
  options.search = args.search;
  options.search.algorithm = *algorithm;
  options.search.interrupt = &InterruptFlag();
  options.search.Validate();
  return options;
}

int RunCandidates(PlanArgs& args) {
  if (args.scene.empty()) throw InputError("--candidates", 0, "", "needs --scene");
  const SolveOptions options = MakeSolveOptions(args);
  const Scene scene =
      LoadSceneWithOverrides(task::ResolveSceneOrProblem(args.scene).string(), args.objects);
  std::vector<task::Candidate> candidates;
  for (const std::string& file : args.candidates) {
    candidates.push_back(task::Candidate{.file = file, .steps = pddl::LoadPlan(file)});
  }
  const std::unique_ptr<RobotSetup> setup = LoadSetup(args);
  const task::CandidatesResult result =
      task::EvaluateCandidates(candidates, scene, *setup, options, args.plan.time_limit_s);
  if (!args.out.empty() && result.sequence && result.solve) {
    MakeOutDir(args.out);
    std::string text;
    for (const Action& a : result.sequence->actions) text += a.text + '\n';
    WriteTextFile(fs::path(args.out) / "plan.txt", text);
    const SolutionContext context{.robot = &setup->robot,
                                  .scene = &scene,
                                  .sequence = &*result.sequence,
                                  .options = &options.search,
                                  .overrides = &args.objects};
    WriteJsonFile(fs::path(args.out) / "solution.json",
                  SolutionToJson(context, result.solve->result));
  }
  if (args.json) {
    std::cout << CandidatesResultToJson(result).dump(2) << '\n';
  } else {
    for (const task::CandidateReport& c : result.candidates) {
      std::cout << fmt::format("{}: {}", c.file.string(), c.verdict);
      if (c.culprit > 0) std::cout << fmt::format(" (culprit: action {})", c.culprit);
      std::cout << fmt::format(", {:.3f} s\n", c.time_s);
    }
    std::cout << fmt::format("{} candidates, {} filtered, {:.3f} s\n", result.candidates.size(),
                             result.filtered, result.time_s);
  }
  for (const task::CandidateReport& c : result.candidates) {
    if (c.verdict == "interrupted") return kExitInterrupted;
  }
  return result.solved_index >= 0 ? kExitOk : kExitNegative;
}

int RunPlan(PlanArgs& args) {
  InstallInterruptHandler();
  if (!args.candidates.empty()) return RunCandidates(args);
  args.plan.prefix_filter = !args.no_prefix_filter;
  args.plan.adaptive_prefix_filter = !args.eager_prefix_filter;
  args.plan.prefix_filter_by_search = args.prefix_filter_by_search;
  args.plan.partial_order_reduction = !args.no_reduction;
  args.plan.interrupt = &InterruptFlag();
  args.plan.Validate();
  const SolveOptions solve = MakeSolveOptions(args);
  const task::PlanProblem problem = task::LoadPlanProblem({.scene = args.scene,
                                                           .objects = args.objects,
                                                           .goal = args.goal,
                                                           .domain = args.domain,
                                                           .problem = args.problem});
  const pddl::GroundTask& ground = problem.task;
  const std::optional<Scene>& scene = problem.scene;
  const fs::path& scene_file = problem.scene_file;

  std::ofstream trace_file;
  if (!args.trace.empty()) {
    trace_file.open(args.trace);
    if (!trace_file) throw InputError(args.trace, 0, "--trace", "cannot open for writing");
    args.plan.trace = [&](const task::PlanTraceEvent& e) {
      std::vector<std::string> steps;
      for (int a : e.actions) steps.push_back(pddl::PlanText(ground.actions[a]));
      trace_file << nlohmann::json{{"what", e.what},
                                   {"actions", steps},
                                   {"verdict", e.verdict},
                                   {"filtered", e.filtered},
                                   {"time_s", e.time_s}}
                        .dump()
                 << std::endl;
    };
  }
  ProgressLine progress(!args.quiet && !args.json);
  args.plan.progress = [&](const task::PlanProgress& p) { progress.Update(p); };

  std::unique_ptr<RobotSetup> setup;
  if (scene) setup = LoadSetup(args);
  const task::LoopResult result = task::RunPlanProblem(
      problem, setup.get(), task::LoopOptions{.plan = args.plan, .solve = solve});
  const task::PlanSummary& summary = result.plan.summary;

  if (!args.out.empty() && summary.status == task::PlanStatus::kSolved) {
    MakeOutDir(args.out);
    WriteTextFile(fs::path(args.out) / "plan.pddl", PlanFileText(result.plan_text));
    if (result.sequence) {
      std::string text =
          fmt::format("# A plan found by `ctamp plan` for {}.\n", scene_file.filename().string());
      for (const Action& a : result.sequence->actions) text += a.text + '\n';
      const fs::path sequence_file = fs::path(args.out) / "plan.txt";
      WriteTextFile(sequence_file, text);
      WriteJsonFile(fs::path(args.out) / "solution.json",
                    *PlanSolutionToJson(result, problem, setup->robot, solve.search, args.objects,
                                        sequence_file));
    }
  }
  if (args.json) {
    std::cout << PlanResultToJson(summary, result.plan_text).dump(2) << '\n';
  } else {
    for (const std::string& step : result.plan_text) std::cout << step << '\n';
    std::cout << summary.BriefReport() << '\n';
    if (result.solve) std::cout << result.solve->result.summary.BriefReport() << '\n';
    if (!args.out.empty() && summary.status == task::PlanStatus::kSolved) {
      std::cout << "  plan written to " << args.out << '\n';
    }
  }
  return ExitCode(summary.status);
}

int RunPddl(const std::string& scene, const std::string& goal, const std::string& out) {
  const task::PlanProblem problem = task::LoadPlanProblem({.scene = scene, .goal = goal});
  MakeOutDir(out);
  WriteTextFile(fs::path(out) / "domain.pddl", pddl::WriteDomain(problem.domain));
  WriteTextFile(fs::path(out) / "problem.pddl", pddl::WriteProblem(problem.problem));
  std::cout << "wrote " << (fs::path(out) / "domain.pddl").string() << " and "
            << (fs::path(out) / "problem.pddl").string() << '\n';
  return kExitOk;
}

}  // namespace

void AddPlanCommand(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Plan from a goal: task planning with the geometric reasoner in the loop");
  sub->add_option(
      "--scene", args->scene,
      "scene or problem YAML (with a goal: section), or a shipped problem or scene name");
  sub->add_option("--object", args->objects,
                  "NAME=x,y,z,yaw: replace an object's initial pose (repeatable)");
  sub->add_option("--goal", args->goal, "goal YAML (default: the scene's goal: section)");
  sub->add_option("--domain", args->domain, "PDDL domain (with --problem)");
  sub->add_option("--problem", args->problem,
                  "PDDL problem; without --scene it is planned purely symbolically");
  sub->add_option("--candidates", args->candidates,
                  "evaluate these plan files in order (an external planner's plans) instead of "
                  "planning")
      ->expected(1, -1);
  sub->add_option("--max-length", args->plan.max_length, "the bound on the plan length")
      ->capture_default_str();
  sub->add_option("--algorithm", args->algorithm,
                  "geometric search: saf (with prefix filtering) or dfs (the baseline, no filter)")
      ->capture_default_str();
  sub->add_flag("--no-prefix-filter", args->no_prefix_filter,
                "saf: filter complete plans only, not their prefixes");
  sub->add_flag("--eager-prefix-filter", args->eager_prefix_filter,
                "saf: filter every prefix as soon as it is built, not only once a candidate "
                "plan below it is met");
  sub->add_flag("--prefix-filter-by-search", args->prefix_filter_by_search,
                "saf: let the search's filtering of a candidate's whole network, and its "
                "culprit, stand for the filtering of the candidate's prefixes");
  sub->add_flag("--no-reduction", args->no_reduction,
                "try every order of independent actions (no partial-order reduction)");
  sub->add_option("--time-limit", args->plan.time_limit_s, "seconds for the whole loop (0: none)")
      ->capture_default_str();
  sub->add_option("--plan-time-limit", args->plan.plan_time_limit_s,
                  "seconds for the geometric search of one plan (0: what is left)")
      ->capture_default_str();
  sub->add_option("--plan-budget", args->plan.plan_budget_s,
                  "first time budget of one geometric search: a plan it stops is searched "
                  "again later with twice the budget (0: no budget)")
      ->capture_default_str();
  sub->add_option("--max-configs", args->search.max_configs,
                  "cutoff on configurations explored per plan (0: none)")
      ->capture_default_str();
  sub->add_option("--seed", args->search.seed, "seed of path planning and smoothing")
      ->check(kNonNegativeInteger)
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
  sub->add_option("--maps", args->maps,
                  "kinematic map file (default: the cache, built if missing)");
  sub->add_option("--out", args->out,
                  "write DIR/plan.txt (a sequence), DIR/plan.pddl (plan-file form) and "
                  "DIR/solution.json");
  sub->add_option("--trace", args->trace, "write every prefix and plan checked as a JSON line");
  sub->add_flag("--json", args->json, "print the result as JSON");
  sub->add_flag("--quiet", args->quiet, "no progress line");
  AddRobotOptions(sub, &args->robot);
  SetAction(sub, [args] { return RunPlan(*args); });

  auto scene = std::make_shared<std::string>();
  auto goal = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* pddl = app.add_subcommand(
      "pddl", "Write the task planner's domain and a scene's problem as PDDL files");
  pddl->add_option("--scene", *scene, "scene or problem YAML, or a shipped name")->required();
  pddl->add_option("--goal", *goal, "goal YAML (default: the scene's goal: section)");
  pddl->add_option("--out", *out, "directory for domain.pddl and problem.pddl")->required();
  SetAction(pddl, [scene, goal, out] { return RunPddl(*scene, *goal, *out); });
}

}  // namespace ctamp::cli
