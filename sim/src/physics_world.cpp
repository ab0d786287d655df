#include "physics_world.hpp"

#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>

#include <mutex>

namespace groundstar::sim::detail {
namespace {

// Bullet reports mesh contacts through this process-wide hook, set once for every world. Adjusting
// contact normals at internal edges stops wheels from catching on the seams between a mesh's
// coplanar triangles.
bool adjust_internal_edge_contacts(btManifoldPoint& cp, const btCollisionObjectWrapper* w0,
                                   int part0, int index0, const btCollisionObjectWrapper* w1,
                                   int part1, int index1) {
  btAdjustInternalEdgeContacts(cp, w1, w0, part1, index1);
  btAdjustInternalEdgeContacts(cp, w0, w1, part0, index0);
  return true;
}

}  // namespace

PhysicsWorld::PhysicsWorld(const worlds::World& world, const PhysicsWorldOptions& options)
    : config_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btSequentialImpulseConstraintSolver>()),
      dynamics_(std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                          solver_.get(), config_.get())) {
  static std::once_flag hook_set;  // Bullet's hook is process-wide: set it once
  std::call_once(hook_set, [] { gContactAddedCallback = adjust_internal_edge_contacts; });
  dynamics_->setGravity(to_bt(options.gravity_m_s2));
  // Static bodies never move: only the vehicle's bounding boxes need refreshing each step.
  dynamics_->setForceUpdateAllAabbs(false);
  btContactSolverInfo& info = dynamics_->getSolverInfo();
  info.m_numIterations = options.solver_iterations;
  info.m_splitImpulse = 1;  // penetration recovery without adding energy
  const double friction = options.friction;

  if (world.floor) {
    btTransform pose;
    pose.setIdentity();
    add_static(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), world.grid.origin_m.z()),
               pose, false);
  }
  std::vector<char> skip(world.parts.size(), 0);
  if (options.box_primitives) {
    for (const worlds::BoxObstacle& b : world.boxes) {
      btTransform pose;
      pose.setIdentity();
      pose.setOrigin(to_bt(b.center_m));
      pose.setRotation(btQuaternion(btVector3(0, 0, 1), b.yaw_rad));
      auto shape = std::make_unique<btBoxShape>(to_bt(b.half_extents_m));
      shape->setMargin(0.0);  // exact faces: the step is where the planner saw it
      add_static(std::move(shape), pose, false);
      if (b.part >= 0 && std::size_t(b.part) < skip.size()) skip[std::size_t(b.part)] = 1;
    }
  }
  for (std::size_t p = 0; p < world.parts.size(); ++p) {
    if (skip[p]) continue;
    const worlds::MeshPart& part = world.parts[p];
    for (std::uint32_t t = 0; t < part.triangle_count; ++t) {
      for (std::uint32_t v : world.mesh.triangles[part.first_triangle + t]) {
        indices_.push_back(static_cast<int>(v));
      }
    }
  }
  std::size_t vertex_count = indices_.empty() ? 0 : world.mesh.vertices.size();
  if (!indices_.empty()) {
    vertices_.reserve(world.mesh.vertices.size() * 3);
    for (const Vec3& v : world.mesh.vertices) {
      vertices_.insert(vertices_.end(), {v.x(), v.y(), v.z()});
    }
  }
  if (options.extra_mesh && !options.extra_mesh->empty()) {
    // One shape for all static triangles, so the internal-edge info spans both.
    const int base = static_cast<int>(vertex_count);
    for (const auto& t : options.extra_mesh->triangles) {
      for (std::uint32_t v : t) indices_.push_back(base + static_cast<int>(v));
    }
    for (const Vec3& v : options.extra_mesh->vertices) {
      vertices_.insert(vertices_.end(), {v.x(), v.y(), v.z()});
    }
    vertex_count += options.extra_mesh->vertices.size();
  }
  if (!indices_.empty()) {
    mesh_interface_ = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(indices_.size() / 3), indices_.data(), int(3 * sizeof(int)),
        static_cast<int>(vertex_count), vertices_.data(), int(3 * sizeof(btScalar)));
    auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh_interface_.get(), true);
    triangle_info_ = std::make_unique<btTriangleInfoMap>();
    btGenerateInternalEdgeInfo(shape.get(), triangle_info_.get());
    btTransform pose;
    pose.setIdentity();
    add_static(std::move(shape), pose, true);
  }
  if (options.fields) {
    // Each patch a heightfield centred on its box (Bullet's local origin), split into
    // triangles as worlds::HeightField splits them for the planner.
    field_heights_.reserve(options.fields->size());  // Bullet keeps pointers into them
    for (const FieldPatch& f : *options.fields) {
      field_heights_.push_back(f.z_m);
      auto shape = std::make_unique<btHeightfieldTerrainShape>(
          f.nx, f.ny, field_heights_.back().data(), f.min_z_m, f.max_z_m, 2, false);
      shape->setLocalScaling(btVector3(f.dx_m, f.dy_m, 1.0));
      field_info_.push_back(std::make_unique<btTriangleInfoMap>());
      btGenerateInternalEdgeInfo(shape.get(), field_info_.back().get());
      btTransform pose;
      pose.setIdentity();
      pose.setOrigin(btVector3(f.x0_m + 0.5 * f.dx_m * (f.nx - 1),
                               f.y0_m + 0.5 * f.dy_m * (f.ny - 1), 0.5 * (f.min_z_m + f.max_z_m)));
      add_static(std::move(shape), pose, true);
    }
  }
  for (auto& body : bodies_) body->setFriction(friction);
}

void PhysicsWorld::add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& pose,
                              bool triangle_mesh) {
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, shape.get());
  ci.m_startWorldTransform = pose;
  auto body = std::make_unique<btRigidBody>(ci);
  if (triangle_mesh) {
    body->setCollisionFlags(body->getCollisionFlags() |
                            btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
  }
  dynamics_->addRigidBody(body.get());
  shapes_.push_back(std::move(shape));
  bodies_.push_back(std::move(body));
}

bool PhysicsWorld::is_static(const btCollisionObject* o) const {
  return o != nullptr && o->isStaticObject();
}

PhysicsWorld::~PhysicsWorld() {
  // Bodies leave the world before anything they reference is freed.
  for (int i = dynamics_->getNumConstraints() - 1; i >= 0; --i) {
    dynamics_->removeConstraint(dynamics_->getConstraint(i));
  }
  for (int i = dynamics_->getNumCollisionObjects() - 1; i >= 0; --i) {
    dynamics_->removeCollisionObject(dynamics_->getCollisionObjectArray()[i]);
  }
}

}  // namespace groundstar::sim::detail
