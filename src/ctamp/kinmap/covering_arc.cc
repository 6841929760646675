#include "ctamp/kinmap/covering_arc.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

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
                std::vector<Arc>* arcs) {
  const int nx = size.x(), ny = size.y(), nz = size.z();
  const int count = nx * ny * nz;
  CTAMP_DEMAND(static_cast<int>(reachable.size()) == count);
  CTAMP_DEMAND(static_cast<int>(arcs->size()) == count);
  std::vector<Arc>& a = *arcs;
  auto coords = [&](int c) { return Eigen::Vector3i(c % nx, (c / nx) % ny, c / (nx * ny)); };

  // Connected components first, to seed each at its cell closest to its centroid.
  std::vector<int> component(count, -1);
  std::vector<int> seeds;
  std::deque<int> queue;
  const int offsets[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  auto for_neighbours = [&](int c, auto&& f) {
    const Eigen::Vector3i ijk = coords(c);
    for (const auto& o : offsets) {
      const int i = ijk.x() + o[0], j = ijk.y() + o[1], k = ijk.z() + o[2];
      if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) continue;
      const int d = (k * ny + j) * nx + i;
      if (reachable[d]) f(d);
    }
  };
  int components = 0;
  for (int c = 0; c < count; ++c) {
    if (!reachable[c] || component[c] >= 0) continue;
    std::vector<int> members{c};
    component[c] = components;
    queue.push_back(c);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop_front();
      sum += coords(u).cast<double>();
      for_neighbours(u, [&](int d) {
        if (component[d] < 0) {
          component[d] = components;
          members.push_back(d);
          queue.push_back(d);
        }
      });
    }
    const Eigen::Vector3d centroid = sum / static_cast<double>(members.size());
    int seed = members.front();
    double best = 1e300;
    for (int m : members) {
      const double d2 = (coords(m).cast<double>() - centroid).squaredNorm();
      if (d2 < best) {
        best = d2;
        seed = m;
      }
    }
    seeds.push_back(seed);
    ++components;
  }

  std::vector<std::uint8_t> done(count, 0);
  for (int seed : seeds) {
    // The seed keeps its arc as CoveringArc returned it (midpoint within about [-π, π]).
    done[seed] = 1;
    queue.push_back(seed);
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop_front();
      for_neighbours(u, [&](int d) {
        if (done[d]) return;
        double sum_mid = 0;
        int n = 0;
        for_neighbours(d, [&](int e) {
          if (done[e]) {
            sum_mid += 0.5 * (a[e].lo + a[e].hi);
            ++n;
          }
        });
        const double ref = sum_mid / n;
        Arc& arc = a[d];
        if (arc.IsFull()) {
          const double width = arc.hi - arc.lo;
          arc.lo = ref - 0.5 * width;
          arc.hi = ref + 0.5 * width;
        } else {
          const double mid = 0.5 * (arc.lo + arc.hi);
          const double shift = kTwoPi * std::round((ref - mid) / kTwoPi);
          arc.lo += shift;
          arc.hi += shift;
        }
        done[d] = 1;
        queue.push_back(d);
      });
    }
  }
}

}  // namespace ctamp
