// A skid-steer vehicle of real bodies: the chassis box and one cylinder per wheel, each
// wheel on a btGeneric6DofSpring2Constraint whose linear z is the suspension (spring and
// damper within +-travel) and whose angular x (the axle) is a velocity motor with a torque
// cap. Not btRaycastVehicle: its rays cannot meet a step's vertical face.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "vehicle_model.hpp"

namespace groundstar::sim::detail {
namespace {

constexpr double kShapeMargin = 0.005;

class SkidSteer final : public VehicleModel {
 public:
  SkidSteer(PhysicsWorld& world, const vehicles::VehicleSpec& spec, const Vec3& start, double yaw)
      : world_(world), spec_(spec) {
    const auto& b = spec.body;
    const auto& w = spec.wheels;
    const double chassis_z = b.ground_clearance_m + b.height_m / 2;
    // Wheels are dropped from a little above the ground and settle onto their springs.
    constexpr double kDrop = 0.01;
    btTransform base;
    base.setIdentity();
    base.setRotation(btQuaternion(btVector3(0, 0, 1), yaw));
    base.setOrigin(to_bt(start) + btVector3(0, 0, chassis_z + kDrop));

    chassis_shape_ =
        std::make_unique<btBoxShape>(btVector3(b.length_m / 2, b.width_m / 2, b.height_m / 2));
    chassis_shape_->setMargin(kShapeMargin);
    chassis_ = make_body(*chassis_shape_, b.mass_kg, base);
    chassis_->setFriction(0.5);

    const int per_side = w.count / 2;
    const double wheelbase = spec.wheelbase_m(), track = spec.track_m();
    const double hub_z = w.radius_m - chassis_z;
    wheel_shape_ =
        std::make_unique<btCylinderShape>(btVector3(w.radius_m, w.width_m / 2, w.radius_m));
    wheel_shape_->setMargin(kShapeMargin);
    // Constraint frames turned 90 degrees about z: their x is the axle (the chassis' y),
    // so the free, motorised axis is the first Euler axis and never meets gimbal lock.
    btMatrix3x3 axle_frame;
    axle_frame.setEulerZYX(0, 0, std::numbers::pi / 2);  // (x, y, z) angles
    const double k = spec.suspension_stiffness_n_m();
    const double c = spec.suspension_damping_n_s_m();
    const double travel = spec.suspension.travel_m;
    wheels_.reserve(std::size_t(w.count));  // joints keep pointers to their feedback slots
    for (int side = 0; side < 2; ++side) {  // left (+y) first, then right
      for (int i = 0; i < per_side; ++i) {
        const double x = per_side == 1 ? 0.0 : wheelbase / 2 - i * wheelbase / (per_side - 1);
        const btVector3 hub(x, side == 0 ? track / 2 : -track / 2, hub_z);
        btTransform local;
        local.setIdentity();
        local.setOrigin(hub);
        Wheel& wheel = wheels_.emplace_back();
        wheel.left = side == 0;
        wheel.hub = hub;
        // Bullet writes the feedback from the first step on; until then it reads as none.
        wheel.feedback.m_appliedForceBodyA.setZero();
        wheel.feedback.m_appliedForceBodyB.setZero();
        wheel.feedback.m_appliedTorqueBodyA.setZero();
        wheel.feedback.m_appliedTorqueBodyB.setZero();
        wheel.body = make_body(*wheel_shape_, w.mass_kg, base * local);
        wheel.body->setFriction(w.friction);
        wheel.body->setRollingFriction(w.rolling_friction);
        btTransform frame_a(axle_frame, hub), frame_b(axle_frame, btVector3(0, 0, 0));
        wheel.joint = std::make_unique<btGeneric6DofSpring2Constraint>(*chassis_, *wheel.body,
                                                                       frame_a, frame_b, RO_XYZ);
        btGeneric6DofSpring2Constraint& j = *wheel.joint;
        j.setLinearLowerLimit(btVector3(0, 0, -travel));
        j.setLinearUpperLimit(btVector3(0, 0, travel));
        j.setAngularLowerLimit(btVector3(1, 0, 0));  // lower > upper: free
        j.setAngularUpperLimit(btVector3(-1, 0, 0));
        j.enableSpring(2, true);
        // Bullet softens a spring it would sample faster than a quarter of its frequency
        // (sqrt(k / m) dt > 0.25, m the reduced mass); the shipped vehicles stay below it
        // (the physics test checks their sag).
        j.setStiffness(2, k);
        j.setDamping(2, c);
        j.setEquilibriumPoint(2, 0.0);
        j.enableMotor(3, true);
        j.setMaxMotorForce(3, spec.motors.max_torque_nm);
        j.setTargetVelocity(3, 0.0);
        j.setJointFeedback(&wheel.feedback);
        j.enableFeedback(true);
      }
    }
    // Creation order fixes solver order: chassis, then wheels, then joints.
    world_.dynamics().addRigidBody(chassis_.get());
    for (Wheel& wh : wheels_) world_.dynamics().addRigidBody(wh.body.get());
    for (Wheel& wh : wheels_) world_.dynamics().addConstraint(wh.joint.get(), true);
  }

  ~SkidSteer() override {
    for (Wheel& wh : wheels_) world_.dynamics().removeConstraint(wh.joint.get());
    for (Wheel& wh : wheels_) world_.dynamics().removeRigidBody(wh.body.get());
    world_.dynamics().removeRigidBody(chassis_.get());
  }

  void command(const DriveCommand& cmd) override {
    const WheelSpeeds ws = skid_steer_wheel_speeds(
        cmd, spec_.steering_track_m(), spec_.wheels.radius_m, spec_.motors.max_speed_rad_s);
    for (Wheel& wh : wheels_) {
      wh.joint->setTargetVelocity(3, kMotorSign * (wh.left ? ws.left_rad_s : ws.right_rad_s));
    }
  }

  void brake() override {
    for (Wheel& wh : wheels_) wh.joint->setTargetVelocity(3, 0.0);
  }

  void after_step() override {
    const btTransform& ct = chassis_->getWorldTransform();
    const btVector3 forward = ct.getBasis().getColumn(0);
    const btVector3 axle = ct.getBasis().getColumn(1);
    const double cap = spec_.motors.max_torque_nm;
    for (Wheel& wh : wheels_) {
      const double torque = std::abs(wh.feedback.m_appliedTorqueBodyB.dot(axle));
      sample_.max_torque_nm = std::max(sample_.max_torque_nm, torque);
      if (torque >= 0.98 * cap) sample_.at_torque_cap = true;
      const double spin =
          (wh.body->getAngularVelocity() - chassis_->getAngularVelocity()).dot(axle);
      const double rim = spin * spec_.wheels.radius_m;
      const double hub = wh.body->getLinearVelocity().dot(forward);
      const double slip = std::abs(rim - hub) / std::max({std::abs(rim), std::abs(hub), 0.05});
      sample_.max_slip = std::max(sample_.max_slip, slip);
    }
  }

  ActuatorSample take_sample() override { return std::exchange(sample_, ActuatorSample{}); }

  const btRigidBody& chassis() const override { return *chassis_; }

  std::vector<ReplayBody> describe_bodies() const override {
    std::vector<ReplayBody> out;
    ReplayBody c;
    c.name = "chassis";
    c.shape = ReplayBody::Shape::kBox;
    c.half_extents_m = Vec3(spec_.body.length_m, spec_.body.width_m, spec_.body.height_m) / 2;
    out.push_back(c);
    for (std::size_t i = 0; i < wheels_.size(); ++i) {
      ReplayBody w;
      w.name = "wheel_" + std::to_string(i);
      w.shape = ReplayBody::Shape::kCylinder;
      w.radius_m = spec_.wheels.radius_m;
      w.width_m = spec_.wheels.width_m;
      out.push_back(w);
    }
    return out;
  }

  std::vector<Pose> body_poses() const override {
    std::vector<Pose> out;
    out.reserve(wheels_.size() + 1);
    out.push_back(pose_of(*chassis_));
    for (const Wheel& wh : wheels_) out.push_back(pose_of(*wh.body));
    return out;
  }

  std::vector<WheelState> wheel_states() const override {
    const btTransform& ct = chassis_->getWorldTransform();
    const btVector3 up = ct.getBasis().getColumn(2);
    const btVector3 axle = ct.getBasis().getColumn(1);
    std::vector<WheelState> out(wheels_.size());
    for (std::size_t i = 0; i < wheels_.size(); ++i) {
      const Wheel& wh = wheels_[i];
      WheelState& s = out[i];
      // The hub's place in the chassis frame: the joint's frames meet at `hub` unloaded.
      s.compression_m = (ct.invXform(wh.body->getWorldTransform().getOrigin()) - wh.hub).z();
      s.suspension_force_n = -wh.feedback.m_appliedForceBodyB.dot(up);
      s.spin_rad_s = (wh.body->getAngularVelocity() - chassis_->getAngularVelocity()).dot(axle);
    }
    // Contact impulses of the last step (split impulse keeps penetration recovery out of
    // them), as forces.
    const btDiscreteDynamicsWorld& dw = world_.dynamics();
    const double dt = dw.getSolverInfo().m_timeStep;
    const auto& d = *static_cast<const btCollisionDispatcher*>(dw.getDispatcher());
    for (int m = 0; m < d.getNumManifolds(); ++m) {
      const btPersistentManifold* pm = d.getManifoldByIndexInternal(m);
      const btCollisionObject* a = pm->getBody0();
      const btCollisionObject* b = pm->getBody1();
      for (std::size_t i = 0; i < wheels_.size(); ++i) {
        const btCollisionObject* w = wheels_[i].body.get();
        if ((a != w && b != w) || !world_.is_static(a == w ? b : a)) continue;
        for (int k = 0; k < pm->getNumContacts(); ++k) {
          out[i].ground_force_n += pm->getContactPoint(k).getAppliedImpulse() / dt;
        }
      }
    }
    return out;
  }

  bool unstable(double max_speed_m_s) const override {
    auto bad = [&](const btRigidBody& b) {
      const btVector3& p = b.getWorldTransform().getOrigin();
      const btVector3& v = b.getLinearVelocity();
      const btVector3& w = b.getAngularVelocity();
      for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return true;
      }
      return v.length() > max_speed_m_s;
    };
    if (bad(*chassis_)) return true;
    return std::any_of(wheels_.begin(), wheels_.end(),
                       [&](const Wheel& wh) { return bad(*wh.body); });
  }

 private:
  // A wheel rolls forward (+x) spinning positively about the chassis' +y (the frames' x);
  // Spring2's motor target has the opposite sign (checked by the flat-drive test).
  static constexpr double kMotorSign = -1.0;

  struct Wheel {
    bool left = true;
    btVector3 hub;  // unloaded, in the chassis frame
    std::unique_ptr<btRigidBody> body;
    std::unique_ptr<btGeneric6DofSpring2Constraint> joint;
    btJointFeedback feedback;
  };

  static Pose pose_of(const btRigidBody& b) {
    const btTransform& t = b.getWorldTransform();
    const btQuaternion q = t.getRotation();
    Pose p;
    p.position_m = from_bt(t.getOrigin());
    p.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
    return p;
  }

  static std::unique_ptr<btRigidBody> make_body(btCollisionShape& shape, double mass,
                                                const btTransform& pose) {
    btVector3 inertia(0, 0, 0);
    shape.calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, &shape, inertia);
    ci.m_startWorldTransform = pose;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);  // a parked vehicle must not freeze
    return body;
  }

  PhysicsWorld& world_;
  vehicles::VehicleSpec spec_;
  std::unique_ptr<btBoxShape> chassis_shape_;
  std::unique_ptr<btCylinderShape> wheel_shape_;
  std::unique_ptr<btRigidBody> chassis_;
  std::vector<Wheel> wheels_;
  ActuatorSample sample_;
};

}  // namespace

std::unique_ptr<VehicleModel> make_skid_steer(PhysicsWorld& world,
                                              const vehicles::VehicleSpec& spec,
                                              const Vec3& start_on_surface_m, double yaw_rad) {
  return std::make_unique<SkidSteer>(world, spec, start_on_surface_m, yaw_rad);
}

}  // namespace groundstar::sim::detail
