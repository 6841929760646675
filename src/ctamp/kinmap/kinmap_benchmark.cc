// Kinematic-map benchmarks: build throughput (cells per second) on the fake arm and on the
// default robot with the exact analytic IK, Linearize calls per second, and the load of the
// default robot's map file with its checksum.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>

#include "ctamp/kinmap/binary_io.h"
#include "ctamp/kinmap/build_maps.h"
#include "ctamp/kinmap/fake_arm_ik.h"
#include "ctamp/kinmap/kinematic_maps.h"
#include "ctamp/kinmap/robot_maps.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp {
namespace {

const RobotModel& Robot() {
  static const RobotModel robot = RobotModel::LoadDefault();
  return robot;
}

// One pair of the default robot at 5 cm / 0.1 rad, with 1 or 2 threads: cells/s is the figure
// that scales to the full build (12 tested pairs x 2 arms).
void BM_BuildOnePairDefaultRobot(benchmark::State& state) {
  const KinmapOptions options{.resolution = 0.05,
                              .angle_step = 0.1,
                              .pairs = {"top/Oz1"},
                              .threads = static_cast<int>(state.range(0)),
                              .progress = false};
  KinmapSummary summary;
  for (auto _ : state) {
    benchmark::DoNotOptimize(BuildKinematicMaps(Robot(), options, &summary));
  }
  state.counters["cells_per_s"] = benchmark::Counter(
      static_cast<double>(summary.cell_tests) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["ik_calls_per_s"] = benchmark::Counter(
      static_cast<double>(summary.ik_calls) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BuildOnePairDefaultRobot)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One exact existence test of the default robot's analytic IK on poses of the top/Oz1 map.
void BM_AnalyticIkHasSolution(benchmark::State& state) {
  const auto ik = MakeIkSolver(Robot(), Arm::kLeft);
  const MapPair pair = *FindMapPair("top/Oz1");
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::Isometry3d> poses(1024, Eigen::Isometry3d::Identity());
  for (auto& X : poses) {
    X.linear() = pair.RotationAt(-3.14 + 6.28 * unit(rng));
    X.translation() =
        Eigen::Vector3d(0.2 + 0.7 * unit(rng), -0.3 + 0.9 * unit(rng), 0.8 + 0.8 * unit(rng));
  }
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ik->HasSolution(poses[i++ & 1023]));
}
BENCHMARK(BM_AnalyticIkHasSolution);

const KinematicMaps& FakeMaps() {
  static const KinematicMaps maps = BuildKinematicMaps(FakeArmSetups(true), "fake", "id",
                                                       {.resolution = 0.05,
                                                        .angle_step = 0.2,
                                                        .pairs = {"top/Oz1"},
                                                        .threads = 2,
                                                        .progress = false});
  return maps;
}

// The same maps saved and loaded again: cells read from the mapped file, each chunk checked
// on first use (format version 4).
const KinematicMaps& LoadedFakeMaps() {
  static const KinematicMaps maps = [] {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / "ctamp_kinmap_benchmark.ctkm";
    FakeMaps().Save(path);
    KinematicMaps loaded = KinematicMaps::Load(path);
    std::filesystem::remove(path);  // the mapping stays
    return loaded;
  }();
  return maps;
}

// Linearize on random boxes of edge range(0) mm inside the fake arm's workspace; range(1) = 1:
// on the loaded maps (the check of each call's chunks included).
void BM_Linearize(benchmark::State& state) {
  const KinematicMaps& maps = state.range(1) != 0 ? LoadedFakeMaps() : FakeMaps();
  const double edge = state.range(0) / 1000.0;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Box3> boxes(1024);
  for (Box3& b : boxes) {
    const Eigen::Vector3d c(0.2 + 0.3 * unit(rng), 0.1 + 0.3 * unit(rng), 1.1 + 0.3 * unit(rng));
    b.lo = c.array() - edge / 2;
    b.hi = c.array() + edge / 2;
  }
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(maps.Linearize(Arm::kLeft, "top/Oz1", boxes[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Linearize)->ArgsProduct({{20, 100, 300, 1000}, {0, 1}});

// KinematicMaps::Load of the default robot's cached map file (5 cm / 0.1 rad, 24 MB; built by
// any command that needs it), from the page cache: the header's checksum and fields, the
// identity check, the arrays' views (version 4: no cell is read).
void BM_LoadDefaultRobotMaps(benchmark::State& state) {
  const std::filesystem::path path = MapCachePath(Robot(), {});
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("no cached maps at " + path.string()).c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(KinematicMaps::Load(path, Robot().identity()));
  state.SetBytesProcessed(state.iterations() *
                          static_cast<std::int64_t>(std::filesystem::file_size(path)));
}
BENCHMARK(BM_LoadDefaultRobotMaps)->Unit(benchmark::kMillisecond)->UseRealTime();

// The two checksums of the map file over 24 MB: format version 2's CRC-32 (zlib) and version
// 3's XXH3-64.
std::string MapSizedBytes() {
  std::string bytes(24 << 20, '\0');
  std::mt19937_64 rng(2);
  for (char& c : bytes) c = static_cast<char>(rng());
  return bytes;
}

void BM_ChecksumCrc32(benchmark::State& state) {
  const std::string bytes = MapSizedBytes();
  for (auto _ : state) benchmark::DoNotOptimize(binary_io::Crc32(bytes.data(), bytes.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_ChecksumCrc32)->Unit(benchmark::kMillisecond);

void BM_ChecksumXxh3(benchmark::State& state) {
  const std::string bytes = MapSizedBytes();
  for (auto _ : state) benchmark::DoNotOptimize(binary_io::Xxh3(bytes.data(), bytes.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_ChecksumXxh3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctamp
