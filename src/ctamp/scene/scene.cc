#include "ctamp/scene/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "ctamp/common/error.h"
#include "ctamp/geometry/hybrid_pose.h"

namespace ctamp {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
/// How far a location may sit off its body's top face, and a rectangle reach past its edges.
constexpr double kSurfaceTolerance = 1e-3;

/// Reads typed values out of yaml-cpp nodes and turns every problem into an InputError with
/// the file, the 1-based line and the key path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& path,
                         const std::string& what) const {
    throw InputError(file_, Line(node), path, what);
  }

  static int Line(const YAML::Node& node) {
    const int line = node.Mark().line;
    return line >= 0 ? line + 1 : 0;
  }

  /// Demands a map whose keys are all in `allowed` and appear once.
  void ExpectMap(const YAML::Node& node, const std::string& path,
                 std::initializer_list<std::string_view> allowed) const {
    if (!node.IsMap()) Fail(node, path, "expected a map of keys");
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const std::string key_path = Join(path, key);
      bool known = false;
      for (std::string_view a : allowed) known = known || a == key;
      if (!known) {
        std::string list;
        for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        Fail(kv.first, key_path, "unknown key (allowed: " + list + ")");
      }
      if (!seen.insert(key).second) Fail(kv.first, key_path, "duplicate key");
    }
  }

  /// The child `key` of a map, failing when it is required and absent. A missing field is
  /// reported at the line of `owner`, the key naming the map (or the map itself).
  YAML::Node Child(const YAML::Node& owner, const YAML::Node& map, const std::string& path,
                   const std::string& key, bool required) const {
    YAML::Node child = map[key];
    if (!child && required) Fail(owner, Join(path, key), "missing required field");
    return child;
  }

  double Number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) Fail(node, path, "expected a number");
    double value = 0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, path, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(value)) Fail(node, path, "must be finite, got " + node.Scalar());
    return value;
  }

  double NonNegative(const YAML::Node& node, const std::string& path) const {
    const double v = Number(node, path);
    if (v < 0) Fail(node, path, "must not be negative, got " + node.Scalar());
    return v;
  }

  double Positive(const YAML::Node& node, const std::string& path) const {
    const double v = Number(node, path);
    if (v <= 0) Fail(node, path, "must be positive, got " + node.Scalar());
    return v;
  }

  bool Bool(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) Fail(node, path, "expected true or false");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(node, path, "expected true or false, got '" + node.Scalar() + "'");
    }
  }

  std::string String(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar() || node.Scalar().empty()) Fail(node, path, "expected a non-empty name");
    return node.Scalar();
  }

  /// A sequence of numbers whose length is one of `sizes`.
  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& path,
                         std::initializer_list<int> sizes) const {
    bool size_ok = false;
    if (node.IsSequence()) {
      for (int n : sizes) size_ok = size_ok || static_cast<int>(node.size()) == n;
    }
    if (!size_ok) {
      std::string list;
      for (int n : sizes) list += (list.empty() ? "" : " or ") + std::to_string(n);
      Fail(node, path, "expected a list of " + list + " numbers");
    }
    Eigen::VectorXd v(node.size());
    for (std::size_t i = 0; i < node.size(); ++i) {
      v[static_cast<int>(i)] = Number(node[i], path + "[" + std::to_string(i) + "]");
    }
    return v;
  }

  /// `yaw` (radians) or `yaw_deg` (degrees), at most one of them, wrapped into (-π, π]; 0 when
  /// both are absent.
  double Yaw(const YAML::Node& map, const std::string& path) const {
    const YAML::Node rad = map["yaw"];
    const YAML::Node deg = map["yaw_deg"];
    if (rad && deg) Fail(deg, Join(path, "yaw_deg"), "give either yaw or yaw_deg, not both");
    if (rad) return WrapAngle(Number(rad, Join(path, "yaw")));
    if (deg) return WrapAngle(Number(deg, Join(path, "yaw_deg")) * kDegToRad);
    return 0.0;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// A number as a person writes it: 0.9, not 0.900000.
std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// Why (x, y) in the world is not on the rectangle of `loc`, or nullopt when it is. The
/// rectangle bounds the origin of an object standing there initially (its footprint may reach
/// past the rectangle, not past the body: the initial state's collision check sees to that).
std::optional<std::string> OffRectangle(const Location& loc, double x, double y) {
  const Eigen::Vector3d p_LO =
      loc.X_WL.inverse() * Eigen::Vector3d(x, y, loc.X_WL.translation().z());
  if (std::abs(p_LO.x()) <= loc.half_size.x() + 1e-9 &&
      std::abs(p_LO.y()) <= loc.half_size.y() + 1e-9) {
    return std::nullopt;
  }
  return "(" + Num(x) + ", " + Num(y) + ") does not lie inside the rectangle of location '" +
         loc.name + "' (" + Num(2 * loc.half_size.x()) + " x " + Num(2 * loc.half_size.y()) +
         " m centred at (" + Num(loc.X_WL.translation().x()) + ", " +
         Num(loc.X_WL.translation().y()) + "))";
}

Eigen::Isometry3d YawPose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rotation(Eigen::Vector3d::UnitZ(), yaw);
  X.translation() = p;
  return X;
}

void CheckNewName(const Reader& r, const YAML::Node& key, const std::string& path,
                  std::set<std::string>* names) {
  if (!names->insert(key.Scalar()).second) r.Fail(key, path, "duplicate name");
}

FixedBody ParseBody(const Reader& r, const YAML::Node& key, const YAML::Node& node) {
  FixedBody body;
  body.name = key.Scalar();
  const std::string path = "bodies." + body.name;
  r.ExpectMap(node, path, {"size", "position", "yaw", "yaw_deg"});
  const YAML::Node size = r.Child(key, node, path, "size", true);
  const Eigen::VectorXd s = r.Vector(size, path + ".size", {3});
  for (int i = 0; i < 3; ++i) {
    if (s[i] <= 0) r.Fail(size, path + ".size", "extents must be positive");
  }
  body.size = s;
  const Eigen::VectorXd p =
      r.Vector(r.Child(key, node, path, "position", true), path + ".position", {3});
  body.X_WB = YawPose(p, r.Yaw(node, path));
  return body;
}

Location ParseLocation(const Reader& r, const YAML::Node& key, const YAML::Node& node,
                       const Scene& scene) {
  Location loc;
  loc.name = key.Scalar();
  const std::string path = "locations." + loc.name;
  r.ExpectMap(node, path, {"body", "position", "size", "yaw", "yaw_deg"});
  const FixedBody* body = nullptr;
  if (const YAML::Node b = r.Child(key, node, path, "body", false)) {
    loc.body = r.String(b, path + ".body");
    body = scene.FindBody(loc.body);
    if (body == nullptr) r.Fail(b, path + ".body", "unknown body '" + loc.body + "'");
  }
  const YAML::Node pos = r.Child(key, node, path, "position", true);
  const Eigen::VectorXd p = r.Vector(pos, path + ".position", {2, 3});
  Eigen::Vector3d p_WL(p[0], p[1], 0.0);
  if (body != nullptr) {
    const double top = body->X_WB.translation().z() + body->size.z() / 2;
    if (p.size() == 3 && std::abs(p[2] - top) > kSurfaceTolerance) {
      r.Fail(pos, path + ".position",
             "z = " + Num(p[2]) + " is not on the top of body '" + body->name +
                 "' (z = " + Num(top) + ")");
    }
    p_WL.z() = top;
  } else {
    if (p.size() != 3) r.Fail(pos, path + ".position", "needs z when no body is given");
    p_WL.z() = p[2];
  }
  const YAML::Node size = r.Child(key, node, path, "size", true);
  const Eigen::VectorXd s = r.Vector(size, path + ".size", {2});
  if (s[0] < 0 || s[1] < 0) r.Fail(size, path + ".size", "extents must not be negative");
  loc.half_size = s / 2;
  loc.X_WL = YawPose(p_WL, r.Yaw(node, path));
  if (body != nullptr) {
    // Every corner of the rectangle must lie on the body's top face.
    const Eigen::Vector2d half_body = body->size.head<2>() / 2;
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const Eigen::Vector3d corner_W =
            loc.X_WL * Eigen::Vector3d(sx * loc.half_size.x(), sy * loc.half_size.y(), 0);
        const Eigen::Vector3d corner_B = body->X_WB.inverse() * corner_W;
        if (std::abs(corner_B.x()) > half_body.x() + kSurfaceTolerance ||
            std::abs(corner_B.y()) > half_body.y() + kSurfaceTolerance) {
          r.Fail(size, path + ".size",
                 "the rectangle reaches beyond the top face of body '" + body->name + "'");
        }
      }
    }
  }
  return loc;
}

PourParams ParsePour(const Reader& r, const YAML::Node& key, const YAML::Node& node,
                     const std::string& path) {
  r.ExpectMap(node, path, {"tcp_offset_min", "tcp_offset_max"});
  PourParams pour;
  pour.tcp_offset.lo =
      r.Vector(r.Child(key, node, path, "tcp_offset_min", true), path + ".tcp_offset_min", {3});
  const YAML::Node hi = r.Child(key, node, path, "tcp_offset_max", true);
  pour.tcp_offset.hi = r.Vector(hi, path + ".tcp_offset_max", {3});
  if ((pour.tcp_offset.hi.array() < pour.tcp_offset.lo.array()).any()) {
    r.Fail(hi, path + ".tcp_offset_max", "must not be below tcp_offset_min");
  }
  return pour;
}

MovableObject ParseObject(const Reader& r, const YAML::Node& key, const YAML::Node& node,
                          const Scene& scene) {
  MovableObject obj;
  obj.name = key.Scalar();
  const std::string path = "objects." + obj.name;
  r.ExpectMap(node, path,
              {"kind", "radius", "height", "grasps", "stackable", "stack_height",
               "stack_same_orientation", "location", "orientation", "pose", "pour"});
  obj.kind = "object";
  if (const YAML::Node k = r.Child(key, node, path, "kind", false))
    obj.kind = r.String(k, path + ".kind");
  obj.radius = r.Positive(r.Child(key, node, path, "radius", true), path + ".radius");
  obj.height = r.Positive(r.Child(key, node, path, "height", true), path + ".height");

  const std::string gpath = path + ".grasps";
  const YAML::Node grasps = r.Child(key, node, path, "grasps", true);
  r.ExpectMap(grasps, gpath, {"top", "side", "bottom"});
  if (grasps.size() == 0) r.Fail(grasps, gpath, "needs at least one grasp type");
  for (const auto& kv : grasps) {
    const std::string name = kv.first.Scalar();
    const std::string p = gpath + "." + name;
    r.ExpectMap(kv.second, p, {"delta", "epsilon"});
    GraspParams g;
    const YAML::Node delta = r.Child(kv.first, kv.second, p, "delta", true);
    g.delta = r.NonNegative(delta, p + ".delta");
    g.epsilon = r.NonNegative(r.Child(kv.first, kv.second, p, "epsilon", true), p + ".epsilon");
    const GraspType type = *ParseGraspType(name);
    if (type == GraspType::kSide && g.delta > obj.height) {
      r.Fail(delta, p + ".delta", "a side grasp's height must lie within the object's height");
    }
    obj.grasps[static_cast<int>(type)] = g;
  }

  if (const YAML::Node s = r.Child(key, node, path, "stackable", false)) {
    obj.stackable = r.Bool(s, path + ".stackable");
  }
  if (const YAML::Node h = r.Child(key, node, path, "stack_height", false)) {
    obj.stack_height = r.NonNegative(h, path + ".stack_height");
  } else if (obj.stackable) {
    r.Fail(key, path + ".stack_height", "missing required field (the object is stackable)");
  }
  if (const YAML::Node s = r.Child(key, node, path, "stack_same_orientation", false)) {
    obj.stack_same_orientation = r.Bool(s, path + ".stack_same_orientation");
  }

  const YAML::Node loc_node = r.Child(key, node, path, "location", true);
  obj.initial_location = r.String(loc_node, path + ".location");
  const Location* loc = scene.FindLocation(obj.initial_location);
  if (loc == nullptr) {
    r.Fail(loc_node, path + ".location", "unknown location '" + obj.initial_location + "'");
  }
  if (const YAML::Node o = r.Child(key, node, path, "orientation", false)) {
    const auto parsed = ParseOrientation(r.String(o, path + ".orientation"));
    if (!parsed) {
      r.Fail(o, path + ".orientation",
             "unknown orientation '" + o.Scalar() + "' (Ox1 Ox2 Oy1 Oy2 Oz1 Oz2)");
    }
    obj.initial_orientation = *parsed;
  }

  const std::string ppath = path + ".pose";
  const YAML::Node pose = r.Child(key, node, path, "pose", true);
  r.ExpectMap(pose, ppath, {"x", "y", "yaw", "yaw_deg"});
  const double x = r.Number(r.Child(pose, pose, ppath, "x", true), ppath + ".x");
  const double y = r.Number(r.Child(pose, pose, ppath, "y", true), ppath + ".y");
  obj.initial_angle = r.Yaw(pose, ppath);
  if (const auto off = OffRectangle(*loc, x, y)) r.Fail(pose, ppath, *off);
  const double z = loc->X_WL.translation().z() + RestingHeight(obj, obj.initial_orientation);
  obj.X_WO = ObjectPose(Eigen::Vector3d(x, y, z), obj.initial_orientation, obj.initial_angle);

  if (const YAML::Node p = r.Child(key, node, path, "pour", false)) {
    obj.pour = ParsePour(r, p, p, path + ".pour");
  }
  return obj;
}

Scene ParseRoot(const Reader& r, const YAML::Node& root, const std::filesystem::path& file) {
  Scene scene;
  scene.file = file;
  scene.name = file.stem().string();
  if (!root || root.IsNull()) throw InputError(r.file(), 0, "", "the scene file is empty");
  // `goal` belongs to the task planner (task/goal.h, docs/planning.md); a scene ignores it.
  r.ExpectMap(root, "", {"name", "bodies", "locations", "objects", "initial_q", "goal"});
  if (const YAML::Node n = root["name"]) scene.name = r.String(n, "name");

  std::set<std::string> body_names;
  if (const YAML::Node bodies = root["bodies"]) {
    if (!bodies.IsMap()) r.Fail(bodies, "bodies", "expected a map from body names to bodies");
    for (const auto& kv : bodies) {
      CheckNewName(r, kv.first, "bodies." + kv.first.Scalar(), &body_names);
      scene.bodies.push_back(ParseBody(r, kv.first, kv.second));
    }
  }
  std::set<std::string> location_names;
  const YAML::Node locations = r.Child(root, root, "", "locations", true);
  if (!locations.IsMap()) r.Fail(locations, "locations", "expected a map from names to locations");
  for (const auto& kv : locations) {
    CheckNewName(r, kv.first, "locations." + kv.first.Scalar(), &location_names);
    scene.locations.push_back(ParseLocation(r, kv.first, kv.second, scene));
  }
  std::set<std::string> object_names;
  const YAML::Node objects = r.Child(root, root, "", "objects", true);
  if (!objects.IsMap()) r.Fail(objects, "objects", "expected a map from names to objects");
  for (const auto& kv : objects) {
    const std::string name = kv.first.Scalar();
    const std::string path = "objects." + name;
    CheckNewName(r, kv.first, path, &object_names);
    if (body_names.count(name) || location_names.count(name)) {
      r.Fail(kv.first, path, "an object may not share its name with a body or a location");
    }
    scene.objects.push_back(ParseObject(r, kv.first, kv.second, scene));
  }
  if (const YAML::Node q = root["initial_q"]) {
    r.ExpectMap(q, "initial_q", {"left", "right"});
    // Spelled out rather than ToString(Arm), which would make the scene link the robot module.
    const char* const keys[2] = {"left", "right"};
    for (Arm arm : kBothArms) {
      const std::string key = keys[Index(arm)];
      if (const YAML::Node v = q[key]) {
        // 6 angles for a 6-DoF arm: its unused entry stays 0 (robot/arm.h).
        const Eigen::VectorXd q_values = r.Vector(v, "initial_q." + key, {kMinArmDofs, kArmDofs});
        scene.initial_q[Index(arm)].head(q_values.size()) = q_values;
        scene.initial_q_size[Index(arm)] = static_cast<int>(q_values.size());
        scene.initial_q_line[Index(arm)] = Reader::Line(v);
      }
    }
  }
  return scene;
}

}  // namespace

const MovableObject* Scene::FindObject(std::string_view name) const {
  const int i = FindObjectIndex(name);
  return i < 0 ? nullptr : &objects[i];
}

const Location* Scene::FindLocation(std::string_view name) const {
  for (const Location& l : locations) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

const FixedBody* Scene::FindBody(std::string_view name) const {
  for (const FixedBody& b : bodies) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

int Scene::FindObjectIndex(std::string_view name) const {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

double RestingHeight(const MovableObject& object, Orientation o) {
  switch (o) {
    case Orientation::kOz1:
      return 0.0;
    case Orientation::kOz2:
      return object.height;
    case Orientation::kOx1:
    case Orientation::kOx2:
    case Orientation::kOy1:
    case Orientation::kOy2:
      return object.radius;
  }
  CTAMP_DEMAND(false);
}

Eigen::Isometry3d ObjectPose(const Eigen::Vector3d& p, Orientation o, double gamma) {
  HybridPose pose;
  pose.template_frame = ObjectTemplateFrame(o);
  pose.axis = ReferenceAxis(o);
  pose.angle = gamma;
  pose.p = p;
  return pose.ToTransform();
}

Scene ParseScene(const std::string& yaml, const std::filesystem::path& file) {
  const Reader reader(file.string());
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(file.string(), e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                     "malformed YAML: " + e.msg);
  }
  return ParseRoot(reader, root, file);
}

Scene LoadScene(const std::filesystem::path& file) {
  RequireInputFile(file, "scene");
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "", "cannot open the scene file");
  std::stringstream text;
  text << in.rdbuf();
  return ParseScene(text.str(), file);
}

void OverrideObjectPose(Scene* scene, std::string_view object, const Eigen::Vector4d& xyz_yaw) {
  const int i = scene->FindObjectIndex(object);
  const std::string name(object);
  if (i < 0) throw InputError("--object", 0, name, "unknown object in scene '" + scene->name + "'");
  if (!xyz_yaw.allFinite()) {
    throw InputError("--object", 0, name, "x, y, z and yaw must be finite");
  }
  MovableObject& o = scene->objects[i];
  const Location* loc = scene->FindLocation(o.initial_location);
  CTAMP_DEMAND_MSG(loc != nullptr, "a loaded scene's object stands on a known location");
  if (const auto off = OffRectangle(*loc, xyz_yaw.x(), xyz_yaw.y())) {
    throw InputError("--object", 0, name, *off + ", where " + name + " stands");
  }
  const double z = loc->X_WL.translation().z() + RestingHeight(o, o.initial_orientation);
  if (std::abs(xyz_yaw.z() - z) > kSurfaceTolerance) {
    throw InputError("--object", 0, name,
                     "z = " + Num(xyz_yaw.z()) + " is not on location '" + loc->name + "', where " +
                         name + " stands " + std::string(ToString(o.initial_orientation)) +
                         " (z = " + Num(z) + ")");
  }
  o.initial_angle = WrapAngle(xyz_yaw[3]);
  o.X_WO = ObjectPose(xyz_yaw.head<3>(), o.initial_orientation, o.initial_angle);
}

PlacementRegion PlacementRegionFor(const Location& location, const MovableObject& object,
                                   Orientation orientation) {
  PlacementRegion region;
  region.X_WL = location.X_WL;
  region.z_L = RestingHeight(object, orientation);
  // The footprint of the object about its origin, in the location frame's x and y. The
  // cylinder's shape does not depend on its angle about its own axis, so neither does this.
  const Eigen::Vector3d u_L = location.X_WL.linear().transpose() * ReferenceAxis(orientation);
  double fx_lo, fx_hi, fy_lo, fy_hi;
  if (std::abs(u_L.z()) > 0.5) {
    fx_lo = fy_lo = -object.radius;  // standing: a disc
    fx_hi = fy_hi = object.radius;
  } else {
    // Lying: the rectangle [0, h] along the axis by [-r, r] across, then its bounding box in L.
    const Eigen::Vector2d axis = u_L.head<2>().normalized();
    const Eigen::Vector2d across(-axis.y(), axis.x());
    fx_lo = fy_lo = std::numeric_limits<double>::infinity();
    fx_hi = fy_hi = -std::numeric_limits<double>::infinity();
    for (double s : {0.0, object.height}) {
      for (double w : {-object.radius, object.radius}) {
        const Eigen::Vector2d corner = s * axis + w * across;
        fx_lo = std::min(fx_lo, corner.x());
        fx_hi = std::max(fx_hi, corner.x());
        fy_lo = std::min(fy_lo, corner.y());
        fy_hi = std::max(fy_hi, corner.y());
      }
    }
  }
  region.x_lo = -location.half_size.x() - fx_lo;
  region.x_hi = location.half_size.x() - fx_hi;
  region.y_lo = -location.half_size.y() - fy_lo;
  region.y_hi = location.half_size.y() - fy_hi;
  region.footprint = Eigen::Vector2d(fx_hi - fx_lo, fy_hi - fy_lo);
  return region;
}

}  // namespace ctamp
