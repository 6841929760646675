#include "ctamp/service/methods.h"

#include <algorithm>
#include <limits>

#include "ctamp/common/error.h"
#include "ctamp/io/plan_result.h"
#include "ctamp/io/results.h"
#include "ctamp/io/robot_info.h"
#include "ctamp/io/solution.h"
#include "ctamp/reasoner/filter_report.h"

namespace ctamp::service {
namespace {

RpcError BadParam(const std::string& name, const std::string& what) {
  return {.code = ErrorCode::kInvalidParams,
          .message = name + ": " + what,
          .data = Json{{"field", name}}};
}

/// The params every method that takes a problem reads.
const std::vector<std::string>& ProblemNames() {
  static const std::vector<std::string> kNames = {"scene", "scene_yaml", "sequence",
                                                  "sequence_text", "object"};
  return kNames;
}

void RequireKnown(const Json& params, const std::vector<std::vector<std::string>>& lists) {
  for (const auto& [key, value] : params.items()) {
    const bool known = std::any_of(lists.begin(), lists.end(), [&](const auto& names) {
      return std::find(names.begin(), names.end(), key) != names.end();
    });
    if (!known) throw BadParam(key, "unknown parameter");
  }
}

/// Exactly one of `path_key` and `text_key`.
bool UsesText(const Json& params, const std::string& path_key, const std::string& text_key) {
  const bool path = params.contains(path_key);
  const bool text = params.contains(text_key);
  if (path == text) {
    throw BadParam(path_key, path ? "give " + path_key + " or " + text_key + ", not both"
                                  : "required (or " + text_key + ")");
  }
  return text;
}

int IntParam(const Json& params, const std::string& name, int fallback) {
  return static_cast<int>(
      UnsignedParam(params, name, static_cast<std::uint64_t>(fallback),
                    static_cast<std::uint64_t>(std::numeric_limits<int>::max())));
}

Json FilterMethod(const ServiceSetup& s, const Json& params, const RequestContext& context) {
  RequireKnown(params, {ProblemNames()});
  const RequestProblem problem = LoadRequestProblem(params, s.roots);
  if (context.stop->load()) return nullptr;  // answered by the server with its reason
  const FilterReport report =
      FilterSequence(s.setup->robot, problem.scene, problem.sequence, s.setup->maps);
  return FilterReportToJson(report, problem.scene, problem.sequence);
}

Json SolveMethod(const ServiceSetup& s, const Json& params, const RequestContext& context) {
  RequireKnown(params, {ProblemNames(), SolveOptionNames(), {"solution"}});
  const bool with_solution = BoolParam(params, "solution", false);
  SolveOptions options = SolveOptionsFromParams(params);
  const RequestProblem problem = LoadRequestProblem(params, s.roots);
  options.search.interrupt = context.stop;
  const SolveReport report = SolveSequence(*s.setup, problem.scene, problem.sequence, options);
  Json result = SolveReportToJson(report, problem.scene, problem.sequence, options.search);
  if (with_solution) {
    const SolutionContext solution_context{.robot = &s.setup->robot,
                                           .scene = &problem.scene,
                                           .sequence = &problem.sequence,
                                           .options = &options.search,
                                           .overrides = &problem.objects};
    result["solution"] = SolutionToJson(solution_context, report.result);
  }
  return result;
}

Json PlanMethod(const ServiceSetup& s, const Json& params, const RequestContext& context) {
  RequireKnown(params, {PlanInputNames(), PlanOptionNames(), {"solution"}});
  const bool with_solution = BoolParam(params, "solution", false);
  task::LoopOptions options = PlanOptionsFromParams(params);
  const task::PlanProblem problem = task::LoadPlanProblem(PlanSpecFromParams(params, s.roots));
  options.plan.interrupt = context.stop;
  options.solve.search.interrupt = context.stop;
  const task::LoopResult result = task::RunPlanProblem(problem, s.setup, options);
  Json answer = PlanResultToJson(result.plan.summary, result.plan_text);
  if (with_solution) {
    const std::optional<Json> solution = PlanSolutionToJson(
        result, problem, s.setup->robot, options.solve.search, StringListParam(params, "object"));
    answer["solution"] = solution ? *solution : Json(nullptr);
  }
  return answer;
}

Json RobotInfoMethod(const ServiceSetup& s, const Json& params) {
  RequireKnown(params, {});
  return RobotInfoToJson(s.setup->robot, ResolveRobotFiles(s.robot_files));
}

}  // namespace

const std::vector<std::string>& SolveOptionNames() {
  static const std::vector<std::string> kNames = {
      "algorithm",     "planner",         "seed",         "max_configs",
      "time_limit",    "path_time_limit", "path_checks",  "pick_samples",
      "place_samples", "regrasp_samples", "pour_samples", "stack_samples",
      "instance_seed", "ik_alternatives", "no_lookahead", "no_smooth"};
  return kNames;
}

const std::vector<std::string>& PlanInputNames() {
  static const std::vector<std::string> kNames = {"scene",     "scene_yaml",   "goal",
                                                  "goal_yaml", "domain",       "domain_text",
                                                  "problem",   "problem_text", "object"};
  return kNames;
}

const std::vector<std::string>& PlanOptionNames() {
  static const std::vector<std::string> kNames = {"max_length",
                                                  "algorithm",
                                                  "no_prefix_filter",
                                                  "eager_prefix_filter",
                                                  "prefix_filter_by_search",
                                                  "no_reduction",
                                                  "time_limit",
                                                  "plan_time_limit",
                                                  "plan_budget",
                                                  "max_configs",
                                                  "seed",
                                                  "path_time_limit",
                                                  "pick_samples",
                                                  "place_samples",
                                                  "regrasp_samples"};
  return kNames;
}

task::PlanProblemSpec PlanSpecFromParams(const Json& params, const AllowedRoots* roots) {
  const auto text = [&](const std::string& key) -> std::optional<std::string> {
    if (!params.contains(key)) return std::nullopt;
    return StringParam(params, key, "");
  };
  task::PlanProblemSpec spec{.scene = StringParam(params, "scene", ""),
                             .scene_yaml = text("scene_yaml"),
                             .objects = StringListParam(params, "object"),
                             .goal = StringParam(params, "goal", ""),
                             .goal_yaml = text("goal_yaml"),
                             .domain = StringParam(params, "domain", ""),
                             .domain_text = text("domain_text"),
                             .problem = StringParam(params, "problem", ""),
                             .problem_text = text("problem_text"),
                             .check_file = {}};
  if (roots != nullptr) {
    spec.check_file = [roots](const std::filesystem::path& file, std::string_view field) {
      roots->Check(file, field);
    };
  }
  return spec;
}

task::LoopOptions PlanOptionsFromParams(const Json& params) {
  // The search options plan shares with solve, read by solve's code; `time_limit` is the
  // loop's here, not one search's.
  Json search_params = Json::object();
  for (const char* key : {"algorithm", "max_configs", "seed", "path_time_limit", "pick_samples",
                          "place_samples", "regrasp_samples"}) {
    if (params.contains(key)) search_params[key] = params[key];
  }
  task::LoopOptions options{.plan = {}, .solve = SolveOptionsFromParams(search_params)};
  task::PlanOptions& plan = options.plan;
  plan.max_length = IntParam(params, "max_length", plan.max_length);
  plan.prefix_filter = !BoolParam(params, "no_prefix_filter", !plan.prefix_filter);
  plan.adaptive_prefix_filter =
      !BoolParam(params, "eager_prefix_filter", !plan.adaptive_prefix_filter);
  plan.prefix_filter_by_search =
      BoolParam(params, "prefix_filter_by_search", plan.prefix_filter_by_search);
  plan.partial_order_reduction = !BoolParam(params, "no_reduction", !plan.partial_order_reduction);
  plan.time_limit_s = NumberParam(params, "time_limit", plan.time_limit_s);
  plan.plan_time_limit_s = NumberParam(params, "plan_time_limit", plan.plan_time_limit_s);
  plan.plan_budget_s = NumberParam(params, "plan_budget", plan.plan_budget_s);
  plan.Validate();
  return options;
}

SolveOptions SolveOptionsFromParams(const Json& params) {
  SolveOptions options;
  SearchOptions& search = options.search;
  const std::string algorithm = StringParam(params, "algorithm", "saf");
  const std::optional<Algorithm> parsed = ParseAlgorithm(algorithm);
  if (!parsed) throw BadParam("algorithm", "expected saf or dfs, got '" + algorithm + "'");
  search.algorithm = *parsed;
  const std::string planner = StringParam(params, "planner", "rrtconnect");
  if (planner == "rrtconnect") {
    options.planner.algorithm = PlannerAlgorithm::kRrtConnect;
  } else if (planner == "rrt") {
    options.planner.algorithm = PlannerAlgorithm::kRrt;
  } else {
    throw BadParam("planner", "expected rrtconnect or rrt, got '" + planner + "'");
  }
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  search.seed = UnsignedParam(params, "seed", search.seed, kMax);
  search.instance_seed = UnsignedParam(params, "instance_seed", search.instance_seed, kMax);
  search.max_configs = IntParam(params, "max_configs", search.max_configs);
  search.time_limit_s = NumberParam(params, "time_limit", search.time_limit_s);
  search.path_time_limit_s = NumberParam(params, "path_time_limit", search.path_time_limit_s);
  options.planner.max_validity_checks = static_cast<std::int64_t>(UnsignedParam(
      params, "path_checks", static_cast<std::uint64_t>(options.planner.max_validity_checks),
      static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())));
  search.pick_samples = IntParam(params, "pick_samples", search.pick_samples);
  search.place_samples = IntParam(params, "place_samples", search.place_samples);
  search.regrasp_samples = IntParam(params, "regrasp_samples", search.regrasp_samples);
  search.pour_samples = IntParam(params, "pour_samples", search.pour_samples);
  search.stack_samples = IntParam(params, "stack_samples", search.stack_samples);
  search.ik_alternatives = IntParam(params, "ik_alternatives", search.ik_alternatives);
  search.lookahead = !BoolParam(params, "no_lookahead", !search.lookahead);
  search.smooth = !BoolParam(params, "no_smooth", !search.smooth);
  search.Validate();
  return options;
}

RequestProblem LoadRequestProblem(const Json& params, const AllowedRoots* roots) {
  const bool scene_text = UsesText(params, "scene", "scene_yaml");
  const bool sequence_text = UsesText(params, "sequence", "sequence_text");
  std::vector<std::string> objects = StringListParam(params, "object");
  const auto checked = [&](const std::string& key, DataKind kind) {
    const std::string name = StringParam(params, key, "");
    if (roots != nullptr) roots->Check(ResolveDataFile(name, kind), key);
    return name;
  };
  if (!scene_text && !sequence_text) {
    // Both named: exactly what the command line loads.
    const std::string scene = checked("scene", DataKind::kScene);
    const std::string sequence = checked("sequence", DataKind::kSequence);
    Problem p = LoadProblem({.scene = scene, .sequence = sequence, .objects = objects});
    return {.scene = std::move(p.scene),
            .sequence = std::move(*p.sequence),
            .objects = std::move(objects)};
  }
  Scene scene = scene_text
                    ? SceneFromYaml(StringParam(params, "scene_yaml", ""), "<scene_yaml>", objects)
                    : LoadSceneWithOverrides(checked("scene", DataKind::kScene), objects);
  Sequence sequence =
      sequence_text
          ? ParseSequence(StringParam(params, "sequence_text", ""), "<sequence_text>", scene)
          : LoadSequence(
                ResolveDataFile(checked("sequence", DataKind::kSequence), DataKind::kSequence),
                scene);
  return {
      .scene = std::move(scene), .sequence = std::move(sequence), .objects = std::move(objects)};
}

MethodTable MakeMethods(const ServiceSetup& setup) {
  MethodTable methods;
  methods["filter"] = [setup](const Json& params, const RequestContext& context) {
    return FilterMethod(setup, params, context);
  };
  methods["solve"] = [setup](const Json& params, const RequestContext& context) {
    return SolveMethod(setup, params, context);
  };
  methods["plan"] = [setup](const Json& params, const RequestContext& context) {
    return PlanMethod(setup, params, context);
  };
  methods["robot_info"] = [setup](const Json& params, const RequestContext&) {
    return RobotInfoMethod(setup, params);
  };
  return methods;
}

}  // namespace ctamp::service
