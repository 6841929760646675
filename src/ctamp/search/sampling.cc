#include "ctamp/search/sampling.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "ctamp/common/error.h"

// Written by hand: none of the project's libraries (OMPL, Eigen) offers Van der Corput or
// Halton sequences, and Boost.Random's quasi-random engines (Sobol, Faure, Niederreiter) are
// other sequences than the paper's.

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::array<int, kMaxHaltonDims> kPrimes = {2,  3,  5,  7,  11, 13, 17, 19,
                                                     23, 29, 31, 37, 41, 43, 47, 53};
// The largest double below 1: radical inverses are clamped to it, since summing the digits of
// a huge index in an odd base may round up to exactly 1.
const double kBelowOne = std::nextafter(1.0, 0.0);

void CheckCount(const char* function, int n, const SequenceOptions& options) {
  if (n < 0) throw InputError(function, 0, "n", fmt::format("must be >= 0, got {}", n));
  if (options.offset > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(n)) {
    throw InputError(function, 0, "offset",
                     fmt::format("offset {} + n {} overflows the index", options.offset, n));
  }
}

void CheckDims(const char* function, int dims) {
  if (dims < 1 || dims > kMaxHaltonDims) {
    throw InputError(function, 0, "dims",
                     fmt::format("must lie in [1, {}], got {}", kMaxHaltonDims, dims));
  }
}

// Maps u in [0, 1) to [lo, hi), keeping the result below hi despite rounding (lo when lo == hi).
double Scale(double u, double lo, double hi) {
  const double x = lo + (hi - lo) * u;
  return x < hi ? x : (lo < hi ? std::nextafter(hi, lo) : lo);
}

}  // namespace

double RadicalInverse(std::uint64_t index, int base) {
  if (base < 2)
    throw InputError("RadicalInverse", 0, "base", fmt::format("must be >= 2, got {}", base));
  const auto b = static_cast<std::uint64_t>(base);
  const double inv_base = 1.0 / base;
  double factor = inv_base;
  double value = 0;
  while (index > 0) {
    value += static_cast<double>(index % b) * factor;
    index /= b;
    factor *= inv_base;
  }
  return std::min(value, kBelowOne);
}

std::vector<double> VanDerCorput(int n, int base, const SequenceOptions& options) {
  CheckCount("VanDerCorput", n, options);
  if (base < 2)
    throw InputError("VanDerCorput", 0, "base", fmt::format("must be >= 2, got {}", base));
  std::vector<double> values(n);
  for (int i = 0; i < n; ++i) values[i] = RadicalInverse(options.offset + i + 1, base);
  return values;
}

Eigen::VectorXd HaltonPoint(std::uint64_t index, int dims) {
  CheckDims("HaltonPoint", dims);
  Eigen::VectorXd p(dims);
  for (int k = 0; k < dims; ++k) p[k] = RadicalInverse(index, kPrimes[k]);
  return p;
}

std::vector<Eigen::VectorXd> Halton(int n, int dims, const SequenceOptions& options) {
  CheckCount("Halton", n, options);
  CheckDims("Halton", dims);
  std::vector<Eigen::VectorXd> points;
  points.reserve(n);
  for (int i = 0; i < n; ++i) points.push_back(HaltonPoint(options.offset + i + 1, dims));
  return points;
}

std::vector<double> SampleAngles(int n, const SequenceOptions& options) {
  CheckCount("SampleAngles", n, options);
  std::vector<double> angles = VanDerCorput(n, 2, options);
  for (double& a : angles) a = Scale(a, -kPi, kPi);
  return angles;
}

std::vector<Eigen::Vector3d> SamplePlacements(int n, const Eigen::Vector2d& half_sizes,
                                              const SequenceOptions& options) {
  CheckCount("SamplePlacements", n, options);
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(half_sizes[k]) || half_sizes[k] < 0) {
      throw InputError("SamplePlacements", 0, k == 0 ? "half_sizes.x" : "half_sizes.y",
                       fmt::format("must be finite and >= 0, got {}", half_sizes[k]));
    }
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const std::uint64_t index = options.offset + i + 1;
    out.emplace_back(Scale(RadicalInverse(index, 2), -half_sizes.x(), half_sizes.x()),
                     Scale(RadicalInverse(index, 3), -half_sizes.y(), half_sizes.y()),
                     Scale(RadicalInverse(index, 5), -kPi, kPi));
  }
  return out;
}

std::vector<Eigen::Vector4d> SampleRegrasp(int n, const Box3& box, const SequenceOptions& options) {
  CheckCount("SampleRegrasp", n, options);
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(box.lo[k]) || !std::isfinite(box.hi[k]) || box.lo[k] > box.hi[k]) {
      throw InputError("SampleRegrasp", 0, fmt::format("box[{}]", k),
                       fmt::format("need finite lo <= hi, got [{}, {}]", box.lo[k], box.hi[k]));
    }
  }
  std::vector<Eigen::Vector4d> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const std::uint64_t index = options.offset + i + 1;
    out.emplace_back(Scale(RadicalInverse(index, 2), box.lo.x(), box.hi.x()),
                     Scale(RadicalInverse(index, 3), box.lo.y(), box.hi.y()),
                     Scale(RadicalInverse(index, 5), box.lo.z(), box.hi.z()),
                     Scale(RadicalInverse(index, 7), -kPi, kPi));
  }
  return out;
}

}  // namespace ctamp
