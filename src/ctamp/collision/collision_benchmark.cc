// Collision checks in the shipped pick-and-place scene (target: < 20 µs per full check,
// docs/INTERPRETATIONS.md). Each benchmark cycles through 256 different random configurations so
// that the per-arm pose cache of FclCollisionWorld never hits.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "ctamp/collision/fcl_world.h"

namespace ctamp {
namespace {

struct Fixture {
  RobotModel robot = RobotModel::LoadDefault();
  Scene scene = LoadScene(std::filesystem::path(CTAMP_DATA_DIR) / "scenes" / "pick_place.yaml");
  FclCollisionWorld world{robot, scene};
  std::vector<WorldState> free_states;
  std::vector<WorldState> colliding_states;

  Fixture() {
    std::mt19937 rng(42);
    while (free_states.size() < 256 || colliding_states.size() < 256) {
      WorldState s = InitialWorldState(scene);
      for (Arm a : kBothArms) {
        for (int j = 0; j < kArmDofs; ++j) {
          const ArmJoint& joint = robot.arm(a).joints[j];
          s.q[Index(a)][j] = std::uniform_real_distribution<double>(joint.lower, joint.upper)(rng);
        }
      }
      auto& bucket = world.InCollision(s) ? colliding_states : free_states;
      if (bucket.size() < 256) bucket.push_back(s);
    }
  }
};

Fixture& Get() {
  static Fixture f;
  return f;
}

void BM_FullCheckFree(benchmark::State& st) {
  Fixture& f = Get();
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.world.InCollision(f.free_states[i++ & 255]));
  }
}
BENCHMARK(BM_FullCheckFree);

void BM_FullCheckColliding(benchmark::State& st) {
  Fixture& f = Get();
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.world.InCollision(f.colliding_states[i++ & 255]));
  }
}
BENCHMARK(BM_FullCheckColliding);

/// The motion planner's check: the left arm moves, the right arm stays where it is.
void BM_LeftArmCheckFree(benchmark::State& st) {
  Fixture& f = Get();
  std::vector<WorldState> states = f.free_states;
  for (WorldState& s : states) s.q[1] = states[0].q[1];
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.world.ArmInCollision(states[i++ & 255], Arm::kLeft));
  }
}
BENCHMARK(BM_LeftArmCheckFree);

/// Two threads checking concurrently on the same world.
void BM_FullCheckFreeTwoThreads(benchmark::State& st) {
  Fixture& f = Get();
  std::size_t i = st.thread_index() * 128;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.world.InCollision(f.free_states[i++ & 255]));
  }
}
BENCHMARK(BM_FullCheckFreeTwoThreads)->Threads(2)->UseRealTime();

/// The same checks on the mesh test robot (tests/data/robots/mesh_torso: every primitive of
/// the default robot as a mesh), its meshes as FCL BVH models or as convex hulls.
struct MeshFixture {
  RobotModel robot;
  Scene scene = LoadScene(std::filesystem::path(CTAMP_DATA_DIR) / "scenes" / "pick_place.yaml");
  FclCollisionWorld world;
  std::vector<WorldState> free_states;

  static RobotModel Load() {
    const auto dir = std::filesystem::path(CTAMP_DATA_DIR) / ".." / "tests" / "data" / "robots";
    return RobotModel::Load(dir / "mesh_torso" / "mesh_torso.urdf",
                            dir / "mesh_torso" / "mesh_torso.profile.yaml",
                            {.mesh_paths = {.package_paths = {dir}}});
  }

  explicit MeshFixture(FclWorldOptions::Meshes meshes)
      : robot(Load()), world(robot, scene, {.meshes = meshes}) {
    std::mt19937 rng(42);
    while (free_states.size() < 256) {
      WorldState s = InitialWorldState(scene);
      for (Arm a : kBothArms) s.q[Index(a)] = robot.arm(a).RandomWithinLimits(&rng);
      if (!world.InCollision(s)) free_states.push_back(s);
    }
  }
};

void BM_MeshFullCheckFree(benchmark::State& st) {
  static MeshFixture bvh(FclWorldOptions::Meshes::kBvh);
  static MeshFixture hull(FclWorldOptions::Meshes::kConvexHull);
  MeshFixture& f = st.range(0) == 0 ? bvh : hull;
  st.SetLabel(st.range(0) == 0 ? "bvh" : "convex hull");
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.world.InCollision(f.free_states[i++ & 255]));
  }
}
BENCHMARK(BM_MeshFullCheckFree)->Arg(0)->Arg(1);

void BM_MeshLeftArmCheckFree(benchmark::State& st) {
  static MeshFixture bvh(FclWorldOptions::Meshes::kBvh);
  static MeshFixture hull(FclWorldOptions::Meshes::kConvexHull);
  MeshFixture& f = st.range(0) == 0 ? bvh : hull;
  st.SetLabel(st.range(0) == 0 ? "bvh" : "convex hull");
  std::vector<WorldState> states = f.free_states;
  for (WorldState& s : states) s.q[1] = states[0].q[1];
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.world.ArmInCollision(states[i++ & 255], Arm::kLeft));
  }
}
BENCHMARK(BM_MeshLeftArmCheckFree)->Arg(0)->Arg(1);

}  // namespace
}  // namespace ctamp
