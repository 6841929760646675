#pragma once

// The experiments of §VIII-B: the same randomised instances (generators.h) solved by DFS and
// SAF end to end (SolveSequence), one record per run and algorithm, the paper's statistics
// (summary.json), and runs.csv. `ctamp experiment` is the command line of this file.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/common/shard.h"
#include "ctamp/experiments/generators.h"
#include "ctamp/reasoner/reasoner.h"

namespace ctamp {

/// Options of RunExperiment.
struct ExperimentOptions {
  /// Runs (randomised instances); each is solved by every algorithm. >= 1.
  int runs = 100;
  /// Run r uses seed + r for its instance and for the search (path planning, smoothing).
  std::uint64_t seed = 1;
  /// The slice of the runs to do: runs [shard.First(runs), shard.Last(runs)) with their own
  /// seeds seed + r, so that a shard's records equal the same records of the whole
  /// experiment (with path_checks, the machine-independent path budget). Whole by default.
  Shard shard;
  /// The algorithms, in output order. Not empty, no duplicates.
  std::vector<Algorithm> algorithms{Algorithm::kDfs, Algorithm::kSaf};
  /// Cutoff on configurations explored (the paper's plateau in Figs. 19-21); -1 means the
  /// experiment's default: none for 1-3, kRejectionMaxConfigs for 4-6. >= -1.
  int max_configs = -1;
  /// Wall-clock limit of one solve, seconds (a run can never hang). > 0.
  double time_limit_s = 60;
  /// Threads solving instances in parallel. >= 1.
  int jobs = 1;
  /// Budget of one path-planning call in collision checks (OMPL's validity checks), the
  /// planner's machine-independent limit: with it a run's result does not depend on the
  /// machine's speed or load, so the same seed gives the same runs anywhere. 0: time only.
  /// >= 0. The time limit search.path_time_limit_s still applies as a safety net.
  std::int64_t path_checks = 200000;
  /// false (default): every run draws each action's instances in the same, unshifted
  /// low-discrepancy order (instance seed 0), as the paper's "deterministic uniform sampling
  /// procedure based on Van der Corput sequences" (§III-A); runs differ in their objects'
  /// poses only. true: run r also seeds that order with seed + r
  /// (SearchOptions::instance_seed). The same for DFS and SAF.
  bool shuffle_instances = false;
  /// Search options other than algorithm, seed, max_configs and time_limit_s (sample counts of
  /// Table I, path budget, filter). Smoothing is off by default: the paper's times exclude it
  /// and the experiment compares searches.
  SearchOptions search = [] {
    SearchOptions s;
    s.smooth = false;
    return s;
  }();
  /// Optional stop flag (InterruptFlag() in common/interrupt.h): once set, no new solve
  /// starts and the solves under way end with outcome interrupted (search.interrupt is
  /// overridden by this). Not owned.
  const std::atomic<bool>* interrupt = nullptr;
  /// Called after each finished solve with (finished, total), from the worker threads but
  /// never concurrently.
  std::function<void(int, int)> progress;

  /// @throws InputError ("--runs", "--jobs", ...) for impossible values.
  void Validate() const;
};

/// The default cutoff of the rejection experiments (the paper's plateau).
inline constexpr int kRejectionMaxConfigs = 500;

/// One solve: one run, one algorithm. Steps are kept for the same-solution comparison.
struct RunRecord {
  int run = 0;
  std::uint64_t seed = 0;
  Algorithm algorithm = Algorithm::kDfs;
  SearchSummary summary;
  /// Per action of the solution: instance index and configuration (empty unless solved).
  std::vector<int> instances;
  std::vector<JointVector> configurations;
  /// The object the rejection generator put out of reach (empty for 1-3).
  std::string unreachable_object;
};

/// What RunExperiment produced.
struct ExperimentResult {
  ExperimentKind kind = ExperimentKind::kPickPlace;
  ExperimentOptions options;  ///< with max_configs resolved
  /// Ordered by run, then by options.algorithms, whatever options.jobs was; the runs of
  /// options.shard only. When interrupted, only the runs that every algorithm finished (none
  /// interrupted).
  std::vector<RunRecord> records;
  double wall_time_s = 0;
  /// The interrupt flag stopped the experiment before the shard's runs were done.
  bool interrupted = false;
};

/// Runs `kind` on `setup`'s robot: options.runs instances from the task's shipped scene and
/// sequence (data/scenes/<task>.yaml, data/sequences/<task>.txt), each solved by every
/// algorithm. Deterministic in everything but the times. When options.interrupt is set during
/// the experiment, returns early with `interrupted` and the runs finished so far.
/// @throws InputError for invalid options or when the shipped files are missing or bad.
ExperimentResult RunExperiment(const RobotSetup& setup, ExperimentKind kind,
                               const ExperimentOptions& options);

/// Whether two solved records return the same solution: same instance index at every step and
/// configurations equal within 1e-9 rad.
bool SameSolution(const RunRecord& a, const RunRecord& b);

/// runs.csv: header `run,seed,algorithm,outcome,configs,samples,time_s,overhead_s,
/// filter_time_s,path_time_s,ik_calls,collision_checks`, one row per record.
std::string RunsCsv(const ExperimentResult& result);

/// RunsCsv written to `file` (WriteFileAtomically).
/// @throws InputError when the file cannot be written.
void WriteRunsCsv(const ExperimentResult& result, const std::filesystem::path& file);

/// instances.csv: `run,seed,object,x,y,z,yaw,unreachable`, the initial pose of every object of
/// every run in `result.records` (regenerated from the seeds), so that a run can be replayed with
/// `ctamp solve --object NAME=x,y,z,yaw`.
/// @throws InputError when the shipped scene is missing or bad.
std::string InstancesCsv(const ExperimentResult& result);

/// InstancesCsv written to `file` (WriteFileAtomically).
/// @throws InputError when the file cannot be written.
void WriteInstancesCsv(const ExperimentResult& result, const std::filesystem::path& file);

/// summary.json: `runs` (the runs in records), `runs_requested`, `interrupted`; per algorithm the
/// mean, median and percentiles (10, 25, 75, 90) of configs and time_s, mean overhead, outcome
/// counts, rejections without search; across algorithms (when both DFS and SAF ran)
/// false_rejections (DFS solved, SAF rejected), saf_limit_where_dfs_solved (DFS solved, SAF hit
/// the cutoff or timeout), same_solution_rate, saf_more_configs (instances where SAF explored
/// more configurations than DFS), and the DFS/SAF ratios of mean configs and mean time.
nlohmann::json SummaryJson(const ExperimentResult& result);

/// Writes an experiment's folder: runs.csv, instances.csv and summary.json (pretty-printed),
/// each through WriteFileAtomically. Creates `dir`.
/// @throws InputError when a file cannot be written.
void WriteExperimentFolder(const ExperimentResult& result, const std::filesystem::path& dir);

}  // namespace ctamp
