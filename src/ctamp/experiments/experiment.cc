#include "ctamp/experiments/experiment.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "ctamp/common/atomic_file.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
namespace {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return 0;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

nlohmann::json Stats(const std::vector<double>& v) {
  return {{"mean", Mean(v)},
          {"median", Percentile(v, 50)},
          {"p10", Percentile(v, 10)},
          {"p25", Percentile(v, 25)},
          {"p75", Percentile(v, 75)},
          {"p90", Percentile(v, 90)},
          {"min", v.empty() ? 0.0 : *std::min_element(v.begin(), v.end())},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

bool IsLimit(SearchOutcome o) {
  return o == SearchOutcome::kCutoff || o == SearchOutcome::kTimeout;
}

}  // namespace

void ExperimentOptions::Validate() const {
  if (runs < 1) throw InputError("--runs", 0, "runs", fmt::format("must be >= 1, got {}", runs));
  if (jobs < 1) throw InputError("--jobs", 0, "jobs", fmt::format("must be >= 1, got {}", jobs));
  if (path_checks < 0) {
    throw InputError("--path-checks", 0, "path_checks",
                     fmt::format("must be >= 0, got {}", path_checks));
  }
  if (max_configs < -1) {
    throw InputError("--max-configs", 0, "max_configs",
                     fmt::format("must be >= 0 (or -1 for the default), got {}", max_configs));
  }
  if (!(time_limit_s > 0) || !std::isfinite(time_limit_s)) {
    throw InputError("--time-limit", 0, "time_limit_s",
                     fmt::format("must be a positive number of seconds, got {}", time_limit_s));
  }
  shard.Validate();
  if (algorithms.empty()) throw InputError("--algorithms", 0, "algorithms", "none given");
  const std::set<Algorithm> unique(algorithms.begin(), algorithms.end());
  if (unique.size() != algorithms.size()) {
    throw InputError("--algorithms", 0, "algorithms", "an algorithm is given twice");
  }
  search.Validate();
}

ExperimentResult RunExperiment(const RobotSetup& setup, ExperimentKind kind,
                               const ExperimentOptions& options) {
  using Clock = std::chrono::steady_clock;
  options.Validate();
  const Clock::time_point start = Clock::now();
  ExperimentResult result{.kind = kind, .options = options, .records = {}, .wall_time_s = 0};
  result.options.progress = nullptr;
  if (result.options.max_configs < 0) {
    result.options.max_configs = IsRejection(kind) ? kRejectionMaxConfigs : 0;
  }
  const std::string task(TaskName(kind));
  const Scene base = LoadScene(DataDir() / "scenes" / (task + ".yaml"));
  const std::filesystem::path sequence_file = DataDir() / "sequences" / (task + ".txt");
  // Fail on a bad sequence before starting threads.
  (void)LoadSequence(sequence_file, base);

  const int num_algorithms = static_cast<int>(options.algorithms.size());
  const int first_run = options.shard.First(options.runs);
  const int shard_runs = options.shard.Last(options.runs) - first_run;
  const int total = shard_runs * num_algorithms;
  result.records.resize(total);
  // filled[i]: records[i] holds a finished solve (written by the one worker that took i).
  std::vector<char> filled(total, 0);
  std::atomic<int> next{0};
  std::mutex progress_mutex;
  int finished = 0;
  std::exception_ptr failure;

  auto worker = [&] {
    while (true) {
      if (Interrupted(options.interrupt)) return;
      const int index = next.fetch_add(1);
      if (index >= total) return;
      try {
        const int run = first_run + index / num_algorithms;
        const Algorithm algorithm = options.algorithms[index % num_algorithms];
        const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(run);
        const ExperimentInstance instance = GenerateInstance(kind, base, seed);
        const Sequence sequence = LoadSequence(sequence_file, instance.scene);
        SolveOptions solve;
        solve.search = options.search;
        solve.search.algorithm = algorithm;
        solve.search.seed = seed;
        if (options.shuffle_instances) solve.search.instance_seed = seed;
        solve.search.max_configs = result.options.max_configs;
        solve.search.time_limit_s = options.time_limit_s;
        solve.planner.max_validity_checks = options.path_checks;
        solve.search.interrupt = options.interrupt;
        const SolveReport report = SolveSequence(setup, instance.scene, sequence, solve);
        RunRecord& r = result.records[index];
        r.run = run;
        r.seed = seed;
        r.algorithm = algorithm;
        r.summary = report.result.summary;
        r.unreachable_object = instance.unreachable_object;
        filled[index] = 1;
        if (r.summary.outcome == SearchOutcome::kSolved) {
          for (const PlanStep& step : report.result.steps) {
            r.instances.push_back(step.instance);
            r.configurations.push_back(step.q);
          }
        }
      } catch (...) {
        std::lock_guard lock(progress_mutex);
        if (!failure) failure = std::current_exception();
        next.store(total);
        return;
      }
      std::lock_guard lock(progress_mutex);
      ++finished;
      if (options.progress) options.progress(finished, total);
    }
  };
  const int threads = std::min(options.jobs, total);
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  if (Interrupted(options.interrupt)) {
    // Keep the runs that every algorithm finished without being interrupted; a run's records
    // sit next to each other.
    std::vector<RunRecord> done;
    for (int i = 0; i < shard_runs; ++i) {
      bool complete = true;
      for (int a = 0; a < num_algorithms; ++a) {
        const RunRecord& r = result.records[i * num_algorithms + a];
        complete = complete && filled[i * num_algorithms + a] &&
                   r.summary.outcome != SearchOutcome::kInterrupted;
      }
      if (!complete) continue;
      for (int a = 0; a < num_algorithms; ++a) {
        done.push_back(std::move(result.records[i * num_algorithms + a]));
      }
    }
    result.interrupted = static_cast<int>(done.size()) < total;
    result.records = std::move(done);
  }
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

bool SameSolution(const RunRecord& a, const RunRecord& b) {
  if (a.summary.outcome != SearchOutcome::kSolved || b.summary.outcome != SearchOutcome::kSolved) {
    return false;
  }
  if (a.instances != b.instances || a.configurations.size() != b.configurations.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.configurations.size(); ++i) {
    if ((a.configurations[i] - b.configurations[i]).cwiseAbs().maxCoeff() > 1e-9) return false;
  }
  return true;
}

std::string RunsCsv(const ExperimentResult& result) {
  std::string out =
      "run,seed,algorithm,outcome,configs,samples,time_s,overhead_s,filter_time_s,"
      "path_time_s,ik_calls,collision_checks,cpu_time_s\n";
  for (const RunRecord& r : result.records) {
    const SearchSummary& s = r.summary;
    out += fmt::format("{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{:.6f}\n", r.run,
                       r.seed, ToString(r.algorithm), ToString(s.outcome), s.configs, s.samples,
                       s.time_s, s.overhead_s, s.filter_time_s, s.path_time_s, s.ik_calls,
                       s.collision_checks, s.cpu_time_s);
  }
  return out;
}

void WriteRunsCsv(const ExperimentResult& result, const std::filesystem::path& file) {
  WriteFileAtomically(file, RunsCsv(result));
}

std::string InstancesCsv(const ExperimentResult& result) {
  const Scene base =
      LoadScene(DataDir() / "scenes" / (std::string(TaskName(result.kind)) + ".yaml"));
  std::string out = "run,seed,object,x,y,z,yaw,unreachable\n";
  std::set<int> runs;
  for (const RunRecord& r : result.records) runs.insert(r.run);
  for (const int run : runs) {
    const std::uint64_t seed = result.options.seed + static_cast<std::uint64_t>(run);
    const ExperimentInstance instance = GenerateInstance(result.kind, base, seed);
    for (const MovableObject& o : instance.scene.objects) {
      const Eigen::Vector3d p = o.X_WO.translation();
      out += fmt::format("{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", run, seed, o.name, p.x(),
                         p.y(), p.z(), o.initial_angle, o.name == instance.unreachable_object);
    }
  }
  return out;
}

void WriteInstancesCsv(const ExperimentResult& result, const std::filesystem::path& file) {
  WriteFileAtomically(file, InstancesCsv(result));
}

void WriteExperimentFolder(const ExperimentResult& result, const std::filesystem::path& dir) {
  WriteRunsCsv(result, dir / "runs.csv");
  WriteInstancesCsv(result, dir / "instances.csv");
  WriteFileAtomically(dir / "summary.json", SummaryJson(result).dump(2) + "\n");
}

nlohmann::json SummaryJson(const ExperimentResult& result) {
  const ExperimentOptions& o = result.options;
  nlohmann::json j;
  j["experiment"] = std::string(ToString(result.kind));
  j["paper_experiment"] = static_cast<int>(result.kind);
  j["task"] = std::string(TaskName(result.kind));
  std::set<int> runs;
  for (const RunRecord& r : result.records) runs.insert(r.run);
  j["runs"] = static_cast<int>(runs.size());
  j["runs_requested"] = o.runs;
  j["interrupted"] = result.interrupted;
  j["seed"] = o.seed;
  j["max_configs"] = o.max_configs;
  j["time_limit_s"] = o.time_limit_s;
  j["jobs"] = o.jobs;
  j["path_checks"] = o.path_checks;
  j["path_time_limit_s"] = o.search.path_time_limit_s;
  j["ik_alternatives"] = o.search.ik_alternatives;
  j["lookahead"] = o.search.lookahead;
  j["filter_after_checks"] = o.search.filter_after_checks;
  j["adaptive_filter"] = o.search.adaptive_filter;
  j["lazy_domain_list"] = o.search.lazy_domain_list;
  j["backjump"] = o.search.backjump;
  j["linearize_memory"] = o.search.linearize_memory;
  j["shuffle_instances"] = o.shuffle_instances;
  j["wall_time_s"] = result.wall_time_s;
  j["samples_per_action"] = {{"pick", o.search.pick_samples},
                             {"stack", o.search.stack_samples},
                             {"place", o.search.place_samples},
                             {"regrasp", o.search.regrasp_samples},
                             {"pour", o.search.pour_samples}};

  // By algorithm, then by run.
  std::map<Algorithm, std::vector<const RunRecord*>> by;
  for (const RunRecord& r : result.records) by[r.algorithm].push_back(&r);
  nlohmann::json algos = nlohmann::json::object();
  for (const Algorithm a : o.algorithms) {
    std::vector<double> configs, times, cpu_times, overheads, solved_times, rejected_times;
    std::vector<double> filter_calls, filters_skipped, backjumped, collision_checks;
    nlohmann::json outcomes = {
        {"solved", 0}, {"rejected", 0}, {"cutoff", 0}, {"timeout", 0}, {"interrupted", 0}};
    int rejected_without_search = 0;
    for (const RunRecord* r : by[a]) {
      const SearchSummary& s = r->summary;
      configs.push_back(s.configs);
      times.push_back(s.time_s);
      cpu_times.push_back(s.cpu_time_s);
      overheads.push_back(s.overhead_s);
      filter_calls.push_back(s.filter_calls);
      filters_skipped.push_back(s.filters_skipped);
      backjumped.push_back(s.backjumped_actions);
      collision_checks.push_back(s.collision_checks);
      outcomes[std::string(ToString(s.outcome))] =
          outcomes[std::string(ToString(s.outcome))].get<int>() + 1;
      if (s.outcome == SearchOutcome::kSolved) solved_times.push_back(s.time_s);
      if (s.outcome == SearchOutcome::kRejected) {
        rejected_times.push_back(s.time_s);
        if (s.configs == 0) ++rejected_without_search;
      }
    }
    algos[std::string(ToString(a))] = {
        {"configs", Stats(configs)},
        {"time_s", Stats(times)},
        {"cpu_time_s", Stats(cpu_times)},
        {"overhead_s_mean", Mean(overheads)},
        {"filter_calls_mean", Mean(filter_calls)},
        {"filters_skipped_mean", Mean(filters_skipped)},
        {"backjumped_actions_mean", Mean(backjumped)},
        {"collision_checks_mean", Mean(collision_checks)},
        {"outcomes", outcomes},
        {"solved_time_s_mean", Mean(solved_times)},
        {"rejected_time_s_mean", Mean(rejected_times)},
        {"rejected_without_search", rejected_without_search},
        {"rejected_without_search_share",
         by[a].empty()
             ? 0.0
             : static_cast<double>(rejected_without_search) / static_cast<double>(by[a].size())}};
  }
  j["algorithms"] = algos;

  // DFS against each filtering algorithm: "comparison" for saf, "comparison_saf_paper" for
  // saf-paper.
  for (const Algorithm other : {Algorithm::kSaf, Algorithm::kSafPaper}) {
    if (!by.count(Algorithm::kDfs) || !by.count(other)) continue;
    const auto& dfs = by[Algorithm::kDfs];
    const auto& saf = by[other];
    int false_rejections = 0, saf_limit = 0, both_solved = 0, same = 0, saf_more = 0;
    int saf_fewer = 0, comparable = 0;
    std::vector<int> saf_more_runs, false_rejection_runs;
    for (std::size_t i = 0; i < dfs.size(); ++i) {
      const SearchSummary& d = dfs[i]->summary;
      const SearchSummary& s = saf[i]->summary;
      if (d.outcome == SearchOutcome::kSolved && s.outcome == SearchOutcome::kRejected) {
        ++false_rejections;
        false_rejection_runs.push_back(dfs[i]->run);
      }
      if (d.outcome == SearchOutcome::kSolved && IsLimit(s.outcome)) ++saf_limit;
      if (d.outcome == SearchOutcome::kSolved && s.outcome == SearchOutcome::kSolved) {
        ++both_solved;
        if (SameSolution(*dfs[i], *saf[i])) ++same;
      }
      // "SAF never explores more than DFS": violated whenever DFS finished (not timed out)
      // and SAF explored more, even if SAF then timed out; inconclusive when DFS timed out or
      // SAF timed out below DFS's count (a timed-out count depends on the machine's speed).
      const bool dfs_finished = d.outcome != SearchOutcome::kTimeout;
      if (dfs_finished && (s.outcome != SearchOutcome::kTimeout || s.configs > d.configs)) {
        ++comparable;
        if (s.configs > d.configs) {
          ++saf_more;
          saf_more_runs.push_back(dfs[i]->run);
        }
        if (s.configs < d.configs) ++saf_fewer;
      }
    }
    const double dfs_configs = algos["dfs"]["configs"]["mean"].get<double>();
    const std::string name(ToString(other));
    const double saf_configs = algos[name]["configs"]["mean"].get<double>();
    const double dfs_time = algos["dfs"]["time_s"]["mean"].get<double>();
    const double saf_time = algos[name]["time_s"]["mean"].get<double>();
    // DFS's statistic `key` of `what` over the other algorithm's, 0 when that one is 0.
    const auto ratio = [&](const char* what, const char* key) {
      const double o = algos[name][what][key].get<double>();
      return o > 0 ? algos["dfs"][what][key].get<double>() / o : 0.0;
    };
    j[other == Algorithm::kSaf ? "comparison" : "comparison_saf_paper"] = {
        {"false_rejections", false_rejections},
        {"false_rejection_runs", false_rejection_runs},
        {"saf_limit_where_dfs_solved", saf_limit},
        {"both_solved", both_solved},
        {"same_solution", same},
        {"same_solution_rate",
         both_solved == 0 ? 0.0 : static_cast<double>(same) / static_cast<double>(both_solved)},
        {"comparable_runs", comparable},
        {"saf_more_configs", saf_more},
        {"saf_more_configs_runs", saf_more_runs},
        {"saf_fewer_configs", saf_fewer},
        {"configs_ratio_dfs_over_saf", saf_configs > 0 ? dfs_configs / saf_configs : 0.0},
        {"time_ratio_dfs_over_saf", saf_time > 0 ? dfs_time / saf_time : 0.0},
        {"median_time_ratio_dfs_over_saf", ratio("time_s", "median")},
        {"cpu_time_ratio_dfs_over_saf", ratio("cpu_time_s", "mean")},
        {"median_cpu_time_ratio_dfs_over_saf", ratio("cpu_time_s", "median")}};
  }
  return j;
}

}  // namespace ctamp
