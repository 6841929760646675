#include "ctamp/collision/fcl_world.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "ctamp/collision/convex_hull.h"
#include "ctamp/common/error.h"

namespace ctamp {
namespace {

enum class Kind { kLink, kHand, kObject };

/// One collision shape that can move: a robot link's shape, a hand, a movable object.
struct Element {
  std::string name;
  Kind kind = Kind::kLink;
  /// Type, size and the shape's frame in its parent frame: the link frame for links and hands
  /// (a hand is placed in its arm's tip link frame), the object frame for objects.
  CollisionShape shape;
  int link = -1;    ///< the robot link it is attached to (links, hands)
  int arm = -1;     ///< the arm that moves it; -1 for the torso and for objects
  int group = -1;   ///< the rigid robot body (links joined by fixed joints); -1 for objects
  int object = -1;  ///< the scene object (objects)
};

/// A CollisionObject whose world AABB is set tightly from the shape's type and size: FCL's
/// computeAABB bounds a rotated shape by its bounding sphere, which is loose for the long
/// cylinders of arm links and lets many more pairs through to the narrow phase.
class PlacedObject : public fcl::CollisionObjectd {
 public:
  PlacedObject(std::shared_ptr<fcl::CollisionGeometryd> geometry, CollisionShape shape, int tag)
      : fcl::CollisionObjectd(std::move(geometry)), shape_(std::move(shape)), tag_(tag) {}

  /// Places the shape at X_WS and recomputes its tight world AABB.
  void Place(const Eigen::Isometry3d& X_WS) {
    setTransform(X_WS);
    const Eigen::Matrix3d& R = X_WS.linear();
    Eigen::Vector3d half;
    switch (shape_.type) {
      case CollisionShape::Type::kBox:
        half = R.cwiseAbs() * (shape_.size / 2);
        break;
      case CollisionShape::Type::kSphere:
        half = Eigen::Vector3d::Constant(shape_.size[0]);
        break;
      case CollisionShape::Type::kCylinder:
      case CollisionShape::Type::kCapsule: {
        const double r = shape_.size[0];
        const double h = shape_.size[1] / 2;
        for (int i = 0; i < 3; ++i) {
          const double z = std::abs(R(i, 2));
          half[i] = h * z + (shape_.type == CollisionShape::Type::kCapsule
                                 ? r
                                 : r * std::sqrt(std::max(0.0, 1.0 - z * z)));
        }
        break;
      }
      case CollisionShape::Type::kMesh:
        computeAABB();  // from the geometry's own local bound
        return;
    }
    aabb.min_ = X_WS.translation() - half;
    aabb.max_ = X_WS.translation() + half;
  }

  int tag() const { return tag_; }

 private:
  CollisionShape shape_;
  int tag_;
};

/// An FCL geometry of a mesh: a BVH model of its triangles, or a convex polytope (the mesh
/// is then already its hull, FclCollisionWorld's constructor made it so).
std::shared_ptr<fcl::CollisionGeometryd> MakeMeshGeometry(const TriangleMesh& mesh,
                                                          FclWorldOptions::Meshes kind) {
  if (kind == FclWorldOptions::Meshes::kConvexHull) {
    auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(mesh.vertices);
    auto faces = std::make_shared<std::vector<int>>();
    faces->reserve(4 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    return std::make_shared<fcl::Convexd>(
        std::move(vertices), static_cast<int>(mesh.triangles.size()), std::move(faces));
  }
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
  bvh->addSubModel(mesh.vertices, triangles);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

std::shared_ptr<fcl::CollisionGeometryd> MakeGeometry(const CollisionShape& s,
                                                      FclWorldOptions::Meshes meshes) {
  switch (s.type) {
    case CollisionShape::Type::kMesh:
      CTAMP_DEMAND(s.mesh != nullptr);
      return MakeMeshGeometry(*s.mesh, meshes);
    case CollisionShape::Type::kBox:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case CollisionShape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size[0], s.size[1]);
    case CollisionShape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.size[0]);
    case CollisionShape::Type::kCapsule:
      return std::make_shared<fcl::Capsuled>(s.size[0], s.size[1]);
  }
  CTAMP_DEMAND(false);
}

/// The cylinder of an object, its frame at the centre (the object frame is at its base), shrunk
/// by `shrink` on every side.
CollisionShape ObjectShape(const MovableObject& o, double shrink) {
  CollisionShape s;
  s.type = CollisionShape::Type::kCylinder;
  s.size = Eigen::Vector3d(std::max(o.radius - shrink, 1e-6), std::max(o.height - 2 * shrink, 1e-6),
                           0.0);
  s.X_LS = Eigen::Isometry3d::Identity();
  s.X_LS.translation() = Eigen::Vector3d(0, 0, o.height / 2);
  return s;
}

bool Collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  static const fcl::CollisionRequestd kRequest(1, false);
  fcl::CollisionResultd result;
  return fcl::collide(&a, &b, kRequest, result) > 0;
}

using NamePair = std::pair<std::string, std::string>;

NamePair Ordered(const std::string& a, const std::string& b) {
  return a < b ? NamePair(a, b) : NamePair(b, a);
}

}  // namespace

void FclWorldOptions::Validate() const {
  if (!std::isfinite(resting_tolerance) || resting_tolerance < 0) {
    throw InputError("FclWorldOptions", 0, "resting_tolerance", "must be finite and >= 0");
  }
  if (min_link_separation < 1) {
    throw InputError("FclWorldOptions", 0, "min_link_separation", "must be at least 1");
  }
}

struct FclCollisionWorld::Model {
  std::vector<Element> elements;
  std::vector<int> torso_elements;
  std::array<std::vector<int>, 2> arm_elements;  ///< links and hand of each arm
  std::vector<int> object_elements;              ///< per scene object
  std::array<int, 2> tip_link{-1, -1};
  std::array<int, 2> gripper_group{-1, -1};
  /// Candidate pairs of elements, filtered by the state-independent rules.
  std::vector<std::pair<int, int>> pairs;
  /// Torso shapes colliding with fixed bodies (constant), as names.
  std::vector<NamePair> torso_fixed_collisions;
  std::vector<std::unique_ptr<PlacedObject>> fixed_objects;
  fcl::DynamicAABBTreeCollisionManagerd fixed_tree;
};

struct FclCollisionWorld::Scratch {
  std::vector<Eigen::Isometry3d> X_WL;
  std::vector<std::unique_ptr<PlacedObject>> placed;   ///< per element
  std::vector<std::unique_ptr<PlacedObject>> resting;  ///< per scene object, shrunk
  std::vector<char> active;                            ///< per element, this query
  std::array<JointVector, 2> q;                        ///< the arm poses `placed` holds
  std::array<bool, 2> q_valid{false, false};
};

class FclCollisionWorld::Lease {
 public:
  explicit Lease(const FclCollisionWorld& world) : world_(world), scratch_(world.Acquire()) {}
  ~Lease() { world_.Release(std::move(scratch_)); }
  Scratch& operator*() { return *scratch_; }
  Scratch* operator->() { return scratch_.get(); }

 private:
  const FclCollisionWorld& world_;
  std::unique_ptr<Scratch> scratch_;
};

namespace {

/// Tree distance, in movable joints, between two rigid robot bodies.
int Separation(const std::vector<int>& group_parent, const std::vector<int>& depth, int a, int b) {
  int n = 0;
  while (a != b) {
    if (depth[a] >= depth[b]) {
      a = group_parent[a];
    } else {
      b = group_parent[b];
    }
    ++n;
    if (a < 0 || b < 0) return 1 << 20;  // different roots: never adjacent
  }
  return n;
}

/// Computes the poses of one arm's links from its joint angles, the fixed links' poses being
/// already in X_WL. The links are in tree order (parents first), as ArmChain::links lists them.
void ArmLinkPoses(const RobotModel& robot, Arm arm, const JointVector& q,
                  std::vector<Eigen::Isometry3d>* X_WL) {
  const auto& links = robot.links();
  for (int i : robot.arm(arm).links) {
    const RobotLink& l = links[i];
    Eigen::Isometry3d X = (*X_WL)[l.parent] * l.X_PJ;
    if (l.arm >= 0) X.linear() = X.linear() * Eigen::AngleAxisd(q[l.arm_joint], l.axis).matrix();
    (*X_WL)[i] = X;
  }
}

}  // namespace

FclCollisionWorld::FclCollisionWorld(const RobotModel& robot, const Scene& scene,
                                     FclWorldOptions options)
    : robot_(robot), scene_(scene), options_(options) {
  options_.Validate();
  auto model = std::make_unique<Model>();
  const auto& links = robot.links();
  const int n_links = static_cast<int>(links.size());

  // Rigid bodies: a link joins its parent's body across a fixed joint.
  std::vector<int> group(n_links), link_arm(n_links, -1);
  for (int l = 0; l < n_links; ++l) {
    const int p = links[l].parent;
    group[l] = (p < 0 || links[l].movable) ? l : group[p];
  }
  std::vector<int> group_parent(n_links, -1), depth(n_links, 0);
  for (int l = 0; l < n_links; ++l) {
    if (group[l] != l) continue;
    const int p = links[l].parent;
    group_parent[l] = p < 0 ? -1 : group[p];
    depth[l] = p < 0 ? 0 : depth[group[p]] + 1;
  }
  for (Arm a : kBothArms) {
    const ArmChain& chain = robot.arm(a);
    for (int l : chain.links) link_arm[l] = Index(a);
    for (int l = 0; l < n_links; ++l) {
      if (links[l].name == chain.tip_link) model->tip_link[Index(a)] = l;
    }
    CTAMP_DEMAND_MSG(model->tip_link[Index(a)] >= 0, "tip link " + chain.tip_link);
    model->gripper_group[Index(a)] = group[model->tip_link[Index(a)]];
  }

  // Elements: link shapes, hands, objects.
  auto& elements = model->elements;
  for (int l = 0; l < n_links; ++l) {
    const auto& shapes = links[l].shapes;
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      Element e;
      e.name = links[l].name + (shapes.size() > 1 ? "#" + std::to_string(k) : "");
      e.kind = Kind::kLink;
      e.shape = shapes[k];
      if (e.shape.type == CollisionShape::Type::kMesh &&
          options_.meshes == FclWorldOptions::Meshes::kConvexHull) {
        try {
          e.shape.mesh = std::make_shared<const TriangleMesh>(ConvexHull(*e.shape.mesh));
        } catch (const InputError& err) {
          throw InputError(e.shape.mesh_file.string(), 0, "link '" + links[l].name + "' mesh",
                           err.what());
        }
      }
      e.link = l;
      e.arm = link_arm[l];
      e.group = group[l];
      elements.push_back(e);
    }
  }
  for (Arm a : kBothArms) {
    const ArmChain& chain = robot.arm(a);
    Element e;
    e.name = std::string(ToString(a)) + "_hand";
    e.kind = Kind::kHand;
    e.shape = chain.hand;
    e.shape.X_LS = chain.X_FT * chain.hand.X_LS;  // in the tip (flange) frame
    e.link = model->tip_link[Index(a)];
    e.arm = Index(a);
    e.group = model->gripper_group[Index(a)];
    elements.push_back(e);
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    Element e;
    e.name = scene.objects[i].name;
    e.kind = Kind::kObject;
    e.shape = ObjectShape(scene.objects[i], 0.0);
    e.object = static_cast<int>(i);
    model->object_elements.push_back(static_cast<int>(elements.size()));
    elements.push_back(e);
  }
  const int n = static_cast<int>(elements.size());
  for (int i = 0; i < n; ++i) {
    if (elements[i].kind == Kind::kObject) continue;
    if (elements[i].arm < 0) {
      model->torso_elements.push_back(i);
    } else {
      model->arm_elements[elements[i].arm].push_back(i);
    }
  }

  // Fixed bodies in an AABB tree.
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    CollisionShape s;
    s.type = CollisionShape::Type::kBox;
    s.size = scene.bodies[b].size;
    auto placed =
        std::make_unique<PlacedObject>(MakeGeometry(s, options_.meshes), s, static_cast<int>(b));
    placed->Place(scene.bodies[b].X_WB);
    model->fixed_tree.registerObject(placed.get());
    model->fixed_objects.push_back(std::move(placed));
  }
  model->fixed_tree.setup();
  model_ = std::move(model);
  Model& m = *model_;

  // Candidate pairs, and the robot pairs that overlap at the zero configuration.
  Lease scratch(*this);
  scratch->q_valid = {false, false};
  for (Arm a : kBothArms) ArmLinkPoses(robot, a, JointVector::Zero(), &scratch->X_WL);
  for (int i = 0; i < n; ++i) {
    if (elements[i].kind != Kind::kObject) {
      scratch->placed[i]->Place(scratch->X_WL[elements[i].link] * elements[i].shape.X_LS);
    }
  }
  std::set<NamePair> disabled;
  for (const auto& p : robot.disabled_link_pairs()) disabled.insert(Ordered(p.link1, p.link2));
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Element& a = elements[i];
      const Element& b = elements[j];
      const bool robot_a = a.kind != Kind::kObject;
      const bool robot_b = b.kind != Kind::kObject;
      if (robot_a && robot_b) {
        if (a.group == b.group) continue;
        if (disabled.count(Ordered(links[a.link].name, links[b.link].name)) > 0) continue;
        if (a.arm < 0 && b.arm < 0) continue;  // torso with torso: rigid
        if (Separation(group_parent, depth, a.group, b.group) < options_.min_link_separation) {
          continue;
        }
        if (options_.ignore_pairs_colliding_at_zero &&
            Collide(*scratch->placed[i], *scratch->placed[j])) {
          ignored_robot_pairs_.push_back(Ordered(a.name, b.name));
          continue;
        }
      }
      pairs.emplace_back(i, j);
    }
  }
  std::sort(ignored_robot_pairs_.begin(), ignored_robot_pairs_.end());
  m.pairs = std::move(pairs);

  // The torso does not move: its collisions with fixed bodies are constant.
  for (int i : m.torso_elements) {
    for (const auto& fixed : m.fixed_objects) {
      if (Collide(*scratch->placed[i], *fixed)) {
        m.torso_fixed_collisions.push_back(
            Ordered(elements[i].name, scene.bodies[fixed->tag()].name));
      }
    }
  }
}

FclCollisionWorld::~FclCollisionWorld() = default;

std::unique_ptr<FclCollisionWorld::Scratch> FclCollisionWorld::Acquire() const {
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!pool_.empty()) {
      std::unique_ptr<Scratch> s = std::move(pool_.back());
      pool_.pop_back();
      return s;
    }
  }
  // A new scratch, with its own copies of every geometry: FCL objects cache bounding data in
  // their geometry, so query objects must not share geometries across threads.
  auto s = std::make_unique<Scratch>();
  s->X_WL.resize(robot_.links().size());
  robot_.LinkPoses(JointVector::Zero(), JointVector::Zero(), &s->X_WL);
  const auto& elements = model_->elements;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    s->placed.push_back(std::make_unique<PlacedObject>(
        MakeGeometry(elements[i].shape, options_.meshes), elements[i].shape, static_cast<int>(i)));
    if (elements[i].kind != Kind::kObject && elements[i].arm < 0) {
      s->placed[i]->Place(s->X_WL[elements[i].link] * elements[i].shape.X_LS);
    }
  }
  for (std::size_t o = 0; o < scene_.objects.size(); ++o) {
    const CollisionShape shape = ObjectShape(scene_.objects[o], options_.resting_tolerance);
    s->resting.push_back(std::make_unique<PlacedObject>(MakeGeometry(shape, options_.meshes), shape,
                                                        model_->object_elements[o]));
  }
  s->active.assign(elements.size(), 0);
  return s;
}

void FclCollisionWorld::Release(std::unique_ptr<Scratch> scratch) const {
  std::lock_guard<std::mutex> lock(pool_mutex_);
  pool_.push_back(std::move(scratch));
}

namespace {

/// What one query does: stop at the first collision, or collect every colliding pair.
struct Query {
  std::vector<NamePair>* report = nullptr;  ///< null: stop at the first collision
  bool collided = false;
};

struct TreeQuery {
  Query* query;
  const std::vector<Element>* elements;
  const Scene* scene;
};

bool TreeCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* d = static_cast<TreeQuery*>(data);
  if (!Collide(*o1, *o2)) return false;
  d->query->collided = true;
  if (d->query->report == nullptr) return true;
  // The tree passes its own object first.
  const auto* fixed = static_cast<const PlacedObject*>(o1);
  const auto* moving = static_cast<const PlacedObject*>(o2);
  d->query->report->push_back(
      Ordered((*d->elements)[moving->tag()].name, d->scene->bodies[fixed->tag()].name));
  return false;
}

}  // namespace

namespace {

/// Places every element for `state`, recomputing an arm's links only when its configuration
/// changed since this scratch last placed it; marks as active the elements moving with an arm
/// in `arms` (everything for a full check, `arms` = both).
void PlaceAll(const RobotModel& robot, const Scene& scene, const FclCollisionWorld::Model& m,
              const WorldState& state, std::array<bool, 2> arms, FclCollisionWorld::Scratch* s) {
  const int n_objects = static_cast<int>(scene.objects.size());
  CTAMP_DEMAND_MSG(static_cast<int>(state.X_WO.size()) == n_objects,
                   "WorldState.X_WO must hold one pose per scene object");
  CTAMP_DEMAND(state.stands_on.empty() || static_cast<int>(state.stands_on.size()) == n_objects);
  for (int k = 0; k < 2; ++k) {
    CTAMP_DEMAND(state.held[k] >= -1 && state.held[k] < n_objects);
    CTAMP_DEMAND(state.touching[k] >= -1 && state.touching[k] < n_objects);
    CTAMP_DEMAND(state.released[k] >= -1 && state.released[k] < n_objects);
  }
  const auto& elements = m.elements;
  std::array<Eigen::Isometry3d, 2> X_WT;
  for (Arm a : kBothArms) {
    const int k = Index(a);
    if (!s->q_valid[k] || s->q[k] != state.q[k]) {
      ArmLinkPoses(robot, a, state.q[k], &s->X_WL);
      for (int i : m.arm_elements[k]) {
        s->placed[i]->Place(s->X_WL[elements[i].link] * elements[i].shape.X_LS);
      }
      s->q[k] = state.q[k];
      s->q_valid[k] = true;
    }
    X_WT[k] = s->X_WL[m.tip_link[k]] * robot.arm(a).X_FT;
  }
  const bool full = arms[0] && arms[1];
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const Element& e = elements[i];
    s->active[i] = full || (e.arm >= 0 && arms[e.arm]);
  }
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const int i = m.object_elements[o];
    Eigen::Isometry3d X_WO = state.X_WO[o];
    for (int k = 0; k < 2; ++k) {
      if (state.held[k] == static_cast<int>(o)) {
        X_WO = X_WT[k] * state.X_TO[k];
        if (arms[k]) s->active[i] = 1;
      }
    }
    const Eigen::Isometry3d X_WS = X_WO * elements[i].shape.X_LS;
    s->placed[i]->Place(X_WS);
    s->resting[o]->Place(X_WS);
  }
}

/// Whether the state allows elements i and j (a candidate pair) to touch.
bool AllowedByState(const std::vector<Element>& elements, const std::array<int, 2>& gripper_group,
                    const WorldState& state, int i, int j) {
  const Element& a = elements[i];
  const Element& b = elements[j];
  if (a.kind == Kind::kObject && b.kind == Kind::kObject) {
    if (state.stands_on.empty()) return false;
    // Stacked cups nest, so an object may overlap every object below it in its stack.
    const auto below = [&state](int upper, int lower) {
      for (int o = state.stands_on[upper], steps = 0;
           o >= 0 && steps < static_cast<int>(state.stands_on.size());
           o = state.stands_on[o], ++steps) {
        if (o == lower) return true;
      }
      return false;
    };
    return below(a.object, b.object) || below(b.object, a.object);
  }
  const Element& object = a.kind == Kind::kObject ? a : b;
  const Element& robot = a.kind == Kind::kObject ? b : a;
  if (object.kind != Kind::kObject) return false;
  for (int k = 0; k < 2; ++k) {
    if ((state.held[k] == object.object || state.touching[k] == object.object ||
         state.released[k] == object.object) &&
        robot.group == gripper_group[k]) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool FclCollisionWorld::InCollision(const WorldState& state) const {
  if (!model_->torso_fixed_collisions.empty()) return true;
  Lease s(*this);
  PlaceAll(robot_, scene_, *model_, state, {true, true}, &*s);
  Query query;
  const Model& m = *model_;
  TreeQuery tq{&query, &m.elements, &scene_};
  // Moving bodies against the fixed ones (objects with their resting tolerance).
  for (std::size_t i = 0; i < m.elements.size() && !query.collided; ++i) {
    const Element& e = m.elements[i];
    if (e.kind != Kind::kObject && e.arm < 0) continue;  // torso: done at construction
    PlacedObject* obj = e.kind == Kind::kObject ? s->resting[e.object].get() : s->placed[i].get();
    m.fixed_tree.collide(obj, &tq, TreeCallback);
  }
  if (query.collided) return true;
  for (const auto& [i, j] : m.pairs) {
    if (!s->placed[i]->getAABB().overlap(s->placed[j]->getAABB())) continue;
    if (AllowedByState(m.elements, m.gripper_group, state, i, j)) continue;
    if (Collide(*s->placed[i], *s->placed[j])) return true;
  }
  return false;
}

bool FclCollisionWorld::ArmInCollision(const WorldState& state, Arm arm) const {
  Lease s(*this);
  std::array<bool, 2> arms{false, false};
  arms[Index(arm)] = true;
  PlaceAll(robot_, scene_, *model_, state, arms, &*s);
  Query query;
  const Model& m = *model_;
  TreeQuery tq{&query, &m.elements, &scene_};
  for (std::size_t i = 0; i < m.elements.size() && !query.collided; ++i) {
    if (!s->active[i]) continue;
    const Element& e = m.elements[i];
    PlacedObject* obj = e.kind == Kind::kObject ? s->resting[e.object].get() : s->placed[i].get();
    m.fixed_tree.collide(obj, &tq, TreeCallback);
  }
  if (query.collided) return true;
  for (const auto& [i, j] : m.pairs) {
    if (!s->active[i] && !s->active[j]) continue;
    if (!s->placed[i]->getAABB().overlap(s->placed[j]->getAABB())) continue;
    if (AllowedByState(m.elements, m.gripper_group, state, i, j)) continue;
    if (Collide(*s->placed[i], *s->placed[j])) return true;
  }
  return false;
}

ObjectCollision FclCollisionWorld::ObjectCollides(const WorldState& state, int object) const {
  CTAMP_DEMAND(object >= 0 && object < static_cast<int>(scene_.objects.size()));
  Lease s(*this);
  PlaceAll(robot_, scene_, *model_, state, {false, false}, &*s);
  const Model& m = *model_;
  ObjectCollision result{.known = true, .collides = false, .other = -1};
  Query query;
  TreeQuery tq{&query, &m.elements, &scene_};
  m.fixed_tree.collide(s->resting[object].get(), &tq, TreeCallback);
  if (query.collided) {
    result.collides = true;
    return result;
  }
  // Every two objects are a candidate pair (no state-independent rule removes one).
  const int i = m.object_elements[static_cast<std::size_t>(object)];
  for (std::size_t o = 0; o < m.object_elements.size(); ++o) {
    const int j = m.object_elements[o];
    if (j == i || !s->placed[i]->getAABB().overlap(s->placed[j]->getAABB())) continue;
    if (AllowedByState(m.elements, m.gripper_group, state, i, j)) continue;
    if (Collide(*s->placed[i], *s->placed[j])) {
      result.collides = true;
      result.other = static_cast<int>(o);
      return result;
    }
  }
  return result;
}

std::string FclCollisionWorld::DescribeCollisions(const WorldState& state) const {
  std::string out;
  for (const auto& [a, b] : CollidingPairs(state)) {
    out += (out.empty() ? "" : ", ") + a + " / " + b;
  }
  return out;
}

namespace {

/// The robot-robot candidate pairs, as link names, through `keep(i, j)`; sorted and unique.
template <typename Keep>
std::vector<NamePair> RobotLinkPairs(const RobotModel& robot, const FclCollisionWorld::Model& m,
                                     Keep keep);

}  // namespace

std::vector<std::pair<std::string, std::string>> FclCollisionWorld::CheckedRobotLinkPairs() const {
  return RobotLinkPairs(robot_, *model_, [](int, int) { return true; });
}

std::vector<std::pair<std::string, std::string>> FclCollisionWorld::CollidingRobotLinkPairs(
    const WorldState& state) const {
  Lease s(*this);
  PlaceAll(robot_, scene_, *model_, state, {true, true}, &*s);
  return RobotLinkPairs(robot_, *model_, [&s](int i, int j) {
    return s->placed[i]->getAABB().overlap(s->placed[j]->getAABB()) &&
           Collide(*s->placed[i], *s->placed[j]);
  });
}

namespace {

template <typename Keep>
std::vector<NamePair> RobotLinkPairs(const RobotModel& robot, const FclCollisionWorld::Model& m,
                                     Keep keep) {
  std::vector<NamePair> out;
  for (const auto& [i, j] : m.pairs) {
    const Element& a = m.elements[i];
    const Element& b = m.elements[j];
    if (a.kind == Kind::kObject || b.kind == Kind::kObject) continue;
    if (keep(i, j)) out.push_back(Ordered(robot.links()[a.link].name, robot.links()[b.link].name));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> FclCollisionWorld::CollidingPairs(
    const WorldState& state) const {
  Lease s(*this);
  PlaceAll(robot_, scene_, *model_, state, {true, true}, &*s);
  const Model& m = *model_;
  std::vector<NamePair> out = m.torso_fixed_collisions;
  Query query{.report = &out, .collided = false};
  TreeQuery tq{&query, &m.elements, &scene_};
  for (std::size_t i = 0; i < m.elements.size(); ++i) {
    const Element& e = m.elements[i];
    if (e.kind != Kind::kObject && e.arm < 0) continue;
    PlacedObject* obj = e.kind == Kind::kObject ? s->resting[e.object].get() : s->placed[i].get();
    m.fixed_tree.collide(obj, &tq, TreeCallback);
  }
  for (const auto& [i, j] : m.pairs) {
    if (!s->placed[i]->getAABB().overlap(s->placed[j]->getAABB())) continue;
    if (AllowedByState(m.elements, m.gripper_group, state, i, j)) continue;
    if (Collide(*s->placed[i], *s->placed[j])) {
      out.push_back(Ordered(m.elements[i].name, m.elements[j].name));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

CollisionMovers FclCollisionWorld::CollidingMovers(const WorldState& state) const {
  // The elements in the pairs CollidingPairs finds, without their names: one
  // fixed body per moving element is enough, and a pair whose two elements are known to
  // collide already adds nothing.
  Lease s(*this);
  PlaceAll(robot_, scene_, *model_, state, {true, true}, &*s);
  const Model& m = *model_;
  std::vector<char> hit(m.elements.size(), 0);
  for (std::size_t i = 0; i < m.elements.size(); ++i) {
    const Element& e = m.elements[i];
    if (e.kind != Kind::kObject && e.arm < 0) continue;  // the torso moves nothing
    PlacedObject* obj = e.kind == Kind::kObject ? s->resting[e.object].get() : s->placed[i].get();
    Query query;
    TreeQuery tq{&query, &m.elements, &scene_};
    m.fixed_tree.collide(obj, &tq, TreeCallback);
    if (query.collided) hit[i] = 1;
  }
  for (const auto& [i, j] : m.pairs) {
    if (hit[i] && hit[j]) continue;
    if (!s->placed[i]->getAABB().overlap(s->placed[j]->getAABB())) continue;
    if (AllowedByState(m.elements, m.gripper_group, state, i, j)) continue;
    if (Collide(*s->placed[i], *s->placed[j])) hit[i] = hit[j] = 1;
  }
  CollisionMovers movers{
      .known = true, .arms = {false, false}, .arm_links = {false, false}, .objects = {}};
  for (std::size_t i = 0; i < m.elements.size(); ++i) {
    if (!hit[i]) continue;
    const Element& e = m.elements[i];
    if (e.kind == Kind::kObject) {
      movers.objects.push_back(e.object);
    } else if (e.arm >= 0) {
      movers.arms[static_cast<std::size_t>(e.arm)] = true;
      if (e.kind == Kind::kLink) movers.arm_links[static_cast<std::size_t>(e.arm)] = true;
    }
  }
  std::sort(movers.objects.begin(), movers.objects.end());
  movers.objects.erase(std::unique(movers.objects.begin(), movers.objects.end()),
                       movers.objects.end());
  return movers;
}

std::vector<ShapePose> FclCollisionWorld::ShapePoses(const WorldState& state) const {
  Lease s(*this);
  PlaceAll(robot_, scene_, *model_, state, {true, true}, &*s);
  std::vector<ShapePose> out;
  for (std::size_t i = 0; i < model_->elements.size(); ++i) {
    const Element& e = model_->elements[i];
    ShapePose p;
    p.name = e.name;
    p.owner = e.kind == Kind::kObject ? ShapePose::Owner::kObject
              : e.kind == Kind::kHand ? ShapePose::Owner::kHand
                                      : ShapePose::Owner::kRobot;
    p.shape = e.shape;
    if (e.kind == Kind::kHand) p.shape.X_LS = robot_.arm(kBothArms[e.arm]).hand.X_LS;
    p.X_WS = s->placed[i]->getTransform();
    out.push_back(std::move(p));
  }
  for (const FixedBody& b : scene_.bodies) {
    ShapePose p;
    p.name = b.name;
    p.owner = ShapePose::Owner::kFixedBody;
    p.shape.type = CollisionShape::Type::kBox;
    p.shape.size = b.size;
    p.X_WS = b.X_WB;
    out.push_back(std::move(p));
  }
  return out;
}

WorldState InitialWorldState(const Scene& scene) {
  WorldState state;
  state.q = scene.initial_q;
  for (const MovableObject& o : scene.objects) state.X_WO.push_back(o.X_WO);
  state.stands_on.assign(scene.objects.size(), -1);
  return state;
}

}  // namespace ctamp
