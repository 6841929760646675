#include "ctamp/io/results.h"

#include <algorithm>
#include <limits>

namespace ctamp {
namespace {

using ojson = nlohmann::ordered_json;

ojson Header(const char* format) { return {{"format", format}, {"version", kResultsVersion}}; }

// The culprit keys shared by every result.
void AddCulprit(int action, bool finals, int final_line, const Sequence& sequence, ojson* j) {
  const bool has_action = action > 0 && action <= static_cast<int>(sequence.actions.size());
  (*j)["culprit_action"] = has_action ? ojson(action) : ojson(nullptr);
  (*j)["culprit_line"] = has_action ? ojson(sequence.actions[action - 1].line) : ojson(nullptr);
  (*j)["culprit_text"] = has_action ? ojson(sequence.actions[action - 1].text) : ojson(nullptr);
  (*j)["culprit_finals"] = finals;
  // The one `final` goal to blame (FindCulprit), as a list so that the key keeps its type.
  (*j)["culprit_final_lines"] = finals ? ojson::array({final_line}) : ojson::array();
}

ojson Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
ojson Vec(const Eigen::Vector3i& v) { return {v.x(), v.y(), v.z()}; }

ojson CountsJson(const CheckCounts& c) {
  return {{"samples", c.samples},
          {"feasible", c.feasible},
          {"violations_cells", c.violations_cells},
          {"violations_linear", c.violations_linear},
          {"rate_cells", c.CellRate()},
          {"rate_linear", c.LinearRate()}};
}

}  // namespace

ojson SolveReportToJson(const SolveReport& report, const Scene& scene, const Sequence& sequence,
                        const SearchOptions& options) {
  const SearchSummary& s = report.result.summary;
  ojson j = Header("ctamp-solve-result");
  j["scene"] = scene.file.string();
  j["sequence"] = sequence.file.string();
  j["algorithm"] = std::string(ToString(options.algorithm));
  j["seed"] = options.seed;
  j["outcome"] = std::string(ToString(s.outcome));
  j["message"] = s.message;
  j["num_actions"] = sequence.actions.size();
  j["num_variables"] = report.num_variables;
  j["num_constraints"] = report.num_constraints;
  j["configs"] = s.configs;
  j["samples"] = s.samples;
  j["rejected_domain"] = s.rejected_domain;
  j["rejected_filter"] = s.rejected_filter;
  j["rejected_ik"] = s.rejected_ik;
  j["rejected_collision"] = s.rejected_collision;
  j["rejected_path"] = s.rejected_path;
  j["backtracks"] = s.backtracks;
  j["ik_calls"] = s.ik_calls;
  j["collision_checks"] = s.collision_checks;
  j["filter_calls"] = s.filter_calls;
  j["lp_solves"] = s.lp_solves;
  j["domains_created"] = s.domains_created;
  j["domains_kept"] = s.domains_kept;
  AddCulprit(s.culprit_action, s.culprit_finals, s.culprit_final_line, sequence, &j);
  j["time_s"] = s.time_s;
  j["overhead_s"] = s.overhead_s;
  j["network_time_s"] = report.network_time_s;
  j["filter_time_s"] = s.filter_time_s;
  j["ik_time_s"] = s.ik_time_s;
  j["collision_time_s"] = s.collision_time_s;
  j["path_time_s"] = s.path_time_s;
  j["smoothing_time_s"] = s.smoothing_time_s;
  return j;
}

ojson FilterReportToJson(const FilterReport& report, const Scene& scene, const Sequence& sequence) {
  const ConstraintNetwork& network = report.network;
  const FilterSummary& s = report.summary;
  ojson j = Header("ctamp-filter-result");
  j["scene"] = scene.file.string();
  j["sequence"] = sequence.file.string();
  j["outcome"] = s.consistent() ? "consistent" : "inconsistent";
  j["consistent"] = s.consistent();
  j["message"] = s.message;
  j["num_actions"] = sequence.actions.size();
  j["num_variables"] = network.variables.size();
  j["num_constraints"] = report.num_constraints;
  j["num_constraint_instances"] = ConstraintInstances(network).size();
  j["num_rows"] = network.rows.size();
  j["num_kinematic"] = network.kinematic.size();
  j["num_periodic"] = network.periodic.size();
  j["lp_solves"] = s.lp_solves;
  j["domains_created"] = s.domains_created;
  j["domains_kept"] = s.domains_kept;
  AddCulprit(report.culprit.action, report.culprit.finals, report.culprit.final_line, sequence, &j);
  j["time_s"] = report.time_s;
  j["network_time_s"] = report.network_time_s;
  j["filter_time_s"] = report.filter_time_s;
  j["culprit_time_s"] = report.culprit_time_s;
  ojson intervals = ojson::object();
  for (std::size_t i = 0; i < network.variables.size() && !report.domains.empty(); ++i) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const Domain& d : report.domains) {
      lo = std::min(lo, d.lo[i]);
      hi = std::max(hi, d.hi[i]);
    }
    intervals[network.variables[i].name] = {lo, hi};
  }
  j["intervals"] = std::move(intervals);
  return j;
}

ojson KinmapBuildToJson(const KinmapSummary& summary, const RobotModel& robot,
                        const std::filesystem::path& file) {
  ojson j = Header("ctamp-kinmap-build");
  j["file"] = file.string();
  j["robot"] = robot.name();
  j["robot_identity"] = robot.identity();
  j["pairs"] = summary.pairs;
  j["threads"] = summary.threads;
  j["cells"] = summary.cells;
  j["cells_in_reach"] = summary.cells_in_reach;
  j["cell_tests"] = summary.cell_tests;
  j["angle_tests"] = summary.angle_tests;
  j["ik_calls"] = summary.ik_calls;
  j["reachable_cells"] = summary.reachable_cells;
  j["cells_per_s"] = summary.CellsPerSecond();
  j["build_time_s"] = summary.build_time_s;
  return j;
}

ojson KinmapInfoToJson(const KinematicMaps& maps, const std::filesystem::path& file) {
  ojson j = Header("ctamp-kinmap-info");
  j["file"] = file.string();
  j["format_version"] = maps.format_version();
  j["robot"] = maps.robot_name();
  j["robot_identity"] = maps.robot_identity();
  j["resolution"] = maps.resolution();
  j["angle_step"] = maps.angle_step();
  j["angle_samples"] = AngleSampleCount(maps.angle_step());
  j["build_time_s"] = maps.build_time_s();
  ojson arms = ojson::object();
  for (Arm a : kBothArms) {
    const ArmMaps& am = maps.arm(a);
    arms[std::string(ToString(a))] = {{"grid_origin", Vec(am.grid.origin)},
                                      {"grid_size", Vec(am.grid.size)},
                                      {"cells", am.grid.CellCount()},
                                      {"shoulder", Vec(am.p_W_shoulder)},
                                      {"reach", am.reach}};
  }
  j["arms"] = std::move(arms);
  ojson pairs = ojson::array();
  for (std::size_t p = 0; p < maps.pairs().size(); ++p) {
    const MapPair& mp = maps.pairs()[p];
    ojson reachable = ojson::object();
    for (Arm a : kBothArms) {
      reachable[std::string(ToString(a))] = maps.map(a, static_cast<int>(p)).ReachableCount();
    }
    pairs.push_back({{"name", mp.name}, {"axis", Vec(mp.axis)}, {"reachable_cells", reachable}});
  }
  j["pairs"] = std::move(pairs);
  return j;
}

ojson KinmapCheckToJson(const CheckSummary& summary, const CheckOptions& options, bool exact_ik,
                        const std::array<std::string_view, 2>& reference_ik) {
  // The counts at cell centres (the ones that must be 0) at the top, those off the centres
  // under "off_grid".
  ojson j = Header("ctamp-kinmap-check");
  j.update(CountsJson(summary.on_grid));
  j["off_grid"] = CountsJson(summary.off_grid);
  j["seed"] = options.seed;
  j["exact_ik"] = exact_ik;
  j["reference_ik"] = {{"left", reference_ik[0]}, {"right", reference_ik[1]}};
  j["time_s"] = summary.time_s;
  return j;
}

}  // namespace ctamp
