#include "ctamp/task/plan_problem.h"

#include <yaml-cpp/yaml.h>

#include "ctamp/common/error.h"
#include "ctamp/problem/problem.h"
#include "ctamp/task/domain.h"
#include "ctamp/task/goal.h"
#include "ctamp/task/planner.h"

namespace ctamp::task {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSpec = "PlanProblemSpec";

// One input of the spec: a file (a path or a shipped name) or inline text.
struct Input {
  const std::string& name;
  const std::optional<std::string>& text;
  bool given() const { return !name.empty() || text.has_value(); }
};

void RequireOne(const Input& input, const char* field, const char* text_field) {
  if (!input.name.empty() && input.text) {
    throw InputError(kSpec, 0, field,
                     std::string("give ") + field + " or " + text_field + ", not both");
  }
}

fs::path Checked(const PlanProblemSpec& spec, fs::path file, std::string_view field) {
  if (spec.check_file) spec.check_file(file, field);
  return file;
}

bool HasGoalKey(const std::string& yaml) {
  try {
    const YAML::Node root = YAML::Load(yaml);
    return root.IsMap() && root["goal"];
  } catch (const YAML::Exception&) {
    return false;  // ParseScene reported a malformed document already
  }
}

Goal LoadSpecGoal(const PlanProblemSpec& spec, const fs::path& scene_file, const Scene& scene) {
  if (spec.goal_yaml) return ParseGoal(*spec.goal_yaml, "<goal_yaml>", scene);
  if (!spec.goal.empty()) {
    return LoadGoal(Checked(spec, ResolveDataFile(spec.goal, DataKind::kProblem), "goal"), scene);
  }
  const bool has_goal = spec.scene_yaml ? HasGoalKey(*spec.scene_yaml) : HasGoalSection(scene_file);
  if (!has_goal) {
    throw InputError(scene_file.string(), 0, "goal",
                     "the scene has no goal: section; give a goal file (docs/planning.md)");
  }
  return spec.scene_yaml ? ParseGoal(*spec.scene_yaml, scene_file, scene)
                         : LoadGoal(scene_file, scene);
}

}  // namespace

fs::path ResolveSceneOrProblem(const std::string& name_or_path) {
  const fs::path problem = ResolveDataFile(name_or_path, DataKind::kProblem);
  std::error_code ec;
  if (fs::exists(problem, ec)) return problem;
  return ResolveDataFile(name_or_path, DataKind::kScene);
}

PlanProblem LoadPlanProblem(const PlanProblemSpec& spec) {
  const Input scene{spec.scene, spec.scene_yaml};
  const Input goal{spec.goal, spec.goal_yaml};
  const Input domain{spec.domain, spec.domain_text};
  const Input problem{spec.problem, spec.problem_text};
  RequireOne(scene, "scene", "scene_yaml");
  RequireOne(goal, "goal", "goal_yaml");
  RequireOne(domain, "domain", "domain_text");
  RequireOne(problem, "problem", "problem_text");
  const bool pddl_input = domain.given() || problem.given();
  if (pddl_input && !(domain.given() && problem.given())) {
    throw InputError(kSpec, 0, domain.given() ? "problem" : "domain",
                     "a PDDL domain and problem go together");
  }
  if (pddl_input && goal.given()) {
    throw InputError(kSpec, 0, "goal", "the goal of a PDDL problem is in the problem file");
  }
  if (!pddl_input && !scene.given()) {
    throw InputError(kSpec, 0, "scene", "plan needs a scene, or a PDDL domain and problem");
  }
  if (!scene.given() && !spec.objects.empty()) {
    throw InputError(kSpec, 0, "objects", "object overrides need a scene");
  }

  PlanProblem out;
  if (spec.scene_yaml) {
    out.scene_file = "<scene_yaml>";
    out.scene = SceneFromYaml(*spec.scene_yaml, out.scene_file.string(), spec.objects);
  } else if (!spec.scene.empty()) {
    out.scene_file = Checked(spec, ResolveSceneOrProblem(spec.scene), "scene");
    out.scene = LoadSceneWithOverrides(out.scene_file.string(), spec.objects);
  }
  if (pddl_input) {
    out.domain = spec.domain_text
                     ? pddl::ParseDomain(*spec.domain_text, "<domain_text>")
                     : pddl::LoadDomain(Checked(spec, fs::path(spec.domain), "domain"));
    out.problem =
        spec.problem_text
            ? pddl::ParseProblem(*spec.problem_text, "<problem_text>", out.domain)
            : pddl::LoadProblem(Checked(spec, fs::path(spec.problem), "problem"), out.domain);
  } else {
    out.domain = MakeDomain();
    out.problem = MakeProblem(*out.scene, LoadSpecGoal(spec, out.scene_file, *out.scene));
  }
  out.task = pddl::Ground(out.domain, out.problem);
  return out;
}

LoopResult RunPlanProblem(const PlanProblem& problem, const RobotSetup* setup, LoopOptions options,
                          const TraceSink& search_trace) {
  // The baseline loop is the loop without constraints: DFS never filters.
  if (options.solve.search.algorithm == Algorithm::kDfs) {
    options.plan.prefix_filter = false;
    options.plan.prefix_filter_by_search = false;
  }
  if (options.solve.search.interrupt == nullptr) {
    options.solve.search.interrupt = options.plan.interrupt;
  }
  options.plan.Validate();
  options.solve.search.Validate();
  if (problem.scene) {
    CTAMP_DEMAND_MSG(setup != nullptr, "a plan with a scene needs a robot setup");
    return RunPlanningLoop(problem.task, *problem.scene, *setup, options, search_trace);
  }
  LoopResult result;
  result.plan = Plan(problem.task, nullptr, options.plan);
  for (int a : result.plan.plan) {
    result.plan_text.push_back(pddl::PlanText(problem.task.actions[a]));
  }
  return result;
}

}  // namespace ctamp::task
