#include "ctamp/kinmap/kinematic_maps.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ctamp/common/error.h"
#include "ctamp/kinmap/cell_chunks.h"

namespace ctamp {
namespace {

// Outward slack on the returned plane offsets, radians: covers the rounding of the change to
// world coordinates.
constexpr double kOffsetSlack = 1e-9;

// The cells [first, last] of one axis that a box intersects.
struct AxisRange {
  int first = 0;
  int last = -1;
  int Count() const { return last - first + 1; }
};

}  // namespace

Eigen::Vector3i MapGrid::Coords(int index) const {
  return Eigen::Vector3i(index % size.x(), (index / size.x()) % size.y(),
                         index / (size.x() * size.y()));
}

Eigen::Vector3d MapGrid::Centre(int index) const {
  return resolution * (origin + Coords(index)).cast<double>();
}

std::optional<int> MapGrid::CellOf(const Eigen::Vector3d& p) const {
  int ijk[3];
  for (int d = 0; d < 3; ++d) {
    const double u = std::floor(p[d] / resolution + 0.5) - origin[d];
    if (!(u >= 0 && u < size[d])) return std::nullopt;  // also rejects NaN
    ijk[d] = static_cast<int>(u);
  }
  return Index(ijk[0], ijk[1], ijk[2]);
}

MapGrid MapGrid::Covering(const Eigen::Vector3d& centre, double radius, double resolution) {
  MapGrid grid;
  grid.resolution = resolution;
  for (int d = 0; d < 3; ++d) {
    const int lo = static_cast<int>(std::floor((centre[d] - radius) / resolution + 0.5));
    const int hi = static_cast<int>(std::floor((centre[d] + radius) / resolution + 0.5));
    grid.origin[d] = lo;
    grid.size[d] = hi - lo + 1;
  }
  return grid;
}

int KinematicMap::ReachableCount() const {
  return static_cast<int>(std::count(reachable.begin(), reachable.end(), std::uint8_t{1}));
}

std::optional<Arc> KinematicMap::CellArc(int index) const {
  if (!reachable[index]) return std::nullopt;
  return Arc{gamma_min[index], gamma_max[index]};
}

void LinearizeOptions::Validate() const {
  if (max_fit_cells < 1) {
    throw InputError("--max-fit-cells", 0, "max_fit_cells",
                     "must be at least 1, got " + std::to_string(max_fit_cells));
  }
  if (dilation_cells < 0) {
    throw InputError("LinearizeOptions", 0, "dilation_cells",
                     "must be at least 0, got " + std::to_string(dilation_cells));
  }
  if (!(angle_margin_steps >= 0) || !std::isfinite(angle_margin_steps)) {
    throw InputError("LinearizeOptions", 0, "angle_margin_steps",
                     "must be a finite number >= 0, got " + std::to_string(angle_margin_steps));
  }
}

KinematicMaps::KinematicMaps(std::string robot_name, std::string robot_identity, double resolution,
                             double angle_step, std::vector<MapPair> pairs,
                             std::array<ArmMaps, 2> arms, double build_time_s)
    : robot_name_(std::move(robot_name)),
      robot_identity_(std::move(robot_identity)),
      resolution_(resolution),
      angle_step_(angle_step),
      pairs_(std::move(pairs)),
      arms_(std::move(arms)),
      build_time_s_(build_time_s) {
  for (const ArmMaps& a : arms_) {
    CTAMP_DEMAND(a.maps.size() == pairs_.size());
    CTAMP_DEMAND(a.grid.resolution == resolution_);
    for (const KinematicMap& m : a.maps) {
      const auto n = static_cast<std::size_t>(a.grid.CellCount());
      CTAMP_DEMAND(m.reachable.size() == n && m.gamma_min.size() == n && m.gamma_max.size() == n);
    }
  }
}

int KinematicMaps::PairIndex(std::string_view name) const {
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    if (pairs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int KinematicMaps::PairIndexOrThrow(std::string_view name) const {
  const int index = PairIndex(name);
  if (index < 0) {
    std::string known;
    for (const MapPair& p : pairs_) known += (known.empty() ? "" : ", ") + p.name;
    throw InputError("kinematic maps", 0, "pair",
                     "no map for pair '" + std::string(name) + "' (maps hold: " + known + ")");
  }
  return index;
}

const KinematicMap& KinematicMaps::map(Arm a, int pair_index) const {
  CTAMP_DEMAND(pair_index >= 0 && pair_index < static_cast<int>(pairs_.size()));
  const ArmMaps& am = arms_[Index(a)];
  if (chunks_) {
    chunks_->Require(Index(a) * pairs_.size() + pair_index, 0, am.grid.CellCount() - 1);
  }
  return am.maps[pair_index];
}

const ArmMaps& KinematicMaps::arm(Arm a) const {
  for (int p = 0; p < static_cast<int>(pairs_.size()); ++p) map(a, p);
  return arms_[Index(a)];
}

void KinematicMaps::VerifyAll() const {
  if (chunks_) chunks_->RequireAll();
}

void KinematicMaps::set_linearize_options(const LinearizeOptions& options) {
  options.Validate();
  linearize_options_ = options;
}

bool KinematicMaps::MayBeFeasible(Arm a, std::string_view pair, const Eigen::Vector3d& p_WT,
                                  double gamma) const {
  const int index = PairIndexOrThrow(pair);
  const ArmMaps& am = arms_[Index(a)];
  const std::optional<int> cell = am.grid.CellOf(p_WT);
  if (!cell) return false;
  if (chunks_) chunks_->Require(Index(a) * pairs_.size() + index, *cell, *cell);
  const std::optional<Arc> arc = am.maps[index].CellArc(*cell);
  return arc && arc->ContainsModulo(gamma);
}

LinearBounds KinematicMaps::Linearize(Arm arm, std::string_view pair, const Box3& box) const {
  const int index = PairIndexOrThrow(pair);
  if (box.lo.hasNaN() || box.hi.hasNaN()) {
    throw InputError("Linearize", 0, "box", "NaN bound on the TCP position");
  }
  const ArmMaps& am = arms_[Index(arm)];
  const MapGrid& grid = am.grid;
  const KinematicMap& map = am.maps[index];
  const double h = grid.resolution;

  // The cells the box intersects: cell n spans u in [n - 1/2, n + 1/2] with u = x / h - origin.
  // Closed on both sides, with a little slack outward, so that a TCP on a cell boundary counts
  // for both cells.
  AxisRange range[3];
  for (int d = 0; d < 3; ++d) {
    if (box.lo[d] > box.hi[d]) return {};
    const double ulo = std::max(box.lo[d] / h - grid.origin[d], -1.0);
    const double uhi = std::min(box.hi[d] / h - grid.origin[d], static_cast<double>(grid.size[d]));
    const int dilation = linearize_options_.dilation_cells;
    range[d].first = std::max(0, static_cast<int>(std::ceil(ulo - 0.5 - 1e-9)) - dilation);
    range[d].last =
        std::min(grid.size[d] - 1, static_cast<int>(std::floor(uhi + 0.5 + 1e-9)) + dilation);
    if (range[d].Count() <= 0) return {};
  }
  const long cells = static_cast<long>(range[0].Count()) * range[1].Count() * range[2].Count();
  const int nx = grid.size.x(), ny = grid.size.y();
  if (chunks_) {
    // Every cell read below lies between these two in memory.
    chunks_->Require(Index(arm) * pairs_.size() + index,
                     grid.Index(range[0].first, range[1].first, range[2].first),
                     grid.Index(range[0].last, range[1].last, range[2].last));
  }
  const std::uint8_t* reachable = map.reachable.data();
  const float* gmin = map.gamma_min.data();
  const float* gmax = map.gamma_max.data();

  if (cells > linearize_options_.max_fit_cells) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int k = range[2].first; k <= range[2].last; ++k) {
      for (int j = range[1].first; j <= range[1].last; ++j) {
        const int row = (k * ny + j) * nx;
        for (int i = range[0].first; i <= range[0].last; ++i) {
          if (!reachable[row + i]) continue;
          lo = std::min<double>(lo, gmin[row + i]);
          hi = std::max<double>(hi, gmax[row + i]);
        }
      }
    }
    if (lo > hi) return {};
    const double margin = linearize_options_.angle_margin_steps * angle_step_;
    return {.feasible = true, .m_lo = lo - margin, .m_hi = hi + margin};
  }

  // Local coordinates t = r - r0 about the middle of the cell range, for conditioning. Per axis
  // and cell: the centre t, the part [a, b] of the cell inside the box, and (pass 2) the extreme
  // values of the planes' terms over [a, b]. On the stack unless a range exceeds 64 cells.
  enum Column { kCentre, kClipA, kClipB, kMinHi, kMaxLo, kColumns };
  int longest = 0;
  for (int d = 0; d < 3; ++d) longest = std::max(longest, range[d].Count());
  constexpr int kStackCells = 64;
  double stack_buffer[3 * kColumns * kStackCells];
  std::vector<double> heap_buffer;
  const int stride = std::max(longest, kStackCells);
  double* buffer = stack_buffer;
  if (longest > kStackCells) {
    heap_buffer.resize(3 * kColumns * static_cast<std::size_t>(stride));
    buffer = heap_buffer.data();
  }
  auto column = [&](int d, Column c) { return buffer + (d * kColumns + c) * stride; };
  Eigen::Vector3d r0;
  for (int d = 0; d < 3; ++d) {
    r0[d] = h * (grid.origin[d] + 0.5 * (range[d].first + range[d].last));
    double* centre = column(d, kCentre);
    double* a = column(d, kClipA);
    double* b = column(d, kClipB);
    for (int cell = range[d].first; cell <= range[d].last; ++cell) {
      const double c = h * (grid.origin[d] + cell);
      const int s = cell - range[d].first;
      centre[s] = c - r0[d];
      // The part of the cell inside the box; a dilated cell outside the box applies at the
      // nearest face of the box.
      a[s] = std::clamp(c - 0.5 * h, box.lo[d], box.hi[d]) - r0[d];
      b[s] = std::clamp(c + 0.5 * h, box.lo[d], box.hi[d]) - r0[d];
    }
  }
  const double* cx = column(0, kCentre);
  const double* cy = column(1, kCentre);
  const double* cz = column(2, kCentre);

  // Pass 1: the sums of the two least-squares fits.
  int n = 0;
  Eigen::Vector3d st = Eigen::Vector3d::Zero();
  Eigen::Matrix3d stt = Eigen::Matrix3d::Zero();
  double sg_hi = 0, sg_lo = 0;
  Eigen::Vector3d stg_hi = Eigen::Vector3d::Zero(), stg_lo = Eigen::Vector3d::Zero();
  for (int k = range[2].first; k <= range[2].last; ++k) {
    const double tz = cz[k - range[2].first];
    for (int j = range[1].first; j <= range[1].last; ++j) {
      const double ty = cy[j - range[1].first];
      const int row = (k * ny + j) * nx;
      for (int i = range[0].first; i <= range[0].last; ++i) {
        if (!reachable[row + i]) continue;
        const Eigen::Vector3d t(cx[i - range[0].first], ty, tz);
        const double ghi = gmax[row + i], glo = gmin[row + i];
        ++n;
        st += t;
        stt.noalias() += t * t.transpose();
        sg_hi += ghi;
        sg_lo += glo;
        stg_hi += ghi * t;
        stg_lo += glo * t;
      }
    }
  }
  if (n == 0) return {};

  // Normals: n = C^+ c with C the covariance of the centres and c their covariance with gamma.
  // The pseudo-inverse gives zero slope along directions the cells do not span (a single
  // layer), where the least-squares plane is undetermined.
  const Eigen::Vector3d mean = st / n;
  const Eigen::Matrix3d cov = stt / n - mean * mean.transpose();
  Eigen::Vector3d n_hi = Eigen::Vector3d::Zero(), n_lo = Eigen::Vector3d::Zero();
  if (n >= 2) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    const Eigen::Vector3d c_hi = stg_hi / n - mean * (sg_hi / n);
    const Eigen::Vector3d c_lo = stg_lo / n - mean * (sg_lo / n);
    const double threshold = 1e-6 * h * h;
    for (int e = 0; e < 3; ++e) {
      const double lambda = eig.eigenvalues()[e];
      if (lambda <= threshold) continue;
      const Eigen::Vector3d v = eig.eigenvectors().col(e);
      n_hi += v * (v.dot(c_hi) / lambda);
      n_lo += v * (v.dot(c_lo) / lambda);
    }
  }

  // Pass 2: offsets. Per axis and cell, the minimum of n_hi . t and the maximum of n_lo . t over
  // the clipped cell, so that the plane bounds the cell value over the whole of cell ∩ box.
  for (int d = 0; d < 3; ++d) {
    const double* a = column(d, kClipA);
    const double* b = column(d, kClipB);
    double* min_hi = column(d, kMinHi);
    double* max_lo = column(d, kMaxLo);
    for (int s = 0; s < range[d].Count(); ++s) {
      min_hi[s] = std::min(n_hi[d] * a[s], n_hi[d] * b[s]);
      max_lo[s] = std::max(n_lo[d] * a[s], n_lo[d] * b[s]);
    }
  }
  const double* mh[3] = {column(0, kMinHi), column(1, kMinHi), column(2, kMinHi)};
  const double* ml[3] = {column(0, kMaxLo), column(1, kMaxLo), column(2, kMaxLo)};
  double m_hi = -std::numeric_limits<double>::infinity();
  double m_lo = std::numeric_limits<double>::infinity();
  for (int k = range[2].first; k <= range[2].last; ++k) {
    const double hz = mh[2][k - range[2].first], lz = ml[2][k - range[2].first];
    for (int j = range[1].first; j <= range[1].last; ++j) {
      const double hy = hz + mh[1][j - range[1].first], ly = lz + ml[1][j - range[1].first];
      const int row = (k * ny + j) * nx;
      for (int i = range[0].first; i <= range[0].last; ++i) {
        if (!reachable[row + i]) continue;
        m_hi = std::max(m_hi, gmax[row + i] - (hy + mh[0][i - range[0].first]));
        m_lo = std::min(m_lo, gmin[row + i] - (ly + ml[0][i - range[0].first]));
      }
    }
  }
  // Back to world coordinates: f(r) = n . (r - r0) + m.
  const double margin = linearize_options_.angle_margin_steps * angle_step_;
  return {.feasible = true,
          .n_lo = n_lo,
          .m_lo = m_lo - n_lo.dot(r0) - kOffsetSlack - margin,
          .n_hi = n_hi,
          .m_hi = m_hi - n_hi.dot(r0) + kOffsetSlack + margin};
}

}  // namespace ctamp
