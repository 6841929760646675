#include "ctamp/robot/robot_model.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"

namespace ctamp {
namespace {

std::string ReadFileOrThrow(const std::filesystem::path& path, std::string_view kind) {
  RequireInputFile(path, kind);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "file", "cannot be read");
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), 0, "file", "read error");
  return out.str();
}

// FNV-1a, 64 bit: a stable content hash without a crypto dependency; map files only need to
// notice that the robot changed.
void Fnv1a(const std::string& bytes, std::uint64_t* h) {
  for (unsigned char c : bytes) {
    *h ^= c;
    *h *= 0x100000001b3ULL;
  }
}

// urdfdom reports through console_bridge: lines of its own on stderr, and some defects only
// as a log line (an invalid collision element is dropped and parsing goes on). While it
// parses, its errors are collected here instead, so that a URDF with any error is refused,
// with urdfdom's words, as one InputError. console_bridge's handler is global: one parse at a
// time.
class UrdfErrorCapture : public console_bridge::OutputHandler {
 public:
  UrdfErrorCapture() { console_bridge::useOutputHandler(this); }
  ~UrdfErrorCapture() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfErrorCapture(const UrdfErrorCapture&) = delete;
  UrdfErrorCapture& operator=(const UrdfErrorCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    errors_.push_back(text);
  }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};

// The 1-based line of `<kind name="name"` in the URDF text, 0 if absent (urdfdom keeps no
// line numbers, so messages find the element by its name).
int ElementLine(const std::string& text, const std::string& kind, const std::string& name) {
  const std::string open = "<" + kind;
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const std::size_t end = text.find('>', at);
    const std::string tag = text.substr(at, end == std::string::npos ? end : end - at);
    if (tag.find("name=\"" + name + "\"") == std::string::npos &&
        tag.find("name='" + name + "'") == std::string::npos) {
      continue;
    }
    if (tag.size() > open.size() && !std::isspace(static_cast<unsigned char>(tag[open.size()]))) {
      continue;  // <jointX ...>, not <joint ...>
    }
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  }
  return 0;
}

// Where urdfdom's errors point: the last "[name]" in them that names a joint or a link of the
// text, as (line, "joint 'name'"); (0, "robot") when none does.
std::pair<int, std::string> ErrorElement(const std::string& text,
                                         const std::vector<std::string>& errors) {
  static const std::regex kBracketed(R"(\[([^\]\s]+)\])");
  for (auto e = errors.rbegin(); e != errors.rend(); ++e) {
    std::vector<std::string> names;
    for (auto m = std::sregex_iterator(e->begin(), e->end(), kBracketed);
         m != std::sregex_iterator(); ++m) {
      names.push_back((*m)[1].str());
    }
    for (auto n = names.rbegin(); n != names.rend(); ++n) {
      for (const char* kind : {"joint", "link"}) {
        if (const int line = ElementLine(text, kind, *n); line > 0) {
          return {line, std::string(kind) + " '" + *n + "'"};
        }
      }
    }
  }
  return {0, "robot"};
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

bool Finite(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
         std::isfinite(p.position.z) && std::isfinite(p.rotation.x) &&
         std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
}

// R = cos q I + sin q [a]x + (1 - cos q) a a^T, written out: this runs in every FK call.
inline Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& a, double q) {
  const double c = std::cos(q), s = std::sin(q), v = 1.0 - c;
  Eigen::Matrix3d R;
  R << c + a.x() * a.x() * v, a.x() * a.y() * v - a.z() * s, a.x() * a.z() * v + a.y() * s,
      a.y() * a.x() * v + a.z() * s, c + a.y() * a.y() * v, a.y() * a.z() * v - a.x() * s,
      a.z() * a.x() * v - a.y() * s, a.z() * a.y() * v + a.x() * s, c + a.z() * a.z() * v;
  return R;
}

// ---- YAML helpers: every error names the profile file, the line and the key path. ----

struct YamlContext {
  std::string file;
};

int Line(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

void CheckKeys(const YamlContext& ctx, const YAML::Node& map, const std::string& where,
               std::initializer_list<const char*> allowed) {
  if (!map.IsMap()) throw InputError(ctx.file, Line(map), where, "must be a mapping");
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(ctx.file, Line(kv.first), where.empty() ? key : where + "." + key,
                       "unknown key (expected one of: " + list + ")");
    }
  }
}

YAML::Node Require(const YamlContext& ctx, const YAML::Node& map, const std::string& where,
                   const char* key) {
  YAML::Node n = map[key];
  if (!n) {
    throw InputError(ctx.file, Line(map), where.empty() ? key : where + "." + key,
                     "missing required key");
  }
  return n;
}

std::string ScalarString(const YamlContext& ctx, const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    throw InputError(ctx.file, Line(n), where, "must be a non-empty string");
  }
  return n.Scalar();
}

double FiniteNumber(const YamlContext& ctx, const YAML::Node& n, const std::string& where) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(ctx.file, Line(n), where, "must be a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) throw InputError(ctx.file, Line(n), where, "must be finite");
  return v;
}

Eigen::Vector3d Vector3(const YamlContext& ctx, const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != 3) {
    throw InputError(ctx.file, Line(n), where, "must be a list of 3 numbers");
  }
  return {FiniteNumber(ctx, n[0], where + "[0]"), FiniteNumber(ctx, n[1], where + "[1]"),
          FiniteNumber(ctx, n[2], where + "[2]")};
}

Eigen::Matrix3d RpyToMatrix(const Eigen::Vector3d& rpy) {
  // URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z.
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// {xyz: [..], rpy: [..]} with both optional (zero by default), plus any extra keys allowed.
Eigen::Isometry3d PoseFromYaml(const YamlContext& ctx, const YAML::Node& n,
                               const std::string& where) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (n["xyz"]) X.translation() = Vector3(ctx, n["xyz"], where + ".xyz");
  if (n["rpy"]) X.linear() = RpyToMatrix(Vector3(ctx, n["rpy"], where + ".rpy"));
  return X;
}

struct ArmProfile {
  std::string base_link;
  std::string tip_link;
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  CollisionShape hand;
  int line = 0;
};

struct Profile {
  std::string name;
  std::array<ArmProfile, 2> arms;
};

Profile ParseProfile(const std::filesystem::path& path, const std::string& text) {
  YamlContext ctx{path.string()};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(ctx.file, e.mark.line + 1, "yaml", e.msg);
  }
  if (!root.IsMap()) throw InputError(ctx.file, Line(root), "", "the profile must be a mapping");
  CheckKeys(ctx, root, "", {"name", "arms"});
  Profile p;
  p.name = ScalarString(ctx, Require(ctx, root, "", "name"), "name");
  const YAML::Node arms = Require(ctx, root, "", "arms");
  CheckKeys(ctx, arms, "arms", {"left", "right"});
  for (Arm a : kBothArms) {
    const std::string where = "arms." + std::string(ToString(a));
    const YAML::Node n = Require(ctx, arms, "arms", std::string(ToString(a)).c_str());
    CheckKeys(ctx, n, where, {"base_link", "tip_link", "tcp_offset", "hand"});
    ArmProfile& ap = p.arms[Index(a)];
    ap.line = Line(n);
    ap.base_link = ScalarString(ctx, Require(ctx, n, where, "base_link"), where + ".base_link");
    ap.tip_link = ScalarString(ctx, Require(ctx, n, where, "tip_link"), where + ".tip_link");
    if (const YAML::Node t = n["tcp_offset"]) {
      CheckKeys(ctx, t, where + ".tcp_offset", {"xyz", "rpy"});
      ap.X_FT = PoseFromYaml(ctx, t, where + ".tcp_offset");
    }
    const YAML::Node h = Require(ctx, n, where, "hand");
    CheckKeys(ctx, h, where + ".hand", {"size", "xyz", "rpy"});
    ap.hand.type = CollisionShape::Type::kBox;
    ap.hand.size = Vector3(ctx, Require(ctx, h, where + ".hand", "size"), where + ".hand.size");
    for (int i = 0; i < 3; ++i) {
      if (ap.hand.size[i] <= 0) {
        throw InputError(ctx.file, Line(h["size"]), where + ".hand.size",
                         "every extent must be positive");
      }
    }
    ap.hand.X_LS = PoseFromYaml(ctx, h, where + ".hand");
  }
  return p;
}

/// Sorts disabled pairs by their link names, the order RobotModel::disabled_link_pairs keeps.
void SortByLinks(std::vector<DisabledLinkPair>* pairs) {
  std::sort(pairs->begin(), pairs->end(), [](const auto& a, const auto& b) {
    return std::tie(a.link1, a.link2) < std::tie(b.link1, b.link2);
  });
}

/// The `<disable_collisions link1=".." link2=".." reason=".."/>` elements of an SRDF (MoveIt's
/// convention), checked against the robot's links; sorted, each pair once, link1 < link2.
std::vector<DisabledLinkPair> ParseSrdfDisabledPairs(const std::string& text,
                                                     const std::filesystem::path& path,
                                                     const RobotModel& robot) {
  const std::string file = path.string();
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(file, doc.ErrorLineNum(), "xml",
                     std::string("not well-formed XML: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string_view(root->Name()) != "robot") {
    throw InputError(file, root ? root->GetLineNum() : 0, "robot",
                     "an SRDF's root element must be <robot>");
  }
  std::set<std::string> links;
  for (const RobotLink& l : robot.links()) links.insert(l.name);
  std::vector<DisabledLinkPair> pairs;
  for (const auto* e = root->FirstChildElement("disable_collisions"); e != nullptr;
       e = e->NextSiblingElement("disable_collisions")) {
    std::array<std::string, 2> names;
    for (int k = 0; k < 2; ++k) {
      const std::string attr = k == 0 ? "link1" : "link2";
      const char* v = e->Attribute(attr.c_str());
      if (v == nullptr) {
        throw InputError(file, e->GetLineNum(), "disable_collisions " + attr, "missing");
      }
      if (links.count(v) == 0) {
        throw InputError(file, e->GetLineNum(), "disable_collisions " + attr,
                         "no link '" + std::string(v) + "' in the URDF");
      }
      names[k] = v;
    }
    if (names[1] < names[0]) std::swap(names[0], names[1]);
    const char* reason = e->Attribute("reason");
    pairs.push_back({names[0], names[1], "srdf" + (reason ? ": " + std::string(reason) : "")});
  }
  SortByLinks(&pairs);
  pairs.erase(std::unique(pairs.begin(), pairs.end(),
                          [](const auto& a, const auto& b) {
                            return a.link1 == b.link1 && a.link2 == b.link2;
                          }),
              pairs.end());
  return pairs;
}

}  // namespace

// Builds a RobotModel from parsed files; a friend so that RobotModel stays a plain value.
class RobotModelLoader {
 public:
  /// `mesh_bytes` receives the contents of every collision mesh file read, for the identity.
  static RobotModel Build(const std::filesystem::path& urdf_path, const std::string& urdf_text,
                          const std::filesystem::path& profile_path, const Profile& profile,
                          const MeshPathOptions& mesh_paths, std::string* mesh_bytes);
};

RobotModel RobotModelLoader::Build(const std::filesystem::path& urdf_path,
                                   const std::string& urdf_text,
                                   const std::filesystem::path& profile_path,
                                   const Profile& profile, const MeshPathOptions& mesh_paths,
                                   std::string* mesh_bytes) {
  const std::string ufile = urdf_path.string();
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> errors;
  {
    static std::mutex parse_mutex;
    const std::lock_guard lock(parse_mutex);
    UrdfErrorCapture capture;
    try {
      model = urdf::parseURDF(urdf_text);
    } catch (const std::exception& e) {
      errors.push_back(e.what());
    }
    errors.insert(errors.end(), capture.errors().begin(), capture.errors().end());
  }
  if (!errors.empty() || !model || !model->getRoot()) {
    std::string what;
    for (const std::string& e : errors) what += (what.empty() ? "" : "; ") + e;
    if (what.empty()) what = "urdfdom could not parse it";
    const auto [line, field] = ErrorElement(urdf_text, errors);
    throw InputError(ufile, line, field, "not a valid URDF: " + what);
  }
  const auto joint_line = [&](const std::string& name) {
    return ElementLine(urdf_text, "joint", name);
  };
  const auto link_line = [&](const std::string& name) {
    return ElementLine(urdf_text, "link", name);
  };

  RobotModel robot;
  robot.name_ = profile.name;

  // Links in depth-first order from the root so that a parent always precedes its children.
  std::map<std::string, int> index;
  std::map<std::string, std::string> joint_of_link;  // link -> name of its parent joint
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit =
      [&](const urdf::LinkConstSharedPtr& l, int parent) {
        RobotLink link;
        link.name = l->name;
        link.parent = parent;
        if (const auto& j = l->parent_joint) {
          const std::string where = "joint '" + j->name + "'";
          if (!Finite(j->parent_to_joint_origin_transform)) {
            throw InputError(ufile, joint_line(j->name), where + " origin", "must be finite");
          }
          link.X_PJ = ToIsometry(j->parent_to_joint_origin_transform);
          joint_of_link[l->name] = j->name;
          if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
            Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
            if (!axis.allFinite() || axis.norm() < 1e-9) {
              throw InputError(ufile, joint_line(j->name), where + " axis",
                               "must be a finite non-zero vector");
            }
            link.movable = true;
            link.axis = axis.normalized();
          }
        }
        const auto add_shape = [&](const urdf::CollisionSharedPtr& c) {
          if (!c || !c->geometry) return;
          const std::string where = "link '" + l->name + "' collision";
          if (!Finite(c->origin)) {
            throw InputError(ufile, link_line(l->name), where + " origin", "must be finite");
          }
          CollisionShape shape;
          shape.X_LS = ToIsometry(c->origin);
          switch (c->geometry->type) {
            case urdf::Geometry::BOX: {
              const auto& d = static_cast<const urdf::Box&>(*c->geometry).dim;
              shape.type = CollisionShape::Type::kBox;
              shape.size = Eigen::Vector3d(d.x, d.y, d.z);
              break;
            }
            case urdf::Geometry::CYLINDER: {
              const auto& g = static_cast<const urdf::Cylinder&>(*c->geometry);
              shape.type = CollisionShape::Type::kCylinder;
              shape.size = Eigen::Vector3d(g.radius, g.length, 0);
              break;
            }
            case urdf::Geometry::SPHERE: {
              shape.type = CollisionShape::Type::kSphere;
              shape.size =
                  Eigen::Vector3d(static_cast<const urdf::Sphere&>(*c->geometry).radius, 0, 0);
              break;
            }
            case urdf::Geometry::MESH: {
              const auto& g = static_cast<const urdf::Mesh&>(*c->geometry);
              const Eigen::Vector3d scale(g.scale.x, g.scale.y, g.scale.z);
              if (!scale.allFinite() || (scale.array() <= 0).any()) {
                throw InputError(ufile, link_line(l->name), where + " mesh scale",
                                 "must be finite and positive");
              }
              std::vector<std::filesystem::path> tried;
              const std::filesystem::path file =
                  ResolveMeshUri(g.filename, urdf_path.parent_path(), mesh_paths, &tried);
              if (file.empty()) {
                std::string looked;
                for (const auto& t : tried) looked += (looked.empty() ? "" : ", ") + t.string();
                throw InputError(
                    ufile, link_line(l->name), where + " mesh",
                    "cannot find '" + g.filename + "' (" +
                        (looked.empty() ? "no package folder given" : "looked for " + looked) +
                        "; set --package-path or ROS_PACKAGE_PATH)");
              }
              TriangleMesh mesh;
              try {
                mesh = LoadMesh(file, scale);
              } catch (const InputError& e) {
                // LoadMesh's message starts with the file and field, named here already.
                std::string why = e.what();
                const std::string prefix = file.string() + ": mesh: ";
                if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
                throw InputError(ufile, link_line(l->name), where + " mesh",
                                 "'" + file.string() + "': " + why);
              }
              Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
              for (const auto& v : mesh.vertices) {
                lo = lo.cwiseMin(v);
                hi = hi.cwiseMax(v);
              }
              shape.type = CollisionShape::Type::kMesh;
              shape.size = (hi - lo).cwiseMax(1e-9);  // a flat mesh still has a bounding box
              *mesh_bytes += ReadFileOrThrow(file, "mesh");
              shape.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
              shape.mesh_file = file;
              break;
            }
            default:
              return;
          }
          if (!shape.size.allFinite()) {
            throw InputError(ufile, link_line(l->name), where + " size", "must be finite");
          }
          if ((shape.size.array() < 0).any() || shape.size[0] <= 0) {
            throw InputError(ufile, link_line(l->name), where + " size", "must be positive");
          }
          link.shapes.push_back(shape);
        };
        if (!l->collision_array.empty()) {
          for (const auto& c : l->collision_array) add_shape(c);
        } else {
          add_shape(l->collision);
        }
        const int self = static_cast<int>(robot.links_.size());
        index[l->name] = self;
        robot.links_.push_back(std::move(link));
        for (const auto& child : l->child_links) visit(child, self);
      };
  visit(model->getRoot(), -1);

  // World poses of all links at q = 0 (other movable joints are held at 0 as well).
  std::vector<Eigen::Isometry3d> X_W0(robot.links_.size());
  for (std::size_t i = 0; i < robot.links_.size(); ++i) {
    const RobotLink& l = robot.links_[i];
    X_W0[i] = l.parent < 0 ? Eigen::Isometry3d::Identity() : X_W0[l.parent] * l.X_PJ;
  }

  const std::string pfile = profile_path.string();
  for (Arm a : kBothArms) {
    const ArmProfile& ap = profile.arms[Index(a)];
    const std::string where = "arms." + std::string(ToString(a));
    ArmChain& chain = robot.arms_[Index(a)];
    chain.arm = a;
    chain.base_link = ap.base_link;
    chain.tip_link = ap.tip_link;
    chain.X_FT = ap.X_FT;
    chain.hand = ap.hand;
    const auto base_it = index.find(ap.base_link);
    if (base_it == index.end()) {
      throw InputError(pfile, ap.line, where + ".base_link",
                       "no link '" + ap.base_link + "' in " + ufile);
    }
    const auto tip_it = index.find(ap.tip_link);
    if (tip_it == index.end()) {
      throw InputError(pfile, ap.line, where + ".tip_link",
                       "no link '" + ap.tip_link + "' in " + ufile);
    }
    const int base = base_it->second;
    // Walk from the tip up to the base, collecting the chain's links (base excluded).
    std::vector<int> path;
    int k = tip_it->second;
    while (k != base && k >= 0) {
      path.push_back(k);
      k = robot.links_[k].parent;
    }
    if (k != base) {
      throw InputError(
          pfile, ap.line, where + ".tip_link",
          "link '" + ap.tip_link + "' is not below base link '" + ap.base_link + "' in " + ufile);
    }
    std::reverse(path.begin(), path.end());
    std::vector<int> joints;  // the links whose parent joint is one of the arm's joints
    for (int li : path) {
      const RobotLink& l = robot.links_[li];
      const auto j = model->getJoint(joint_of_link[l.name]);
      if (j->type == urdf::Joint::FIXED) continue;
      if (!l.movable) {
        throw InputError(ufile, joint_line(j->name), "joint '" + j->name + "'",
                         "the " + std::string(ToString(a)) +
                             " arm chain may hold only revolute and fixed joints");
      }
      joints.push_back(li);
    }
    if (joints.size() < static_cast<std::size_t>(kMinArmDofs) ||
        joints.size() > static_cast<std::size_t>(kArmDofs)) {
      throw InputError(pfile, ap.line, where,
                       "the chain from '" + ap.base_link + "' to '" + ap.tip_link + "' has " +
                           std::to_string(joints.size()) + " revolute joints, expected 6 or 7");
    }
    chain.dofs = static_cast<int>(joints.size());
    RobotModel::ArmFk& fk = robot.fk_[Index(a)];
    fk.dofs = chain.dofs;
    Eigen::Isometry3d X_acc = X_W0[base];  // fixed transform accumulated since the last joint
    std::size_t next = 0;
    for (int li : path) {
      RobotLink& l = robot.links_[li];
      if (next < joints.size() && li == joints[next]) {
        const auto j = model->getJoint(joint_of_link[l.name]);
        ArmJoint& aj = chain.joints[next];
        aj.name = j->name;
        if (j->type == urdf::Joint::CONTINUOUS) {
          aj.lower = -M_PI;
          aj.upper = M_PI;
        } else {
          if (!j->limits) {
            throw InputError(ufile, joint_line(j->name), "joint '" + j->name + "' limit",
                             "missing");
          }
          aj.lower = j->limits->lower;
          aj.upper = j->limits->upper;
          if (!std::isfinite(aj.lower) || !std::isfinite(aj.upper) || aj.lower > aj.upper) {
            throw InputError(ufile, joint_line(j->name), "joint '" + j->name + "' limit",
                             "lower and upper must be finite with lower <= upper");
          }
        }
        l.arm = Index(a);
        l.arm_joint = static_cast<int>(next);
        fk.X_prev_J[next] = X_acc * l.X_PJ;
        fk.axis[next] = l.axis;
        X_acc = Eigen::Isometry3d::Identity();
        ++next;
      } else {
        X_acc = X_acc * l.X_PJ;
      }
    }
    fk.X_7F = X_acc;
    robot.X_WB_[Index(a)] = X_W0[base];

    // Links moved by the arm: every descendant of the first joint's child, in tree order.
    std::vector<bool> moved(robot.links_.size(), false);
    for (std::size_t i = 0; i < robot.links_.size(); ++i) {
      const int p = robot.links_[i].parent;
      moved[i] = static_cast<int>(i) == joints[0] || (p >= 0 && moved[p]);
      if (moved[i]) chain.links.push_back(static_cast<int>(i));
    }

    // Reach: the distance between consecutive joint origins is invariant under the joints
    // in between, so the sum bounds the shoulder-to-TCP distance (triangle inequality).
    std::array<Eigen::Vector3d, kArmDofs> p, axes;
    robot.JointAxes(a, JointVector::Zero(), &p, &axes);
    double reach = 0;
    for (int i = 1; i < chain.dofs; ++i) reach += (p[i] - p[i - 1]).norm();
    reach += (robot.TcpPose(a, JointVector::Zero()).translation() - p[chain.dofs - 1]).norm();
    chain.reach = reach;
  }
  return robot;
}

JointVector ArmChain::LowerLimits() const {
  JointVector v;
  for (int i = 0; i < kArmDofs; ++i) v[i] = joints[i].lower;
  return v;
}

JointVector ArmChain::UpperLimits() const {
  JointVector v;
  for (int i = 0; i < kArmDofs; ++i) v[i] = joints[i].upper;
  return v;
}

bool ArmChain::WithinLimits(const JointVector& q, double slack) const {
  for (int i = 0; i < kArmDofs; ++i) {
    if (!(q[i] >= joints[i].lower - slack && q[i] <= joints[i].upper + slack)) return false;
  }
  return true;
}

JointVector ArmChain::RandomWithinLimits(std::mt19937* rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q;
  for (int i = 0; i < kArmDofs; ++i) {
    q[i] = joints[i].lower + u(*rng) * (joints[i].upper - joints[i].lower);
  }
  return q;
}

RobotModel RobotModel::Load(const std::filesystem::path& urdf, const std::filesystem::path& profile,
                            const RobotLoadOptions& options) {
  const std::string urdf_text = ReadFileOrThrow(urdf, "URDF");
  const std::string profile_text = ReadFileOrThrow(profile, "robot profile");
  return Parse(urdf_text, urdf, profile_text, profile, options);
}

RobotModel RobotModel::Parse(const std::string& urdf_text, const std::filesystem::path& urdf,
                             const std::string& profile_text, const std::filesystem::path& profile,
                             const RobotLoadOptions& options) {
  const Profile parsed = ParseProfile(profile, profile_text);
  std::string mesh_bytes;
  RobotModel robot =
      RobotModelLoader::Build(urdf, urdf_text, profile, parsed, options.mesh_paths, &mesh_bytes);
  std::string srdf_text;
  if (!options.srdf.empty()) {
    srdf_text = ReadFileOrThrow(options.srdf, "SRDF");
    robot.disabled_pairs_ = ParseSrdfDisabledPairs(srdf_text, options.srdf, robot);
    robot.has_srdf_ = true;
  }
  std::uint64_t h = 0xcbf29ce484222325ULL;
  Fnv1a(urdf_text, &h);
  Fnv1a(std::string(1, '\0'), &h);
  Fnv1a(profile_text, &h);
  // Robots without meshes and SRDF keep the identity they had before either existed.
  if (!mesh_bytes.empty()) Fnv1a(mesh_bytes, &h);
  if (!srdf_text.empty()) Fnv1a(srdf_text, &h);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  robot.identity_ = hex;
  return robot;
}

RobotModel RobotModel::WithDisabledPairs(const std::vector<DisabledLinkPair>& pairs) && {
  std::set<std::string> names;
  for (const RobotLink& l : links_) names.insert(l.name);
  for (const DisabledLinkPair& p : pairs) {
    for (const std::string& n : {p.link1, p.link2}) {
      if (names.count(n) == 0) {
        throw InputError("disabled link pairs", 0, n, "no such link in robot '" + name_ + "'");
      }
    }
    disabled_pairs_.push_back(p.link1 < p.link2 ? p : DisabledLinkPair{p.link2, p.link1, p.reason});
  }
  SortByLinks(&disabled_pairs_);
  return std::move(*this);
}

RobotModel RobotModel::LoadDefault() {
  const std::filesystem::path dir = DataDir() / "robots";
  return Load(dir / "justin_torso.urdf", dir / "justin_torso.profile.yaml");
}

Eigen::Isometry3d RobotModel::FlangePose(Arm a, const JointVector& q) const {
  const ArmFk& fk = fk_[Index(a)];
  Eigen::Isometry3d X = fk.X_prev_J[0];
  X.linear() = X.linear() * AxisRotation(fk.axis[0], q[0]);
  for (int i = 1; i < fk.dofs; ++i) {
    X = X * fk.X_prev_J[i];
    X.linear() = X.linear() * AxisRotation(fk.axis[i], q[i]);
  }
  return X * fk.X_7F;
}

Eigen::Isometry3d RobotModel::TcpPose(Arm a, const JointVector& q) const {
  return FlangePose(a, q) * arms_[Index(a)].X_FT;
}

void RobotModel::JointAxes(Arm a, const JointVector& q, std::array<Eigen::Vector3d, kArmDofs>* p_WJ,
                           std::array<Eigen::Vector3d, kArmDofs>* axis_W) const {
  const ArmFk& fk = fk_[Index(a)];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < fk.dofs; ++i) {
    X = X * fk.X_prev_J[i];
    (*p_WJ)[i] = X.translation();
    (*axis_W)[i] = X.linear() * fk.axis[i];
    X.linear() = X.linear() * AxisRotation(fk.axis[i], q[i]);
  }
  for (int i = fk.dofs; i < kArmDofs; ++i) {
    (*p_WJ)[i] = (X * fk.X_7F).translation();
    (*axis_W)[i].setZero();
  }
}

Eigen::Isometry3d RobotModel::TcpPoseAndJacobian(Arm a, const JointVector& q,
                                                 Eigen::Matrix<double, 6, kArmDofs>* J_W) const {
  std::array<Eigen::Vector3d, kArmDofs> p, w;
  JointAxes(a, q, &p, &w);
  const Eigen::Isometry3d X_WT = TcpPose(a, q);
  for (int i = 0; i < kArmDofs; ++i) {
    J_W->block<3, 1>(0, i) = w[i].cross(X_WT.translation() - p[i]);
    J_W->block<3, 1>(3, i) = w[i];
  }
  return X_WT;
}

void RobotModel::LinkPoses(const JointVector& q_left, const JointVector& q_right,
                           std::vector<Eigen::Isometry3d>* X_WL) const {
  if (X_WL->size() != links_.size()) X_WL->resize(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const RobotLink& l = links_[i];
    Eigen::Isometry3d X = l.parent < 0 ? Eigen::Isometry3d::Identity() : (*X_WL)[l.parent] * l.X_PJ;
    if (l.arm >= 0) {
      const double q = l.arm == 0 ? q_left[l.arm_joint] : q_right[l.arm_joint];
      X.linear() = X.linear() * AxisRotation(l.axis, q);
    }
    (*X_WL)[i] = X;
  }
}

}  // namespace ctamp
