#include "ctamp/constraints/build_network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "ctamp/common/error.h"
#include "ctamp/kinmap/kinematic_bounds.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Coefficients below this are rounding noise of the template frames (cos(π/2) ~ 6e-17).
constexpr double kCoefEps = 1e-12;

const char* const kCoord[4] = {"x", "y", "z", "gamma"};

std::string ArmPrefix(Arm arm) { return arm == Arm::kLeft ? "left" : "right"; }

double Clean(double c) {
  if (std::abs(c) < kCoefEps) return 0.0;
  const double r = std::round(c);
  return std::abs(c - r) < kCoefEps ? r : c;
}

using Vars4 = std::array<int, 4>;

/// What a hand holds while the network is built: the grasp state (§V-B, "j denotes the state
/// index during which o_i was grasped").
struct Hold {
  int object = -1;  ///< index into scene.objects
  GraspType grasp = GraspType::kTop;
  int tcp_gamma_at_grasp = -1;  ///< gamma_r^(j)
  int obj_gamma_at_grasp = -1;  ///< gamma_o^(j)
};

class Builder {
 public:
  Builder(const Scene& scene, const Sequence& sequence, const NetworkOptions& options)
      : scene_(scene), sequence_(sequence), options_(options) {}

  ConstraintNetwork Build(int num_actions) {
    options_.Validate();
    const int n = static_cast<int>(sequence_.actions.size());
    if (num_actions < 0 || num_actions > n) {
      throw InputError(sequence_.file.string(), 0, "num_actions",
                       "prefix of " + std::to_string(num_actions) + " actions of a sequence of " +
                           std::to_string(n));
    }
    AddInitialState();
    for (int i = 0; i < num_actions; ++i) AddAction(sequence_.actions[i], i + 1);
    if (options_.include_finals && num_actions == n) {
      const int m = static_cast<int>(sequence_.finals.size());
      const int count = options_.num_finals < 0 ? m : std::min(options_.num_finals, m);
      for (int f = 0; f < count; ++f) AddFinal(sequence_.finals[f]);
    }
    if (static_cast<int>(net_.periodic.size()) > options_.max_periodic) {
      throw InputError(
          sequence_.file.string(), 0, "periodic",
          "the sequence needs " + std::to_string(net_.periodic.size()) +
              " periodic variables (stacks with equal orientation, pours and finals), " + "3^" +
              std::to_string(net_.periodic.size()) + " domains; the limit is " +
              std::to_string(options_.max_periodic));
    }
    return std::move(net_);
  }

 private:
  [[noreturn]] void FailAction(const Action& a, std::string_view field,
                               const std::string& what) const {
    throw InputError(sequence_.file.string(), a.line, std::string(field), what);
  }

  int ObjectIndex(const std::string& name, const Action* a) const {
    for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
      if (scene_.objects[i].name == name) return i;
    }
    const std::string what = "object '" + name + "' is not in scene " + scene_.name;
    if (a != nullptr) FailAction(*a, "object", what);
    throw InputError(sequence_.file.string(), 0, "object", what);
  }

  int AddVariable(std::string name, double lo, double hi, int action) {
    net_.variables.push_back({.name = std::move(name), .lo = lo, .hi = hi, .action = action});
    return static_cast<int>(net_.variables.size()) - 1;
  }

  /// The variables of a pose: positions in ±position_bound, the angle in
  /// angle_centre ± angle_bound.
  Vars4 AddPose(const std::string& who, int state, int action, double angle_centre) {
    Vars4 v;
    for (int c = 0; c < 4; ++c) {
      const double centre = c < 3 ? 0.0 : angle_centre;
      const double b = c < 3 ? options_.position_bound : options_.angle_bound;
      v[c] = AddVariable(who + "." + kCoord[c] + "@" + std::to_string(state), centre - b,
                         centre + b, action);
    }
    return v;
  }

  /// A TCP's pose variables: its angle is what the kinematic maps hold (unwrapped about 0).
  Vars4 AddTcpPose(Arm arm, int action) { return AddPose(ArmPrefix(arm), action, action, 0.0); }

  /// An object's pose variables after `action`: its angle within angle_bound of its initial
  /// angle (in (-π, π]), which is how far a solution may turn it (§VI-D's extra turn).
  Vars4 AddObjectPose(int object, int action) {
    const MovableObject& o = scene_.objects[object];
    return AddPose(o.name, action, action, o.initial_angle);
  }

  void AddRow(std::vector<LinearRow::Term> terms, double lo, double hi, ConstraintKind kind,
              int action, std::string label) {
    std::erase_if(terms, [](const LinearRow::Term& t) { return t.coef == 0.0; });
    net_.rows.push_back({.terms = std::move(terms),
                         .lo = lo,
                         .hi = hi,
                         .kind = kind,
                         .action = action,
                         .label = std::move(label)});
  }

  /// One axis of a box constraint A x <= b: lo <= a.v <= hi as one row, or, when the box is
  /// empty on that axis (lo > hi), its two one-sided rows, which contradict each other.
  void AddBoxAxis(const std::vector<LinearRow::Term>& terms, double lo, double hi,
                  ConstraintKind kind, int action, const std::string& label) {
    if (lo <= hi) {
      AddRow(terms, lo, hi, kind, action, label);
    } else {
      AddRow(terms, lo, kInf, kind, action, label + " lower");
      AddRow(terms, -kInf, hi, kind, action, label + " upper");
    }
  }

  void AddInitialState() {
    for (const MovableObject& o : scene_.objects) {
      const Eigen::Vector3d p = o.X_WO.translation();
      Vars4 v;
      for (int c = 0; c < 3; ++c) {
        v[c] = AddVariable(o.name + "." + kCoord[c] + "@0", p[c], p[c], 0);
      }
      v[3] = AddVariable(o.name + ".gamma@0", o.initial_angle, o.initial_angle, 0);
      pose_.push_back(v);
      last_move_.push_back(0);
    }
  }

  /// C_G (§V-A): A O_p^T (r - p) <= b, b = (eps, eps, delta, eps, eps, -delta) for top and
  /// side grasps, -delta for bottom grasps. O_p is a signed permutation, so each component of
  /// O_p^T (r - p) is one coordinate difference.
  void AddGraspRegion(const Action& a, int action, const MovableObject& object,
                      Orientation orientation, const Vars4& tcp, const Vars4& obj,
                      ConstraintKind kind) {
    const auto& params = object.grasp(a.grasp);
    if (!params) {
      FailAction(a, "grasp",
                 object.name + " does not allow a " + std::string(ToString(a.grasp)) + " grasp");
    }
    const Eigen::Matrix3d O = ObjectTemplateFrame(orientation);
    const double eps = params->epsilon;
    const double height = a.grasp == GraspType::kBottom ? -params->delta : params->delta;
    const std::string name = "C_G(" + std::to_string(action) + ")";
    for (int k = 0; k < 3; ++k) {
      std::vector<LinearRow::Term> terms;
      for (int m = 0; m < 3; ++m) {
        const double c = Clean(O(m, k));
        terms.push_back({tcp[m], c});
        terms.push_back({obj[m], -c});
      }
      const double lo = k < 2 ? -eps : height;
      const double hi = k < 2 ? eps : height;
      static const char* const kFrameAxis[3] = {"u", "v", "w"};
      AddBoxAxis(terms, lo, hi, kind, action, name + " " + kFrameAxis[k]);
    }
  }

  void AddKinematic(Arm arm, std::string pair, const Vars4& tcp, int action) {
    net_.kinematic.push_back({.arm = arm, .pair = std::move(pair), .vars = tcp, .action = action});
  }

  /// Equation (2): gamma_r(q) - gamma_r(j) = gamma_o(q) - gamma_o(j).
  void AddTransferAngle(const Hold& hold, const Vars4& tcp, const Vars4& obj, int action) {
    AddRow({{tcp[3], 1.0},
            {hold.tcp_gamma_at_grasp, -1.0},
            {obj[3], -1.0},
            {hold.obj_gamma_at_grasp, 1.0}},
           0.0, 0.0, ConstraintKind::kTransfer, action,
           "C_T(" + std::to_string(action) + ") gamma");
  }

  void AddPlacement(const Action& a, int action, const MovableObject& object, const Vars4& obj) {
    const Location* location = nullptr;
    for (const Location& l : scene_.locations) {
      if (l.name == a.location) location = &l;
    }
    if (location == nullptr) {
      FailAction(a, "location", "location '" + a.location + "' is not in scene " + scene_.name);
    }
    const PlacementRegion region = PlacementRegionFor(*location, object, a.orientation);
    // A R_L^T (p - t_L) <= c_loc: component k of R_L^T (p - t_L) is column k of R_L dotted
    // with p, minus the same with t_L.
    const Eigen::Matrix3d R = region.X_WL.linear();
    const Eigen::Vector3d t = region.X_WL.translation();
    const double lo[3] = {region.x_lo, region.y_lo, region.z_L};
    const double hi[3] = {region.x_hi, region.y_hi, region.z_L};
    const std::string name = "C_P(" + std::to_string(action) + ")";
    for (int k = 0; k < 3; ++k) {
      std::vector<LinearRow::Term> terms;
      double offset = 0;
      for (int m = 0; m < 3; ++m) {
        const double c = Clean(R(m, k));
        terms.push_back({obj[m], c});
        offset += c * t[m];
      }
      AddBoxAxis(terms, lo[k] + offset, hi[k] + offset, ConstraintKind::kPlacement, action,
                 name + " " + kCoord[k]);
    }
  }

  /// C_S (§V-D): the origin of the stacked object is the point stack_height along the
  /// reference axis of the object below (its main axis); with stack_same_orientation, equation
  /// (3) gamma_top = gamma_below + 2 pi k with a periodic k (§VI-D 2).
  void AddStack(const Action& a, int action, int below, const Vars4& obj) {
    const MovableObject& b = scene_.objects[below];
    const Vars4& bv = pose_[below];
    const Eigen::Vector3d offset = b.stack_height * ReferenceAxis(a.orientation);
    const std::string name = "C_S(" + std::to_string(action) + ")";
    for (int c = 0; c < 3; ++c) {
      AddRow({{obj[c], 1.0}, {bv[c], -1.0}}, offset[c], offset[c], ConstraintKind::kStack, action,
             name + " " + kCoord[c]);
    }
    if (b.stack_same_orientation) {
      const int k = AddVariable("k@stack" + std::to_string(action), -1, 1, action);
      net_.periodic.push_back(k);
      AddRow({{obj[3], 1.0}, {bv[3], -1.0}, {k, -2 * kPi}}, 0.0, 0.0, ConstraintKind::kStack,
             action, name + " gamma");
    }
  }

  void AddAction(const Action& a, int action) {
    ActionVariables av;
    av.arm = a.arm;
    Hold& hold = holds_[Index(a.arm)];
    switch (a.kind) {
      case ActionKind::kPick:
      case ActionKind::kPickRegrasp: {
        const int o = ObjectIndex(a.object, &a);
        const Vars4 tcp = AddTcpPose(a.arm, action);
        AddGraspRegion(a, action, scene_.objects[o], a.orientation, tcp, pose_[o],
                       ConstraintKind::kGrasp);
        AddKinematic(a.arm, MapPairName(a.grasp, a.orientation), tcp, action);
        if (a.kind == ActionKind::kPickRegrasp) holds_[Index(Other(a.arm))] = Hold{};
        hold = Hold{.object = o,
                    .grasp = a.grasp,
                    .tcp_gamma_at_grasp = tcp[3],
                    .obj_gamma_at_grasp = pose_[o][3]};
        av.tcp = tcp;
        break;
      }
      case ActionKind::kPlace:
      case ActionKind::kStack:
      case ActionKind::kPlaceRegrasp: {
        const int o = ObjectIndex(a.object, &a);
        CTAMP_DEMAND_MSG(hold.object == o, "sequence not symbolically checked: " + a.text);
        // The stack point refers to the pose of the object below before this action.
        const int below = a.kind == ActionKind::kStack ? ObjectIndex(a.below, &a) : -1;
        const Vars4 tcp = AddTcpPose(a.arm, action);
        const Vars4 obj = AddObjectPose(o, action);
        // C_T (§V-B): a new grasp constraint at the release state plus equation (2).
        AddGraspRegion(a, action, scene_.objects[o], a.orientation, tcp, obj,
                       ConstraintKind::kTransfer);
        AddTransferAngle(hold, tcp, obj, action);
        if (a.kind == ActionKind::kPlace) AddPlacement(a, action, scene_.objects[o], obj);
        if (a.kind == ActionKind::kStack) AddStack(a, action, below, obj);
        AddKinematic(a.arm, MapPairName(a.grasp, a.orientation), tcp, action);
        pose_[o] = obj;
        last_move_[o] = action;
        if (a.kind == ActionKind::kPlaceRegrasp) {
          // Still held: a later place by this hand refers to the grasp at this state.
          hold.tcp_gamma_at_grasp = tcp[3];
          hold.obj_gamma_at_grasp = obj[3];
        } else {
          hold = Hold{};
        }
        av.tcp = tcp;
        av.object = obj;
        break;
      }
      case ActionKind::kMoveAway:
        break;
      case ActionKind::kPourPrepare: {
        const int o = ObjectIndex(a.object, &a);
        const int target = ObjectIndex(a.target, &a);
        const MovableObject& bottle = scene_.objects[o];
        if (!bottle.pour) {
          FailAction(a, "object", bottle.name + " has no pour parameters in scene " + scene_.name);
        }
        const Vars4 tcp = AddTcpPose(a.arm, action);
        const Box3& box = bottle.pour->tcp_offset;
        const std::string name = "C_Pour1(" + std::to_string(action) + ")";
        for (int c = 0; c < 3; ++c) {
          AddBoxAxis({{tcp[c], 1.0}, {pose_[target][c], -1.0}}, box.lo[c], box.hi[c],
                     ConstraintKind::kPour, action, name + " " + kCoord[c]);
        }
        // The bottle is upright in the side-grasp template frame, at angle 0 about z, so that
        // the pour map's template frame (side/Oz1 rotated about +x) applies to the next action.
        // The kinematic maps are unwrapped (§VI-D), so the map may hold this angle one turn
        // away: gamma = 0 + 2 pi k with a periodic k, as for stacks and finals.
        const int k = AddVariable("k@pour" + std::to_string(action), -1, 1, action);
        net_.periodic.push_back(k);
        AddRow({{tcp[3], 1.0}, {k, -2 * kPi}}, 0.0, 0.0, ConstraintKind::kPour, action,
               name + " gamma");
        AddKinematic(a.arm, MapPairName(GraspType::kSide, Orientation::kOz1), tcp, action);
        pour_prepare_tcp_[Index(a.arm)] = tcp;
        av.tcp = tcp;
        break;
      }
      case ActionKind::kPour: {
        const Vars4 prepared = pour_prepare_tcp_[Index(a.arm)];
        CTAMP_DEMAND_MSG(prepared[0] >= 0, "sequence not symbolically checked: " + a.text);
        const Vars4 tcp = AddTcpPose(a.arm, action);
        const std::string pos = "C_Pour2(" + std::to_string(action) + ")";
        for (int c = 0; c < 3; ++c) {
          AddRow({{tcp[c], 1.0}, {prepared[c], -1.0}}, 0.0, 0.0, ConstraintKind::kPour, action,
                 pos + " " + kCoord[c]);
        }
        const MovableObject& bottle = scene_.objects[ObjectIndex(a.object, &a)];
        CTAMP_DEMAND_MSG(bottle.pour.has_value(), "checked at pour_prepare: " + a.text);
        const double end = PourEndAngle(*bottle.pour);
        // gamma = end + 2 pi k, k periodic: the pour map is unwrapped too.
        const int k = AddVariable("k@pour" + std::to_string(action), -1, 1, action);
        net_.periodic.push_back(k);
        AddRow({{tcp[3], 1.0}, {k, -2 * kPi}}, end, end, ConstraintKind::kPour, action,
               "C_Pour3(" + std::to_string(action) + ") gamma");
        AddKinematic(a.arm, std::string(kPourPairName), tcp, action);
        pour_prepare_tcp_[Index(a.arm)] = {-1, -1, -1, -1};
        av.tcp = tcp;
        break;
      }
    }
    net_.actions.push_back(av);
  }

  /// §VI-D: gamma of the object's last state = goal + 2 pi k, k periodic.
  void AddFinal(const FinalOrientation& f) {
    const int o = ObjectIndex(f.object, nullptr);
    const int k = AddVariable("k@final." + f.object, -1, 1, last_move_[o]);
    net_.periodic.push_back(k);
    AddRow({{pose_[o][3], 1.0}, {k, -2 * kPi}}, f.angle, f.angle, ConstraintKind::kFinalOrientation,
           last_move_[o], "C_F(" + f.object + ") gamma");
  }

  const Scene& scene_;
  const Sequence& sequence_;
  NetworkOptions options_;
  ConstraintNetwork net_;
  std::vector<Vars4> pose_;     ///< per object, its current pose variables
  std::vector<int> last_move_;  ///< per object, the last action that moved it (0: none)
  std::array<Hold, 2> holds_;
  std::array<Vars4, 2> pour_prepare_tcp_{Vars4{-1, -1, -1, -1}, Vars4{-1, -1, -1, -1}};
};

}  // namespace

void NetworkOptions::Validate() const {
  if (!std::isfinite(position_bound) || position_bound <= 0) {
    throw InputError("--position-bound", 0, "position_bound",
                     "must be a positive finite number, got " + std::to_string(position_bound));
  }
  if (!std::isfinite(angle_bound) || angle_bound <= 0) {
    throw InputError("--angle-bound", 0, "angle_bound",
                     "must be a positive finite number, got " + std::to_string(angle_bound));
  }
  if (num_finals < -1) {
    throw InputError("NetworkOptions", 0, "num_finals",
                     "must be -1 (all) or at least 0, got " + std::to_string(num_finals));
  }
  if (max_periodic < 0) {
    throw InputError("--max-periodic", 0, "max_periodic",
                     "must not be negative, got " + std::to_string(max_periodic));
  }
}

ConstraintNetwork BuildNetwork(const Scene& scene, const Sequence& sequence,
                               const NetworkOptions& options) {
  return Builder(scene, sequence, options).Build(static_cast<int>(sequence.actions.size()));
}

ConstraintNetwork BuildNetworkPrefix(const Scene& scene, const Sequence& sequence, int num_actions,
                                     const NetworkOptions& options) {
  return Builder(scene, sequence, options).Build(num_actions);
}

double PourEndAngle(const PourParams& pour) {
  // Rot(+x, gamma) takes the upright bottle's axis z to (0, -sin gamma, cos gamma): its mouth
  // swings towards -y for +pi/2 and +y for -pi/2, i.e. towards the target when the sign of
  // gamma is that of the TCP's y offset from the target.
  const double y = 0.5 * (pour.tcp_offset.lo.y() + pour.tcp_offset.hi.y());
  return y < 0 ? -kPi / 2 : kPi / 2;
}

std::string_view ConstraintInstanceName(const LinearRow& row) {
  const std::string_view label = row.label;
  return label.substr(0, label.find(' '));
}

std::string ConstraintInstanceName(const KinematicConstraint& k) {
  return "C_K(" + std::to_string(k.action) + ")";
}

std::vector<std::string> ConstraintInstances(const ConstraintNetwork& network) {
  // Kinematic constraints are listed after the rows of their action, rows in build order.
  std::vector<std::string> names;
  auto add = [&names](std::string name) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      names.push_back(std::move(name));
  };
  size_t k = 0;
  for (size_t r = 0; r <= network.rows.size(); ++r) {
    const int action =
        r < network.rows.size() ? network.rows[r].action : std::numeric_limits<int>::max();
    while (k < network.kinematic.size() && network.kinematic[k].action < action) {
      add(ConstraintInstanceName(network.kinematic[k++]));
    }
    if (r < network.rows.size()) add(std::string(ConstraintInstanceName(network.rows[r])));
  }
  while (k < network.kinematic.size()) add(ConstraintInstanceName(network.kinematic[k++]));
  return names;
}

int CountPaperRows(const ConstraintNetwork& network) {
  int count = 2 * static_cast<int>(network.kinematic.size());
  for (const LinearRow& row : network.rows) {
    const std::string_view name = ConstraintInstanceName(row);
    const bool box = name.starts_with("C_G(") || name.starts_with("C_P(") ||
                     (name.starts_with("C_Pour1(") && !row.label.ends_with("gamma"));
    if (box) {
      count += (std::isfinite(row.lo) ? 1 : 0) + (std::isfinite(row.hi) ? 1 : 0);
    } else {
      count += 1;
    }
  }
  return count;
}

}  // namespace ctamp
