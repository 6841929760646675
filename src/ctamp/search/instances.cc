#include "ctamp/search/instances.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/geometry/orientation.h"
#include "ctamp/scene/grasp.h"
#include "ctamp/search/sampling.h"
#include "ctamp/search/search.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * kPi;
// Angles closer than this (modulo 2π) meet a final goal; well above the rounding of WrapAngle.
constexpr double kAngleTolerance = 1e-9;

double AngleDistance(double a, double b) { return std::abs(WrapAngle(a - b)); }

int ObjectIndex(const Scene& scene, const std::string& name) {
  const MovableObject* object = scene.FindObject(name);
  CTAMP_DEMAND_MSG(object != nullptr, "unknown object " + name + " in a parsed sequence");
  return static_cast<int>(object - scene.objects.data());
}

bool IsPickLike(ActionKind kind) {
  return kind == ActionKind::kPick || kind == ActionKind::kPickRegrasp;
}

bool IsPlaceLike(ActionKind kind) {
  return kind == ActionKind::kPlace || kind == ActionKind::kStack ||
         kind == ActionKind::kPlaceRegrasp;
}

// Coordinate d of instance k's Halton point, the same points as sampling.h's sequences
// (index k + 1: index 0 is the origin in every base), computed one at a time because the
// search draws instances lazily and usually needs only the first few.
double HaltonCoordinate(int k, int d, const InstanceShift& shift) {
  constexpr int kPrimes[] = {2, 3, 5, 7};
  const double u = RadicalInverse(static_cast<std::uint64_t>(k) + 1, kPrimes[d]) + shift[d];
  return u < 1.0 ? u : u - 1.0;
}

// Angle k spread over [-π, π) in Van der Corput order (as SampleAngles).
double SampleAngle(int k, const InstanceShift& shift) {
  return -kPi + kTwoPi * HaltonCoordinate(k, 0, shift);
}

// SplitMix64 (Steele et al. 2014): a fixed, portable mix of the seed into offsets.
std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Eigen::Isometry3d ObjectPose(Orientation o, double angle, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rotation(ReferenceAxis(o), angle) * ObjectTemplateFrame(o);
  X.translation() = p;
  return X;
}

Eigen::Isometry3d PourTemplate() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = TcpTemplateFrame(GraspType::kSide, Orientation::kOz1);
  return X;
}

// The held object's current TCP pose.
Eigen::Isometry3d HeldTcpPose(const SymbolicGeometricState& state, Arm arm) {
  const int held = state.world.held[Index(arm)];
  CTAMP_DEMAND(held >= 0);
  return state.world.X_WO[held] * state.world.X_TO[Index(arm)].inverse();
}

}  // namespace

void SymbolicGeometricState::AttachVariables(const ConstraintNetwork& network) {
  object_vars.assign(world.X_WO.size(), {-1, -1, -1, -1});
  // Initial pose variables are named "<object>.<coordinate>@0" (constraints/network.h).
  // Object names come from the scene, which InitialState copied in order.
  for (std::size_t i = 0; i < object_names.size(); ++i) {
    const char* coords[] = {"x", "y", "z", "gamma"};
    for (int c = 0; c < 4; ++c) {
      object_vars[i][c] = network.FindVariable(object_names[i] + "." + coords[c] + "@0");
    }
  }
}

void SymbolicGeometricState::RecordAssignment(const ActionVariables& vars, const Action& action) {
  const int a = Index(action.arm);
  if (action.kind == ActionKind::kMoveAway) return;
  const int object = static_cast<int>(
      std::find(object_names.begin(), object_names.end(), action.object) - object_names.begin());
  CTAMP_DEMAND(object < static_cast<int>(object_names.size()));
  if (vars.object[0] >= 0) object_vars[object] = vars.object;
  if (IsPickLike(action.kind)) {
    grasp_tcp_gamma[a] = vars.tcp[3];
    grasp_object_gamma[a] = object_vars[object][3];
    if (action.kind == ActionKind::kPickRegrasp) {
      grasp_tcp_gamma[1 - a] = -1;
      grasp_object_gamma[1 - a] = -1;
    }
  } else if (IsPlaceLike(action.kind) && action.kind != ActionKind::kPlaceRegrasp) {
    grasp_tcp_gamma[a] = -1;
    grasp_object_gamma[a] = -1;
  }
}

SymbolicGeometricState InitialState(const Scene& scene, const std::array<JointVector, 2>& q_start) {
  SymbolicGeometricState state;
  state.world.q = q_start;
  state.world.stands_on.assign(scene.objects.size(), -1);
  for (const MovableObject& object : scene.objects) {
    state.world.X_WO.push_back(object.X_WO);
    state.orientation.push_back(object.initial_orientation);
    state.angle.push_back(object.initial_angle);
    state.object_names.push_back(object.name);
  }
  state.object_vars.assign(scene.objects.size(), {-1, -1, -1, -1});
  return state;
}

FinalAngles ResolveFinalAngles(const Scene& scene, const Sequence& sequence) {
  FinalAngles out;
  out.at_action.assign(sequence.actions.size(), std::nullopt);
  for (const FinalOrientation& f : sequence.finals) {
    int last = -1;
    for (int j = 0; j < static_cast<int>(sequence.actions.size()); ++j) {
      const Action& a = sequence.actions[j];
      if (IsPlaceLike(a.kind) && a.object == f.object) last = j;
    }
    if (last >= 0) {
      out.at_action[last] = f.angle;
      continue;
    }
    const MovableObject& object = scene.objects[ObjectIndex(scene, f.object)];
    if (AngleDistance(object.initial_angle, f.angle) > kAngleTolerance) {
      out.unmet.push_back(
          fmt::format("{} (line {}): it never moves and stands at {:.6g} rad, "
                      "the goal is {:.6g}",
                      f.object, f.line, object.initial_angle, f.angle));
    }
  }
  return out;
}

int InstanceCount(const Scene& scene, const SymbolicGeometricState& state, const Action& action,
                  const SearchOptions& options, std::optional<double> final_angle) {
  (void)state;
  switch (action.kind) {
    case ActionKind::kPick:
    case ActionKind::kPickRegrasp:
      return options.pick_samples;
    case ActionKind::kPlace:
      return options.place_samples;
    case ActionKind::kStack: {
      const MovableObject& below = scene.objects[ObjectIndex(scene, action.below)];
      return below.stack_same_orientation || final_angle ? 1 : options.stack_samples;
    }
    case ActionKind::kPlaceRegrasp:
      return options.regrasp_samples;
    case ActionKind::kMoveAway:
    case ActionKind::kPour:
      return 1;
    case ActionKind::kPourPrepare:
      return options.pour_samples;
  }
  CTAMP_DEMAND(false);
}

InstanceShift MakeInstanceShift(std::uint64_t seed, int action_index) {
  InstanceShift shift{0, 0, 0, 0};
  if (seed == 0) return shift;
  std::uint64_t state =
      seed ^ (0x632be59bd9b4e019ULL * static_cast<std::uint64_t>(action_index + 1));
  for (double& d : shift) d = static_cast<double>(SplitMix64(&state) >> 11) * 0x1.0p-53;
  return shift;
}

std::optional<Instance> MakeInstance(const Scene& scene, const SymbolicGeometricState& state,
                                     const Action& action, int k, const SearchOptions& options,
                                     const InstanceShift& shift,
                                     std::optional<double> final_angle) {
  Instance instance;
  instance.kind = action.kind;
  instance.index = k;
  const Arm arm = action.arm;
  if (action.kind == ActionKind::kMoveAway) {
    instance.to_home = true;
    return instance;
  }
  const int i = ObjectIndex(scene, action.object);
  instance.object = i;
  const MovableObject& object = scene.objects[i];
  switch (action.kind) {
    case ActionKind::kPick:
    case ActionKind::kPickRegrasp: {
      const double theta = SampleAngle(k, shift);
      instance.sampled = {theta};
      instance.grasp_angle = theta;
      instance.X_WT = state.world.X_WO[i] * GraspTransform(object, action.grasp, theta);
      return instance;
    }
    case ActionKind::kPlace: {
      const Location* location = scene.FindLocation(action.location);
      CTAMP_DEMAND(location != nullptr);
      // The same region as the placement constraint C_P, so that DFS and SAF sample alike.
      const PlacementRegion region = PlacementRegionFor(*location, object, action.orientation);
      if (!region.Fits()) return std::nullopt;
      const double u = region.x_lo + HaltonCoordinate(k, 0, shift) * (region.x_hi - region.x_lo);
      const double v = region.y_lo + HaltonCoordinate(k, 1, shift) * (region.y_hi - region.y_lo);
      const double theta =
          final_angle ? *final_angle : -kPi + kTwoPi * HaltonCoordinate(k, 2, shift);
      instance.sampled = {u, v, theta};
      instance.X_WO =
          ObjectPose(action.orientation, theta, region.X_WL * Eigen::Vector3d(u, v, region.z_L));
      break;
    }
    case ActionKind::kStack: {
      const int b = ObjectIndex(scene, action.below);
      const MovableObject& below = scene.objects[b];
      double theta = final_angle ? *final_angle : SampleAngle(k, shift);
      if (below.stack_same_orientation) {
        theta = state.angle[b];
        if (final_angle && AngleDistance(theta, *final_angle) > kAngleTolerance)
          return std::nullopt;
      }
      instance.sampled = {theta};
      const Eigen::Vector3d p =
          state.world.X_WO[b].translation() + Eigen::Vector3d(0, 0, below.stack_height);
      instance.X_WO = ObjectPose(action.orientation, theta, p);
      break;
    }
    case ActionKind::kPlaceRegrasp: {
      const Box3& box = options.regrasp_region;
      const Eigen::Vector3d p(
          box.lo.x() + HaltonCoordinate(k, 0, shift) * (box.hi.x() - box.lo.x()),
          box.lo.y() + HaltonCoordinate(k, 1, shift) * (box.hi.y() - box.lo.y()),
          box.lo.z() + HaltonCoordinate(k, 2, shift) * (box.hi.z() - box.lo.z()));
      const double theta =
          final_angle ? *final_angle : -kPi + kTwoPi * HaltonCoordinate(k, 3, shift);
      instance.sampled = {p.x(), p.y(), p.z(), theta};
      instance.X_WO = ObjectPose(action.orientation, theta, p);
      break;
    }
    case ActionKind::kPourPrepare: {
      CTAMP_DEMAND(object.pour.has_value());
      const Box3& box = object.pour->tcp_offset;
      const int t = ObjectIndex(scene, action.target);
      const Eigen::Vector3d offset(
          box.lo.x() + HaltonCoordinate(k, 0, shift) * (box.hi.x() - box.lo.x()),
          box.lo.y() + HaltonCoordinate(k, 1, shift) * (box.hi.y() - box.lo.y()),
          box.lo.z() + HaltonCoordinate(k, 2, shift) * (box.hi.z() - box.lo.z()));
      instance.sampled = {offset.x(), offset.y(), offset.z()};
      instance.X_WT = PourTemplate();
      instance.X_WT.translation() = state.world.X_WO[t].translation() + offset;
      instance.tcp_angle = 0;
      instance.moves_object = true;
      instance.X_WO = instance.X_WT * state.world.X_TO[Index(arm)];
      // gamma_T = gamma_O + θ_grasp about the bottle's upright axis, with gamma_T = 0 here.
      instance.object_angle = WrapAngle(-state.grasp_angle[Index(arm)]);
      return instance;
    }
    case ActionKind::kPour: {
      const Eigen::Isometry3d X_WT_before = HeldTcpPose(state, arm);
      instance.X_WT = PourTemplate();
      CTAMP_DEMAND(object.pour.has_value());
      // The quarter turn about +x that tips the bottle towards the target (C_Pour3).
      const double end_angle = PourEndAngle(*object.pour);
      instance.X_WT.linear() =
          Rotation(Eigen::Vector3d::UnitX(), end_angle) * instance.X_WT.linear();
      instance.X_WT.translation() = X_WT_before.translation();
      instance.tcp_angle = end_angle;
      instance.moves_object = true;
      instance.X_WO = instance.X_WT * state.world.X_TO[Index(arm)];
      instance.object_angle = state.angle[i];
      return instance;
    }
    case ActionKind::kMoveAway:
      break;
  }
  // Place-like: the grasp is rigid, X_WT = X_WO * X_OT with X_OT = X_TO^-1.
  instance.moves_object = true;
  instance.object_angle = WrapAngle(instance.sampled.back());
  instance.X_WT = instance.X_WO * state.world.X_TO[Index(arm)].inverse();
  return instance;
}

WorldState PlacedWorld(const Scene& scene, const WorldState& world, const Action& action,
                       const Instance& instance) {
  CTAMP_DEMAND(action.kind == ActionKind::kPlace || action.kind == ActionKind::kStack);
  const int a = Index(action.arm);
  const int i = ObjectIndex(scene, action.object);
  WorldState placed = world;
  // The held object may meet the object it is stacked onto while being put down.
  placed.stands_on[i] = action.kind == ActionKind::kStack ? ObjectIndex(scene, action.below) : -1;
  placed.held[a] = -1;
  placed.released[a] = i;
  placed.X_WO[i] = instance.X_WO;
  return placed;
}

Transition Apply(const Scene& scene, const SymbolicGeometricState& state, const Action& action,
                 const Instance& instance, const JointVector& q) {
  (void)scene;
  const int a = Index(action.arm);
  Transition t{.during = state.world, .at_goal = state.world, .after = state};
  if (action.kind == ActionKind::kMoveAway) {
    t.at_goal.q[a] = q;
    t.after.world.q[a] = q;
    t.after.world.touching[a] = -1;
    t.after.world.released[a] = -1;
    return t;
  }
  const int i = ObjectIndex(scene, action.object);
  WorldState& after = t.after.world;
  switch (action.kind) {
    case ActionKind::kPick:
    case ActionKind::kPickRegrasp: {
      // Approaching and at the grasp the hand may touch the object; then it holds it.
      t.during.touching[a] = i;
      t.at_goal = t.during;
      t.at_goal.q[a] = q;
      after.q[a] = q;
      after.held[a] = i;
      after.touching[a] = -1;
      after.released[a] = -1;
      after.X_TO[a] = instance.X_WT.inverse() * state.world.X_WO[i];
      t.after.grasp_angle[a] = instance.grasp_angle;
      if (action.kind == ActionKind::kPickRegrasp) {
        after.held[1 - a] = -1;
        after.released[1 - a] = i;
      }
      return t;
    }
    case ActionKind::kPlace:
    case ActionKind::kStack: {
      t.at_goal = PlacedWorld(scene, state.world, action, instance);
      t.at_goal.q[a] = q;
      t.during.stands_on[i] = t.at_goal.stands_on[i];
      after = t.at_goal;
      t.after.orientation[i] = action.orientation;
      t.after.angle[i] = instance.object_angle;
      return t;
    }
    case ActionKind::kPlaceRegrasp:
    case ActionKind::kPourPrepare:
    case ActionKind::kPour: {
      t.during.stands_on[i] = -1;
      t.at_goal = t.during;
      t.at_goal.q[a] = q;
      t.at_goal.X_WO[i] = instance.X_WO;
      after = t.at_goal;
      if (action.kind == ActionKind::kPlaceRegrasp) t.after.orientation[i] = action.orientation;
      if (action.kind != ActionKind::kPour) t.after.angle[i] = instance.object_angle;
      return t;
    }
    case ActionKind::kMoveAway:
      break;
  }
  CTAMP_DEMAND(false);
}

bool HasAssignedVariables(const ActionVariables& vars) {
  return vars.tcp[0] >= 0 || vars.object[0] >= 0;
}

bool AssignedValues(const SymbolicGeometricState& state, const Instance& instance,
                    const ActionVariables& vars, const Domain& domain, int turns,
                    std::vector<std::pair<int, double>>* values) {
  values->clear();
  const int a = Index(vars.arm);
  const double lift = kTwoPi * turns;
  // The lifted TCP-object angle offset c of the current grasp (equation (2)).
  const auto grasp_offset = [&](double* c) {
    if (state.grasp_tcp_gamma[a] < 0 || state.grasp_object_gamma[a] < 0) return false;
    *c = domain.lo[state.grasp_tcp_gamma[a]] - domain.lo[state.grasp_object_gamma[a]];
    return true;
  };
  double tcp_gamma = 0;
  double object_gamma = 0;
  if (IsPickLike(instance.kind)) {
    // gamma_T = gamma_O (lifted, fixed by an earlier assignment or the initial state) + θ.
    const int object_gamma_var = state.object_vars[instance.object][3];
    if (object_gamma_var < 0) return false;
    tcp_gamma = domain.lo[object_gamma_var] + instance.grasp_angle + lift;
  } else {
    double c = 0;
    if (!grasp_offset(&c)) return false;
    if (IsPlaceLike(instance.kind)) {
      object_gamma = instance.object_angle + lift;
      tcp_gamma = object_gamma + c;
    } else {  // pouring: the TCP angle is prescribed
      tcp_gamma = instance.tcp_angle + lift;
      object_gamma = tcp_gamma - c;
    }
  }
  const Eigen::Vector3d r = instance.X_WT.translation();
  for (int d = 0; d < 3; ++d) {
    if (vars.tcp[d] >= 0) values->emplace_back(vars.tcp[d], r[d]);
  }
  if (vars.tcp[3] >= 0) values->emplace_back(vars.tcp[3], tcp_gamma);
  const Eigen::Vector3d p = instance.X_WO.translation();
  for (int d = 0; d < 3; ++d) {
    if (vars.object[d] >= 0) values->emplace_back(vars.object[d], p[d]);
  }
  if (vars.object[3] >= 0) values->emplace_back(vars.object[3], object_gamma);
  return true;
}

}  // namespace ctamp
