#pragma once
// Bullet's static world: the scene's collision geometry. Internal to groundstar::sim.

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

#include "groundstar/worlds/world.hpp"

namespace groundstar::sim::detail {

/// Set from SimParams (which holds the defaults).
/// A rectangle of a height field's samples, as Bullet's btHeightfieldTerrainShape reads them:
/// nx x ny heights (x fastest, no NaN), sample (0, 0) at (x0, y0), spacing dx, dy (metres).
struct FieldPatch {
  std::int32_t nx = 0, ny = 0;
  double x0_m = 0.0, y0_m = 0.0, dx_m = 1.0, dy_m = 1.0;
  std::vector<double> z_m;
  double min_z_m = 0.0, max_z_m = 0.0;
};

struct PhysicsWorldOptions {
  bool box_primitives = true;
  double friction = 1.0;
  int solver_iterations = 12;
  Vec3 gravity_m_s2 = Vec3(0, 0, -9.81);
  /// More static triangles beside the world's own (the surface of its cloud cells); may be
  /// null. Must outlive the PhysicsWorld's construction only (it is copied).
  const worlds::TriangleMesh* extra_mesh = nullptr;
  /// Height-field ground (a raster's samples along the route); may be null. Must outlive the
  /// PhysicsWorld's construction only (copied).
  const std::vector<FieldPatch>* fields = nullptr;
};

/// Owns every Bullet object of the static scene and the dynamics world the vehicle joins.
/// Creation order is fixed, which (with a fixed step) makes runs bit-for-bit repeatable.
class PhysicsWorld {
 public:
  PhysicsWorld(const worlds::World& world, const PhysicsWorldOptions& options);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  btDiscreteDynamicsWorld& dynamics() { return *dynamics_; }
  const btDiscreteDynamicsWorld& dynamics() const { return *dynamics_; }
  /// True for static bodies: only the world's (floor, boxes, mesh) are static.
  bool is_static(const btCollisionObject* o) const;

 private:
  void add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& pose,
                  bool triangle_mesh);

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics_;

  // Mesh storage Bullet reads in place.
  std::vector<btScalar> vertices_;
  std::vector<int> indices_;
  std::unique_ptr<btTriangleIndexVertexArray> mesh_interface_;
  std::unique_ptr<btTriangleInfoMap> triangle_info_;
  // Height fields Bullet reads in place, and their internal-edge maps.
  std::vector<std::vector<double>> field_heights_;
  std::vector<std::unique_ptr<btTriangleInfoMap>> field_info_;

  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
};

inline btVector3 to_bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 from_bt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace groundstar::sim::detail
