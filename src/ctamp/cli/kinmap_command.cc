// `ctamp kinmap build|info|check|export|plot`: kinematic maps (§V-E), docs/cli/kinmap.md.

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ctamp/cli/command.h"
#include "ctamp/cli/inputs.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/common/shard.h"
#include "ctamp/kinmap/check_maps.h"
#include "ctamp/kinmap/kinematic_maps.h"
#include "ctamp/kinmap/map_shards.h"
#include "ctamp/kinmap/robot_maps.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/robot_model.h"

namespace ctamp::cli {
namespace {

Arm ParseArmOption(const std::string& text) {
  const std::optional<Arm> arm = ParseArm(text);
  if (!arm) throw InputError("--arm", 0, "arm", "expected left or right, got '" + text + "'");
  return *arm;
}

int PairOrThrow(const KinematicMaps& maps, const std::string& name) {
  const int index = maps.PairIndex(name);
  if (index < 0) {
    std::string known;
    for (const MapPair& p : maps.pairs()) known += (known.empty() ? "" : ", ") + p.name;
    throw InputError("--pair", 0, "pair",
                     "no map pair '" + name + "' (the file has: " + known + ")");
  }
  return index;
}

std::string ArmName(Arm a) { return a == Arm::kLeft ? "left" : "right"; }

nlohmann::json InfoJson(const KinematicMaps& maps, const std::filesystem::path& file) {
  nlohmann::json j;
  j["file"] = file.string();
  j["format_version"] = maps.format_version();
  j["robot"] = maps.robot_name();
  j["robot_identity"] = maps.robot_identity();
  j["resolution"] = maps.resolution();
  j["angle_step"] = maps.angle_step();
  j["angle_samples"] = AngleSampleCount(maps.angle_step());
  j["build_time_s"] = maps.build_time_s();
  for (Arm a : kBothArms) {
    const ArmMaps& am = maps.arm(a);
    nlohmann::json arm;
    arm["grid_origin"] = {am.grid.origin.x(), am.grid.origin.y(), am.grid.origin.z()};
    arm["grid_size"] = {am.grid.size.x(), am.grid.size.y(), am.grid.size.z()};
    arm["cells"] = am.grid.CellCount();
    arm["shoulder"] = {am.p_W_shoulder.x(), am.p_W_shoulder.y(), am.p_W_shoulder.z()};
    arm["reach"] = am.reach;
    j["arms"][ArmName(a)] = arm;
  }
  for (std::size_t p = 0; p < maps.pairs().size(); ++p) {
    const MapPair& mp = maps.pairs()[p];
    nlohmann::json pair;
    pair["name"] = mp.name;
    pair["axis"] = {mp.axis.x(), mp.axis.y(), mp.axis.z()};
    for (Arm a : kBothArms) {
      pair["reachable_cells"][ArmName(a)] = maps.map(a, static_cast<int>(p)).ReachableCount();
    }
    j["pairs"].push_back(pair);
  }
  return j;
}

void PrintInfo(const KinematicMaps& maps, const std::filesystem::path& file) {
  std::printf("file:        %s\n", file.string().c_str());
  std::printf("format:      version %u\n", maps.format_version());
  std::printf("robot:       %s (identity %s)\n", maps.robot_name().c_str(),
              maps.robot_identity().c_str());
  std::printf("resolution:  %.4f m, angle step %.5f rad (%d samples)\n", maps.resolution(),
              maps.angle_step(), AngleSampleCount(maps.angle_step()));
  std::printf("build time:  %.2f s\n", maps.build_time_s());
  for (Arm a : kBothArms) {
    const ArmMaps& am = maps.arm(a);
    std::printf("%-5s arm:   %d x %d x %d cells, reach %.3f m around (%.3f, %.3f, %.3f)\n",
                ArmName(a).c_str(), am.grid.size.x(), am.grid.size.y(), am.grid.size.z(), am.reach,
                am.p_W_shoulder.x(), am.p_W_shoulder.y(), am.p_W_shoulder.z());
  }
  std::printf("%-12s %-12s %8s %8s\n", "pair", "axis", "left", "right");
  for (std::size_t p = 0; p < maps.pairs().size(); ++p) {
    const MapPair& mp = maps.pairs()[p];
    std::printf("%-12s (%+.0f,%+.0f,%+.0f) %8d %8d\n", mp.name.c_str(), mp.axis.x(), mp.axis.y(),
                mp.axis.z(), maps.map(Arm::kLeft, static_cast<int>(p)).ReachableCount(),
                maps.map(Arm::kRight, static_cast<int>(p)).ReachableCount());
  }
}

nlohmann::json CountsJson(const CheckCounts& c) {
  return {{"samples", c.samples},
          {"feasible", c.feasible},
          {"violations_cells", c.violations_cells},
          {"violations_linear", c.violations_linear},
          {"rate_cells", c.CellRate()},
          {"rate_linear", c.LinearRate()}};
}

// The slice z of one map as CSV rows x,y,reachable,gamma_min,gamma_max.
void WriteCsv(const KinematicMaps& maps, Arm arm, int pair, std::FILE* out,
              std::optional<int> layer) {
  const ArmMaps& am = maps.arm(arm);
  const KinematicMap& m = maps.map(arm, pair);
  std::fprintf(out, "x,y,z,reachable,gamma_min,gamma_max\n");
  for (int c = 0; c < am.grid.CellCount(); ++c) {
    if (layer && am.grid.Coords(c).z() != *layer) continue;
    const Eigen::Vector3d p = am.grid.Centre(c);
    if (m.reachable[c]) {
      std::fprintf(out, "%.4f,%.4f,%.4f,1,%.9g,%.9g\n", p.x(), p.y(), p.z(), m.gamma_min[c],
                   m.gamma_max[c]);
    } else {
      std::fprintf(out, "%.4f,%.4f,%.4f,0,nan,nan\n", p.x(), p.y(), p.z());
    }
  }
}

std::filesystem::path FindPlotScript() {
  const std::filesystem::path data = DataDir();
  for (const std::filesystem::path& candidate :
       {data.parent_path() / "scripts" / "plot_kinmap.py", data / "scripts" / "plot_kinmap.py"}) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  throw InputError("plot_kinmap.py", 0, "",
                   "the plot script is not installed (looked beside " + data.string() + ")");
}

// Debian's interpreter, which has python3-matplotlib, unless $CTAMP_PYTHON names another; a
// python3 first in PATH (pyenv, venv) often lacks matplotlib.
std::string PythonInterpreter() {
  if (const char* env = std::getenv("CTAMP_PYTHON"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  if (std::filesystem::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// The map file of a command: FILE, or when it is omitted the cache file that `solve` and
// `kinmap build` use for the robot (the default robot without one) at the default resolution
// (MapCachePath).
std::string MapFileArg(const std::string& file, const RobotModel* robot_or_default = nullptr) {
  if (!file.empty()) return file;
  std::optional<RobotModel> default_robot;
  const RobotModel& robot =
      robot_or_default ? *robot_or_default : default_robot.emplace(RobotModel::LoadDefault());
  const std::filesystem::path path = MapCachePath(robot, KinmapOptions{});
  if (!std::filesystem::exists(path)) {
    throw InputError(path.string(), 0, "FILE",
                     "no kinematic maps of robot " + robot.name() +
                         " in the cache yet: `ctamp kinmap build` (or any solve) makes them, or "
                         "name a map file");
  }
  return path.string();
}

}  // namespace

void AddKinmapCommand(CLI::App& app) {
  constexpr const char* kDefaultMapHelp =
      "map file (default: the cached maps of the default robot)";
  CLI::App* kinmap = app.add_subcommand("kinmap", "build, inspect, check and plot kinematic maps");
  kinmap->require_subcommand(1);

  // build
  {
    auto* sub = kinmap->add_subcommand("build", "build the kinematic maps of a robot");
    auto robot_files = std::make_shared<RobotFiles>();
    auto options = std::make_shared<KinmapOptions>();
    auto out = std::make_shared<std::string>();
    auto quiet = std::make_shared<bool>(false);
    auto json = std::make_shared<bool>(false);
    auto shard = std::make_shared<std::string>();
    AddRobotOptions(sub, robot_files.get());
    sub->add_option("--resolution", options->resolution, "cell edge, metres")
        ->capture_default_str();
    sub->add_option("--angle-step", options->angle_step, "angle step, radians")
        ->capture_default_str();
    sub->add_option("--threads", options->threads, "worker threads (0: all cores)")
        ->capture_default_str();
    sub->add_option("--pair", options->pairs, "build only these pairs (repeatable)");
    sub->add_option("--out", *out, "map file (default: the cache path)");
    sub->add_option("--shard", *shard,
                    "K/N: build only the K-th (0-based) of N slices of the work (by arm and "
                    "pair) into the shard file --out, for `kinmap merge` (docs/cluster.md)");
    sub->add_flag("--quiet", *quiet, "no progress bar");
    sub->add_flag("--json", *json, "print the summary as JSON");
    SetAction(sub, [=] {
      options->progress = !*quiet;
      if (!shard->empty()) {
        const Shard slice = ParseShard(*shard);
        if (out->empty()) throw InputError("--out", 0, "", "--shard needs --out FILE");
        options->Validate();
        InstallInterruptHandler();
        options->interrupt = &InterruptFlag();
        const RobotModel robot = LoadRobotFiles(*robot_files);
        const KinematicMapShard part = BuildKinematicMapShard(robot, *options, slice);
        SaveMapShard(part, *out);
        std::printf(
            "built shard %s: %zu of the build's units in %.2f s (%lld cell tests)\nwrote %s\n",
            slice.ToString().c_str(), part.units.size(), part.build_time_s,
            static_cast<long long>(part.cell_tests), out->c_str());
        return kExitOk;
      }
      // Ctrl-C stops the build (InterruptedError, exit 130) before anything is written; Save
      // writes a temporary file and renames it, so no half-written map is ever left.
      InstallInterruptHandler();
      options->interrupt = &InterruptFlag();
      const RobotModel robot = LoadRobotFiles(*robot_files);
      const std::filesystem::path path =
          out->empty() ? MapCachePath(robot, *options) : std::filesystem::path(*out);
      KinmapSummary summary;
      const KinematicMaps maps = BuildKinematicMaps(robot, *options, &summary);
      maps.Save(path);
      if (*json) {
        nlohmann::json j{{"file", path.string()},
                         {"robot", robot.name()},
                         {"pairs", summary.pairs},
                         {"threads", summary.threads},
                         {"build_time_s", summary.build_time_s},
                         {"cells", summary.cells},
                         {"cells_in_reach", summary.cells_in_reach},
                         {"cell_tests", summary.cell_tests},
                         {"cells_per_s", summary.CellsPerSecond()},
                         {"angle_tests", summary.angle_tests},
                         {"ik_calls", summary.ik_calls},
                         {"reachable_cells", summary.reachable_cells}};
        std::printf("%s\n", j.dump(2).c_str());
      } else {
        std::printf("%s\nwrote %s\n", summary.BriefReport().c_str(), path.string().c_str());
      }
      return kExitOk;
    });
  }

  // merge
  {
    auto* sub = kinmap->add_subcommand(
        "merge", "merge the shard files of one map build (build --shard K/N) into a map file");
    auto robot_files = std::make_shared<RobotFiles>();
    auto files = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    AddRobotOptions(sub, robot_files.get());
    sub->add_option("FILE", *files, "the shard files, every shard once")->required();
    sub->add_option("--out", *out, "map file (default: the cache path)");
    SetAction(sub, [=] {
      const RobotModel robot = LoadRobotFiles(*robot_files);
      std::vector<std::filesystem::path> paths(files->begin(), files->end());
      KinmapSummary summary;
      const KinematicMaps maps = MergeMapShardFiles(robot, paths, &summary);
      const std::filesystem::path path =
          out->empty() ? MapCachePath(robot, {.resolution = maps.resolution(),
                                              .angle_step = LoadMapShard(paths[0]).angle_step})
                       : std::filesystem::path(*out);
      maps.Save(path);
      std::printf("merged %zu shards: %s\nwrote %s\n", paths.size(), summary.BriefReport().c_str(),
                  path.string().c_str());
      return kExitOk;
    });
  }

  // info
  {
    auto* sub = kinmap->add_subcommand("info", "describe a map file");
    auto file = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    sub->add_option("FILE", *file, kDefaultMapHelp);
    sub->add_flag("--json", *json, "machine-readable output");
    SetAction(sub, [=] {
      const std::string path = MapFileArg(*file);
      const KinematicMaps maps = KinematicMaps::Load(path);
      if (*json) {
        std::printf("%s\n", InfoJson(maps, path).dump(2).c_str());
      } else {
        PrintInfo(maps, path);
      }
      return kExitOk;
    });
  }

  // check
  {
    auto* sub = kinmap->add_subcommand(
        "check",
        "count conservativeness violations against the exact IK (exit 1 if any at centres)");
    auto file = std::make_shared<std::string>();
    auto robot_files = std::make_shared<RobotFiles>();
    auto options = std::make_shared<CheckOptions>();
    auto json = std::make_shared<bool>(false);
    sub->add_option("FILE", *file, "map file (default: the cached maps of the robot)");
    AddRobotOptions(sub, robot_files.get());
    sub->add_option("--samples", options->samples, "random poses at cell centres (and as many off)")
        ->capture_default_str();
    sub->add_option("--seed", options->seed, "random seed")
        ->check(kNonNegativeInteger)
        ->capture_default_str();
    sub->add_flag("--json", *json, "machine-readable output");
    SetAction(sub, [=] {
      const RobotModel robot = LoadRobotFiles(*robot_files);
      const KinematicMaps maps = KinematicMaps::Load(MapFileArg(*file, &robot), robot.identity());
      const auto left = MakeIkSolver(robot, Arm::kLeft);
      const auto right = MakeIkSolver(robot, Arm::kRight);
      const CheckSummary s = CheckKinematicMaps(maps, {left.get(), right.get()}, *options);
      if (*json) {
        nlohmann::json j = CountsJson(s.on_grid);
        j["off_grid"] = CountsJson(s.off_grid);
        j["seed"] = options->seed;
        j["time_s"] = s.time_s;
        j["exact_ik"] = left->IsAnalytic() && right->IsAnalytic();
        std::printf("%s\n", j.dump(2).c_str());
      } else {
        std::printf("%s", s.BriefReport().c_str());
      }
      const bool ok = s.on_grid.violations_cells == 0 && s.on_grid.violations_linear == 0;
      return ok ? kExitOk : kExitNegative;
    });
  }

  // export
  {
    auto* sub = kinmap->add_subcommand("export", "every cell of one map as CSV");
    auto file = std::make_shared<std::string>();
    auto arm = std::make_shared<std::string>();
    auto pair = std::make_shared<std::string>();
    auto csv = std::make_shared<std::string>();
    sub->add_option("FILE", *file, kDefaultMapHelp);
    sub->add_option("--arm", *arm, "left or right")->required();
    sub->add_option("--pair", *pair, "map pair, e.g. top/Oz1 or pour")->required();
    sub->add_option("--csv", *csv, "output file (default: standard output)");
    SetAction(sub, [=] {
      const Arm a = ParseArmOption(*arm);
      const KinematicMaps maps = KinematicMaps::Load(MapFileArg(*file));
      const int p = PairOrThrow(maps, *pair);
      std::FILE* out = stdout;
      if (!csv->empty()) {
        out = std::fopen(csv->c_str(), "w");
        if (out == nullptr) throw InputError(*csv, 0, "--csv", "cannot write the file");
      }
      WriteCsv(maps, a, p, out, std::nullopt);
      if (out != stdout && std::fclose(out) != 0) {
        throw InputError(*csv, 0, "--csv", "write failed");
      }
      return kExitOk;
    });
  }

  // plot
  {
    auto* sub = kinmap->add_subcommand("plot", "picture of one horizontal slice of a map (PNG)");
    auto file = std::make_shared<std::string>();
    auto arm = std::make_shared<std::string>();
    auto pair = std::make_shared<std::string>();
    auto z = std::make_shared<double>(0.0);
    auto out = std::make_shared<std::string>();
    sub->add_option("FILE", *file, kDefaultMapHelp);
    sub->add_option("--arm", *arm, "left or right")->required();
    sub->add_option("--pair", *pair, "map pair, e.g. top/Oz1 or pour")->required();
    sub->add_option("--z", *z, "height of the slice, metres (the layer of cells containing it)")
        ->required();
    sub->add_option("--out", *out, "PNG file")->required();
    SetAction(sub, [=] {
      const Arm a = ParseArmOption(*arm);
      if (!std::isfinite(*z)) throw InputError("--z", 0, "z", "must be finite");
      const KinematicMaps maps = KinematicMaps::Load(MapFileArg(*file));
      const int p = PairOrThrow(maps, *pair);
      const MapGrid& grid = maps.arm(a).grid;
      const int layer = static_cast<int>(std::floor(*z / grid.resolution + 0.5)) - grid.origin.z();
      if (layer < 0 || layer >= grid.size.z()) {
        throw InputError("--z", 0, "z",
                         fmt::format("{} is outside the {} arm's grid, z in [{:.3f}, {:.3f}]", *z,
                                     ArmName(a), grid.resolution * (grid.origin.z() - 0.5),
                                     grid.resolution * (grid.origin.z() + grid.size.z() - 0.5)));
      }
      const std::filesystem::path script = FindPlotScript();
      const std::filesystem::path data = std::filesystem::temp_directory_path() /
                                         fmt::format("ctamp-kinmap-slice-{}.csv", ::getpid());
      std::FILE* f = std::fopen(data.c_str(), "w");
      if (f == nullptr) throw InputError(data.string(), 0, "", "cannot write the slice data");
      WriteCsv(maps, a, p, f, layer);
      std::fclose(f);
      const double z_cell = grid.resolution * (grid.origin.z() + layer);
      const std::string title =
          fmt::format("{} {} arm, {}, z = {:.3f} m", maps.robot_name(), ArmName(a), *pair, z_cell);
      const std::string command =
          fmt::format("{} {} {} {} --title {}", ShellQuote(PythonInterpreter()), ShellQuote(script),
                      ShellQuote(data.string()), ShellQuote(*out), ShellQuote(title));
      const int status = std::system(command.c_str());
      std::error_code ec;
      std::filesystem::remove(data, ec);
      if (status != 0) {
        std::fprintf(stderr,
                     "ctamp: error: the plot script failed (%s); it needs matplotlib "
                     "(python3-matplotlib), set CTAMP_PYTHON to choose the interpreter\n",
                     command.c_str());
        return kExitInternal;
      }
      std::printf("wrote %s (layer z = %.3f m)\n", out->c_str(), z_cell);
      return kExitOk;
    });
  }
}

}  // namespace ctamp::cli
