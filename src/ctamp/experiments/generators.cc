#include "ctamp/experiments/generators.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

// Uniform doubles from mt19937_64 (whose output sequence the standard fixes) by hand:
// std::uniform_real_distribution's output is implementation-defined, and the same seed must
// give the same instance with any standard library.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    const double u = static_cast<double>(engine_() >> 11) * 0x1.0p-53;  // [0, 1)
    return lo + (hi - lo) * u;
  }
  int Index(int n) { return static_cast<int>((*this)(0.0, static_cast<double>(n))) % n; }

 private:
  std::mt19937_64 engine_;
};

struct Rect {
  double x_lo, x_hi, y_lo, y_hi;
};

double Distance(double x, double y, const std::array<double, 2>& c) {
  return std::hypot(x - c[0], y - c[1]);
}

// Where objects may stand: on the table's top, `margin` inside its edges, clear of every
// other fixed body by `margin`.
bool ClearOfBodies(const Scene& scene, double x, double y, double margin) {
  for (const FixedBody& b : scene.bodies) {
    if (b.name == "table") continue;
    const Eigen::Vector3d c = b.X_WB.translation();
    if (std::abs(x - c.x()) < 0.5 * b.size.x() + margin &&
        std::abs(y - c.y()) < 0.5 * b.size.y() + margin) {
      return false;
    }
  }
  return true;
}

bool ClearOfPlaced(const std::vector<Eigen::Vector2d>& placed, double x, double y, double gap) {
  for (const Eigen::Vector2d& p : placed) {
    if (std::hypot(p.x() - x, p.y() - y) < gap) return false;
  }
  return true;
}

// Draws (x, y) in `rect` satisfying `accept` by rejection sampling. The regions are chosen so
// that acceptance is likely; 100000 failures mean a broken region, our bug.
template <typename Accept>
Eigen::Vector2d Draw(Uniform& uniform, const Rect& rect, Accept accept) {
  for (int i = 0; i < 100000; ++i) {
    const double x = uniform(rect.x_lo, rect.x_hi);
    const double y = uniform(rect.y_lo, rect.y_hi);
    if (accept(x, y)) return {x, y};
  }
  CTAMP_DEMAND_MSG(false, "experiment generator: no admissible position in the region");
  return {};
}

const MovableObject& Require(const Scene& scene, const std::string& name) {
  const MovableObject* o = scene.FindObject(name);
  if (o == nullptr) {
    throw InputError(scene.file.string(), 0, "objects",
                     "the experiment needs an object '" + name + "'");
  }
  return *o;
}

void SetPose(Scene* scene, const std::string& name, const Eigen::Vector2d& xy, double yaw) {
  const double z = Require(*scene, name).X_WO.translation().z();
  OverrideObjectPose(scene, name, Eigen::Vector4d(xy.x(), xy.y(), z, yaw));
}

// The table's top, `margin` inside its edges.
Rect TableTop(const Scene& scene, double margin) {
  const FixedBody* table = scene.FindBody("table");
  if (table == nullptr) throw InputError(scene.file.string(), 0, "bodies", "no body 'table'");
  const Eigen::Vector3d c = table->X_WB.translation();
  return {c.x() - 0.5 * table->size.x() + margin, c.x() + 0.5 * table->size.x() - margin,
          c.y() - 0.5 * table->size.y() + margin, c.y() + 0.5 * table->size.y() - margin};
}

// The pick-place and stacking generators: three cups in `region`, `clearance` apart (rim to
// rim), random yaw; for rejection one of them (uniformly chosen, the paper's types 1, 2, 3)
// anywhere on the table at least `unreachable_from` from the left shoulder (out of reach of
// the task's grasp).
ExperimentInstance Cups(const Scene& base, std::uint64_t seed, const Rect& region, bool reject,
                        double clearance, double unreachable_from, double max_reach = 1e9) {
  Uniform uniform(seed);
  ExperimentInstance out{.scene = base, .unreachable_object = {}};
  const std::array<std::string, 3> cups{"cup1", "cup2", "cup3"};
  double radius = 0;
  for (const std::string& c : cups) radius = std::max(radius, Require(base, c).radius);
  const double gap = 2 * radius + clearance;
  const int unreachable = reject ? uniform.Index(3) : -1;
  std::vector<Eigen::Vector2d> placed;
  const Rect table = TableTop(base, radius + 0.01);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2d xy;
    if (i == unreachable) {
      xy = Draw(uniform, table, [&](double x, double y) {
        return Distance(x, y, kLeftShoulderXy) >= unreachable_from &&
               ClearOfBodies(out.scene, x, y, radius + 0.02) && ClearOfPlaced(placed, x, y, gap);
      });
      out.unreachable_object = cups[i];
    } else {
      xy = Draw(uniform, region, [&](double x, double y) {
        return Distance(x, y, kLeftShoulderXy) <= max_reach &&
               ClearOfBodies(out.scene, x, y, radius + 0.02) && ClearOfPlaced(placed, x, y, gap);
      });
    }
    placed.push_back(xy);
    SetPose(&out.scene, cups[i], xy, uniform(-std::numbers::pi, std::numbers::pi));
  }
  return out;
}

ExperimentInstance Glass(const Scene& base, std::uint64_t seed, bool reject) {
  Uniform uniform(seed);
  ExperimentInstance out{.scene = base, .unreachable_object = {}};
  const MovableObject& glass = Require(base, "glass");
  const MovableObject& bottle = Require(base, "bottle");
  // The glass on the left arm's side, the bottle on the right arm's, as in Fig. 13.
  const Eigen::Vector2d p_glass =
      Draw(uniform, Rect{0.50, 0.74, 0.08, 0.40},
           [&](double x, double y) { return ClearOfBodies(out.scene, x, y, glass.radius + 0.02); });
  const double gap = glass.radius + bottle.radius + 0.10;
  Eigen::Vector2d p_bottle;
  if (reject) {
    const Rect table = TableTop(base, bottle.radius + 0.01);
    p_bottle = Draw(uniform, table, [&](double x, double y) {
      return Distance(x, y, kRightShoulderXy) >= kSideGraspUnreachable &&
             ClearOfBodies(out.scene, x, y, bottle.radius + 0.02) &&
             ClearOfPlaced({p_glass}, x, y, gap);
    });
    out.unreachable_object = "bottle";
  } else {
    p_bottle = Draw(uniform, Rect{0.50, 0.74, -0.40, -0.08}, [&](double x, double y) {
      return ClearOfBodies(out.scene, x, y, bottle.radius + 0.02) &&
             ClearOfPlaced({p_glass}, x, y, gap);
    });
  }
  SetPose(&out.scene, "glass", p_glass, uniform(-std::numbers::pi, std::numbers::pi));
  SetPose(&out.scene, "bottle", p_bottle, uniform(-std::numbers::pi, std::numbers::pi));
  return out;
}

}  // namespace

std::string_view ToString(ExperimentKind kind) {
  switch (kind) {
    case ExperimentKind::kPickPlace:
      return "pick-place";
    case ExperimentKind::kStacking:
      return "stacking";
    case ExperimentKind::kFillGlass:
      return "fill-glass";
    case ExperimentKind::kRejectPickPlace:
      return "reject-pick-place";
    case ExperimentKind::kRejectStacking:
      return "reject-stacking";
    case ExperimentKind::kRejectFillGlass:
      return "reject-fill-glass";
  }
  return "?";
}

std::optional<ExperimentKind> ParseExperimentKind(std::string_view text) {
  for (ExperimentKind k : kAllExperiments) {
    if (ToString(k) == text) return k;
  }
  return std::nullopt;
}

bool IsRejection(ExperimentKind kind) { return static_cast<int>(kind) >= 4; }

std::string_view TaskName(ExperimentKind kind) {
  switch (kind) {
    case ExperimentKind::kPickPlace:
    case ExperimentKind::kRejectPickPlace:
      return "pick_place";
    case ExperimentKind::kStacking:
    case ExperimentKind::kRejectStacking:
      return "stacking";
    case ExperimentKind::kFillGlass:
    case ExperimentKind::kRejectFillGlass:
      return "fill_glass";
  }
  return "?";
}

ExperimentInstance GenerateInstance(ExperimentKind kind, const Scene& base, std::uint64_t seed) {
  switch (kind) {
    case ExperimentKind::kPickPlace:
    case ExperimentKind::kRejectPickPlace:
      // In front of the left shoulder, right of the rack (the rack is kept clear by
      // ClearOfBodies), as in Fig. 12.
      return Cups(base, seed, Rect{0.48, 0.74, -0.20, 0.30}, IsRejection(kind), 0.06,
                  kTopGraspUnreachable);
    case ExperimentKind::kStacking:
    case ExperimentKind::kRejectStacking:
      // Side grasps (the cups are stacked from the side, as Justin does in Fig. 1) on the left
      // of the table, where the left arm approaches a cup only from few directions; 14 cm
      // between the cups, for the 16 cm wide hand coming from the side.
      return Cups(base, seed, Rect{0.50, 0.86, -0.15, 0.45}, IsRejection(kind), 0.14,
                  kSideGraspUnreachable, kStackingMaxReach);
    case ExperimentKind::kFillGlass:
    case ExperimentKind::kRejectFillGlass:
      return Glass(base, seed, IsRejection(kind));
  }
  CTAMP_DEMAND(false);
  return {};
}

}  // namespace ctamp
