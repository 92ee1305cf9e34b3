// The services through which blocks reach a robot (see docs/world.md). The world in
// sim/ implements them for each robot; tests implement them with fakes. Blocks see nothing
// else of a robot.
//
// Reads are pulls (`position()`); notifications are pushed by the world into the robot's
// diagram instance on a named channel (see kChannel* below), which starts a wave at every
// block subscribed to it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/block/fire_context.h"
#include "engine/core/time.h"
#include "engine/core/value.h"

namespace formica {

/// Notification channels the world posts to a robot's diagram instance.
inline constexpr const char* kChannelGps = "gps";          // payload: vec2 position
inline constexpr const char* kChannelCompass = "compass";  // payload: number heading (rad)
inline constexpr const char* kChannelLaser = "laser";      // payload: nothing; read the scan
inline constexpr const char* kChannelBumper = "bumper";    // payload: {segment: int, pressed: bool}
/// Radio messages arrive on "radio:<topic>"; payload: the value published.
inline std::string radio_channel(const std::string& topic) {
  return "radio:" + topic;
}
inline constexpr const char* kChannelOperator = "operator";       // payload: nothing; read axes
inline constexpr const char* kChannelDriveFault = "drive_fault";  // payload: string

/// Result of a drive command, as MRDS answers SetDrivePower.
enum class DriveResult { Ok, OutOfRange, NotFinite, Disabled };

class DriveService {
 public:
  virtual ~DriveService() = default;
  /// Wheel powers in [-1, 1]. Outside the range, or non-finite, the command is refused
  /// (a fault) and the drive holds still.
  virtual DriveResult set_power(double left, double right) = 0;
  virtual void set_enabled(bool enabled) = 0;
  virtual bool enabled() const = 0;
  /// AllStop: zero power and disable.
  virtual void stop() = 0;
};

class GpsService {
 public:
  virtual ~GpsService() = default;
  /// World position (x, z) of the antenna; nothing during a dropout.
  virtual std::optional<std::pair<double, double>> position() const = 0;
};

class CompassService {
 public:
  virtual ~CompassService() = default;
  /// Heading in radians, from +Z towards +X, wrapped to (-pi, pi].
  virtual double heading() const = 0;
};

struct LaserScan {
  Time stamp = 0;
  double first_angle = 0;      // rad, relative to the robot's heading; positive towards +X side
  double angle_step = 0;       // rad between consecutive rays
  double max_range = 8.0;      // m; a miss reads exactly this
  std::vector<double> ranges;  // m
};

class RangefinderService {
 public:
  virtual ~RangefinderService() = default;
  /// The latest complete scan (empty ranges before the first one or while failed).
  virtual const LaserScan& scan() const = 0;
};

class BumperService {
 public:
  virtual ~BumperService() = default;
  virtual int segment_count() const = 0;
  virtual bool pressed(int segment) const = 0;
};

/// The payload of a press or release that the host posts on the bumper channel: the one
/// place that knows its record's layout, for the host that writes it and the block that
/// reads it.
struct BumperEvent {
  int64_t segment = 0;
  bool pressed = false;

  static const Type& type() {
    static const Type t =
        Type::record("bumper_event", {{"segment", Type::integer()}, {"pressed", Type::boolean()}});
    return t;
  }
  Value to_value() const { return Value::record(type(), {Value(segment), Value(pressed)}); }
  /// The event a payload holds, or nothing when it is not a bumper event.
  static std::optional<BumperEvent> from(const Value& v) {
    if (!v.is_record() || v.as_record().type != type()) return std::nullopt;
    const auto& f = v.as_record().fields;
    return BumperEvent{f[0].as_int(), f[1].as_bool()};
  }
};

class RadioService {
 public:
  virtual ~RadioService() = default;
  /// Delivered to every other robot subscribed to the topic, no earlier than the next
  /// microstep.
  virtual void publish(const std::string& topic, const Value& value) = 0;
};

class OperatorService {
 public:
  virtual ~OperatorService() = default;
  virtual double axis(const std::string& name) const = 0;  // in [-1, 1]; 0 if unknown
  virtual bool button(const std::string& name) const = 0;
};

/// What one robot offers. Any pointer may be null: a block needing a missing service
/// reports a fault event when it fires.
struct RobotServices : ServiceHub {
  DriveService* drive = nullptr;
  GpsService* gps = nullptr;
  CompassService* compass = nullptr;
  RangefinderService* laser = nullptr;
  BumperService* bumpers = nullptr;
  RadioService* radio = nullptr;
  OperatorService* operator_input = nullptr;
};

}  // namespace formica
