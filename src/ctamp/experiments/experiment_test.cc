#include "ctamp/experiments/experiment.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

RunRecord Record(int run, Algorithm a, SearchOutcome o, int configs, std::vector<int> inst = {}) {
  RunRecord r;
  r.run = run;
  r.seed = 100 + run;
  r.algorithm = a;
  r.summary.outcome = o;
  r.summary.configs = configs;
  r.summary.time_s = 0.01 * configs;
  r.instances = std::move(inst);
  for (std::size_t i = 0; i < r.instances.size(); ++i) {
    r.configurations.push_back(JointVector::Constant(0.1 * r.instances[i]));
  }
  return r;
}

TEST(ExperimentTest, SummaryCountsFalseRejectionsLimitsAndSameSolutions) {
  ExperimentResult result;
  result.kind = ExperimentKind::kStacking;
  result.options.runs = 4;
  result.options.max_configs = 0;
  using A = Algorithm;
  using O = SearchOutcome;
  result.records = {
      Record(0, A::kDfs, O::kSolved, 20, {1, 2}), Record(0, A::kSaf, O::kSolved, 5, {1, 2}),
      Record(1, A::kDfs, O::kSolved, 30, {3, 4}), Record(1, A::kSaf, O::kSolved, 6, {3, 5}),
      Record(2, A::kDfs, O::kSolved, 8, {1, 1}),  Record(2, A::kSaf, O::kRejected, 0),
      Record(3, A::kDfs, O::kSolved, 9, {2, 2}),  Record(3, A::kSaf, O::kCutoff, 12),
  };
  const nlohmann::json j = SummaryJson(result);
  const nlohmann::json& c = j["comparison"];
  EXPECT_EQ(c["false_rejections"], 1);
  EXPECT_EQ(c["false_rejection_runs"], nlohmann::json::array({2}));
  EXPECT_EQ(c["saf_limit_where_dfs_solved"], 1);
  EXPECT_EQ(c["both_solved"], 2);
  EXPECT_DOUBLE_EQ(c["same_solution_rate"].get<double>(), 0.5);
  EXPECT_EQ(c["saf_more_configs"], 1);
  EXPECT_EQ(j["algorithms"]["dfs"]["outcomes"]["solved"], 4);
  EXPECT_EQ(j["algorithms"]["saf"]["outcomes"]["cutoff"], 1);
  EXPECT_EQ(j["algorithms"]["saf"]["rejected_without_search"], 1);
  EXPECT_DOUBLE_EQ(j["algorithms"]["dfs"]["configs"]["mean"].get<double>(), 16.75);
  EXPECT_DOUBLE_EQ(j["algorithms"]["dfs"]["configs"]["median"].get<double>(), 14.5);
}

TEST(ExperimentTest, SummaryOfAnInterruptedExperimentCountsTheRunsDone) {
  ExperimentResult result;
  result.kind = ExperimentKind::kPickPlace;
  result.options.runs = 50;
  result.interrupted = true;
  result.records = {Record(0, Algorithm::kDfs, SearchOutcome::kSolved, 6, {1, 2}),
                    Record(0, Algorithm::kSaf, SearchOutcome::kSolved, 6, {1, 2}),
                    Record(1, Algorithm::kDfs, SearchOutcome::kTimeout, 9),
                    Record(1, Algorithm::kSaf, SearchOutcome::kRejected, 0)};
  const nlohmann::json j = SummaryJson(result);
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["runs_requested"], 50);
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_EQ(j["algorithms"]["dfs"]["outcomes"]["interrupted"], 0);
  EXPECT_EQ(j["comparison"]["both_solved"], 1);
}

TEST(ExperimentTest, SameSolutionComparesInstancesAndConfigurations) {
  RunRecord a = Record(0, Algorithm::kDfs, SearchOutcome::kSolved, 2, {1, 2});
  RunRecord b = Record(0, Algorithm::kSaf, SearchOutcome::kSolved, 2, {1, 2});
  EXPECT_TRUE(SameSolution(a, b));
  b.configurations[1](3) += 1e-6;
  EXPECT_FALSE(SameSolution(a, b));
  b = Record(0, Algorithm::kSaf, SearchOutcome::kSolved, 2, {1, 3});
  EXPECT_FALSE(SameSolution(a, b));
  b = Record(0, Algorithm::kSaf, SearchOutcome::kRejected, 0);
  EXPECT_FALSE(SameSolution(a, b));
}

TEST(ExperimentTest, RejectsBadOptions) {
  auto with = [](auto change) {
    ExperimentOptions o;
    change(o);
    return o;
  };
  EXPECT_NO_THROW(ExperimentOptions().Validate());
  EXPECT_THROW(with([](ExperimentOptions& o) { o.runs = 0; }).Validate(), InputError);
  EXPECT_THROW(with([](ExperimentOptions& o) { o.max_configs = -2; }).Validate(), InputError);
  EXPECT_THROW(with([](ExperimentOptions& o) { o.time_limit_s = 0; }).Validate(), InputError);
  EXPECT_THROW(with([](ExperimentOptions& o) { o.jobs = 0; }).Validate(), InputError);
  EXPECT_THROW(with([](ExperimentOptions& o) {
                 o.algorithms = {Algorithm::kSaf, Algorithm::kSaf};
               }).Validate(),
               InputError);
  EXPECT_THROW(with([](ExperimentOptions& o) { o.algorithms.clear(); }).Validate(), InputError);
}

// The real robot, small runs: every experiment, a few instances, small sample counts.
class ExperimentRunTest : public ::testing::TestWithParam<ExperimentKind> {
 protected:
  static void SetUpTestSuite() { setup_ = LoadRobotSetup(RobotFiles{}, {}).release(); }
  static void TearDownTestSuite() {
    delete setup_;
    setup_ = nullptr;
  }
  static ExperimentOptions SmallOptions(int jobs) {
    ExperimentOptions o;
    o.runs = 2;
    o.seed = 11;
    o.max_configs = 40;
    o.time_limit_s = 30;
    o.jobs = jobs;
    o.search.place_samples = 40;
    o.search.pour_samples = 40;
    // The check budget, not the (load-dependent) time limit, ends a hard path-planning call.
    o.path_checks = 20000;
    o.search.path_time_limit_s = 30;
    return o;
  }
  static const RobotSetup* setup_;
};
const RobotSetup* ExperimentRunTest::setup_ = nullptr;

TEST_P(ExperimentRunTest, WritesWellFormedCsvAndSummaryWithoutFalseRejections) {
  const ExperimentResult r = RunExperiment(*setup_, GetParam(), SmallOptions(2));
  ASSERT_EQ(r.records.size(), 4u);
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    EXPECT_EQ(r.records[i].run, static_cast<int>(i / 2));
    EXPECT_EQ(r.records[i].algorithm, i % 2 == 0 ? Algorithm::kDfs : Algorithm::kSaf);
    EXPECT_LE(r.records[i].summary.configs, 40);
  }
  const std::filesystem::path csv =
      std::filesystem::path(CTAMP_BINARY_DIR) /
      ("experiment_test_" + std::string(ToString(GetParam())) + ".csv");
  WriteRunsCsv(r, csv);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "run,seed,algorithm,outcome,configs,samples,time_s,overhead_s,filter_time_s,"
            "path_time_s,ik_calls,collision_checks,cpu_time_s");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 12) << line;
  }
  EXPECT_EQ(rows, 4);
  const nlohmann::json j = SummaryJson(r);
  EXPECT_EQ(j["comparison"]["false_rejections"], 0) << j.dump(2);
  EXPECT_EQ(j["comparison"]["saf_more_configs"], 0) << j.dump(2);
  if (IsRejection(GetParam())) {
    EXPECT_EQ(j["algorithms"]["dfs"]["outcomes"]["solved"], 0) << j.dump(2);
    EXPECT_EQ(j["algorithms"]["saf"]["outcomes"]["solved"], 0) << j.dump(2);
  }
}

TEST_P(ExperimentRunTest, SameSeedGivesSameRecordsWithAnyNumberOfJobs) {
  const ExperimentResult a = RunExperiment(*setup_, GetParam(), SmallOptions(1));
  const ExperimentResult b = RunExperiment(*setup_, GetParam(), SmallOptions(2));
  ASSERT_EQ(a.records.size(), b.records.size());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    const RunRecord& x = a.records[i];
    const RunRecord& y = b.records[i];
    EXPECT_EQ(x.run, y.run);
    EXPECT_EQ(x.algorithm, y.algorithm);
    EXPECT_EQ(x.summary.outcome, y.summary.outcome);
    EXPECT_EQ(x.summary.configs, y.summary.configs);
    EXPECT_EQ(x.summary.samples, y.summary.samples);
    EXPECT_EQ(x.summary.ik_calls, y.summary.ik_calls);
    if (x.summary.outcome == SearchOutcome::kSolved) {
      EXPECT_TRUE(SameSolution(x, y));
    }
  }
}

TEST_F(ExperimentRunTest, TheInstanceOrderIsFixedUnlessEachRunSeedsIt) {
  ExperimentOptions o = SmallOptions(1);
  EXPECT_FALSE(o.shuffle_instances);  // the paper's deterministic order by default
  const ExperimentResult fixed = RunExperiment(*setup_, ExperimentKind::kPickPlace, o);
  o.shuffle_instances = true;
  const ExperimentResult shuffled = RunExperiment(*setup_, ExperimentKind::kPickPlace, o);
  EXPECT_EQ(SummaryJson(shuffled)["shuffle_instances"], true);
  EXPECT_EQ(SummaryJson(fixed)["shuffle_instances"], false);
  ASSERT_EQ(shuffled.records.size(), fixed.records.size());
  int differ = 0;
  for (std::size_t i = 0; i < fixed.records.size(); ++i) {
    const RunRecord& x = shuffled.records[i];
    const RunRecord& y = fixed.records[i];
    ASSERT_EQ(x.summary.outcome, SearchOutcome::kSolved);
    ASSERT_EQ(y.summary.outcome, SearchOutcome::kSolved);
    // Same instances of the scene, but the first grasp tried (and taken) differs.
    differ += !x.configurations.front().isApprox(y.configurations.front(), 1e-9);
  }
  EXPECT_EQ(differ, static_cast<int>(fixed.records.size()));
}

// Shards by construction: shard K of N holds exactly the records the whole experiment has for
// its runs (the seeds are seed + r, the path budget machine-independent).
TEST_F(ExperimentRunTest, ShardsHoldTheSameRecordsAsTheWholeExperiment) {
  ExperimentOptions o = SmallOptions(1);
  o.runs = 3;
  const ExperimentResult whole = RunExperiment(*setup_, ExperimentKind::kStacking, o);
  ASSERT_EQ(whole.records.size(), 6u);
  std::vector<RunRecord> sharded;
  for (int k = 0; k < 2; ++k) {
    o.shard = {k, 2};
    const ExperimentResult part = RunExperiment(*setup_, ExperimentKind::kStacking, o);
    EXPECT_EQ(part.records.size(), k == 0 ? 2u : 4u);
    sharded.insert(sharded.end(), part.records.begin(), part.records.end());
  }
  ASSERT_EQ(sharded.size(), whole.records.size());
  for (std::size_t i = 0; i < sharded.size(); ++i) {
    const RunRecord& x = sharded[i];
    const RunRecord& y = whole.records[i];
    EXPECT_EQ(x.run, y.run);
    EXPECT_EQ(x.seed, y.seed);
    EXPECT_EQ(x.algorithm, y.algorithm);
    EXPECT_EQ(x.summary.outcome, y.summary.outcome);
    EXPECT_EQ(x.summary.configs, y.summary.configs);
    EXPECT_EQ(x.summary.samples, y.summary.samples);
    EXPECT_EQ(x.summary.collision_checks, y.summary.collision_checks);
    EXPECT_EQ(x.instances, y.instances);
    EXPECT_EQ(x.configurations, y.configurations);
  }
  o.shard = {2, 2};
  EXPECT_THROW(RunExperiment(*setup_, ExperimentKind::kStacking, o), InputError);
}

INSTANTIATE_TEST_SUITE_P(AllExperiments, ExperimentRunTest, ::testing::ValuesIn(kAllExperiments),
                         [](const auto& info) {
                           std::string n(ToString(info.param));
                           std::erase(n, '-');
                           return n;
                         });

}  // namespace
}  // namespace ctamp
