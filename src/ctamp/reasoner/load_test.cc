// Limits under load (docs/RELIABILITY.md): in one process, 1000 filterings of the stacking
// network and 100 end-to-end solves of the pick-and-place task with a time limit. Checks that
// the resident set does not grow once warmed up (no per-call leak of LP models, collision
// worlds, planners or networks) and that every solve returns within its time limit.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ctamp/filter/filter.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/reasoner/test_tasks.h"

namespace ctamp {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Resident set size in bytes: the second field of /proc/self/statm, in pages.
long ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size_pages = 0;
  long resident_pages = 0;
  statm >> size_pages >> resident_pages;
  return resident_pages * sysconf(_SC_PAGESIZE);
}

using e2e::LoadTask;
using e2e::SharedSetup;
using e2e::Task;

// The whole load in one test, so that the memory figures cover both kinds of call.
TEST(LoadTest, ThousandFilteringsAndHundredSolvesKeepMemoryFlatAndObeyTheTimeLimit) {
  constexpr int kFilterCalls = 1000;
  constexpr int kSolves = 100;
  constexpr int kWarmupFilterCalls = 100;
  constexpr int kWarmupSolves = 10;
  constexpr double kTimeLimitS = 0.5;
  // Beyond the limit: building the collision world, the network and the planner before the
  // search, the culprit analysis after a rejection, and one IK/collision/filter step between
  // two polls of the deadline; a noisy shared machine may stall the process for a while, and
  // a sanitizer slows everything about threefold. A solve that ignored its limit would take
  // seconds longer (the search would run to its cutoff or exhaustion).
  const double slack_s = kSanitized ? 4.0 : 1.5;

  const RobotSetup& setup = SharedSetup();
  const Task stacking = LoadTask("stacking");
  const ConstraintNetwork network = BuildNetwork(stacking.scene, stacking.sequence);
  const DomainList initial = InitialDomains(network);
  ASSERT_FALSE(initial.empty());
  Task pick_place = LoadTask("pick_place");
  Task unreachable = pick_place;
  OverrideObjectPose(&unreachable.scene, "cup2", Eigen::Vector4d(1.10, -0.7, 0.80, 0.0));

  int consistent = 0;
  int mismatches = 0;
  double max_filter_s = 0;
  std::vector<Domain> first_results;
  auto filter_once = [&](int i) {
    const std::size_t which = static_cast<std::size_t>(i) % initial.size();
    Domain domain = initial[which];
    const Clock::time_point t0 = Clock::now();
    const FilterSummary s = FilterDomain(network, setup.maps, FilterOptions{}, &domain);
    max_filter_s = std::max(max_filter_s, SecondsSince(t0));
    if (s.consistent()) ++consistent;
    if (first_results.size() == which) {
      first_results.push_back(domain);
    } else if (domain.lo != first_results[which].lo || domain.hi != first_results[which].hi) {
      ++mismatches;
    }
  };

  int outcomes[5] = {0, 0, 0, 0, 0};
  double max_solve_s = 0;
  auto solve_once = [&](int i) {
    // DFS and SAF in turn, a new seed each time, and two in ten instances unreachable: SAF
    // rejects them in the initial filtering (and runs the culprit analysis), DFS searches
    // until its time limit.
    const Task& task = i % 10 >= 8 ? unreachable : pick_place;
    SolveOptions options;
    options.search.algorithm = i % 2 == 0 ? Algorithm::kSaf : Algorithm::kDfs;
    options.search.seed = static_cast<std::uint64_t>(i);
    options.search.time_limit_s = kTimeLimitS;
    options.search.path_time_limit_s = 0.2;
    options.search.smooth = false;  // smoothing is outside time_s (search.h)
    const Clock::time_point t0 = Clock::now();
    const SolveReport report = SolveSequence(setup, task.scene, task.sequence, options);
    const double wall_s = SecondsSince(t0);
    max_solve_s = std::max(max_solve_s, wall_s);
    ++outcomes[static_cast<int>(report.result.summary.outcome)];
    EXPECT_LE(wall_s, kTimeLimitS + slack_s)
        << "solve " << i << ": " << report.result.summary.BriefReport();
    EXPECT_LE(report.result.summary.time_s, kTimeLimitS + slack_s) << "solve " << i;
  };

  // Warm-up: lazily built tables (CLP's message tables in the per-thread simplex pool, OMPL's
  // and FCL's static data, the allocator's arenas) reach their steady size.
  for (int i = 0; i < kWarmupFilterCalls; ++i) filter_once(i);
  for (int i = 0; i < kWarmupSolves; ++i) solve_once(i);
  const long rss_warm = ResidentBytes();

  for (int i = kWarmupFilterCalls; i < kFilterCalls; ++i) filter_once(i);
  for (int i = kWarmupSolves; i < kSolves; ++i) solve_once(i);
  const long rss_end = ResidentBytes();

  const double growth_mb = static_cast<double>(rss_end - rss_warm) / (1 << 20);
  std::printf(
      "load: rss after warm-up %.1f MB, at the end %.1f MB (growth %+.2f MB); max filter call "
      "%.1f ms; max solve %.3f s for a limit of %.1f s; outcomes solved %d rejected %d cutoff "
      "%d timeout %d\n",
      static_cast<double>(rss_warm) / (1 << 20), static_cast<double>(rss_end) / (1 << 20),
      growth_mb, 1e3 * max_filter_s, max_solve_s, kTimeLimitS, outcomes[0], outcomes[1],
      outcomes[2], outcomes[3]);
  RecordProperty("rss_growth_kb", static_cast<int>((rss_end - rss_warm) / 1024));

  // Every call on the same domain gives the same bounds: no state leaks between calls.
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(consistent, 0);
  EXPECT_GT(outcomes[static_cast<int>(SearchOutcome::kSolved)], 0);
  EXPECT_GT(outcomes[static_cast<int>(SearchOutcome::kRejected)], 0);
  // The limit was reached, so the check above tested it (DFS cannot exhaust the unreachable
  // instance's 10 x 500 x 10 ... samples, with a path per configuration, in 0.5 s).
  EXPECT_GT(outcomes[static_cast<int>(SearchOutcome::kTimeout)], 0);

  // Memory. After the warm-up the process is at its steady size; what remains is allocator
  // noise, measured at 0.01 MB here (the heap only grows when a later call needs a larger
  // peak than every earlier one). The threshold of 1.5 MB is far above that and below the
  // smallest per-call leak measured by leaking on purpose in this test: one FclCollisionWorld
  // of the pick-and-place scene per solve (about 29 KB) gave +2.6 MB over the 90 solves, one
  // ClpSimplex with the stacking network's columns and 40 rows per filter call (about 40 KB)
  // gave +35 MB over the 900 filterings. Under AddressSanitizer freed blocks sit in its
  // quarantine (256 MB by default), so the RSS grows without a leak; there LeakSanitizer
  // checks leaks instead, at exit.
  constexpr double kMaxGrowthMb = 1.5;
  if (!kSanitized) {
    EXPECT_LT(growth_mb, kMaxGrowthMb);
  }
}

}  // namespace
}  // namespace ctamp
