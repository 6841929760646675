#include "ctamp/kinmap/covering_arc.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <queue>
#include <utility>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;

}  // namespace

bool Arc::IsFull() const { return hi - lo >= kTwoPi; }

bool Arc::ContainsModulo(double gamma) const {
  if (IsFull()) return true;
  // The smallest gamma + 2πk >= lo.
  const double shifted = gamma + kTwoPi * std::ceil((lo - gamma) / kTwoPi);
  return shifted <= hi;
}

int AngleSampleCount(double angle_step) {
  CTAMP_DEMAND(angle_step > 0);
  return static_cast<int>(std::ceil(kTwoPi / angle_step - 1e-9));
}

std::optional<Arc> CoveringArc(std::span<const std::uint8_t> feasible) {
  const int n = static_cast<int>(feasible.size());
  CTAMP_DEMAND(n > 0);
  const double step = kTwoPi / n;
  // The largest circular run of infeasible samples.
  int first_feasible = -1;
  for (int k = 0; k < n; ++k) {
    if (feasible[k]) {
      first_feasible = k;
      break;
    }
  }
  if (first_feasible < 0) return std::nullopt;
  int best_gap = 0;
  int best_end = 0;  // the first feasible sample after the best gap
  int gap = 0;
  // Walk once round the circle starting just after a feasible sample, so that no gap wraps.
  for (int t = 1; t <= n; ++t) {
    const int k = (first_feasible + t) % n;
    if (feasible[k]) {
      if (gap > best_gap) {
        best_gap = gap;
        best_end = k;
      }
      gap = 0;
    } else {
      ++gap;
    }
  }
  // Widened by one step each side, the arc spans (n - gap + 1) steps: at gap <= 1, a full turn.
  if (best_gap <= 1) return Arc{-kPi, kPi};
  const double lo = -kPi + best_end * step - step;
  const double hi = lo + (n - best_gap + 1) * step;
  return Arc{lo, hi};
}

void UnwrapArcs(const Eigen::Vector3i& size, std::span<const std::uint8_t> reachable,
                std::vector<Arc>* arcs, std::span<const double> delay) {
  const int nx = size.x(), ny = size.y(), nz = size.z();
  const int count = nx * ny * nz;
  CTAMP_DEMAND(static_cast<int>(reachable.size()) == count);
  CTAMP_DEMAND(static_cast<int>(arcs->size()) == count);
  std::vector<Arc>& a = *arcs;
  const int offsets[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  auto for_neighbours = [&](int c, auto&& f) {
    const int i0 = c % nx, j0 = (c / nx) % ny, k0 = c / (nx * ny);
    for (const auto& o : offsets) {
      const int i = i0 + o[0], j = j0 + o[1], k = k0 + o[2];
      if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) continue;
      const int d = (k * ny + j) * nx + i;
      if (reachable[d]) f(d);
    }
  };
  CTAMP_DEMAND(delay.empty() || static_cast<int>(delay.size()) == count);
  // The placement priority: the arc's width plus the cell's delay.
  auto width = [&](int c) { return a[c].hi - a[c].lo + (delay.empty() ? 0.0 : delay[c]); };

  // Quality-guided flood fill (as in phase unwrapping): narrow arcs, whose position is well
  // defined, are placed first; wide arcs last, so that where the field winds round a line (a
  // top grasp's angle follows the azimuth round the shoulder) the unavoidable cut falls where
  // the arcs are widest. Each component is seeded at its narrowest arc, which keeps its value.
  using Entry = std::pair<double, int>;  // (width, cell); ties broken by cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> frontier;
  std::vector<std::uint8_t> state(count, 0);  // 0 untouched, 1 queued, 2 placed
  std::vector<int> order;
  order.reserve(count);
  for (int c = 0; c < count; ++c) {
    if (reachable[c]) order.push_back(c);
  }
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return width(x) < width(y); });
  for (int seed : order) {
    if (state[seed] != 0) continue;
    state[seed] = 2;
    for_neighbours(seed, [&](int d) {
      if (state[d] == 0) {
        state[d] = 1;
        frontier.push({width(d), d});
      }
    });
    while (!frontier.empty()) {
      const int u = frontier.top().second;
      frontier.pop();
      double sum_mid = 0;
      int n = 0;
      for_neighbours(u, [&](int e) {
        if (state[e] == 2) {
          sum_mid += 0.5 * (a[e].lo + a[e].hi);
          ++n;
        }
      });
      CTAMP_DEMAND(n > 0);
      const double ref = sum_mid / n;
      Arc& arc = a[u];
      if (arc.IsFull()) {
        const double w = arc.hi - arc.lo;
        arc.lo = ref - 0.5 * w;
        arc.hi = ref + 0.5 * w;
      } else {
        const double mid = 0.5 * (arc.lo + arc.hi);
        const double shift = kTwoPi * std::round((ref - mid) / kTwoPi);
        arc.lo += shift;
        arc.hi += shift;
      }
      state[u] = 2;
      for_neighbours(u, [&](int d) {
        if (state[d] == 0) {
          state[d] = 1;
          frontier.push({width(d), d});
        }
      });
    }
  }
}

}  // namespace ctamp
