#include "ctamp/experiments/shards.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

// A whole experiment of `runs` runs with made-up records (no robot needed): outcomes, counts,
// times and solutions vary with the run.
ExperimentResult WholeResult(int runs) {
  ExperimentResult r;
  r.kind = ExperimentKind::kStacking;
  r.options.runs = runs;
  r.options.seed = 40;
  r.options.max_configs = 0;
  r.options.jobs = 2;
  r.wall_time_s = 1.5;
  for (int run = 0; run < runs; ++run) {
    for (const Algorithm a : r.options.algorithms) {
      RunRecord rec;
      rec.run = run;
      rec.seed = 40 + run;
      rec.algorithm = a;
      SearchSummary& s = rec.summary;
      s.outcome = run % 3 == 2 ? SearchOutcome::kRejected : SearchOutcome::kSolved;
      s.configs = 3 + run * (a == Algorithm::kDfs ? 5 : 2);
      s.samples = 10 * s.configs + 1;
      s.ik_calls = s.samples - 1;
      s.collision_checks = 7 * run;
      s.time_s = 0.001 * s.configs + 1e-7 * run;
      s.overhead_s = a == Algorithm::kSaf ? 0.0003 * run : 0;
      s.filter_time_s = s.overhead_s / 3;
      s.path_time_s = 0.1 / (run + 1);
      s.cpu_time_s = 0.9 * s.time_s;
      if (s.outcome == SearchOutcome::kSolved) {
        rec.instances = {run, run + 1, 2};
        for (int i = 0; i < 3; ++i) {
          rec.configurations.push_back(JointVector::Constant(0.1 * run + 1.0 / 3.0 * i));
        }
      }
      r.records.push_back(rec);
    }
  }
  return r;
}

// The shard `k` of `n` of `whole`, as RunExperiment returns it.
ExperimentResult ShardOf(const ExperimentResult& whole, int k, int n) {
  ExperimentResult r = whole;
  r.options.shard = {k, n};
  r.records.clear();
  const int first = r.options.shard.First(whole.options.runs);
  const int last = r.options.shard.Last(whole.options.runs);
  for (const RunRecord& rec : whole.records) {
    if (rec.run >= first && rec.run < last) r.records.push_back(rec);
  }
  r.wall_time_s = 0.5;
  return r;
}

ExperimentProvenance Provenance() {
  return {.robot_name = "justin_torso",
          .robot_identity = "0123456789abcdef",
          .maps_resolution = 0.05,
          .maps_angle_step = 0.0997,
          .commit = "abc"};
}

class ShardsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ctamp_shards_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes the n shards of `whole` into dir_/shard-k and returns the folders.
  std::vector<fs::path> WriteShards(const ExperimentResult& whole, int n) {
    std::vector<fs::path> dirs;
    for (int k = 0; k < n; ++k) {
      const fs::path d = dir_ / ("shard-" + std::to_string(k));
      const ExperimentResult shard = ShardOf(whole, k, n);
      WriteShardStarted(shard.kind, shard.options, Provenance(), d);
      WriteShardFolder(shard, Provenance(), d);
      dirs.push_back(d);
    }
    return dirs;
  }
  // The InputError of MergeShards, or a failure when it merges.
  static InputError MergeError(const std::vector<fs::path>& dirs) {
    try {
      MergeShards(dirs);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "merged";
    return InputError("", 0, "", "");
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fs::path dir_;
};

TEST_F(ShardsTest, MergedShardsGiveTheWholeExperimentsFiles) {
  const ExperimentResult whole = WholeResult(7);
  const std::vector<fs::path> dirs = WriteShards(whole, 3);
  // Given in any order.
  const MergedExperiment merged = MergeShards({dirs[2], dirs[0], dirs[1]});
  EXPECT_EQ(merged.shards, dirs);
  EXPECT_EQ(merged.provenance.commit, "abc");
  EXPECT_TRUE(merged.result.options.shard.whole());
  EXPECT_DOUBLE_EQ(merged.result.wall_time_s, 1.5);
  EXPECT_EQ(RunsCsv(merged.result), RunsCsv(whole));
  EXPECT_EQ(InstancesCsv(merged.result), InstancesCsv(whole));
  EXPECT_EQ(SummaryJson(merged.result).dump(), SummaryJson(whole).dump());
  ASSERT_EQ(merged.result.records.size(), whole.records.size());
  for (std::size_t i = 0; i < whole.records.size(); ++i) {
    EXPECT_EQ(merged.result.records[i].instances, whole.records[i].instances);
    EXPECT_EQ(merged.result.records[i].configurations, whole.records[i].configurations);
  }
  // A shard's runs.csv holds its rows of the whole one.
  const std::string shard_rows = Read(dirs[1] / "runs.csv");
  EXPECT_EQ(RunsCsv(ShardOf(whole, 1, 3)), shard_rows);
  EXPECT_NE(RunsCsv(whole).find(shard_rows.substr(shard_rows.find('\n') + 1)), std::string::npos);
  // More shards than runs: the empty shards merge too.
  fs::remove_all(dir_);
  const std::vector<fs::path> many = WriteShards(WholeResult(2), 4);
  EXPECT_EQ(RunsCsv(MergeShards(many).result), RunsCsv(WholeResult(2)));
}

TEST_F(ShardsTest, RefusesAMissingOrRepeatedShard) {
  const std::vector<fs::path> dirs = WriteShards(WholeResult(5), 3);
  InputError e = MergeError({dirs[0], dirs[2]});
  EXPECT_NE(std::string(e.what()).find("shard 1/3 is missing"), std::string::npos) << e.what();
  EXPECT_EQ(e.file(), dir_.string());
  e = MergeError({dirs[0], dirs[1], dirs[2], dirs[1]});
  EXPECT_EQ(e.file(), dirs[1].string());
  EXPECT_NE(std::string(e.what()).find("is also"), std::string::npos) << e.what();
  EXPECT_NO_THROW(MergeShards(dirs));
}

TEST_F(ShardsTest, RefusesAShardThatDidNotComplete) {
  const ExperimentResult whole = WholeResult(4);
  const std::vector<fs::path> dirs = WriteShards(whole, 2);
  // Killed while running: the manifest still says running; the Slurm script's marker is shown.
  const ExperimentResult shard = ShardOf(whole, 1, 2);
  WriteShardStarted(shard.kind, shard.options, Provenance(), dirs[1]);
  std::ofstream(dirs[1] / "slurm.exit") << "exit status 137 (job 12_1)\n";
  InputError e = MergeError(dirs);
  EXPECT_EQ(e.file(), dirs[1].string());
  EXPECT_EQ(e.field(), "status");
  EXPECT_NE(std::string(e.what()).find("status running; Slurm: exit status 137 (job 12_1)"),
            std::string::npos)
      << e.what();
  WriteShardFailed(shard.kind, shard.options, Provenance(), "scene: bad", dirs[1]);
  e = MergeError(dirs);
  EXPECT_NE(std::string(e.what()).find("status failed: scene: bad"), std::string::npos) << e.what();
  ExperimentResult interrupted = shard;
  interrupted.interrupted = true;
  interrupted.records.resize(2);
  WriteShardFolder(interrupted, Provenance(), dirs[1]);
  EXPECT_NE(std::string(MergeError(dirs).what()).find("status interrupted"), std::string::npos);
  // Run again, it merges.
  WriteShardFolder(shard, Provenance(), dirs[1]);
  EXPECT_EQ(RunsCsv(MergeShards(dirs).result), RunsCsv(whole));
}

TEST_F(ShardsTest, RefusesShardsOfDifferentExperimentsOptionsOrBuilds) {
  const ExperimentResult whole = WholeResult(4);
  const std::vector<fs::path> dirs = WriteShards(whole, 2);
  const auto rewrite = [&](auto change) {
    ExperimentResult shard = ShardOf(whole, 1, 2);
    ExperimentProvenance provenance = Provenance();
    change(&shard, &provenance);
    WriteShardFolder(shard, provenance, dirs[1]);
    return MergeError(dirs);
  };
  InputError e = rewrite([](ExperimentResult* r, ExperimentProvenance*) { r->options.seed = 41; });
  EXPECT_EQ(e.file(), dirs[1].string());
  EXPECT_EQ(e.field(), "options.seed") << e.what();
  e = rewrite([](ExperimentResult*, ExperimentProvenance* p) { p->commit = "def"; });
  EXPECT_EQ(e.field(), "provenance.commit") << e.what();
  e = rewrite(
      [](ExperimentResult* r, ExperimentProvenance*) { r->options.search.lookahead = false; });
  EXPECT_EQ(e.field(), "options.search") << e.what();
  // Every switch of the improved search decides rows too.
  for (bool SearchOptions::*flag :
       {&SearchOptions::filter_after_checks, &SearchOptions::adaptive_filter,
        &SearchOptions::lazy_domain_list, &SearchOptions::backjump,
        &SearchOptions::linearize_memory}) {
    e = rewrite([flag](ExperimentResult* r, ExperimentProvenance*) {
      r->options.search.*flag = !(r->options.search.*flag);
    });
    EXPECT_EQ(e.field(), "options.search") << e.what();
  }
  e = rewrite(
      [](ExperimentResult* r, ExperimentProvenance*) { r->kind = ExperimentKind::kPickPlace; });
  EXPECT_EQ(e.field(), "experiment") << e.what();
  // A different jobs count does not change rows: it merges, with shard 0's jobs.
  ExperimentResult more_jobs = ShardOf(whole, 1, 2);
  more_jobs.options.jobs = 7;
  WriteShardFolder(more_jobs, Provenance(), dirs[1]);
  EXPECT_EQ(MergeShards(dirs).result.options.jobs, 2);
  // Shard 1 of 3 beside shard 0 of 2.
  WriteShardFolder(ShardOf(whole, 1, 3), Provenance(), dirs[1]);
  EXPECT_EQ(MergeError(dirs).field(), "shard.count");
}

TEST_F(ShardsTest, RefusesFoldersThatAreNoShardsOrHoldBadFiles) {
  const std::vector<fs::path> dirs = WriteShards(WholeResult(4), 2);
  EXPECT_EQ(MergeError({dirs[0], dir_ / "nowhere"}).file(), (dir_ / "nowhere").string());
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(MergeError({dirs[0], dir_ / "empty"}).file(), (dir_ / "empty" / "shard.json").string());
  std::ofstream(dirs[1] / "shard.json") << "{\"format\": ";
  InputError e = MergeError(dirs);
  EXPECT_EQ(e.file(), (dirs[1] / "shard.json").string());
  EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
  WriteShardFolder(ShardOf(WholeResult(4), 1, 2), Provenance(), dirs[1]);
  const std::string records = Read(dirs[1] / "records.json");
  std::ofstream(dirs[1] / "records.json") << records.substr(0, records.size() / 2);
  EXPECT_EQ(MergeError(dirs).file(), (dirs[1] / "records.json").string());
  // Records of other runs than the manifest says.
  ExperimentResult wrong = ShardOf(WholeResult(4), 1, 2);
  wrong.records.pop_back();
  WriteShardFolder(wrong, Provenance(), dirs[1]);
  e = MergeError(dirs);
  EXPECT_EQ(e.field(), "records");
  EXPECT_NE(std::string(e.what()).find("3 records, expected 4"), std::string::npos) << e.what();
  EXPECT_EQ(MergeError({}).file(), "DIR");
}

}  // namespace
}  // namespace ctamp
