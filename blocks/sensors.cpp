// sensor and actuator: the robot's services (blocks/services.h) as blocks. Sensors fire on
// their service's notifications (a wave per reading) or when `read` arrives; actuators
// command the drive and report refused commands as fault events, as MRDS did.
#include <algorithm>
#include <cmath>
#include <vector>

#include "blocks/library.h"
#include "blocks/services.h"
#include "engine/block/block.h"

namespace formica {

namespace {

RobotServices* robot(FireContext& c) {
  return dynamic_cast<RobotServices*>(c.services());
}

// A sensor without its service (a diagram run outside a world) faults when asked.
template <class Service>
Service* need(FireContext& c, Service* RobotServices::*member, const char* name) {
  RobotServices* r = robot(c);
  Service* s = r ? r->*member : nullptr;
  if (!s) c.fault("service.missing", std::string("this robot has no ") + name + " service");
  return s;
}

const Type& scan_type() {
  static const Type t = Type::record("scan", {{"ranges", Type::list(Type::number())},
                                              {"first_angle", Type::number()},
                                              {"angle_step", Type::number()},
                                              {"max_range", Type::number()}});
  return t;
}

// ---------------------------------------------------------------------------------------
struct Gps {
  static constexpr In<Value> read{0};
  static constexpr Out<geometry::Vec2> position{0};
  static constexpr Out<double> x{1};
  static constexpr Out<double> z{2};
  static constexpr Param<bool> notify{0};

  static void emit_fix(FireContext& c) {
    auto* gps = need(c, &RobotServices::gps, "GPS");
    if (!gps) return;
    auto fix = gps->position();
    if (!fix) {
      c.fault("gps.no_fix", "no GPS fix (dropout)");
      return;
    }
    c.emit(position, geometry::Vec2{fix->first, fix->second});
    c.emit(x, fix->first);
    c.emit(z, fix->second);
  }

  static BlockInfo info() {
    return BlockInfo("sensor.gps",
                     "The robot's GPS position, on every fix (notification) or when `read` arrives")
        .optional_input(read, "read", Type::any(), "reads the latest fix now")
        .output(position, "position", Type::vec2(), "world position {x, z}, m")
        .output(x, "x", Type::number(), "world X, m")
        .output(z, "z", Type::number(), "world Z, m")
        .param(notify, "notify", Type::boolean(), Value(true), "",
               "fire on every fix the GPS sends")
        .on_start([](FireContext& c) {
          if (c[notify]) c.subscribe(kChannelGps);
        })
        .restart_on_retune()  // `notify` decides the subscription
        .on_event([](FireContext& c, const Value&, uint64_t) { emit_fix(c); })
        .on_fire(emit_fix);
  }
};

struct Compass {
  static constexpr In<Value> read{0};
  static constexpr Out<double> heading{0};
  static constexpr Param<bool> notify{0};

  static void emit_heading(FireContext& c) {
    if (auto* compass = need(c, &RobotServices::compass, "compass")) {
      c.emit(heading, compass->heading());
    }
  }

  static BlockInfo info() {
    return BlockInfo("sensor.compass", "The robot's heading, from +Z towards +X, rad")
        .optional_input(read, "read", Type::any(), "reads the heading now")
        .output(heading, "heading", Type::number(), "heading in (-pi, pi], rad")
        .param(notify, "notify", Type::boolean(), Value(true), "", "fire on every compass reading")
        .on_start([](FireContext& c) {
          if (c[notify]) c.subscribe(kChannelCompass);
        })
        .restart_on_retune()  // `notify` decides the subscription
        .on_event([](FireContext& c, const Value&, uint64_t) { emit_heading(c); })
        .on_fire(emit_heading);
  }
};

// Wheel odometry: the dead-reckoned pose, read when asked (the encoders count all the time).
struct OdometryPose {
  static constexpr In<Value> read{0};
  static constexpr Out<geometry::Pose> pose{0};
  static constexpr Out<double> distance{1};

  static BlockInfo info() {
    return BlockInfo("sensor.odometry",
                     "The pose dead-reckoned from the wheel encoders since the start, when `read` "
                     "arrives: it drifts from the truth as wheels slip")
        .input(read, "read", Type::any(), "reads the latest odometry now")
        .output(pose, "pose", Type::pose(), "{x, z, heading} in the world's frame, m and rad")
        .output(distance, "distance", Type::number(), "path length so far, m")
        .on_fire([](FireContext& c) {
          auto* odometry = need(c, &RobotServices::odometry, "odometry");
          if (!odometry) return;
          const OdometryReading o = odometry->reading();
          c.emit(pose, geometry::Pose{o.x, o.z, o.heading});
          c.emit(distance, o.distance);
        });
  }
};

// Where each field of a scan sits, looked up once by name in scan_type(). A scan input only
// accepts a record with the same fields in the same order (types.h, assignable), so every
// scan that arrives has its fields at these positions too.
struct ScanFields {
  int ranges;
  int first_angle;
  int angle_step;
  int max_range;
};

const ScanFields& scan_fields() {
  static const ScanFields f{
      scan_type().field_index("ranges"), scan_type().field_index("first_angle"),
      scan_type().field_index("angle_step"), scan_type().field_index("max_range")};
  return f;
}

const Value& scan_field(const Value& scan, int index) {
  return scan.as_record().fields[static_cast<size_t>(index)];
}

// ---------------------------------------------------------------------------------------
struct Laser {
  static constexpr In<Value> read{0};
  static constexpr Out<Value> scan{0};
  static constexpr Out<Value> ranges{1};
  static constexpr Out<Value> ranges_mm{2};
  static constexpr Param<bool> notify{0};

  // VPL's SickLRF DistanceMeasurements: whole millimetres (vpl/ imports read this).
  static Value millimetres(const std::vector<double>& ranges) {
    ValueList mm;
    mm.reserve(ranges.size());
    for (double r : ranges) mm.emplace_back(static_cast<int64_t>(std::lround(r * 1000.0)));
    return Value::list(std::move(mm));
  }

  static void emit_scan(FireContext& c) {
    auto* laser = need(c, &RobotServices::laser, "laser rangefinder");
    if (!laser) return;
    const LaserScan& latest = laser->scan();
    if (latest.ranges.empty()) {
      c.fault("laser.no_scan", "the laser has no scan (not started, or failed)");
      return;
    }
    ValueList items(latest.ranges.begin(), latest.ranges.end());
    Value list = Value::list(std::move(items));
    c.emit(scan, Value::record(scan_type(),
                               {list, latest.first_angle, latest.angle_step, latest.max_range}));
    c.emit(ranges, list);
    if (c.output_used(ranges_mm)) c.emit(ranges_mm, millimetres(latest.ranges));
  }

  static BlockInfo info() {
    return BlockInfo("sensor.laser",
                     "The laser rangefinder's scan (SICK LMS200: 180 deg, 0.5 deg steps, 8 m)")
        .optional_input(read, "read", Type::any(), "reads the latest scan now")
        .output(scan, "scan", scan_type(), "{ranges, first_angle, angle_step, max_range}; rad, m")
        .output(ranges, "ranges", Type::list(Type::number()), "ranges, m, from first_angle on")
        .output(ranges_mm, "ranges_mm", Type::list(Type::integer()),
                "ranges in whole mm (VPL's DistanceMeasurements), from first_angle on")
        .param(notify, "notify", Type::boolean(), Value(true), "", "fire on every scan")
        .on_start([](FireContext& c) {
          if (c[notify]) c.subscribe(kChannelLaser);
        })
        .restart_on_retune()  // `notify` decides the subscription
        .on_event([](FireContext& c, const Value&, uint64_t) { emit_scan(c); })
        .on_fire(emit_scan);
  }
};

// The closest reading within [from, to] (angles relative to the robot's heading).
struct SectorHit {
  double range;
  double angle;
  bool found;
};

SectorHit closest_in_sector(const Value& scan, double from, double to) {
  const ScanFields& f = scan_fields();
  const auto& ranges = scan_field(scan, f.ranges).as_list();
  double first = scan_field(scan, f.first_angle).as_number();
  double step = scan_field(scan, f.angle_step).as_number();
  SectorHit hit{scan_field(scan, f.max_range).as_number(), 0.0, false};
  for (size_t i = 0; i < ranges.size(); ++i) {
    double angle = first + step * static_cast<double>(i);
    if (angle < from - 1e-12 || angle > to + 1e-12) continue;
    double r = ranges[i].as_number();
    if (!hit.found || r < hit.range) hit = {r, angle, true};
  }
  return hit;
}

struct LaserSector {
  static constexpr In<Value> scan{0};
  static constexpr Out<double> range{0};
  static constexpr Out<double> angle{1};
  static constexpr Param<double> from{0};
  static constexpr Param<double> to{1};

  static BlockInfo info() {
    return BlockInfo("sensor.laser_sector", "The closest laser reading within a sector of the scan")
        .input(scan, "scan", scan_type(), "a scan from sensor.laser")
        .output(range, "range", Type::number(), "the smallest range in the sector, m")
        .output(angle, "angle", Type::number(), "its angle relative to the heading, rad")
        .param(from, "from", Type::number(), Value(-M_PI / 2), "rad", "start of the sector")
        .range(-M_PI, M_PI)
        .param(to, "to", Type::number(), Value(M_PI / 2), "rad", "end of the sector")
        .range(-M_PI, M_PI)
        .on_setup([](SetupContext& s) {
          if (s[from] > s[to]) {
            SourceLoc at = s.param_loc(to);
            s.error("E032", "parameter 'to' is smaller than 'from'",
                    "a sector runs from 'from' to 'to'", &at);
            return false;
          }
          return true;
        })
        .on_fire([](FireContext& c) {
          SectorHit hit = closest_in_sector(c[scan], c[from], c[to]);
          if (!hit.found) {
            c.fault("laser.empty_sector", "no ray of the scan lies in the sector");
            return;
          }
          c.emit(range, hit.range);
          c.emit(angle, hit.angle);
        });
  }
};

struct LaserClosest {
  static constexpr In<Value> scan{0};
  static constexpr Out<double> range{0};
  static constexpr Out<double> angle{1};
  static constexpr Out<int64_t> index{2};

  static BlockInfo info() {
    return BlockInfo("sensor.laser_closest", "The closest ray of the whole scan")
        .input(scan, "scan", scan_type(), "a scan from sensor.laser")
        .output(range, "range", Type::number(), "the smallest range, m")
        .output(angle, "angle", Type::number(), "its angle relative to the heading, rad")
        .output(index, "index", Type::integer(), "its ray index")
        .on_fire([](FireContext& c) {
          const Value& s = c[scan];
          const ScanFields& f = scan_fields();
          const auto& ranges = scan_field(s, f.ranges).as_list();
          if (ranges.empty()) {
            c.fault("laser.no_scan", "the scan is empty");
            return;
          }
          size_t best = 0;
          for (size_t i = 1; i < ranges.size(); ++i) {
            if (ranges[i].as_number() < ranges[best].as_number()) best = i;
          }
          c.emit(range, ranges[best].as_number());
          c.emit(angle, scan_field(s, f.first_angle).as_number() +
                            scan_field(s, f.angle_step).as_number() * static_cast<double>(best));
          c.emit(index, static_cast<int64_t>(best));
        });
  }
};

// ---------------------------------------------------------------------------------------
// Bumpers: a wave per press or release (the payload names the segment), or a read.
struct Bumpers {
  static constexpr In<Value> read{0};
  static constexpr Out<bool> any{0};
  static constexpr Out<Value> pressed{1};
  static constexpr Out<int64_t> press{2};
  static constexpr Out<int64_t> release{3};
  static constexpr Out<int64_t> mask{4};

  static void emit_state(FireContext& c, const Value* event) {
    auto* bumpers = need(c, &RobotServices::bumpers, "bumper");
    if (!bumpers) return;
    bool some = false;
    int64_t bits = 0;
    ValueList each;
    for (int i = 0; i < bumpers->segment_count(); ++i) {
      bool p = bumpers->pressed(i);
      some = some || p;
      if (p) bits |= int64_t{1} << i;
      each.push_back(p);
    }
    c.emit(any, some);
    c.emit(pressed, Value::list(std::move(each)));
    c.emit(mask, bits);
    if (!event) return;
    if (auto e = BumperEvent::from(*event)) c.emit(e->pressed ? press : release, e->segment);
  }

  static BlockInfo info() {
    return BlockInfo("sensor.bumpers",
                     "The front bumper ring (5 segments at +54, +27, 0, -27, -54 deg): state and "
                     "press/release notifications")
        .optional_input(read, "read", Type::any(), "reads the state now")
        .output(any, "any", Type::boolean(), "some segment is pressed")
        .output(pressed, "pressed", Type::list(Type::boolean()), "pressed state per segment")
        .output(press, "press", Type::integer(), "the segment just pressed (notification)")
        .output(release, "release", Type::integer(), "the segment just released (notification)")
        .output(mask, "mask", Type::integer(),
                "the pressed segments as bits: segment i adds 2^i (1 is +54 deg, 16 is -54 deg); "
                "`(mask | m) ^ m` leaves out the segments of m")
        .on_start([](FireContext& c) { c.subscribe(kChannelBumper); })
        .on_event([](FireContext& c, const Value& payload, uint64_t) { emit_state(c, &payload); })
        .on_fire([](FireContext& c) { emit_state(c, nullptr); });
  }
};

// ---------------------------------------------------------------------------------------
// Operator: the human driver of the leader (a scenario timeline, or live keys).
struct Operator {
  static constexpr In<Value> read{0};
  static constexpr Param<ValueList> axes{0};
  static constexpr Param<ValueList> buttons{1};
  // The axes, then the buttons, one output each (on_ports).
  static constexpr OutputArray outs{};

  static void emit_controls(FireContext& c) {
    auto* op = need(c, &RobotServices::operator_input, "operator");
    if (!op) return;
    ValueList a;
    for (const auto& name : c[axes]) a.push_back(op->axis(name.as_string()));
    ValueList b;
    for (const auto& name : c[buttons]) b.push_back(op->button(name.as_string()));
    for (size_t i = 0; i < a.size(); ++i) c.emit(outs, static_cast<int>(i), a[i]);
    for (size_t i = 0; i < b.size(); ++i) c.emit(outs, static_cast<int>(a.size() + i), b[i]);
  }

  static BlockInfo info() {
    return BlockInfo("sensor.operator",
                     "The operator's axes and buttons, on every change or when `read` arrives")
        .optional_input(read, "read", Type::any(), "reads them now")
        .param(axes, "axes", Type::list(Type::string()),
               Value::list({Value("forward"), Value("turn")}), "",
               "axis names; each becomes a number output in [-1, 1]")
        .param(buttons, "buttons", Type::list(Type::string()), Value::list({}), "",
               "button names; each becomes a bool output")
        .ports_from({"axes", "buttons"})
        .on_ports([](PortsContext& p) {
          for (const auto& a : p[axes]) {
            p.add_output(a.as_string(), Type::number(), "axis " + a.as_string() + ", in [-1, 1]");
          }
          for (const auto& b : p[buttons]) {
            p.add_output(b.as_string(), Type::boolean(), "button " + b.as_string() + " held");
          }
        })
        .on_start([](FireContext& c) { c.subscribe(kChannelOperator); })
        .on_event([](FireContext& c, const Value&, uint64_t) { emit_controls(c); })
        .on_fire(emit_controls);
  }
};

// ---------------------------------------------------------------------------------------
// Actuators.
const char* drive_fault_code(DriveResult r) {
  switch (r) {
    case DriveResult::OutOfRange:
      return "drive.out_of_range";
    case DriveResult::NotFinite:
      return "drive.not_finite";
    case DriveResult::Disabled:
      return "drive.disabled";
    case DriveResult::NoResponse:
      return "drive.no_response";
    default:
      return "";
  }
}

struct SetPower {
  static constexpr In<double> left{0};
  static constexpr In<double> right{1};
  static constexpr Out<bool> done{0};

  static BlockInfo info() {
    return BlockInfo("actuator.set_power",
                     "SetDrivePower: wheel powers in [-1, 1]; outside, or not finite, the command "
                     "is refused with a fault and the drive holds still")
        .input(left, "left", Type::number(), "left wheel power, [-1, 1]")
        .input(right, "right", Type::number(), "right wheel power, [-1, 1]")
        .output(done, "done", Type::boolean(), "true when the drive accepted the command")
        .on_fire([](FireContext& c) {
          auto* drive = need(c, &RobotServices::drive, "drive");
          if (!drive) return;
          double l = c[left];
          double r = c[right];
          DriveResult result = drive->set_power(l, r);
          if (result != DriveResult::Ok) {
            c.fault(drive_fault_code(result),
                    "SetDrivePower(" + Value(l).str() + ", " + Value(r).str() + ") refused");
            return;
          }
          c.emit(done, true);
        });
  }
};

// One wheel of the differential drive (a LEGO NXT motor on its port): the other wheel keeps
// the power it was last given.
struct SetWheelPower {
  static constexpr In<double> power{0};
  static constexpr Out<bool> done{0};
  static constexpr Param<std::string> wheel{0};

  static BlockInfo info() {
    return BlockInfo("actuator.set_wheel_power",
                     "One wheel's power in [-1, 1], the other wheel keeping its last power "
                     "(a motor of its own on one wheel); refused as SetDrivePower is")
        .input(power, "power", Type::number(), "the wheel's power, [-1, 1]")
        .output(done, "done", Type::boolean(), "true when the drive accepted the command")
        .param(wheel, "wheel", Type::string(), Value(std::string("left")), "",
               "\"left\" or \"right\"")
        .on_setup([](SetupContext& s) {
          if (s[wheel] == "left" || s[wheel] == "right") return true;
          SourceLoc at = s.param_loc(wheel);
          s.error("E031", "wheel must be \"left\" or \"right\", not \"" + s[wheel] + "\"", {}, &at);
          return false;
        })
        .on_fire([](FireContext& c) {
          auto* drive = need(c, &RobotServices::drive, "drive");
          if (!drive) return;
          auto [l, r] = drive->commanded_power();
          (c[wheel] == "left" ? l : r) = c[power];
          DriveResult result = drive->set_power(l, r);
          if (result != DriveResult::Ok) {
            c.fault(drive_fault_code(result),
                    c[wheel] + " wheel power " + Value(c[power]).str() + " refused");
            return;
          }
          c.emit(done, true);
        });
  }
};

struct Stop {
  static constexpr In<Value> in{0};
  static constexpr Out<bool> done{0};

  static BlockInfo info() {
    return BlockInfo("actuator.stop", "AllStop: zero power and disable the drive")
        .input(in, "in", Type::any(), "stops the drive")
        .output(done, "done", Type::boolean(), "true once stopped")
        .on_fire([](FireContext& c) {
          if (auto* drive = need(c, &RobotServices::drive, "drive")) {
            drive->stop();
            c.emit(done, true);
          }
        });
  }
};

struct Enable {
  static constexpr In<bool> enable{0};
  static constexpr Out<bool> done{0};

  static BlockInfo info() {
    return BlockInfo("actuator.enable", "EnableDrive: enable (true) or disable (false) the drive")
        .input(enable, "enable", Type::boolean(), "true to enable")
        .output(done, "done", Type::boolean(), "the drive's new state")
        .on_fire([](FireContext& c) {
          if (auto* drive = need(c, &RobotServices::drive, "drive")) {
            drive->set_enabled(c[enable]);
            c.emit(done, drive->enabled());
          }
        });
  }
};

// DriveDistance and RotateDegrees: the drive carries the motion out on its own and reports
// its end on kChannelDriveMotion, which starts a new wave here. Every motion this block
// started and that has not ended yet is remembered by its id, so that a block started again
// before its motion ended still reports the old one as cancelled.
struct MotionState {
  std::vector<int64_t> pending;
};

struct Motion {
  static constexpr In<double> amount{0};
  static constexpr In<double> power{1};
  static constexpr Out<double> done{0};
  static constexpr Out<double> cancelled{1};
  static constexpr Param<double> power_param{0};

  using StartFn = MotionStart (*)(DriveService&, double amount, double power);

  // The inputs are deferred: a command is read at the end of its wave, as every drive
  // command acts from the next physics step, so `done` (a later wave) never closes a cycle
  // within one. A refusal comes back as a fault in the next microstep (kRefused).
  static constexpr uint64_t kRefused = 1;
  static void refuse(FireContext& c, std::string_view code, std::string message) {
    c.schedule(0, Value::record(Type::fault(), {c.path(), std::string(code), std::move(message)}),
               kRefused);
  }

  static void start(FireContext& c, const char* what, StartFn start_motion) {
    if (!c.has(amount)) return;  // fires on the amount alone
    auto* drive = need(c, &RobotServices::drive, "drive");
    if (!drive) return;
    const double a = c[amount];
    const double p = c.has(power) ? c[power] : c[power_param];
    if (!(p > 0 && p <= 1)) {
      return refuse(c, "drive.out_of_range",
                    std::string(what) + " power " + Value(p).str() + " is outside (0, 1]");
    }
    MotionStart m = start_motion(*drive, a, p);
    if (m.result != DriveResult::Ok) {
      return refuse(c, drive_fault_code(m.result),
                    std::string(what) + "(" + Value(a).str() + ", " + Value(p).str() + ") refused");
    }
    c.state<MotionState>().pending.push_back(static_cast<int64_t>(m.id));
  }

  static void ended(FireContext& c, const Value& payload, uint64_t tag) {
    if (tag == kRefused) {
      const auto& f = payload.as_record().fields;
      return c.fault(f[1].as_string(), f[2].as_string());
    }
    auto e = DriveMotionEvent::from(payload);
    if (!e) return;
    auto& pending = c.state<MotionState>().pending;
    auto it = std::find(pending.begin(), pending.end(), e->id);
    if (it == pending.end()) return;  // another block's motion
    pending.erase(it);
    c.emit(e->completed ? done : cancelled, e->amount);
  }

  // `measure` says what `done` and `cancelled` carry ("metres driven").
  static BlockInfo info(std::string type, std::string doc, std::string amount_name,
                        std::string amount_doc, const std::string& measure) {
    return BlockInfo(std::move(type), std::move(doc))
        .deferred_input(amount, amount_name, Type::number(), std::move(amount_doc))
        .deferred_input(power, "power", Type::number(),
                        "power in (0, 1], read when present; else the parameter `power`")
        .output(done, "done", Type::number(), measure + " (odometry), when completed")
        .output(cancelled, "cancelled", Type::number(),
                measure + " so far, when another drive command replaced the motion")
        .param(power_param, "power", Type::number(), Value(0.5), "",
               "power when the `power` input is absent")
        .range(0, 1, true, false)
        .state<MotionState>()
        .on_start([](FireContext& c) { c.subscribe(kChannelDriveMotion); })
        .on_event(ended);
  }
};

struct DriveDistance {
  static BlockInfo info() {
    return Motion::info("actuator.drive_distance",
                        "DriveDistance: drives straight at `power` until the wheel odometry has "
                        "covered `distance`, then stops (power 0, the drive stays enabled); "
                        "fires on `distance`; `done` comes in a new wave when it has got there",
                        "distance", "how far, m; negative drives backwards", "metres driven")
        .on_update([](FireContext& c) {
          Motion::start(c, "DriveDistance",
                        [](DriveService& d, double a, double p) { return d.drive_distance(a, p); });
        });
  }
};

struct RotateDegrees {
  static BlockInfo info() {
    return Motion::info("actuator.rotate_degrees",
                        "RotateDegrees: turns in place at `power` until the wheel odometry has "
                        "turned `degrees`, then stops (power 0, the drive stays enabled); "
                        "fires on `degrees`; `done` comes in a new wave when it has got there",
                        "degrees",
                        "how far, deg; positive turns left (counter-clockwise seen from above)",
                        "degrees turned")
        .on_update([](FireContext& c) {
          Motion::start(c, "RotateDegrees",
                        [](DriveService& d, double a, double p) { return d.rotate_degrees(a, p); });
        });
  }
};

}  // namespace

void register_sensor_blocks(BlockRegistry& r) {
  r.add(Gps::info());
  r.add(Compass::info());
  r.add(OdometryPose::info());
  r.add(Laser::info());
  r.add(LaserSector::info());
  r.add(LaserClosest::info());
  r.add(Bumpers::info());
  r.add(Operator::info());
  r.add(SetPower::info());
  r.add(SetWheelPower::info());
  r.add(Stop::info());
  r.add(Enable::info());
  r.add(DriveDistance::info());
  r.add(RotateDegrees::info());
}

}  // namespace formica
