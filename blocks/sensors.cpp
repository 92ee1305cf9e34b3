// sensor and actuator: the robot's services (blocks/services.h) as blocks. Sensors fire on
// their service's notifications (a wave per reading) or when `read` arrives; actuators
// command the drive and report refused commands as fault events, as MRDS did.
#include <cmath>

#include "blocks/library.h"
#include "blocks/services.h"
#include "engine/block/block.h"

namespace formica {

namespace {

RobotServices* robot(FireContext& c) { return dynamic_cast<RobotServices*>(c.services()); }

// A sensor without its service (a diagram run outside a world) faults when asked.
template <class Service>
Service* need(FireContext& c, Service* RobotServices::*member, const char* name) {
  RobotServices* r = robot(c);
  Service* s = r ? r->*member : nullptr;
  if (!s) c.fault("service.missing", std::string("this robot has no ") + name + " service");
  return s;
}

const Type& scan_type() {
  static const Type t =
      Type::record("scan", {{"ranges", Type::list(Type::number())},
                            {"first_angle", Type::number()},
                            {"angle_step", Type::number()},
                            {"max_range", Type::number()}});
  return t;
}

// ---------------------------------------------------------------------------------------
void emit_gps(FireContext& c) {
  auto* gps = need(c, &RobotServices::gps, "GPS");
  if (!gps) return;
  auto fix = gps->position();
  if (!fix) {
    c.fault("gps.no_fix", "no GPS fix (dropout)");
    return;
  }
  c.emit(0, Value::vec2(fix->first, fix->second));
  c.emit(1, fix->first);
  c.emit(2, fix->second);
}

BlockInfo gps_info() {
  return BlockInfo("sensor.gps",
                   "The robot's GPS position, on every fix (notification) or when `read` arrives")
      .optional_input("read", Type::any(), "reads the latest fix now")
      .output("position", Type::vec2(), "world position {x, z}, m")
      .output("x", Type::number(), "world X, m")
      .output("z", Type::number(), "world Z, m")
      .param("notify", Type::boolean(), Value(true), "", "fire on every fix the GPS sends")
      .on_start([](FireContext& c) {
        if (c.param(0).as_bool()) c.subscribe(kChannelGps);
      })
      .on_event([](FireContext& c, const Value&, uint64_t) { emit_gps(c); })
      .on_fire(emit_gps);
}

void emit_compass(FireContext& c) {
  if (auto* compass = need(c, &RobotServices::compass, "compass")) c.emit(0, compass->heading());
}

BlockInfo compass_info() {
  return BlockInfo("sensor.compass", "The robot's heading, from +Z towards +X, rad")
      .optional_input("read", Type::any(), "reads the heading now")
      .output("heading", Type::number(), "heading in (-pi, pi], rad")
      .param("notify", Type::boolean(), Value(true), "", "fire on every compass reading")
      .on_start([](FireContext& c) {
        if (c.param(0).as_bool()) c.subscribe(kChannelCompass);
      })
      .on_event([](FireContext& c, const Value&, uint64_t) { emit_compass(c); })
      .on_fire(emit_compass);
}

// ---------------------------------------------------------------------------------------
void emit_scan(FireContext& c) {
  auto* laser = need(c, &RobotServices::laser, "laser rangefinder");
  if (!laser) return;
  const LaserScan& scan = laser->scan();
  if (scan.ranges.empty()) {
    c.fault("laser.no_scan", "the laser has no scan (not started, or failed)");
    return;
  }
  ValueList ranges(scan.ranges.begin(), scan.ranges.end());
  Value list = Value::list(std::move(ranges));
  c.emit(0, Value::record(scan_type(), {list, scan.first_angle, scan.angle_step, scan.max_range}));
  c.emit(1, list);
}

BlockInfo laser_info() {
  return BlockInfo("sensor.laser",
                   "The laser rangefinder's scan (SICK LMS200: 180 deg, 0.5 deg steps, 8 m)")
      .optional_input("read", Type::any(), "reads the latest scan now")
      .output("scan", scan_type(), "{ranges, first_angle, angle_step, max_range}; rad, m")
      .output("ranges", Type::list(Type::number()), "ranges, m, from first_angle on")
      .param("notify", Type::boolean(), Value(true), "", "fire on every scan")
      .on_start([](FireContext& c) {
        if (c.param(0).as_bool()) c.subscribe(kChannelLaser);
      })
      .on_event([](FireContext& c, const Value&, uint64_t) { emit_scan(c); })
      .on_fire(emit_scan);
}

// The closest reading within [from, to] (angles relative to the robot's heading).
struct SectorHit {
  double range;
  double angle;
  bool found;
};

SectorHit closest_in_sector(const Value& scan, double from, double to) {
  const auto& ranges = scan.field(0).as_list();
  double first = scan.field(1).as_number();
  double step = scan.field(2).as_number();
  SectorHit hit{scan.field(3).as_number(), 0.0, false};
  for (size_t i = 0; i < ranges.size(); ++i) {
    double angle = first + step * static_cast<double>(i);
    if (angle < from - 1e-12 || angle > to + 1e-12) continue;
    double r = ranges[i].as_number();
    if (!hit.found || r < hit.range) hit = {r, angle, true};
  }
  return hit;
}

BlockInfo laser_sector_info() {
  return BlockInfo("sensor.laser_sector", "The closest laser reading within a sector of the scan")
      .input("scan", scan_type(), "a scan from sensor.laser")
      .output("range", Type::number(), "the smallest range in the sector, m")
      .output("angle", Type::number(), "its angle relative to the heading, rad")
      .param("from", Type::number(), Value(-M_PI / 2), "rad", "start of the sector")
      .range(-M_PI, M_PI)
      .param("to", Type::number(), Value(M_PI / 2), "rad", "end of the sector")
      .range(-M_PI, M_PI)
      .on_setup([](SetupContext& s) {
        if (s.param(0).as_number() > s.param(1).as_number()) {
          SourceLoc at = s.param_loc(1);
          s.error("E032", "parameter 'to' is smaller than 'from'", "a sector runs from 'from' to 'to'", &at);
          return false;
        }
        return true;
      })
      .on_fire([](FireContext& c) {
        SectorHit hit = closest_in_sector(c.in(0), c.num_param(0), c.num_param(1));
        if (!hit.found) {
          c.fault("laser.empty_sector", "no ray of the scan lies in the sector");
          return;
        }
        c.emit(0, hit.range);
        c.emit(1, hit.angle);
      });
}

BlockInfo laser_closest_info() {
  return BlockInfo("sensor.laser_closest", "The closest ray of the whole scan")
      .input("scan", scan_type(), "a scan from sensor.laser")
      .output("range", Type::number(), "the smallest range, m")
      .output("angle", Type::number(), "its angle relative to the heading, rad")
      .output("index", Type::integer(), "its ray index")
      .on_fire([](FireContext& c) {
        const Value& scan = c.in(0);
        const auto& ranges = scan.field(0).as_list();
        if (ranges.empty()) {
          c.fault("laser.no_scan", "the scan is empty");
          return;
        }
        size_t best = 0;
        for (size_t i = 1; i < ranges.size(); ++i) {
          if (ranges[i].as_number() < ranges[best].as_number()) best = i;
        }
        c.emit(0, ranges[best]);
        c.emit(1, scan.field(1).as_number() + scan.field(2).as_number() * static_cast<double>(best));
        c.emit(2, static_cast<int64_t>(best));
      });
}

// ---------------------------------------------------------------------------------------
// Bumpers: a wave per press or release (the payload names the segment), or a read.
void emit_bumpers(FireContext& c, const Value* event) {
  auto* bumpers = need(c, &RobotServices::bumpers, "bumper");
  if (!bumpers) return;
  bool any = false;
  ValueList each;
  for (int i = 0; i < bumpers->segment_count(); ++i) {
    bool p = bumpers->pressed(i);
    any = any || p;
    each.push_back(p);
  }
  c.emit(0, any);
  c.emit(1, Value::list(std::move(each)));
  if (event && event->is_record()) {
    int64_t segment = event->field(0).as_int();
    c.emit(event->field(1).as_bool() ? 2 : 3, segment);
  }
}

BlockInfo bumpers_info() {
  return BlockInfo("sensor.bumpers",
                   "The front bumper ring (5 segments at +54, +27, 0, -27, -54 deg): state and "
                   "press/release notifications")
      .optional_input("read", Type::any(), "reads the state now")
      .output("any", Type::boolean(), "some segment is pressed")
      .output("pressed", Type::list(Type::boolean()), "pressed state per segment")
      .output("press", Type::integer(), "the segment just pressed (notification)")
      .output("release", Type::integer(), "the segment just released (notification)")
      .on_start([](FireContext& c) { c.subscribe(kChannelBumper); })
      .on_event([](FireContext& c, const Value& payload, uint64_t) { emit_bumpers(c, &payload); })
      .on_fire([](FireContext& c) { emit_bumpers(c, nullptr); });
}

// ---------------------------------------------------------------------------------------
// Operator: the human driver of the leader (a scenario timeline, or live keys).
void emit_operator(FireContext& c) {
  auto* op = need(c, &RobotServices::operator_input, "operator");
  if (!op) return;
  const auto& axes = c.param(0).as_list();
  const auto& buttons = c.param(1).as_list();
  ValueList a;
  for (const auto& name : axes) a.push_back(op->axis(name.as_string()));
  ValueList b;
  for (const auto& name : buttons) b.push_back(op->button(name.as_string()));
  for (size_t i = 0; i < a.size(); ++i) c.emit(static_cast<int>(i), a[i]);
  for (size_t i = 0; i < b.size(); ++i) c.emit(static_cast<int>(a.size() + i), b[i]);
}

BlockInfo operator_info() {
  return BlockInfo("sensor.operator",
                   "The operator's axes and buttons, on every change or when `read` arrives")
      .optional_input("read", Type::any(), "reads them now")
      .param("axes", Type::list(Type::string()), Value::list({Value("forward"), Value("turn")}), "",
             "axis names; each becomes a number output in [-1, 1]")
      .param("buttons", Type::list(Type::string()), Value::list({}), "",
             "button names; each becomes a bool output")
      .on_ports([](PortsContext& p) {
        for (const auto& a : p.param(0).as_list()) {
          p.add_output(a.as_string(), Type::number(), "axis " + a.as_string() + ", in [-1, 1]");
        }
        for (const auto& b : p.param(1).as_list()) {
          p.add_output(b.as_string(), Type::boolean(), "button " + b.as_string() + " held");
        }
      })
      .on_start([](FireContext& c) { c.subscribe(kChannelOperator); })
      .on_event([](FireContext& c, const Value&, uint64_t) { emit_operator(c); })
      .on_fire(emit_operator);
}

// ---------------------------------------------------------------------------------------
// Actuators.
const char* drive_fault_code(DriveResult r) {
  switch (r) {
    case DriveResult::OutOfRange: return "drive.out_of_range";
    case DriveResult::NotFinite: return "drive.not_finite";
    case DriveResult::Disabled: return "drive.disabled";
    default: return "";
  }
}

BlockInfo set_power_info() {
  return BlockInfo("actuator.set_power",
                   "SetDrivePower: wheel powers in [-1, 1]; outside, or not finite, the command "
                   "is refused with a fault and the drive holds still")
      .input("left", Type::number(), "left wheel power, [-1, 1]")
      .input("right", Type::number(), "right wheel power, [-1, 1]")
      .output("done", Type::boolean(), "true when the drive accepted the command")
      .on_fire([](FireContext& c) {
        auto* drive = need(c, &RobotServices::drive, "drive");
        if (!drive) return;
        double left = c.num(0);
        double right = c.num(1);
        DriveResult r = drive->set_power(left, right);
        if (r != DriveResult::Ok) {
          c.fault(drive_fault_code(r), "SetDrivePower(" + Value(left).str() + ", " +
                                           Value(right).str() + ") refused");
          return;
        }
        c.emit(0, true);
      });
}

BlockInfo stop_info() {
  return BlockInfo("actuator.stop", "AllStop: zero power and disable the drive")
      .input("in", Type::any(), "stops the drive")
      .output("done", Type::boolean(), "true once stopped")
      .on_fire([](FireContext& c) {
        if (auto* drive = need(c, &RobotServices::drive, "drive")) {
          drive->stop();
          c.emit(0, true);
        }
      });
}

BlockInfo enable_info() {
  return BlockInfo("actuator.enable", "EnableDrive: enable (true) or disable (false) the drive")
      .input("enable", Type::boolean(), "true to enable")
      .output("done", Type::boolean(), "the drive's new state")
      .on_fire([](FireContext& c) {
        if (auto* drive = need(c, &RobotServices::drive, "drive")) {
          drive->set_enabled(c.in(0).as_bool());
          c.emit(0, drive->enabled());
        }
      });
}

}  // namespace

void register_sensor_blocks(BlockRegistry& r) {
  r.add(gps_info());
  r.add(compass_info());
  r.add(laser_info());
  r.add(laser_sector_info());
  r.add(laser_closest_info());
  r.add(bumpers_info());
  r.add(operator_info());
  r.add(set_power_info());
  r.add(stop_info());
  r.add(enable_info());
}

}  // namespace formica
