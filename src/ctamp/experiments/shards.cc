#include "ctamp/experiments/shards.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>

#include "ctamp/common/atomic_file.h"
#include "ctamp/common/build_info.h"
#include "ctamp/common/error.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifestFormat = "ctamp-experiment-shard";
constexpr const char* kRecordsFormat = "ctamp-experiment-records";
constexpr int kShardFormatVersion = 1;

// The options that decide the rows (all but jobs, shard, interrupt and progress). The search
// options not set by the command line are included too, so that shards run by library callers
// with other settings are never merged.
json OptionsJson(const ExperimentOptions& o) {
  json algorithms = json::array();
  for (const Algorithm a : o.algorithms) algorithms.push_back(std::string(ToString(a)));
  const SearchOptions& s = o.search;
  return {{"runs", o.runs},
          {"seed", o.seed},
          {"algorithms", algorithms},
          {"max_configs", o.max_configs},
          {"time_limit_s", o.time_limit_s},
          {"path_checks", o.path_checks},
          {"shuffle_instances", o.shuffle_instances},
          {"search",
           {{"pick_samples", s.pick_samples},
            {"stack_samples", s.stack_samples},
            {"place_samples", s.place_samples},
            {"regrasp_samples", s.regrasp_samples},
            {"pour_samples", s.pour_samples},
            {"ik_alternatives", s.ik_alternatives},
            {"path_time_limit_s", s.path_time_limit_s},
            {"domain_tolerance", s.domain_tolerance},
            {"lookahead", s.lookahead},
            {"filter_after_checks", s.filter_after_checks},
            {"adaptive_filter", s.adaptive_filter},
            {"lazy_domain_list", s.lazy_domain_list},
            {"backjump", s.backjump},
            {"linearize_memory", s.linearize_memory},
            {"filter_cache", s.filter_cache},
            {"smooth", s.smooth}}}};
}

// The inverse of OptionsJson for the fields it holds.
ExperimentOptions OptionsFromJson(const json& j) {
  ExperimentOptions o;
  o.runs = j.at("runs").get<int>();
  o.seed = j.at("seed").get<std::uint64_t>();
  o.algorithms.clear();
  for (const json& a : j.at("algorithms")) {
    const std::optional<Algorithm> algorithm = ParseAlgorithm(a.get<std::string>());
    if (!algorithm) throw std::runtime_error("unknown algorithm " + a.dump());
    o.algorithms.push_back(*algorithm);
  }
  o.max_configs = j.at("max_configs").get<int>();
  o.time_limit_s = j.at("time_limit_s").get<double>();
  o.path_checks = j.at("path_checks").get<std::int64_t>();
  o.shuffle_instances = j.at("shuffle_instances").get<bool>();
  const json& s = j.at("search");
  o.search.pick_samples = s.at("pick_samples").get<int>();
  o.search.stack_samples = s.at("stack_samples").get<int>();
  o.search.place_samples = s.at("place_samples").get<int>();
  o.search.regrasp_samples = s.at("regrasp_samples").get<int>();
  o.search.pour_samples = s.at("pour_samples").get<int>();
  o.search.ik_alternatives = s.at("ik_alternatives").get<int>();
  o.search.path_time_limit_s = s.at("path_time_limit_s").get<double>();
  o.search.domain_tolerance = s.at("domain_tolerance").get<double>();
  o.search.lookahead = s.at("lookahead").get<bool>();
  o.search.filter_after_checks = s.at("filter_after_checks").get<bool>();
  o.search.adaptive_filter = s.at("adaptive_filter").get<bool>();
  o.search.lazy_domain_list = s.at("lazy_domain_list").get<bool>();
  o.search.backjump = s.at("backjump").get<bool>();
  o.search.linearize_memory = s.at("linearize_memory").get<bool>();
  o.search.filter_cache = s.at("filter_cache").get<bool>();
  o.search.smooth = s.at("smooth").get<bool>();
  return o;
}

json ProvenanceJson(const ExperimentProvenance& p) {
  return {{"robot", p.robot_name},
          {"robot_identity", p.robot_identity},
          {"maps_resolution", p.maps_resolution},
          {"maps_angle_step", p.maps_angle_step},
          {"commit", p.commit}};
}

ExperimentProvenance ProvenanceFromJson(const json& j) {
  return {.robot_name = j.at("robot").get<std::string>(),
          .robot_identity = j.at("robot_identity").get<std::string>(),
          .maps_resolution = j.at("maps_resolution").get<double>(),
          .maps_angle_step = j.at("maps_angle_step").get<double>(),
          .commit = j.at("commit").get<std::string>()};
}

// The max_configs RunExperiment resolves -1 to.
int ResolvedMaxConfigs(ExperimentKind kind, int max_configs) {
  if (max_configs >= 0) return max_configs;
  return IsRejection(kind) ? kRejectionMaxConfigs : 0;
}

json Manifest(ExperimentKind kind, const ExperimentOptions& options,
              const ExperimentProvenance& provenance, ShardStatus status) {
  ExperimentOptions resolved = options;
  resolved.max_configs = ResolvedMaxConfigs(kind, options.max_configs);
  return {{"format", kManifestFormat},
          {"version", kShardFormatVersion},
          {"experiment", std::string(ToString(kind))},
          {"shard",
           {{"index", options.shard.index},
            {"count", options.shard.count},
            {"first_run", options.shard.First(options.runs)},
            {"last_run", options.shard.Last(options.runs)}}},
          {"options", OptionsJson(resolved)},
          {"jobs", options.jobs},
          {"provenance", ProvenanceJson(provenance)},
          {"status", std::string(ToString(status))}};
}

json RecordJson(const RunRecord& r) {
  const SearchSummary& s = r.summary;
  json configurations = json::array();
  for (const JointVector& q : r.configurations) {
    configurations.push_back(std::vector<double>(q.data(), q.data() + q.size()));
  }
  return {{"run", r.run},
          {"seed", r.seed},
          {"algorithm", std::string(ToString(r.algorithm))},
          {"outcome", std::string(ToString(s.outcome))},
          {"message", s.message},
          {"configs", s.configs},
          {"samples", s.samples},
          {"ik_calls", s.ik_calls},
          {"collision_checks", s.collision_checks},
          {"filter_calls", s.filter_calls},
          {"filters_skipped", s.filters_skipped},
          {"backjumped_actions", s.backjumped_actions},
          {"time_s", s.time_s},
          {"overhead_s", s.overhead_s},
          {"filter_time_s", s.filter_time_s},
          {"path_time_s", s.path_time_s},
          {"cpu_time_s", s.cpu_time_s},
          {"instances", r.instances},
          {"configurations", configurations},
          {"unreachable_object", r.unreachable_object}};
}

SearchOutcome OutcomeFromString(const std::string& text) {
  for (const SearchOutcome o :
       {SearchOutcome::kSolved, SearchOutcome::kRejected, SearchOutcome::kCutoff,
        SearchOutcome::kTimeout, SearchOutcome::kInterrupted}) {
    if (ToString(o) == text) return o;
  }
  throw std::runtime_error("unknown outcome '" + text + "'");
}

RunRecord RecordFromJson(const json& j) {
  RunRecord r;
  r.run = j.at("run").get<int>();
  r.seed = j.at("seed").get<std::uint64_t>();
  const std::optional<Algorithm> a = ParseAlgorithm(j.at("algorithm").get<std::string>());
  if (!a) throw std::runtime_error("unknown algorithm " + j.at("algorithm").dump());
  r.algorithm = *a;
  SearchSummary& s = r.summary;
  s.outcome = OutcomeFromString(j.at("outcome").get<std::string>());
  s.message = j.at("message").get<std::string>();
  s.configs = j.at("configs").get<int>();
  s.samples = j.at("samples").get<int>();
  s.ik_calls = j.at("ik_calls").get<int>();
  s.collision_checks = j.at("collision_checks").get<int>();
  s.filter_calls = j.at("filter_calls").get<int>();
  s.filters_skipped = j.at("filters_skipped").get<int>();
  s.backjumped_actions = j.at("backjumped_actions").get<int>();
  s.time_s = j.at("time_s").get<double>();
  s.overhead_s = j.at("overhead_s").get<double>();
  s.filter_time_s = j.at("filter_time_s").get<double>();
  s.path_time_s = j.at("path_time_s").get<double>();
  s.cpu_time_s = j.at("cpu_time_s").get<double>();
  r.instances = j.at("instances").get<std::vector<int>>();
  for (const json& q : j.at("configurations")) {
    const std::vector<double> v = q.get<std::vector<double>>();
    if (v.size() != static_cast<std::size_t>(JointVector::RowsAtCompileTime)) {
      throw std::runtime_error("a configuration has " + std::to_string(v.size()) + " joints");
    }
    r.configurations.push_back(Eigen::Map<const JointVector>(v.data()));
  }
  r.unreachable_object = j.at("unreachable_object").get<std::string>();
  return r;
}

// The parsed JSON of `file`; InputError naming it when missing or malformed.
json ReadJson(const fs::path& file, const char* what) {
  std::ifstream in(file);
  if (!in)
    throw InputError(file.string(), 0, "", std::string("no ") + what + " (not a shard folder?)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file.string(), 0, "", std::string("malformed JSON: ") + e.what());
  }
}

// The Slurm marker the array job's script leaves (scripts/slurm/shard.sbatch), or "".
std::string SlurmExit(const fs::path& dir) {
  std::ifstream in(dir / "slurm.exit");
  std::string line;
  if (!in || !std::getline(in, line)) return "";
  return line;
}

struct ShardFolder {
  fs::path dir;
  json manifest;
  int index = 0;
  int count = 0;
  int first_run = 0;
  int last_run = 0;
};

ShardFolder ReadManifest(const fs::path& dir) {
  const fs::path file = dir / "shard.json";
  if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "", "not a folder");
  if (!fs::exists(file) && !SlurmExit(dir).empty()) {
    throw InputError(
        dir.string(), 0, "status",
        "the shard did not start (no shard.json; Slurm: " + SlurmExit(dir) + "); run it again");
  }
  ShardFolder f{.dir = dir, .manifest = ReadJson(file, "shard.json")};
  const json& m = f.manifest;
  try {
    if (m.at("format").get<std::string>() != kManifestFormat) {
      throw InputError(file.string(), 0, "format", "not an experiment shard manifest");
    }
    if (m.at("version").get<int>() != kShardFormatVersion) {
      throw InputError(file.string(), 0, "version",
                       fmt::format("shard format version {} not supported (this ctamp reads {})",
                                   m.at("version").get<int>(), kShardFormatVersion));
    }
    const std::string status = m.at("status").get<std::string>();
    if (status != ToString(ShardStatus::kComplete)) {
      std::string what = "the shard did not complete (status " + status;
      if (m.contains("message")) what += ": " + m.at("message").get<std::string>();
      const std::string slurm = SlurmExit(dir);
      if (!slurm.empty()) what += "; Slurm: " + slurm;
      what += "); run it again";
      throw InputError(dir.string(), 0, "status", what);
    }
    f.index = m.at("shard").at("index").get<int>();
    f.count = m.at("shard").at("count").get<int>();
    f.first_run = m.at("shard").at("first_run").get<int>();
    f.last_run = m.at("shard").at("last_run").get<int>();
    (void)ParseExperimentKind(m.at("experiment").get<std::string>()).value();
    (void)OptionsFromJson(m.at("options"));
    (void)ProvenanceFromJson(m.at("provenance"));
    (void)m.at("jobs").get<int>();
  } catch (const json::exception& e) {
    throw InputError(file.string(), 0, "", std::string("bad shard manifest: ") + e.what());
  } catch (const std::bad_optional_access&) {
    throw InputError(file.string(), 0, "experiment", "unknown experiment");
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e) != nullptr) throw;
    throw InputError(file.string(), 0, "", std::string("bad shard manifest: ") + e.what());
  }
  const int runs = OptionsFromJson(m.at("options")).runs;
  const Shard shard{f.index, f.count};
  if (f.count < 1 || f.index < 0 || f.index >= f.count || shard.First(runs) != f.first_run ||
      shard.Last(runs) != f.last_run) {
    throw InputError(file.string(), 0, "shard", "inconsistent shard index, count and runs");
  }
  return f;
}

// The first field in which two manifests differ, among those that must agree.
std::optional<std::string> Mismatch(const json& a, const json& b) {
  for (const char* key : {"experiment", "options", "provenance"}) {
    if (a.at(key) != b.at(key)) {
      if (a.at(key).is_object()) {
        for (const auto& [k, v] : a.at(key).items()) {
          if (!b.at(key).contains(k) || b.at(key).at(k) != v) {
            return fmt::format("{}.{} ({} here, {} in the first folder)", key, k,
                               b.at(key).value(k, json()).dump(), v.dump());
          }
        }
      }
      return fmt::format("{} ({} here, {} in the first folder)", key, b.at(key).dump(),
                         a.at(key).dump());
    }
  }
  if (a.at("shard").at("count") != b.at("shard").at("count")) {
    return fmt::format("shard.count ({} here, {} in the first folder)",
                       b.at("shard").at("count").dump(), a.at("shard").at("count").dump());
  }
  return std::nullopt;
}

}  // namespace

ExperimentProvenance ProvenanceOf(const RobotSetup& setup) {
  return {.robot_name = setup.robot.name(),
          .robot_identity = setup.robot.identity(),
          .maps_resolution = setup.maps.resolution(),
          .maps_angle_step = setup.maps.angle_step(),
          .commit = std::string(BuildCommit())};
}

std::string_view ToString(ShardStatus status) {
  switch (status) {
    case ShardStatus::kRunning:
      return "running";
    case ShardStatus::kComplete:
      return "complete";
    case ShardStatus::kInterrupted:
      return "interrupted";
    case ShardStatus::kFailed:
      return "failed";
  }
  return "?";
}

void WriteShardStarted(ExperimentKind kind, const ExperimentOptions& options,
                       const ExperimentProvenance& provenance, const fs::path& dir) {
  options.Validate();
  WriteFileAtomically(dir / "shard.json",
                      Manifest(kind, options, provenance, ShardStatus::kRunning).dump(2) + "\n");
}

void WriteShardFolder(const ExperimentResult& result, const ExperimentProvenance& provenance,
                      const fs::path& dir) {
  json records = json::array();
  for (const RunRecord& r : result.records) records.push_back(RecordJson(r));
  const json doc = {{"format", kRecordsFormat},
                    {"version", kShardFormatVersion},
                    {"wall_time_s", result.wall_time_s},
                    {"records", records}};
  WriteFileAtomically(dir / "records.json", doc.dump(1) + "\n");
  WriteRunsCsv(result, dir / "runs.csv");
  WriteInstancesCsv(result, dir / "instances.csv");
  const ShardStatus status =
      result.interrupted ? ShardStatus::kInterrupted : ShardStatus::kComplete;
  WriteFileAtomically(dir / "shard.json",
                      Manifest(result.kind, result.options, provenance, status).dump(2) + "\n");
}

void WriteShardFailed(ExperimentKind kind, const ExperimentOptions& options,
                      const ExperimentProvenance& provenance, const std::string& message,
                      const fs::path& dir) {
  json m = Manifest(kind, options, provenance, ShardStatus::kFailed);
  m["message"] = message;
  WriteFileAtomically(dir / "shard.json", m.dump(2) + "\n");
}

MergedExperiment MergeShards(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw InputError("DIR", 0, "", "no shard folders given");
  std::vector<ShardFolder> folders;
  for (const fs::path& dir : dirs) folders.push_back(ReadManifest(dir));
  const ShardFolder& first = folders.front();
  std::map<int, const ShardFolder*> by_index;
  for (const ShardFolder& f : folders) {
    if (const auto field = Mismatch(first.manifest, f.manifest)) {
      throw InputError(f.dir.string(), 0, field->substr(0, field->find(' ')),
                       "belongs to another experiment than " + first.dir.string() + ": " + *field);
    }
    const auto [it, inserted] = by_index.emplace(f.index, &f);
    if (!inserted) {
      throw InputError(
          f.dir.string(), 0, "shard.index",
          fmt::format("shard {}/{} is also {}", f.index, f.count, it->second->dir.string()));
    }
  }
  for (int k = 0; k < first.count; ++k) {
    if (!by_index.count(k)) {
      throw InputError(first.dir.parent_path().string(), 0, "shard.index",
                       fmt::format("shard {}/{} is missing (given {} of {} shards); run it and "
                                   "merge again",
                                   k, first.count, folders.size(), first.count));
    }
  }

  MergedExperiment merged;
  ExperimentResult& result = merged.result;
  result.kind = *ParseExperimentKind(first.manifest.at("experiment").get<std::string>());
  result.options = OptionsFromJson(first.manifest.at("options"));
  result.options.jobs = by_index.at(0)->manifest.at("jobs").get<int>();
  merged.provenance = ProvenanceFromJson(first.manifest.at("provenance"));
  const int num_algorithms = static_cast<int>(result.options.algorithms.size());
  for (const auto& [index, f] : by_index) {
    merged.shards.push_back(f->dir);
    const fs::path file = f->dir / "records.json";
    const json doc = ReadJson(file, "records.json");
    try {
      if (doc.at("format").get<std::string>() != kRecordsFormat) {
        throw InputError(file.string(), 0, "format", "not an experiment records file");
      }
      result.wall_time_s += doc.at("wall_time_s").get<double>();
      const json& records = doc.at("records");
      const std::size_t expected =
          static_cast<std::size_t>(f->last_run - f->first_run) * num_algorithms;
      if (records.size() != expected) {
        throw InputError(
            file.string(), 0, "records",
            fmt::format("{} records, expected {} (runs {} to {}, {} algorithms)", records.size(),
                        expected, f->first_run, f->last_run - 1, num_algorithms));
      }
      for (std::size_t i = 0; i < records.size(); ++i) {
        RunRecord r = RecordFromJson(records[i]);
        const int run = f->first_run + static_cast<int>(i) / num_algorithms;
        const Algorithm algorithm = result.options.algorithms[i % num_algorithms];
        if (r.run != run || r.algorithm != algorithm ||
            r.seed != result.options.seed + static_cast<std::uint64_t>(run)) {
          throw InputError(file.string(), 0, "records",
                           fmt::format("record {} is run {} ({}), expected run {} ({})", i, r.run,
                                       ToString(r.algorithm), run, ToString(algorithm)));
        }
        result.records.push_back(std::move(r));
      }
    } catch (const json::exception& e) {
      throw InputError(file.string(), 0, "", std::string("bad records: ") + e.what());
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const InputError*>(&e) != nullptr) throw;
      throw InputError(file.string(), 0, "", std::string("bad records: ") + e.what());
    }
  }
  return merged;
}

}  // namespace ctamp
