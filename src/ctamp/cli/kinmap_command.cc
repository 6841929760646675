// `ctamp kinmap build|info|check|export|plot`: kinematic maps (§V-E), docs/cli/kinmap.md.
// Each subcommand is an Args struct filled by its Add* registration and a Run* function.

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/common/shard.h"
#include "ctamp/io/results.h"
#include "ctamp/kinmap/check_maps.h"
#include "ctamp/kinmap/kinematic_maps.h"
#include "ctamp/kinmap/map_shards.h"
#include "ctamp/kinmap/robot_maps.h"
#include "ctamp/problem/problem.h"
#include "ctamp/robot/ik.h"
#include "ctamp/robot/reference_ik.h"
#include "ctamp/robot/robot_model.h"

extern char** environ;

namespace ctamp::cli {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

// ---- Shared helpers -------------------------------------------------------------------------

// The options every subcommand that reads a map file has: FILE, the robot and --json.
struct MapFileArgs {
  std::string file;
  RobotFiles robot;
  bool json = false;
};

void AddMapFileArgs(CLI::App* sub, MapFileArgs* args) {
  sub->add_option("FILE", args->file,
                  "map file (default: the cached maps of the robot, the default robot without "
                  "--robot)");
  AddRobotOptions(sub, &args->robot);
  AddJsonOption(sub, &args->json);
}

// The maps of a command: FILE, or when it is omitted the cache file that `solve` and `kinmap
// build` use for the robot (MapCachePath at the default resolution). The file must be for the
// robot when one is given (--robot, or `robot` when not null): its identity is checked.
KinematicMaps LoadMaps(const MapFileArgs& args, const RobotModel* robot, fs::path* path) {
  std::optional<RobotModel> loaded;
  if (robot == nullptr && (!args.robot.IsDefault() || args.file.empty())) {
    robot = &loaded.emplace(LoadRobot(args.robot));
  }
  *path = args.file;
  if (args.file.empty()) {
    *path = MapCachePath(*robot, KinmapOptions{});
    if (!fs::exists(*path)) {
      throw InputError(path->string(), 0, "FILE",
                       "no kinematic maps of robot " + robot->name() +
                           " in the cache yet: `ctamp kinmap build` (or any solve) makes them, "
                           "or name a map file");
    }
  }
  return KinematicMaps::Load(*path, robot != nullptr ? std::string_view(robot->identity()) : "");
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

// One cell of one map.
struct CellRow {
  Eigen::Vector3d p;
  bool reachable = false;
  double gamma_min = 0;
  double gamma_max = 0;
};

// The cells of one map, of one horizontal layer when `layer` is set.
std::vector<CellRow> MapCells(const KinematicMaps& maps, Arm arm, int pair,
                              std::optional<int> layer) {
  const ArmMaps& am = maps.arm(arm);
  const KinematicMap& m = maps.map(arm, pair);
  std::vector<CellRow> rows;
  for (int c = 0; c < am.grid.CellCount(); ++c) {
    if (layer && am.grid.Coords(c).z() != *layer) continue;
    rows.push_back({.p = am.grid.Centre(c),
                    .reachable = m.reachable[c] != 0,
                    .gamma_min = m.reachable[c] ? m.gamma_min[c] : 0,
                    .gamma_max = m.reachable[c] ? m.gamma_max[c] : 0});
  }
  return rows;
}

// CSV rows x,y,z,reachable,gamma_min,gamma_max; an unreachable cell has no gamma (nan).
void WriteCsv(const std::vector<CellRow>& rows, std::ostream& out) {
  out << "x,y,z,reachable,gamma_min,gamma_max\n";
  for (const CellRow& r : rows) {
    out << fmt::format("{:.4f},{:.4f},{:.4f},", r.p.x(), r.p.y(), r.p.z());
    out << (r.reachable ? fmt::format("1,{:.9g},{:.9g}\n", r.gamma_min, r.gamma_max)
                        : std::string("0,nan,nan\n"));
  }
}

// Opens `file` for writing, or names the real reason it cannot be.
std::ofstream OpenForWriting(const std::string& file, const std::string& option) {
  std::ofstream out(file);
  if (!out) {
    throw InputError(file, 0, option, fmt::format("cannot write: {}", std::strerror(errno)));
  }
  return out;
}

fs::path FindPlotScript() {
  const fs::path data = DataDir();
  for (const fs::path& candidate :
       {data.parent_path() / "scripts" / "plot_kinmap.py", data / "scripts" / "plot_kinmap.py"}) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  throw InputError("plot_kinmap.py", 0, "",
                   "the plot script is not installed (looked beside " + data.string() + ")");
}

// Debian's interpreter, which has python3-matplotlib, unless $CTAMP_PYTHON names another; a
// python3 first in PATH (pyenv, venv) often lacks matplotlib.
std::string PythonInterpreter() {
  if (const char* env = std::getenv("CTAMP_PYTHON"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  if (fs::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

// Runs `argv` (searched on PATH) with its stderr in `err_file`; its exit status, -1 when it
// could not be started. Not through a shell, so arguments need no quoting.
int RunProgram(std::vector<std::string> argv, const fs::path& err_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The last non-empty line of a file (a Python traceback's last line is the error).
std::string LastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t") != std::string::npos) last = line;
  }
  return last;
}

// ---- build ----------------------------------------------------------------------------------

struct BuildArgs {
  RobotFiles robot;
  KinmapOptions options;
  std::string out;
  std::string shard;  ///< --shard K/N; empty: the whole build
  bool quiet = false;
  bool json = false;
};

// One shard of the build into the shard file --out (docs/cluster.md).
int RunBuildShard(const BuildArgs& args, const RobotModel& robot) {
  const Shard shard = ParseShard(args.shard);
  if (args.out.empty()) throw InputError("--out", 0, "", "--shard needs --out FILE");
  const KinematicMapShard part = BuildKinematicMapShard(robot, args.options, shard);
  SaveMapShard(part, args.out);
  std::printf("built shard %s: %zu of the build's units in %.2f s (%lld cell tests)\nwrote %s\n",
              shard.ToString().c_str(), part.units.size(), part.build_time_s,
              static_cast<long long>(part.cell_tests), args.out.c_str());
  return kExitOk;
}

int RunBuild(BuildArgs& args) {
  args.options.progress = !args.quiet;
  // Ctrl-C stops the build (InterruptedError, exit 130) before anything is written; Save
  // writes a temporary file and renames it, so no half-written map is ever left.
  InstallInterruptHandler();
  args.options.interrupt = &InterruptFlag();
  if (!args.shard.empty()) {
    ParseShard(args.shard);  // bad input before loading anything
    if (args.out.empty()) throw InputError("--out", 0, "", "--shard needs --out FILE");
    args.options.Validate();
  }
  const RobotModel robot = LoadRobot(args.robot);
  if (!args.shard.empty()) return RunBuildShard(args, robot);
  const fs::path path = args.out.empty() ? MapCachePath(robot, args.options) : fs::path(args.out);
  KinmapSummary summary;
  const KinematicMaps maps = BuildKinematicMaps(robot, args.options, &summary);
  maps.Save(path);
  if (args.json) {
    PrintJson(KinmapBuildToJson(summary, robot, path));
  } else {
    std::printf("%s\nwrote %s\n", summary.BriefReport().c_str(), path.string().c_str());
  }
  return kExitOk;
}

void AddBuild(CLI::App* kinmap) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* sub = kinmap->add_subcommand("build", "build the kinematic maps of a robot");
  AddRobotOptions(sub, &args->robot);
  sub->add_option("--resolution", args->options.resolution, "cell edge, metres")
      ->capture_default_str();
  sub->add_option("--angle-step", args->options.angle_step, "angle step, radians")
      ->capture_default_str();
  sub->add_option("--threads", args->options.threads, "worker threads (0: all cores)")
      ->capture_default_str();
  sub->add_option("--pair", args->options.pairs, "build only these pairs (repeatable)");
  sub->add_option("--out", args->out, "map file (default: the cache path)");
  sub->add_option("--shard", args->shard,
                  "K/N: build only the K-th (0-based) of N slices of the work (by arm and pair) "
                  "into the shard file --out, for `kinmap merge` (docs/cluster.md)");
  sub->add_flag("--quiet", args->quiet, "no progress bar");
  AddJsonOption(sub, &args->json);
  SetAction(sub, [args] { return RunBuild(*args); });
}

// ---- merge ----------------------------------------------------------------------------------

struct MergeArgs {
  RobotFiles robot;
  std::vector<std::string> files;
  std::string out;
};

int RunMerge(const MergeArgs& args) {
  const RobotModel robot = LoadRobot(args.robot);
  const std::vector<fs::path> files(args.files.begin(), args.files.end());
  KinmapSummary summary;
  const KinematicMaps maps = MergeMapShardFiles(robot, files, &summary);
  // The cache is named by the requested angle step, which the shards record.
  KinmapOptions cache_options;
  cache_options.resolution = maps.resolution();
  cache_options.angle_step = LoadMapShard(files[0]).angle_step;
  const fs::path path = args.out.empty() ? MapCachePath(robot, cache_options) : fs::path(args.out);
  maps.Save(path);
  std::printf("merged %zu shards: %s\nwrote %s\n", files.size(), summary.BriefReport().c_str(),
              path.string().c_str());
  return kExitOk;
}

void AddMerge(CLI::App* kinmap) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub = kinmap->add_subcommand(
      "merge", "merge the shard files of one map build (build --shard K/N) into a map file");
  AddRobotOptions(sub, &args->robot);
  sub->add_option("FILE", args->files, "the shard files, every shard once")->required();
  sub->add_option("--out", args->out, "map file (default: the cache path)");
  SetAction(sub, [args] { return RunMerge(*args); });
}

// ---- info -----------------------------------------------------------------------------------

void PrintInfo(const KinematicMaps& maps, const fs::path& file) {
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
                std::string(ToString(a)).c_str(), am.grid.size.x(), am.grid.size.y(),
                am.grid.size.z(), am.reach, am.p_W_shoulder.x(), am.p_W_shoulder.y(),
                am.p_W_shoulder.z());
  }
  std::printf("%-12s %-12s %8s %8s\n", "pair", "axis", "left", "right");
  for (std::size_t p = 0; p < maps.pairs().size(); ++p) {
    const MapPair& mp = maps.pairs()[p];
    std::printf("%-12s (%+.0f,%+.0f,%+.0f) %8d %8d\n", mp.name.c_str(), mp.axis.x(), mp.axis.y(),
                mp.axis.z(), maps.map(Arm::kLeft, static_cast<int>(p)).ReachableCount(),
                maps.map(Arm::kRight, static_cast<int>(p)).ReachableCount());
  }
}

int RunInfo(const MapFileArgs& args) {
  fs::path path;
  const KinematicMaps maps = LoadMaps(args, nullptr, &path);
  // Every byte, also of the chunks no command has read yet.
  maps.VerifyAll();
  if (args.json) {
    PrintJson(KinmapInfoToJson(maps, path));
  } else {
    PrintInfo(maps, path);
  }
  return kExitOk;
}

void AddInfo(CLI::App* kinmap) {
  auto args = std::make_shared<MapFileArgs>();
  CLI::App* sub = kinmap->add_subcommand("info", "describe a map file");
  AddMapFileArgs(sub, args.get());
  SetAction(sub, [args] { return RunInfo(*args); });
}

// ---- check ----------------------------------------------------------------------------------

struct CheckArgs {
  MapFileArgs maps;
  CheckOptions options;
  ReferenceIkOptions reference;
};

int RunCheck(const CheckArgs& args) {
  // The maps must be the robot's, the default robot's too.
  const RobotModel robot = LoadRobot(args.maps.robot);
  fs::path path;
  const KinematicMaps maps = LoadMaps(args.maps, &robot, &path);
  // Not the maps' own IK: a numeric "no solution" would hide the misses it causes.
  const auto left = MakeReferenceIk(robot, Arm::kLeft, args.reference);
  const auto right = MakeReferenceIk(robot, Arm::kRight, args.reference);
  const CheckSummary s = CheckKinematicMaps(maps, {left.get(), right.get()}, args.options);
  if (args.maps.json) {
    PrintJson(KinmapCheckToJson(s, args.options, left->IsAnalytic() && right->IsAnalytic(),
                                {left->Name(), right->Name()}));
  } else {
    std::printf("%s", s.BriefReport().c_str());
  }
  const bool ok = s.on_grid.violations_cells == 0 && s.on_grid.violations_linear == 0;
  return ok ? kExitOk : kExitNegative;
}

void AddCheck(CLI::App* kinmap) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* sub = kinmap->add_subcommand(
      "check",
      "count conservativeness violations against the exact or a reference IK (exit 1 if any at "
      "centres)");
  AddMapFileArgs(sub, &args->maps);
  sub->add_option("--reference-restarts", args->reference.restarts,
                  "restarts of the reference's numeric IK (arms that are not SRS)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--reference-samples", args->reference.sweep_samples,
                  "joint-7 samples of the reference's semi-analytic sweep")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  sub->add_option("--samples", args->options.samples,
                  "random poses at cell centres (and as many off)")
      ->capture_default_str();
  sub->add_option("--seed", args->options.seed, "random seed")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  SetAction(sub, [args] { return RunCheck(*args); });
}

// ---- export ---------------------------------------------------------------------------------

struct SliceArgs {
  MapFileArgs maps;
  std::string arm;
  std::string pair;
};

void AddSliceArgs(CLI::App* sub, SliceArgs* args) {
  AddMapFileArgs(sub, &args->maps);
  sub->add_option("--arm", args->arm, "left or right")->required();
  sub->add_option("--pair", args->pair, "map pair, e.g. top/Oz1 or pour")->required();
}

struct ExportArgs {
  SliceArgs slice;
  std::string csv;
};

ojson CellsJson(const std::vector<CellRow>& rows) {
  ojson cells = ojson::array();
  for (const CellRow& r : rows) {
    cells.push_back({{"position", {r.p.x(), r.p.y(), r.p.z()}},
                     {"reachable", r.reachable},
                     {"gamma_min", r.reachable ? ojson(r.gamma_min) : ojson(nullptr)},
                     {"gamma_max", r.reachable ? ojson(r.gamma_max) : ojson(nullptr)}});
  }
  return cells;
}

int RunExport(const ExportArgs& args) {
  const Arm arm = ParseArmOption(args.slice.arm);
  fs::path path;
  const KinematicMaps maps = LoadMaps(args.slice.maps, nullptr, &path);
  const int pair = PairOrThrow(maps, args.slice.pair);
  const std::vector<CellRow> rows = MapCells(maps, arm, pair, std::nullopt);
  if (!args.csv.empty()) {
    std::ofstream out = OpenForWriting(args.csv, "--csv");
    WriteCsv(rows, out);
    if (!out.flush()) throw InputError(args.csv, 0, "--csv", "write failed");
  }
  if (args.slice.maps.json) {
    ojson j = {{"format", "ctamp-kinmap-cells"}, {"version", kResultsVersion},
               {"file", path.string()},          {"arm", std::string(ToString(arm))},
               {"pair", args.slice.pair},        {"num_cells", rows.size()}};
    if (args.csv.empty()) {
      j["cells"] = CellsJson(rows);
    } else {
      j["csv"] = args.csv;
    }
    PrintJson(j);
  } else if (args.csv.empty()) {
    WriteCsv(rows, std::cout);
  }
  return kExitOk;
}

void AddExport(CLI::App* kinmap) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* sub = kinmap->add_subcommand("export", "every cell of one map as CSV (or JSON)");
  AddSliceArgs(sub, &args->slice);
  sub->add_option("--csv", args->csv, "output file (default: standard output)");
  SetAction(sub, [args] { return RunExport(*args); });
}

// ---- plot -----------------------------------------------------------------------------------

struct PlotArgs {
  SliceArgs slice;
  double z = 0;
  std::string out;
};

int RunPlot(const PlotArgs& args) {
  const Arm arm = ParseArmOption(args.slice.arm);
  if (!std::isfinite(args.z)) throw InputError("--z", 0, "z", "must be finite");
  fs::path path;
  const KinematicMaps maps = LoadMaps(args.slice.maps, nullptr, &path);
  const int pair = PairOrThrow(maps, args.slice.pair);
  const MapGrid& grid = maps.arm(arm).grid;
  const int layer = static_cast<int>(std::floor(args.z / grid.resolution + 0.5)) - grid.origin.z();
  if (layer < 0 || layer >= grid.size.z()) {
    throw InputError("--z", 0, "z",
                     fmt::format("{} is outside the {} arm's grid, z in [{:.3f}, {:.3f}]", args.z,
                                 ToString(arm), grid.resolution * (grid.origin.z() - 0.5),
                                 grid.resolution * (grid.origin.z() + grid.size.z() - 0.5)));
  }
  // A PNG that cannot be written is bad input, found before the script runs.
  OpenForWriting(args.out, "--out").close();
  const fs::path script = FindPlotScript();
  const fs::path tmp = fs::temp_directory_path();
  const fs::path data = tmp / fmt::format("ctamp-kinmap-slice-{}.csv", ::getpid());
  const fs::path err = tmp / fmt::format("ctamp-kinmap-plot-{}.err", ::getpid());
  {
    std::ofstream f = OpenForWriting(data.string(), "slice data");
    WriteCsv(MapCells(maps, arm, pair, layer), f);
  }
  const double z_cell = grid.resolution * (grid.origin.z() + layer);
  const std::string title = fmt::format("{} {} arm, {}, z = {:.3f} m", maps.robot_name(),
                                        ToString(arm), args.slice.pair, z_cell);
  const std::string python = PythonInterpreter();
  const int status =
      RunProgram({python, script.string(), data.string(), args.out, "--title", title}, err);
  const std::string reason = LastLine(err);
  std::error_code ec;
  fs::remove(data, ec);
  fs::remove(err, ec);
  if (status != 0) {
    // The output was checked above, so what is left is the environment: say what failed, and
    // hint at matplotlib only when it is what is missing.
    const bool no_matplotlib = status < 0 || reason.find("No module named") != std::string::npos;
    std::fprintf(stderr, "ctamp: error: the plot script failed (%s: %s)%s\n", python.c_str(),
                 reason.empty() ? "did not start" : reason.c_str(),
                 no_matplotlib ? "; it needs matplotlib (python3-matplotlib), set CTAMP_PYTHON "
                                 "to choose the interpreter"
                               : "");
    return kExitInternal;
  }
  if (args.slice.maps.json) {
    PrintJson(ojson{{"format", "ctamp-kinmap-plot"},
                    {"version", kResultsVersion},
                    {"file", path.string()},
                    {"arm", std::string(ToString(arm))},
                    {"pair", args.slice.pair},
                    {"z", z_cell},
                    {"out", args.out}});
  } else {
    std::printf("wrote %s (layer z = %.3f m)\n", args.out.c_str(), z_cell);
  }
  return kExitOk;
}

void AddPlot(CLI::App* kinmap) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* sub = kinmap->add_subcommand("plot", "picture of one horizontal slice of a map (PNG)");
  AddSliceArgs(sub, &args->slice);
  sub->add_option("--z", args->z, "height of the slice, metres (the layer of cells containing it)")
      ->required();
  sub->add_option("--out", args->out, "PNG file")->required();
  SetAction(sub, [args] { return RunPlot(*args); });
}

}  // namespace

void AddKinmapCommand(CLI::App& app) {
  CLI::App* kinmap = app.add_subcommand("kinmap", "build, inspect, check and plot kinematic maps");
  kinmap->require_subcommand(1);
  AddBuild(kinmap);
  AddMerge(kinmap);
  AddInfo(kinmap);
  AddCheck(kinmap);
  AddExport(kinmap);
  AddPlot(kinmap);
}

}  // namespace ctamp::cli
