#include "ctamp/reasoner/reasoner.h"

#include <fmt/format.h>

#include <chrono>

#include "ctamp/common/cpu_time.h"
#include "ctamp/common/error.h"
#include "ctamp/filter/filter.h"

namespace ctamp {

std::unique_ptr<RobotSetup> LoadRobotSetup(const std::filesystem::path& urdf,
                                           const std::filesystem::path& profile,
                                           const std::filesystem::path& maps_file,
                                           const KinmapOptions& kinmap_options) {
  return LoadRobotSetup(RobotFiles{.urdf = urdf, .profile = profile}, maps_file, kinmap_options);
}

std::unique_ptr<RobotSetup> LoadRobotSetup(const RobotFiles& files,
                                           const std::filesystem::path& maps_file,
                                           const KinmapOptions& kinmap_options) {
  RobotModel robot = LoadRobot(files);
  KinematicMaps maps = LoadOrBuildMaps(robot, kinmap_options, maps_file);
  auto setup = std::make_unique<RobotSetup>(
      RobotSetup{.robot = std::move(robot), .maps = std::move(maps), .ik = {}});
  // The solvers refer to the robot, so make them once it has its final address.
  for (Arm arm : kBothArms) setup->ik[Index(arm)] = MakeIkSolver(setup->robot, arm);
  return setup;
}

JointVector StartConfiguration(const RobotModel& robot, const Scene& scene, Arm arm) {
  const JointVector& q = scene.initial_q[Index(arm)];
  const ArmChain& chain = robot.arm(arm);
  if (q.isZero(0) && !chain.WithinLimits(q)) {
    return q.cwiseMax(chain.LowerLimits()).cwiseMin(chain.UpperLimits());
  }
  return q;
}

void FillArmData(const RobotModel& robot, const Scene& scene, SearchProblem* problem) {
  for (Arm arm : kBothArms) {
    const int a = Index(arm);
    problem->q_start[a] = StartConfiguration(robot, scene, arm);
    problem->q_home[a] = problem->q_start[a];
    problem->lower[a] = robot.arm(arm).LowerLimits();
    problem->upper[a] = robot.arm(arm).UpperLimits();
  }
}

SolveReport SolveSequence(const RobotSetup& setup, const Scene& scene, const Sequence& sequence,
                          const SolveOptions& options, const TraceSink& trace) {
  using Clock = std::chrono::steady_clock;
  options.search.Validate();
  const FclCollisionWorld world(setup.robot, scene, options.collision);
  RequireCollisionFreeInitialState(world, scene);
  const OmplPathPlanner planner(world, options.planner);

  SearchProblem problem;
  problem.scene = &scene;
  problem.sequence = &sequence;
  problem.ik = {setup.ik[0].get(), setup.ik[1].get()};
  problem.collision = &world;
  problem.planner = &planner;
  FillArmData(setup.robot, scene, &problem);

  SolveReport report;
  ConstraintNetwork network;
  double network_cpu_s = 0;
  const bool saf = UsesNetwork(options.search.algorithm);
  if (saf) {
    const Clock::time_point start = Clock::now();
    const double start_cpu_s = ThreadCpuSeconds();
    network = BuildNetwork(scene, sequence, options.network);
    report.network_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    network_cpu_s = ThreadCpuSeconds() - start_cpu_s;
    report.num_variables = static_cast<int>(network.variables.size());
    report.num_constraints = CountPaperRows(network);
    problem.network = &network;
    problem.bounds = &setup.maps;
  }
  report.result = Search(problem, options.search, trace);
  // The search has no robot model: a move_away step's pose is where its configuration puts
  // the TCP.
  for (PlanStep& step : report.result.steps) {
    if (sequence.actions[step.action].kind == ActionKind::kMoveAway) {
      step.X_WT = setup.robot.TcpPose(step.arm, step.q);
    }
  }
  SearchSummary& summary = report.result.summary;
  summary.overhead_s += report.network_time_s;
  summary.time_s += report.network_time_s;
  summary.cpu_time_s += network_cpu_s;
  if (saf && options.explain_rejection && summary.outcome == SearchOutcome::kRejected &&
      summary.samples == 0) {
    const Culprit culprit =
        FindCulprit(scene, sequence, setup.maps, options.network, options.search.filter);
    summary.culprit_action = culprit.action;
    summary.culprit_finals = culprit.finals;
    summary.culprit_final_line = culprit.final_line;
  }
  return report;
}

Culprit FindCulprit(const Scene& scene, const Sequence& sequence, const KinematicBounds& bounds,
                    const NetworkOptions& network_options, const FilterOptions& filter_options) {
  const int n = static_cast<int>(sequence.actions.size());
  Culprit culprit;
  int filterings = 0;
  culprit.action = FirstInconsistentPrefix(
      n,
      [&](int k) {
        ++filterings;
        return BuildNetworkPrefix(scene, sequence, k, network_options);
      },
      bounds, filter_options);
  if (culprit.action == n && !sequence.finals.empty()) {
    NetworkOptions no_finals = network_options;
    no_finals.include_finals = false;
    const ConstraintNetwork without = BuildNetwork(scene, sequence, no_finals);
    DomainList domains = InitialDomains(without);
    ++filterings;
    if (FilterDomainList(without, bounds, filter_options, &domains).consistent()) {
      // The first goal that, with those before it, leaves no consistent domain.
      const int m = static_cast<int>(sequence.finals.size());
      const int goal = FirstInconsistentPrefix(
          m,
          [&](int k) {
            ++filterings;
            NetworkOptions first_k = network_options;
            first_k.num_finals = k;
            return BuildNetwork(scene, sequence, first_k);
          },
          bounds, filter_options);
      CTAMP_DEMAND_MSG(goal > 0, "the network with every final goal is inconsistent");
      culprit = Culprit{.action = 0, .finals = true, .final_line = sequence.finals[goal - 1].line};
    }
  }
  culprit.filterings = filterings;
  return culprit;
}

std::vector<std::pair<std::string, std::string>> InitialStateCollisions(
    const FclCollisionWorld& world, const Scene& scene) {
  for (Arm arm : kBothArms) {
    const int given = scene.initial_q_size[Index(arm)];
    const int dofs = world.robot().arm(arm).dofs;
    if (given != 0 && given != dofs) {
      throw InputError(scene.file.string(), scene.initial_q_line[Index(arm)],
                       "initial_q." + std::string(ToString(arm)),
                       fmt::format("gives {} joint angles; the {} arm of robot '{}' has {}", given,
                                   ToString(arm), world.robot().name(), dofs));
    }
  }
  return world.CollidingPairs(InitialWorldState(scene));
}

void RequireCollisionFreeInitialState(const FclCollisionWorld& world, const Scene& scene) {
  const auto pairs = InitialStateCollisions(world, scene);
  if (pairs.empty()) return;
  std::string list;
  for (const auto& [a, b] : pairs) list += (list.empty() ? "" : ", ") + a + "/" + b;
  throw InputError(scene.file.string(), 0, "initial state",
                   "the initial state is in collision: " + list +
                       " (objects in their initial poses, the arms at initial_q; `ctamp scene "
                       "check` lists the scene)");
}

void RequireCollisionFreeInitialState(const RobotModel& robot, const Scene& scene) {
  const FclCollisionWorld world(robot, scene);
  RequireCollisionFreeInitialState(world, scene);
}

}  // namespace ctamp
