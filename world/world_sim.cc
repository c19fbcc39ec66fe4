#include "world/world_sim.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-variable"
#include <btBulletDynamicsCommon.h>
#pragma GCC diagnostic pop

#include "core/colours.h"
#include "core/util/random.h"
#include "core/util/stage_stats.h"
#include "world/camera.h"
#include "world/retrieval.h"

namespace bioforage::world {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCollisionMargin = 0.002;  // Bullet collision margin of every box, m
constexpr double kTouchDistance = 0.001;    // a manifold point this close counts as contact, m

// Distance from the centre of a box (half sizes hl, hw) to its outline along local bearing a.
double EdgeDistance(double a, double hl, double hw) {
  const double c = std::abs(std::cos(a)), s = std::abs(std::sin(a));
  double d = 1e300;
  if (c > 1e-12) d = std::min(d, hl / c);
  if (s > 1e-12) d = std::min(d, hw / s);
  return d;
}

// Closest-hit ray that ignores one body (the robot casting it).
struct ExcludingRay : btCollisionWorld::ClosestRayResultCallback {
  ExcludingRay(const btVector3& from, const btVector3& to, const btCollisionObject* self)
      : ClosestRayResultCallback(from, to), self_(self) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (proxy->m_clientObject == self_) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  const btCollisionObject* self_;
};

}  // namespace

struct WorldSim::Impl {
  struct Robot {
    std::unique_ptr<btRigidBody> body;
    WheelSpeeds command;
    WheelSpeeds wheels;
    bool enabled = true;
    bool present = true;  // in the arena (its body in the Bullet world)
    double travelled = 0.0;
    std::array<bool, 3> contact{};
    // Touching something behind (a contact beyond 135 deg of the heading) at the last substep:
    // no sensor reports it; the drive loses its reverse part (see Step).
    bool behind = false;
    // Wheel slip (robot.wheel_speed_noise): this tick's factors on the left and right wheel
    // speeds, from the robot's own stream.
    PortableRandom slip_rng;
    std::array<double, 2> slip{1.0, 1.0};
  };

  explicit Impl(const config::Experiment& cfg)
      : config(cfg),
        camera(cfg),
        retrieval(cfg.retrieval().rule(), cfg.robots()),
        dispatcher(&collision_config),
        world(&dispatcher, &broadphase, &solver, &collision_config) {
    const config::Robot& rc = config.robot();
    half_length = rc.length_m() / 2.0;
    half_width = rc.width_m() / 2.0;
    dt = config.physics().control_period_s() / config.physics().substeps();
    world.setGravity(btVector3(0, 0, -config.physics().gravity_mps2()));

    // Walls: one static box behind each inner face, its inner side on the face.
    const config::Arena& arena = config.arena();
    const double t = arena.wall_thickness_m();
    const double h = arena.wall_height_m();
    for (const WallFace& f : ArenaWallFaces(arena)) {
      const double dx = f.x1 - f.x0, dy = f.y1 - f.y0;
      const double len = std::hypot(dx, dy);
      const double ux = dx / len, uy = dy / len;
      const double nx = -uy, ny = ux;  // inward normal (faces run counter-clockwise)
      auto shape = std::make_unique<btBoxShape>(btVector3(len / 2.0 + t, t / 2.0, h / 2.0));
      shape->setMargin(kCollisionMargin);
      btTransform tr;
      tr.setIdentity();
      tr.setOrigin(btVector3((f.x0 + f.x1) / 2.0 - nx * t / 2.0, (f.y0 + f.y1) / 2.0 - ny * t / 2.0,
                             h / 2.0));
      tr.setRotation(btQuaternion(btVector3(0, 0, 1), std::atan2(uy, ux)));
      btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get());
      info.m_startWorldTransform = tr;
      info.m_friction = rc.friction();
      info.m_restitution = 0.0;
      auto body = std::make_unique<btRigidBody>(info);
      body->setUserIndex(-1);
      world.addRigidBody(body.get());
      wall_shapes.push_back(std::move(shape));
      walls.push_back(std::move(body));
    }

    // Robots.
    robot_shape =
        std::make_unique<btBoxShape>(btVector3(half_length, half_width, rc.height_m() / 2.0));
    robot_shape->setMargin(kCollisionMargin);
    btVector3 inertia(0, 0, 0);
    robot_shape->calculateLocalInertia(rc.mass_kg(), inertia);
    const std::vector<Pose2> start = StartPoses(config);
    robots.resize(start.size());
    poses.resize(start.size());
    const double narrow = std::min(rc.length_m(), rc.width_m());
    for (size_t i = 0; i < start.size(); ++i) {
      btTransform tr;
      tr.setIdentity();
      tr.setOrigin(btVector3(start[i].x, start[i].y, rc.height_m() / 2.0));
      tr.setRotation(btQuaternion(btVector3(0, 0, 1), start[i].theta));
      btRigidBody::btRigidBodyConstructionInfo info(rc.mass_kg(), nullptr, robot_shape.get(),
                                                    inertia);
      info.m_startWorldTransform = tr;
      info.m_friction = rc.friction();
      info.m_restitution = 0.0;
      info.m_linearDamping = 0.0;
      info.m_angularDamping = 0.0;
      auto body = std::make_unique<btRigidBody>(info);
      body->setLinearFactor(btVector3(1, 1, 0));
      body->setAngularFactor(btVector3(0, 0, 1));
      body->setActivationState(DISABLE_DEACTIVATION);
      body->setUserIndex(static_cast<int>(i));
      // Continuous collision detection only engages for a motion of more than a quarter of the
      // robot's width in one substep (5 cm; 0.4 m/s covers 5 mm per default substep).
      body->setCcdMotionThreshold(narrow / 4.0);
      body->setCcdSweptSphereRadius(narrow / 2.5);
      world.addRigidBody(body.get());
      poses[i] = BodyPose(*body);  // as Bullet stores it (btScalar may be float)
      robots[i].body = std::move(body);
      robots[i].slip_rng.Seed(StreamSeed(config.seed(), RandomStream::kWheelSpeed, i));
    }
  }

  ~Impl() {
    for (auto it = robots.rbegin(); it != robots.rend(); ++it) {
      if (it->present) world.removeRigidBody(it->body.get());
    }
    for (auto it = walls.rbegin(); it != walls.rend(); ++it) world.removeRigidBody(it->get());
  }

  Pose2 BodyPose(const btRigidBody& body) const {
    const btTransform& tr = body.getWorldTransform();
    const btMatrix3x3& b = tr.getBasis();
    return {tr.getOrigin().x(), tr.getOrigin().y(), std::atan2(b[1][0], b[0][0])};
  }

  void Step() {
    // The robot that retrieved the target at the last tick (if it is still active: a sequence
    // may activate the same target again) must leave it before it retrieves it again.
    if (const int r = FirstRetriever(); r >= 0) retrieval.Retrieved(r);
    const config::Robot& rc = config.robot();
    const double max_dv = rc.max_wheel_accel_mps2() * dt;
    for (Robot& r : robots) r.contact = {false, false, false};
    DrawSlip();
    for (int sub = 0; sub < config.physics().substeps(); ++sub) {
      for (size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        const WheelSpeeds want = r.enabled ? r.command : WheelSpeeds{};
        r.wheels.left += std::clamp(want.left - r.wheels.left, -max_dv, max_dv);
        r.wheels.right += std::clamp(want.right - r.wheels.right, -max_dv, max_dv);
        // A body cannot be driven backward through what touches its rear: the wheels skid and
        // only the turn is left (without this a robot backed flush against a wall stays pinned
        // there, unable to turn about its centre; docs/world.md, "Robots").
        const double left = r.wheels.left * r.slip[0], right = r.wheels.right * r.slip[1];
        double v = 0.5 * (left + right);
        if (r.behind && v < 0) v = 0;
        const double w = (right - left) / rc.wheel_base_m();
        const double theta = poses[i].theta;
        r.body->setLinearVelocity(btVector3(v * std::cos(theta), v * std::sin(theta), 0));
        r.body->setAngularVelocity(btVector3(0, 0, w));
      }
      world.stepSimulation(dt, 0, dt);
      for (size_t i = 0; i < robots.size(); ++i) {
        const Pose2 p = BodyPose(*robots[i].body);
        robots[i].travelled += std::hypot(p.x - poses[i].x, p.y - poses[i].y);
        poses[i] = p;
        robots[i].behind = false;
      }
      CollectContacts();
    }
    ++tick;
    retrieval.Update(OnDisc());
  }

  // Each wheel of each robot (present or not, so that a robot's draws depend on the tick
  // alone) drives at max(0, 1 + e) times its speed this tick, e ~ N(0, wheel_speed_noise^2).
  void DrawSlip() {
    const double sd = config.robot().wheel_speed_noise();
    if (!(sd > 0)) return;
    for (Robot& r : robots) {
      for (double& f : r.slip) f = std::max(0.0, 1.0 + sd * r.slip_rng.Gaussian());
    }
  }

  // A new active target: the retrieval rule learns who is on its disc now.
  void Activate(int target) {
    if (target == active_target) return;
    active_target = target;
    retrieval.Activate(OnDisc());
  }

  // Whether each robot's centre is on the active disc now (into a kept vector: no allocation
  // per tick).
  const std::vector<bool>& OnDisc() {
    on_disc.resize(robots.size());
    double d = 0;
    for (size_t i = 0; i < robots.size(); ++i) on_disc[i] = Inside(static_cast<int>(i), &d);
    return on_disc;
  }

  // ORs into each robot's contact flags the manifold points touching it, classified by the
  // bearing, in the robot's frame, of the contact normal pointing from the robot toward what it
  // touches: within 45 deg of the heading -> C_C, 45 to 135 deg to the left -> C_L, to the right
  // -> C_R, behind (beyond 135 deg) -> no sensor (Robot::behind, for the drive). The normal,
  // unlike the point, is unambiguous at the body's corners, where face-to-face contacts put
  // their points.
  void CollectContacts() {
    btDispatcher* d = world.getDispatcher();
    const int count = d->getNumManifolds();
    for (int m = 0; m < count; ++m) {
      const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
      const int ia = man->getBody0()->getUserIndex();
      const int ib = man->getBody1()->getUserIndex();
      if (ia < 0 && ib < 0) continue;
      for (int p = 0; p < man->getNumContacts(); ++p) {
        const btManifoldPoint& pt = man->getContactPoint(p);
        if (pt.getDistance() > kTouchDistance) continue;
        // m_normalWorldOnB points from B toward A.
        const btVector3& n = pt.m_normalWorldOnB;
        if (ia >= 0) Classify(ia, -n.x(), -n.y());
        if (ib >= 0) Classify(ib, n.x(), n.y());
      }
    }
  }

  void Classify(int robot, double nx, double ny) {
    const Pose2& p = poses[robot];
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    const double bearing = std::atan2(-s * nx + c * ny, c * nx + s * ny);
    std::array<bool, 3>& flags = robots[robot].contact;
    constexpr double kFront = kPi / 4, kSide = 3 * kPi / 4;
    if (std::abs(bearing) <= kFront) {
      flags[kCentre] = true;
    } else if (bearing > 0 && bearing <= kSide) {
      flags[kLeft] = true;
    } else if (bearing < 0 && bearing >= -kSide) {
      flags[kRight] = true;
    } else {
      robots[robot].behind = true;
    }
  }

  // Distance from the body's outline to the nearest hit along local bearing a; range_max if
  // nothing within range_max.
  double Ray(int robot, double a) const {
    const double range = config.sensors().range_max_m();
    const Pose2& p = poses[robot];
    const double edge = EdgeDistance(a, half_length, half_width);
    const double z = config.robot().height_m() / 2.0;
    const double dir = p.theta + a;
    const btVector3 from(p.x, p.y, z);
    const btVector3 to(p.x + (edge + range) * std::cos(dir), p.y + (edge + range) * std::sin(dir),
                       z);
    ExcludingRay cb(from, to, robots[robot].body.get());
    world.rayTest(from, to, cb);
    if (!cb.hasHit()) return range;
    return std::clamp(cb.m_closestHitFraction * (edge + range) - edge, 0.0, range);
  }

  void Ranges(int robot, SensorData* out) const {
    const config::Sensors& s = config.sensors();
    const double side = s.range_side_angle_deg() * kPi / 180.0;
    const double spread = s.range_side_spread_deg() * kPi / 180.0;
    const int n = s.rays_per_side();
    double left = s.range_max_m(), right = s.range_max_m();
    for (int k = 0; k < n; ++k) {
      const double off = n > 1 ? spread * (static_cast<double>(k) / (n - 1) - 0.5) : 0.0;
      left = std::min(left, Ray(robot, side + off));
      right = std::min(right, Ray(robot, -side - off));
    }
    out->range_m[kLeft] = static_cast<float>(left);
    out->range_m[kCentre] = static_cast<float>(Ray(robot, 0.0));
    out->range_m[kRight] = static_cast<float>(right);
  }

  void RenderInto(int robot, SensorData* out) const {
    out->width = camera.width();
    out->height = camera.height();
    out->rgb.resize(static_cast<size_t>(out->width) * out->height * 3);
    bool all_present = true;
    for (const Robot& r : robots) all_present = all_present && r.present;
    if (all_present) {
      camera.Render(poses, robot, active_target, out->rgb.data());
      return;
    }
    // Robots taken out of the arena are not drawn.
    std::vector<Pose2> seen;
    int self = -1;
    for (size_t i = 0; i < robots.size(); ++i) {
      if (!robots[i].present && static_cast<int>(i) != robot) continue;
      if (static_cast<int>(i) == robot) self = static_cast<int>(seen.size());
      seen.push_back(poses[i]);
    }
    camera.Render(seen, self, active_target, out->rgb.data());
  }

  // The robot's centre is on the active disc (dist: from its centre).
  bool Inside(int robot, double* dist) const {
    if (active_target < 0 || !robots[robot].present) return false;
    const config::Target& t = config.target(active_target);
    *dist = std::hypot(poses[robot].x - t.position().x(), poses[robot].y - t.position().y());
    return *dist < t.radius_m();
  }

  // Calls f(OnDisc) for each robot whose centre is on the active disc, in id order.
  template <typename F>
  void ForEachOnDisc(F&& f) const {
    double d = 0;
    for (size_t i = 0; i < robots.size(); ++i) {
      const int r = static_cast<int>(i);
      if (Inside(r, &d)) f(RetrievalRule::OnDisc{r, d, robots[i].enabled});
    }
  }

  // The robots the retrieval rule lets retrieve the active target now, nearest first; a
  // disabled robot (its agent gone) retrieves nothing.
  std::vector<int> Retrievers() const {
    std::vector<RetrievalRule::OnDisc> on;
    ForEachOnDisc([&on](const RetrievalRule::OnDisc& o) { on.push_back(o); });
    return retrieval.Retrievers(std::move(on));
  }

  // The first of Retrievers(), -1 if none: the robot that retrieves the active target now,
  // found without listing the others (no allocation per tick).
  int FirstRetriever() const {
    RetrievalRule::OnDisc best{-1, 0, false};
    ForEachOnDisc([&](const RetrievalRule::OnDisc& on) {
      if (retrieval.Allows(on) && (best.robot < 0 || RetrievalRule::Precedes(on, best))) best = on;
    });
    return best.robot;
  }

  bool Valid(int robot) const { return robot >= 0 && robot < static_cast<int>(robots.size()); }

  config::Experiment config;
  world::Camera camera;
  RetrievalRule retrieval;
  std::vector<bool> on_disc;  // OnDisc()'s
  double half_length = 0, half_width = 0, dt = 0;
  int64_t tick = 0;
  int active_target = -1;

  // Bullet, constructed in this order and destroyed in reverse.
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher;
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  mutable btDiscreteDynamicsWorld world;  // rayTest is not const in Bullet
  std::vector<std::unique_ptr<btBoxShape>> wall_shapes;
  std::vector<std::unique_ptr<btRigidBody>> walls;
  std::unique_ptr<btBoxShape> robot_shape;
  std::vector<Robot> robots;
  std::vector<Pose2> poses;
};

WorldSim::WorldSim(const config::Experiment& config) : impl_(std::make_unique<Impl>(config)) {}
WorldSim::~WorldSim() = default;

const config::Experiment& WorldSim::config() const { return impl_->config; }
int WorldSim::num_robots() const { return static_cast<int>(impl_->robots.size()); }
int64_t WorldSim::tick() const { return impl_->tick; }
double WorldSim::sim_time() const {
  return static_cast<double>(impl_->tick) * impl_->config.physics().control_period_s();
}

void WorldSim::SetActiveTarget(int target_index) {
  impl_->Activate((target_index >= 0 && target_index < impl_->config.target_size()) ? target_index
                                                                                    : -1);
}
int WorldSim::active_target() const { return impl_->active_target; }

bool WorldSim::SetCommand(int robot, WheelSpeeds command) {
  if (!impl_->Valid(robot)) return false;
  const double top = impl_->config.robot().max_wheel_speed_mps();
  bool unchanged = true;
  auto fix = [&](double v) {
    if (!std::isfinite(v)) {
      unchanged = false;
      return 0.0;
    }
    if (v > top || v < -top) unchanged = false;
    return std::clamp(v, -top, top);
  };
  command.left = fix(command.left);
  command.right = fix(command.right);
  Impl::Robot& r = impl_->robots[robot];
  if (r.enabled) r.command = command;
  return unchanged;
}

void WorldSim::SetEnabled(int robot, bool enabled) {
  if (!impl_->Valid(robot)) return;
  Impl::Robot& r = impl_->robots[robot];
  if (r.enabled != enabled) r.command = WheelSpeeds{};
  r.enabled = enabled;
}

void WorldSim::SetPresent(int robot, bool present) {
  if (!impl_->Valid(robot)) return;
  Impl::Robot& r = impl_->robots[robot];
  if (r.present == present) return;
  r.present = present;
  r.command = WheelSpeeds{};
  r.wheels = WheelSpeeds{};
  r.contact = {false, false, false};
  r.behind = false;
  r.body->setLinearVelocity(btVector3(0, 0, 0));
  r.body->setAngularVelocity(btVector3(0, 0, 0));
  if (present) {
    // Back where it was taken out; Bullet separates it from anything that moved there.
    impl_->world.addRigidBody(r.body.get());
  } else {
    impl_->world.removeRigidBody(r.body.get());
  }
}

bool WorldSim::present(int robot) const {
  return impl_->Valid(robot) && impl_->robots[robot].present;
}

bool WorldSim::enabled(int robot) const {
  return impl_->Valid(robot) && impl_->robots[robot].enabled;
}

WheelSpeeds WorldSim::wheel_speeds(int robot) const {
  return impl_->Valid(robot) ? impl_->robots[robot].wheels : WheelSpeeds{};
}

std::array<double, 2> WorldSim::wheel_slip(int robot) const {
  return impl_->Valid(robot) ? impl_->robots[robot].slip : std::array<double, 2>{1.0, 1.0};
}

void WorldSim::Place(int robot, Pose2 pose, WheelSpeeds wheels, double travelled_m) {
  if (!impl_->Valid(robot)) return;
  Impl::Robot& r = impl_->robots[robot];
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btVector3(pose.x, pose.y, impl_->config.robot().height_m() / 2.0));
  tr.setRotation(btQuaternion(btVector3(0, 0, 1), pose.theta));
  r.body->setWorldTransform(tr);
  r.wheels = wheels;
  r.command = WheelSpeeds{};
  r.travelled = travelled_m;
  impl_->poses[robot] = impl_->BodyPose(*r.body);
}

void WorldSim::SetTick(int64_t tick) { impl_->tick = std::max<int64_t>(0, tick); }

void WorldSim::Step() {
  const stats::ScopedStage timed(stats::Stage::kPhysics);
  impl_->Step();
}

Pose2 WorldSim::pose(int robot) const {
  return impl_->Valid(robot) ? impl_->poses[robot] : Pose2{};
}
const std::vector<Pose2>& WorldSim::poses() const { return impl_->poses; }

double WorldSim::travelled(int robot) const {
  return impl_->Valid(robot) ? impl_->robots[robot].travelled : 0.0;
}

std::vector<int> WorldSim::RobotsOnActiveTarget() const { return impl_->Retrievers(); }

SensorData WorldSim::Sense(int robot) const {
  SensorData out;
  Sense(robot, &out);
  return out;
}

void WorldSim::Sense(int robot, SensorData* out) const {
  out->tick = impl_->tick;
  out->sim_time = sim_time();
  if (!impl_->Valid(robot)) {
    out->width = out->height = 0;
    out->rgb.clear();
    out->range_m = {};
    out->contact = {};
    out->ground_colour = 0;
    return;
  }
  {
    const stats::ScopedStage timed(stats::Stage::kCamera);
    impl_->RenderInto(robot, out);
  }
  {
    const stats::ScopedStage timed(stats::Stage::kRays);
    impl_->Ranges(robot, out);
  }
  out->contact = impl_->robots[robot].contact;
  // Only the robot that retrieves the target has it under its target sensor.
  double dist = 0;
  const bool retrieves = impl_->Inside(robot, &dist) && impl_->FirstRetriever() == robot;
  out->ground_colour =
      retrieves ? static_cast<int>(impl_->config.target(impl_->active_target).colour()) : 0;
}

std::array<bool, 3> WorldSim::contacts(int robot) const {
  return impl_->Valid(robot) ? impl_->robots[robot].contact : std::array<bool, 3>{};
}

void WorldSim::RenderCamera(int robot, SensorData* out) const {
  if (impl_->Valid(robot)) impl_->RenderInto(robot, out);
}

void WorldSim::MeasureRanges(int robot, SensorData* out) const {
  if (impl_->Valid(robot)) impl_->Ranges(robot, out);
}

record::RecordEntry PosesEntry(const WorldSim& sim, int cycle) {
  record::RecordEntry entry;
  record::Poses* p = entry.mutable_poses();
  p->set_tick(sim.tick());
  p->set_sim_time(sim.sim_time());
  p->set_active_target(sim.active_target());
  p->set_cycle(cycle);
  for (int r = 0; r < sim.num_robots(); ++r) {
    record::RobotPose* rp = p->add_robot();
    rp->set_robot_id(r);
    rp->set_x(sim.pose(r).x);
    rp->set_y(sim.pose(r).y);
    rp->set_theta(sim.pose(r).theta);
    rp->set_travelled_m(sim.travelled(r));
    rp->set_alive(true);
  }
  return entry;
}

}  // namespace bioforage::world
