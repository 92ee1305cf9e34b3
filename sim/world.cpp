#include "sim/world.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <tuple>

#include "sim/ode_support.h"

namespace formica::sim {

namespace {

// Box-box can give eight points; four carry the same support and halve the solver rows.
constexpr int kMaxContacts = 4;

// Accumulates wall time into one profile field when profiling is on; no clock otherwise.
class PhaseTimer {
 public:
  PhaseTimer(bool on, double* sink) : sink_(on ? sink : nullptr) {
    if (sink_) start_ = std::chrono::steady_clock::now();
  }
  ~PhaseTimer() {
    if (sink_) {
      *sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
  }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double* sink_;
  std::chrono::steady_clock::time_point start_;
};

class Fnv1a {
 public:
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  void add_reals(const dReal* v, int n) { add(v, sizeof(dReal) * n); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::string validate(const WorldDef& def) {
  if (!(def.step > 0) || !std::isfinite(def.step) || from_seconds(def.step) <= 0) {
    return "world step must be a positive number of seconds";
  }
  if (!std::isfinite(def.gravity.x) || !std::isfinite(def.gravity.y) ||
      !std::isfinite(def.gravity.z)) {
    return "gravity must be finite";
  }
  if (!(def.ground_friction >= 0)) return "ground friction must be >= 0";
  if (!(def.erp >= 0 && def.erp <= 1) || !(def.contact_erp >= 0 && def.contact_erp <= 1)) {
    return "ERP must lie in [0, 1]";
  }
  if (!(def.cfm >= 0) || !(def.contact_cfm >= 0)) return "CFM must be >= 0";
  if (def.contact_gap_steps < 1) return "contact_gap_steps must be >= 1";
  if (!(def.grid_cell > 0) || !std::isfinite(def.grid_cell)) return "grid cell must be positive";
  return {};
}

World::World(const WorldDef& def)
    : def_(def), step_(from_seconds(def.step)), episodes_(def.contact_gap_steps) {
  if (const std::string e = validate(def); !e.empty()) throw std::invalid_argument(e);
  ode::ensure_initialized();
  context_.seed = def.seed;
  world_ = dWorldCreate();
  dWorldSetGravity(world_, def.gravity.x, def.gravity.y, def.gravity.z);
  dWorldSetERP(world_, def.erp);
  dWorldSetCFM(world_, def.cfm);
  // Our own single-threaded implementation: without one, every ODE world shares a
  // process-wide default, which two threads must not use at once.
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                       threading_);
  dWorldSetStepIslandsProcessingMaxThreadCount(world_, 1);

  // Sweep and prune along X, then Z: the world is flat, so X-Z is where bodies spread.
  // With a thousand robots it beat the hash space by a quarter of collision time, and its
  // radix sort orders pairs by position alone, which keeps runs repeatable.
  space_ = dSweepAndPruneSpaceCreate(nullptr, dSAP_AXES_XZY);
  ground_ = dCreatePlane(space_, 0, 1, 0, 0);
  dGeomSetData(ground_, ode::encode({ode::Part::Ground, 0}));
  dGeomSetCategoryBits(ground_, ode::kGround);
  dGeomSetCollideBits(ground_, ode::kGroundCollides);
  contact_group_ = dJointGroupCreate(0);
}

World::~World() {
  // Obstacles and robots hold geoms and bodies of this world; release the obstacles'
  // explicitly, then let the top space (cleanup mode on) and the world take the rest.
  obstacles_.clear();
  robots_.clear();
  dJointGroupDestroy(contact_group_);
  dSpaceDestroy(space_);
  dWorldDestroy(world_);
  dThreadingFreeImplementation(threading_);
}

int World::add_robot(const RobotDef& def) {
  if (const std::string e = validate(def); !e.empty()) throw std::invalid_argument(e);
  const int index = robot_count();
  robots_.push_back(std::make_unique<Robot>(def, index, &context_, world_, space_));
  grid_dirty_ = true;
  return index;
}

ObstacleId World::add_obstacle(const ObstacleDef& def) {
  if (const std::string e = validate(def); !e.empty()) throw std::invalid_argument(e);
  uint32_t slot;
  if (!free_slots_.empty()) {
    // Lowest free slot first, so the slot sequence depends only on the edit sequence.
    const auto it = std::min_element(free_slots_.begin(), free_slots_.end());
    slot = *it;
    free_slots_.erase(it);
  } else {
    slot = static_cast<uint32_t>(obstacles_.size());
    obstacles_.emplace_back();
    generations_.push_back(0);
  }
  obstacles_[slot] = std::make_unique<Obstacle>(def, slot, generations_[slot], world_, space_);
  grid_dirty_ = true;
  return obstacles_[slot]->id();
}

const Obstacle* World::obstacle(ObstacleId id) const {
  if (id.index >= obstacles_.size() || generations_[id.index] != id.generation) return nullptr;
  return obstacles_[id.index].get();
}

std::vector<ObstacleId> World::obstacles() const {
  std::vector<ObstacleId> ids;
  for (const auto& o : obstacles_) {
    if (o) ids.push_back(o->id());
  }
  return ids;
}

bool World::remove_obstacle(ObstacleId id) {
  if (!obstacle(id)) return false;
  obstacles_[id.index].reset();
  ++generations_[id.index];
  free_slots_.push_back(id.index);
  grid_dirty_ = true;
  return true;
}

void World::no_robot(int index, const char* fn) const {
  throw std::out_of_range(std::string(fn) + ": no robot " + std::to_string(index) +
                          " (the world has " + std::to_string(robot_count()) + ")");
}

bool World::move_obstacle(ObstacleId id, Pose pose) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.z) || !std::isfinite(pose.heading)) {
    throw std::invalid_argument("World::move_obstacle: obstacle " + std::to_string(id.index) +
                                " to a pose that is not finite");
  }
  if (!obstacle(id)) return false;
  obstacles_[id.index]->move_to(pose);
  grid_dirty_ = true;
  return true;
}

void World::kill_robot(int index) {
  Robot& r = *robots_[checked(index, "World::kill_robot")];
  if (r.killed()) return;
  r.kill();
  const Pose p = r.pose();
  WorldEvent e{.t = context_.now, .kind = WorldEventKind::RobotKilled, .robot = index};
  e.position = {p.x, p.z};
  context_.events.push_back(e);
}

void World::step() {
  ode::ensure_initialized();
  start();
  const double dt = to_seconds(step_);
  const bool prof = def_.profile;
  {
    PhaseTimer t(prof, &profile_.drive);
    for (auto& r : robots_) r->apply_drive(dt);
  }
  {
    PhaseTimer t(prof, &profile_.collide);
    chassis_contacts_.clear();
    dSpaceCollide(space_, this, &World::near_callback);
    // Robots meet the flat ground outside the spaces (Robot::touch_ground), so the spaces
    // never pair a thousand robots with the plane only to find their wheels on it.
    dSurfaceParameters ground{};
    ground.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    ground.soft_erp = def_.contact_erp;
    ground.soft_cfm = def_.contact_cfm;
    for (auto& r : robots_)
      r->touch_ground(world_, contact_group_, ground_, ground, def_.ground_friction);
  }
  {
    PhaseTimer t(prof, &profile_.physics);
    dWorldStep(world_, dt);
    dJointGroupEmpty(contact_group_);
  }
  context_.now += step_;
  ++steps_;
  ++profile_.steps;
  {
    PhaseTimer t(prof, &profile_.contacts);
    episodes_.update(chassis_contacts_, steps_, &context_);
    profile_.touches += static_cast<int64_t>(chassis_contacts_.size());
  }
  update_robots(true);
}

void World::start() {
  if (started_) return;
  started_ = true;
  update_robots(false);
}

void World::update_robots(bool stepped) {
  const size_t first_update = context_.updates.size();
  const bool prof = def_.profile;
  {
    // One pass per robot for everything that reads its state, while it is in cache.
    PhaseTimer t(prof, &profile_.sensors);
    for (auto& r : robots_) {
      if (stepped) {
        r->bumpers().update();
        r->after_step();
      }
      r->sample_sensors();
    }
  }
  {
    PhaseTimer t(prof, &profile_.laser);
    for (auto& r : robots_) {
      Laser& laser = r->laser();
      if (!r->def().laser.fitted || !laser.due()) continue;
      ensure_grid();
      laser.sample(r->pose(), grid_, footprints_);
      ++profile_.scans;
    }
  }
  // Lasers are sampled after the other sensors of every robot; restore (robot, sensor).
  std::stable_sort(context_.updates.begin() + first_update, context_.updates.end(),
                   [](const SensorUpdate& a, const SensorUpdate& b) {
                     return std::tie(a.t, a.robot, a.sensor) < std::tie(b.t, b.robot, b.sensor);
                   });
}

int64_t World::step_until(Time t) {
  int64_t n = 0;
  while (context_.now < t) {
    step();
    ++n;
  }
  return n;
}

void World::near_callback(void* data, dxGeom* a, dxGeom* b) {
  if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
    // A robot's sub-space against something else: test its geoms, never each other.
    dSpaceCollide2(a, b, data, &World::near_callback);
    return;
  }
  static_cast<World*>(data)->collide_pair(a, b);
}

double World::friction_of(dxGeom* g) const {
  const ode::GeomTag tag = ode::decode(g);
  switch (tag.part) {
    case ode::Part::Ground:
      return def_.ground_friction;
    case ode::Part::Chassis:
      return robots_[tag.index]->def().chassis.friction;
    case ode::Part::Obstacle:
      return obstacles_[tag.index]->def().friction;
  }
  return 0;
}

void World::collide_pair(dxGeom* a, dxGeom* b) {
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (!ba && !bb) return;
  ode::GeomTag ta = ode::decode(a), tb = ode::decode(b);
  dContact c[kMaxContacts];
  const int n = dCollide(a, b, kMaxContacts, &c[0].geom, sizeof(dContact));
  if (n == 0) return;

  dSurfaceParameters s{};
  // Approx1: Coulomb friction scaled by the normal force, so mu is a coefficient and not
  // a force in newtons (ODE's default).
  s.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  s.mu = std::sqrt(friction_of(a) * friction_of(b));
  s.soft_erp = def_.contact_erp;
  s.soft_cfm = def_.contact_cfm;

  for (int i = 0; i < n; ++i) {
    c[i].surface = s;
    dJointAttach(dJointCreateContact(world_, contact_group_, &c[i]), ba, bb);
  }

  // Bumpers and collision episodes care about the chassis meeting robots and obstacles.
  if (tb.part == ode::Part::Chassis && ta.part != ode::Part::Chassis) std::swap(ta, tb);
  if (ta.part != ode::Part::Chassis) return;
  if (tb.part != ode::Part::Chassis && tb.part != ode::Part::Obstacle) return;
  const bool robots = tb.part == ode::Part::Chassis;
  if (robots && tb.index < ta.index) std::swap(ta, tb);
  const BodyRef other = robots ? BodyRef::robot(static_cast<int>(tb.index))
                               : BodyRef::obstacle(obstacles_[tb.index]->id());
  Robot& ra = *robots_[ta.index];
  Robot* rb = robots ? robots_[tb.index].get() : nullptr;
  const double ha = ra.pose().heading;
  const Vec2 ca = ra.chassis_center();
  const double hb = rb ? rb->pose().heading : 0.0;
  const Vec2 cb = rb ? rb->chassis_center() : Vec2{};
  // The centroid of the manifold stands for the whole touch: a face pressed flat against
  // a wall gives its four corners, whose centroid lies straight ahead, while a corner or a
  // post gives one point where it really is.
  Vec2 p;
  for (int i = 0; i < n; ++i) p = p + Vec2{c[i].geom.pos[0], c[i].geom.pos[2]};
  p = (1.0 / n) * p;
  chassis_contacts_.push_back({static_cast<int>(ta.index), other, p});
  ra.bumpers().add_contact(p, ca, ha);
  if (rb) rb->bumpers().add_contact(p, cb, hb);
}

void World::ensure_grid() const {
  if (!grid_dirty_ && grid_step_ == steps_) return;
  footprints_.clear();
  for (const auto& r : robots_) footprints_.push_back(r->footprint());
  for (const auto& o : obstacles_) {
    if (o) footprints_.push_back(o->footprint());
  }
  grid_.build(footprints_, def_.grid_cell);
  grid_step_ = steps_;
  grid_dirty_ = false;
}

const std::vector<Footprint>& World::footprints() const {
  ensure_grid();
  return footprints_;
}

std::vector<Clearance> World::min_clearance(double search_radius) const {
  if (!(search_radius >= 0)) {
    throw std::invalid_argument("World::min_clearance: search radius " +
                                std::to_string(search_radius) + " m (it must be at least 0)");
  }
  ensure_grid();
  std::vector<Clearance> out(robots_.size());
  for (size_t i = 0; i < robots_.size(); ++i) {
    const Footprint& self = footprints_[i];
    const double self_radius = self.bounding_radius();
    const double reach = self_radius + search_radius;
    const Vec2 ext{reach, reach};
    Clearance& c = out[i];
    grid_.query(self.center - ext, self.center + ext, [&](uint32_t k) {
      const Footprint& f = footprints_[k];
      if (k == i || f.y_min > self.y_max || f.y_max < self.y_min) return;
      // The bounding circles bound the gap from below: a footprint that cannot come
      // nearer than the best so far needs no exact distance.
      const bool robot = f.owner.kind == BodyRef::Kind::Robot;
      const double best = std::min(search_radius, robot ? c.to_robot : c.to_obstacle);
      if (length(f.center - self.center) - self_radius - f.bounding_radius() > best) return;
      const double d = distance(self, f);
      if (d > search_radius) return;
      if (robot) {
        if (d < c.to_robot) {
          c.to_robot = d;
          c.nearest_robot = static_cast<int>(f.owner.index);
        }
      } else if (d < c.to_obstacle) {
        c.to_obstacle = d;
        c.nearest_obstacle = {f.owner.index, f.owner.generation};
      }
    });
  }
  return out;
}

uint64_t World::state_hash() const {
  Fnv1a h;
  h.add(&context_.now, sizeof(context_.now));
  const auto add_body = [&h](dBodyID b) {
    h.add_reals(dBodyGetPosition(b), 3);
    h.add_reals(dBodyGetQuaternion(b), 4);
    h.add_reals(dBodyGetLinearVel(b), 3);
    h.add_reals(dBodyGetAngularVel(b), 3);
  };
  for (const auto& r : robots_) {
    for (dBodyID b : r->bodies()) add_body(b);
  }
  for (const auto& o : obstacles_) {
    if (!o) continue;
    if (o->body()) {
      add_body(o->body());
    } else {
      h.add_reals(dGeomGetPosition(o->geom()), 3);
    }
  }
  return h.value();
}

void World::drain_events(std::vector<WorldEvent>& out) {
  out.insert(out.end(), context_.events.begin(), context_.events.end());
  context_.events.clear();
}

void World::drain_sensor_updates(std::vector<SensorUpdate>& out) {
  out.insert(out.end(), context_.updates.begin(), context_.updates.end());
  context_.updates.clear();
}

}  // namespace formica::sim
