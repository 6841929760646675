// RRTConnect and RRT from OmplPathPlanner in a fake 7-D world: obstacles are boxes in the
// arm's joint space, as a cluttered workspace produces (they constrain two or three of the
// proximal joints and span the distal ones). The argument is the number of boxes. Each
// iteration plans a different problem of a fixed, seeded set of 64; counters report the
// median and 90th percentile per call, the fraction solved (within 1 s, 2 s for RRT; some
// problems with many boxes have no solution) and the validity checks per call. A box check
// costs nanoseconds, so times here are OMPL's own cost; with a real collision checker add
// checks x the cost of one check.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <numbers>
#include <random>

#include "ctamp/collision/fcl_world.h"
#include "ctamp/motion/joint_box_checker.h"
#include "ctamp/motion/ompl_path_planner.h"
#include "ctamp/motion/smoothing.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;

struct Problem {
  JointVector from, to;
};

struct World {
  std::vector<JointBox> boxes;
  std::vector<Problem> problems;
};

// `obstacles` boxes, each of side 0.8..1.6 rad in 2 or 3 of joints 0..3 and full range
// elsewhere; 64 start/goal pairs, both free, at least 3 rad apart.
World MakeWorld(int obstacles, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> side(0.8, 1.6);
  std::vector<JointBox> boxes;
  for (int k = 0; k < obstacles; ++k) {
    JointBox box{.lo = JointVector::Constant(-10), .hi = JointVector::Constant(10)};
    std::vector<int> joints = {0, 1, 2, 3};
    std::shuffle(joints.begin(), joints.end(), rng);
    const int constrained = 2 + static_cast<int>(rng() % 2);
    for (int j = 0; j < constrained; ++j) {
      const double c = angle(rng), h = side(rng) / 2;
      box.lo[joints[j]] = c - h;
      box.hi[joints[j]] = c + h;
    }
    boxes.push_back(box);
  }
  World world{boxes, {}};
  const JointBoxChecker checker(Arm::kLeft, boxes);
  const auto random_free = [&] {
    for (;;) {
      JointVector q;
      for (int i = 0; i < kArmDofs; ++i) q[i] = angle(rng);
      if (!checker.InCollision(q)) return q;
    }
  };
  while (world.problems.size() < 64) {
    const Problem p{random_free(), random_free()};
    if ((p.to - p.from).norm() >= 3.0) world.problems.push_back(p);
  }
  return world;
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

void RunPlanner(benchmark::State& state, PlannerAlgorithm algorithm, double resolution,
                bool straight, double time_limit_s) {
  const World world = MakeWorld(static_cast<int>(state.range(0)), 7);
  const JointBoxChecker checker(Arm::kLeft, world.boxes);
  const OmplPathPlanner planner(
      checker,
      {.algorithm = algorithm, .validity_resolution = resolution, .try_straight_line = straight});
  std::vector<double> times_ms;
  std::int64_t solved = 0, checks = 0, straight_lines = 0, i = 0;
  for (auto _ : state) {
    const Problem& p = world.problems[i++ % world.problems.size()];
    const PathResult r = planner.PlanPath({.q_start = p.from,
                                           .q_goal = p.to,
                                           .lower = JointVector::Constant(-kPi),
                                           .upper = JointVector::Constant(kPi),
                                           .time_limit_s = time_limit_s,
                                           .seed = 1});
    times_ms.push_back(r.planning_time_s * 1e3);
    solved += r.solved();
    straight_lines += r.straight_line;
    checks += r.validity_checks;
  }
  const double n = static_cast<double>(times_ms.size());
  state.counters["median_ms"] = Percentile(times_ms, 0.5);
  state.counters["p90_ms"] = Percentile(times_ms, 0.9);
  state.counters["solved_pct"] = 100.0 * solved / n;
  state.counters["straight_pct"] = 100.0 * straight_lines / n;
  state.counters["checks"] = checks / n;
}

void BM_RrtConnect(benchmark::State& state) {
  RunPlanner(state, PlannerAlgorithm::kRrtConnect, 0.005, true, 1.0);
}
void BM_RrtConnectNoStraightLine(benchmark::State& state) {
  RunPlanner(state, PlannerAlgorithm::kRrtConnect, 0.005, false, 1.0);
}
void BM_RrtConnectResolution1pct(benchmark::State& state) {
  RunPlanner(state, PlannerAlgorithm::kRrtConnect, 0.01, true, 1.0);
}
void BM_Rrt(benchmark::State& state) {
  RunPlanner(state, PlannerAlgorithm::kRrt, 0.005, true, 2.0);
}

void BM_SmoothPath(benchmark::State& state) {
  const World world = MakeWorld(static_cast<int>(state.range(0)), 7);
  const JointBoxChecker checker(Arm::kLeft, world.boxes);
  const OmplPathPlanner planner(checker, {.try_straight_line = false});
  std::vector<JointPath> paths;
  for (const Problem& p : world.problems) {
    PathResult r = planner.PlanPath({.q_start = p.from,
                                     .q_goal = p.to,
                                     .lower = JointVector::Constant(-kPi),
                                     .upper = JointVector::Constant(kPi),
                                     .time_limit_s = 1,
                                     .seed = 1});
    if (r.solved()) paths.push_back(std::move(r.waypoints));
  }
  const JointValidityFn valid = MakeArmValidity(checker, WorldState{}, Arm::kLeft);
  double ratio = 0;
  std::int64_t i = 0;
  for (auto _ : state) {
    const JointPath& path = paths[i++ % paths.size()];
    const SmoothingSummary s = SmoothPath(path, valid, JointVector::Constant(-kPi),
                                          JointVector::Constant(kPi), {.seed = 1});
    ratio += s.length_after / s.length_before;
  }
  state.counters["length_ratio"] = ratio / static_cast<double>(i);
}

// The shipped robot in a shipped scene with FCL (FclCollisionWorld): the left arm between 64
// random collision-free configurations within its joint limits (seeded), everything else as
// in the scene's initial state. Random configurations are farther apart than the search's
// motions, so this is a harder problem than the experiments' paths.
void BM_RrtConnectScene(benchmark::State& state, const char* scene_file) {
  const RobotModel robot = RobotModel::LoadDefault();
  const Scene scene = LoadScene(std::string(CTAMP_DATA_DIR) + "/scenes/" + scene_file);
  const FclCollisionWorld world(robot, scene);
  const WorldState initial = InitialWorldState(scene);
  const ArmChain& arm = robot.arm(Arm::kLeft);
  const JointVector lower = arm.LowerLimits(), upper = arm.UpperLimits();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const auto random_free = [&] {
    for (;;) {
      JointVector q;
      for (int i = 0; i < kArmDofs; ++i) q[i] = lower[i] + (upper[i] - lower[i]) * u(rng);
      WorldState s = initial;
      s.q[Index(Arm::kLeft)] = q;
      if (!world.InCollision(s)) return q;
    }
  };
  std::vector<Problem> problems;
  while (problems.size() < 64) problems.push_back({random_free(), random_free()});
  const OmplPathPlanner planner(world);
  std::vector<double> times_ms;
  std::int64_t solved = 0, checks = 0, straight_lines = 0, i = 0;
  for (auto _ : state) {
    const Problem& p = problems[i++ % problems.size()];
    const PathResult r = planner.PlanPath({.arm = Arm::kLeft,
                                           .q_start = p.from,
                                           .q_goal = p.to,
                                           .world = initial,
                                           .lower = lower,
                                           .upper = upper,
                                           .time_limit_s = 1.0,
                                           .seed = 1});
    times_ms.push_back(r.planning_time_s * 1e3);
    solved += r.solved();
    straight_lines += r.straight_line;
    checks += r.validity_checks;
  }
  const double n = static_cast<double>(times_ms.size());
  state.counters["median_ms"] = Percentile(times_ms, 0.5);
  state.counters["p90_ms"] = Percentile(times_ms, 0.9);
  state.counters["solved_pct"] = 100.0 * solved / n;
  state.counters["straight_pct"] = 100.0 * straight_lines / n;
  state.counters["checks"] = checks / n;
}
BENCHMARK_CAPTURE(BM_RrtConnectScene, pick_place, "pick_place.yaml")
    ->Iterations(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RrtConnectScene, stacking, "stacking.yaml")
    ->Iterations(64)
    ->Unit(benchmark::kMillisecond);

BENCHMARK(BM_RrtConnect)
    ->Arg(0)
    ->Arg(24)
    ->Arg(48)
    ->Arg(96)
    ->Iterations(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RrtConnectNoStraightLine)
    ->Arg(24)
    ->Arg(48)
    ->Iterations(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RrtConnectResolution1pct)
    ->Arg(24)
    ->Arg(48)
    ->Iterations(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rrt)->Arg(24)->Arg(48)->Iterations(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SmoothPath)->Arg(24)->Arg(48)->Iterations(64)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctamp
