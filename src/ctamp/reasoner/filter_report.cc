#include "ctamp/reasoner/filter_report.h"

#include <chrono>

namespace ctamp {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

FilterReport FilterSequence(const RobotModel& robot, const Scene& scene, const Sequence& sequence,
                            const KinematicBounds& bounds, const FilterSequenceOptions& options) {
  options.filter.Validate();
  RequireCollisionFreeInitialState(robot, scene);
  FilterReport report;
  const Clock::time_point start = Clock::now();
  report.network = BuildNetwork(scene, sequence, options.network);
  report.num_constraints = CountPaperRows(report.network);
  report.network_time_s = SecondsSince(start);

  Clock::time_point t0 = Clock::now();
  report.initial = InitialDomains(report.network);
  report.domains = report.initial;
  report.summary = FilterDomainList(report.network, bounds, options.filter, &report.domains);
  report.filter_time_s = SecondsSince(t0);

  t0 = Clock::now();
  if (!report.summary.consistent() && options.find_culprit) {
    report.culprit = FindCulprit(scene, sequence, bounds, options.network, options.filter);
  }
  report.culprit_time_s = SecondsSince(t0);
  report.time_s = SecondsSince(start);
  return report;
}

}  // namespace ctamp
