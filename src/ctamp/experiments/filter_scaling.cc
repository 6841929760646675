#include "ctamp/experiments/filter_scaling.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>

#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/constraints/network.h"

namespace ctamp {
namespace {

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void FilterScalingOptions::Validate() const {
  if (max_actions < 1 || max_actions > 10) {
    throw InputError("--max-actions", 0, "max_actions",
                     fmt::format("must be in [1, 10], got {}", max_actions));
  }
  if (repeats < 1) {
    throw InputError("--repeats", 0, "repeats", fmt::format("must be >= 1, got {}", repeats));
  }
  filter.Validate();
}

Scene FilterScalingScene() {
  // Seven cups, as in §VIII-A, in front of the left shoulder (the same table as the shipped
  // scenes); generated as YAML so that the scene loader's checks apply.
  std::string yaml =
      "name: filter_scaling\n"
      "bodies:\n  table:\n    size: [0.70, 1.60, 0.05]\n    position: [0.80, 0.00, 0.775]\n"
      "locations:\n  table:\n    body: table\n    position: [0.80, 0.00]\n"
      "    size: [0.62, 1.52]\nobjects:\n";
  const double xs[7] = {0.55, 0.65, 0.75, 0.55, 0.65, 0.75, 0.60};
  const double ys[7] = {0.30, 0.30, 0.30, 0.15, 0.15, 0.15, 0.00};
  for (int i = 0; i < 7; ++i) {
    yaml += fmt::format(
        "  cup{}:\n    kind: cup\n    radius: 0.04\n    height: 0.09\n    grasps:\n"
        "      top: {{delta: 0.08, epsilon: 0.01}}\n      side: {{delta: 0.05, epsilon: 0.05}}\n"
        "    stackable: true\n    stack_height: 0.025\n    stack_same_orientation: true\n"
        "    location: table\n    orientation: Oz1\n    pose: {{x: {}, y: {}, yaw_deg: {}}}\n",
        i + 1, xs[i], ys[i], 20 * i - 60);
  }
  return ParseScene(yaml, "<filter-scaling scene>");
}

Sequence FilterScalingSequence(const Scene& scene, const std::string& task, int num_actions) {
  if (task != "pick-place" && task != "stacking") {
    throw InputError("filter-scaling", 0, "task", "expected pick-place or stacking, got " + task);
  }
  if (num_actions < 1 || num_actions > 10) {
    throw InputError("filter-scaling", 0, "num_actions",
                     fmt::format("must be in [1, 10], got {}", num_actions));
  }
  std::string text;
  for (int a = 0; a < num_actions; ++a) {
    const int cup = a / 2 + 1;
    if (a % 2 == 0) {
      text += fmt::format("pick left_hand top Oz1 cup{}\n", cup);
    } else if (task == "pick-place" || cup == 1) {
      text += fmt::format("place left_hand top table Oz1 cup{}\n", cup);
    } else {
      text += fmt::format("stack left_hand top cup{} Oz1 cup{}\n", cup - 1, cup);
    }
  }
  return ParseSequence(text, "<" + task + " sequence>", scene);
}

std::vector<FilterScalingRow> RunFilterScaling(const KinematicBounds& bounds,
                                               const FilterScalingOptions& options) {
  using Clock = std::chrono::steady_clock;
  options.Validate();
  const Scene scene = FilterScalingScene();
  std::vector<FilterScalingRow> rows;
  for (const std::string task : {"pick-place", "stacking"}) {
    for (int n = 1; n <= options.max_actions; ++n) {
      const Sequence sequence = FilterScalingSequence(scene, task, n);
      const ConstraintNetwork network = BuildNetwork(scene, sequence);
      FilterScalingRow row{.task = task,
                           .num_actions = n,
                           .num_variables = static_cast<int>(network.variables.size()),
                           .num_constraints = CountPaperRows(network)};
      std::vector<double> times_ms;
      for (int r = 0; r < options.repeats; ++r) {
        DomainList domains = InitialDomains(network);
        row.num_domains = static_cast<int>(domains.size());
        const Clock::time_point start = Clock::now();
        const FilterSummary summary = FilterDomainList(network, bounds, options.filter, &domains);
        times_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        row.domains_kept = summary.domains_kept;
        row.lp_solves = summary.lp_solves;
      }
      row.filter_all_ms = MedianOf(times_ms);
      row.filter_ms = row.filter_all_ms / row.num_domains;
      rows.push_back(row);
    }
  }
  return rows;
}

void WriteFilterScalingCsv(const std::vector<FilterScalingRow>& rows,
                           const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string(), 0, "--out", "cannot open for writing");
  out << "task,num_actions,num_variables,num_constraints,filter_ms,num_domains,domains_kept,"
         "filter_all_ms,lp_solves\n";
  for (const FilterScalingRow& r : rows) {
    out << fmt::format("{},{},{},{},{:.4f},{},{},{:.4f},{}\n", r.task, r.num_actions,
                       r.num_variables, r.num_constraints, r.filter_ms, r.num_domains,
                       r.domains_kept, r.filter_all_ms, r.lp_solves);
  }
  if (!out) throw InputError(file.string(), 0, "--out", "write failed");
}

}  // namespace ctamp
