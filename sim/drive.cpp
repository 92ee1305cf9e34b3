#include "sim/drive.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formica::sim {

namespace {

// How a motion slows down ahead of its goal: at half the wheels' acceleration limit, so that
// the setpoint ramp (Drive::advance) follows the profile without lag and the robot stops on
// the goal instead of coasting past it.
constexpr double kBrakingShare = 0.5;
// The slowest a motion crawls at before its goal: the profile's speed goes to zero only at
// the goal itself, which it would never reach in whole steps.
constexpr double kCrawl = 0.02;  // m/s
// How fast travel off a motion's direction is steered back: 1 cm of it, 0.05 m/s of
// difference between the wheels (at most a crawl's).
constexpr double kDriftGain = 5.0;  // 1/s

}  // namespace

Drive::Drive(const DriveDef& def, int robot, WorldContext* context, double wheel_separation)
    : def_(def),
      robot_(robot),
      context_(context),
      enabled_(def.start_enabled),
      separation_(wheel_separation) {}

DriveResult Drive::accept(bool finite, bool in_range) {
  if (hung_) {
    fault(DriveResult::NoResponse);
    return DriveResult::NoResponse;
  }
  if (motion_) end_motion(false);
  DriveResult result = !finite     ? DriveResult::NotFinite
                       : !in_range ? DriveResult::OutOfRange
                       : !enabled_ ? DriveResult::Disabled
                                   : DriveResult::Ok;
  if (result != DriveResult::Ok) {
    power_ = {};
    fault(result);
  }
  return result;
}

DriveResult Drive::set_power(double left, double right) {
  DriveResult result = accept(std::isfinite(left) && std::isfinite(right),
                              std::abs(left) <= 1 && std::abs(right) <= 1);
  if (result == DriveResult::Ok) power_ = {left, right};
  return result;
}

void Drive::set_enabled(bool enabled) {
  if (killed_ || hung_) return;
  if (!enabled && motion_) end_motion(false);
  if (enabled && !enabled_) disabled_fault_reported_ = false;
  enabled_ = enabled;
  if (!enabled) power_ = {};
}

void Drive::stop() {
  set_enabled(false);
}

void Drive::set_hung(bool hung) {
  if (hung == hung_) return;
  if (hung && motion_) end_motion(false);
  hung_ = hung;
  hung_fault_reported_ = false;
  power_ = {};
  setpoint_ = {};
}

void Drive::kill() {
  if (motion_) end_motion(false);
  enabled_ = false;
  killed_ = true;
  power_ = {};
  setpoint_ = {};
}

MotionStart Drive::drive_distance(double metres, double power) {
  return start_motion(false, metres, power);
}

MotionStart Drive::rotate_degrees(double degrees, double power) {
  return start_motion(true, degrees, power);
}

MotionStart Drive::start_motion(bool rotation, double amount, double power) {
  DriveResult result =
      accept(std::isfinite(amount) && std::isfinite(power), power > 0 && power <= 1);
  if (result != DriveResult::Ok) return {result, 0};
  Motion m;
  m.id = ++next_motion_;
  m.rotation = rotation;
  m.sign = amount < 0 ? -1 : 1;
  // A rotation's wheels each travel the arc of half the separation.
  m.goal =
      rotation ? std::abs(amount) * std::numbers::pi / 180 * separation_ / 2 : std::abs(amount);
  m.speed = power * def_.max_wheel_speed;
  motion_ = m;
  return {DriveResult::Ok, m.id};
}

// The speed that still stops on the goal at the braking rate, never below a crawl nor above
// the requested power.
void Drive::command_motion(double dt) {
  Motion& m = *motion_;
  const double left = std::max(0.0, m.goal - m.covered);
  const double braking = kBrakingShare * def_.max_wheel_accel;
  double v = std::min(m.speed, std::sqrt(2 * braking * left));
  v = std::max(v, std::min(kCrawl, m.speed));
  // The last step goes only as far as the goal.
  if (dt > 0) v = std::min(v, std::max(left / dt, std::min(kCrawl, m.speed)));
  m.command = v;
  m.step = dt;
  const double p = m.sign * v / def_.max_wheel_speed;
  // Travel off the motion's direction (a turn while driving, a drive while turning: the
  // wheels never change speed at the same time, as when a drive starts from a turn) is
  // steered back, so that a distance keeps its heading and a rotation its place.
  const double fix = std::clamp(kDriftGain * m.drift, -kCrawl, kCrawl) / def_.max_wheel_speed;
  power_ = m.rotation ? WheelPair{-p - fix, p - fix} : WheelPair{p + fix, p - fix};
  const auto clamp1 = [](double x) { return std::clamp(x, -1.0, 1.0); };
  power_ = {clamp1(power_.left), clamp1(power_.right)};
}

void Drive::observe(double left, double right) {
  if (!motion_) return;
  Motion& m = *motion_;
  m.covered += m.sign * (m.rotation ? (right - left) / 2 : (left + right) / 2);
  m.drift += m.rotation ? (left + right) / 2 : (right - left) / 2;
  // Done once the travel left is less than half of what the next step would cover: the
  // nearest a whole number of steps gets.
  if (m.goal - m.covered <= 0.5 * m.command * m.step) {
    power_ = {};
    end_motion(true);
  }
}

void Drive::end_motion(bool completed) {
  const Motion m = *motion_;
  motion_.reset();
  WorldEvent e{
      .t = context_->now,
      .kind = completed ? WorldEventKind::MotionCompleted : WorldEventKind::MotionCancelled,
      .robot = robot_};
  e.motion = m.id;
  const double travel = m.sign * m.covered;
  e.amount = m.rotation ? travel * 2 / separation_ * 180 / std::numbers::pi : travel;
  context_->events.push_back(e);
}

WheelPair Drive::advance(double dt) {
  if (motion_) command_motion(dt);
  const double max_change = def_.max_wheel_accel * dt;
  const auto ramp = [max_change](double current, double target) {
    return current + std::clamp(target - current, -max_change, max_change);
  };
  setpoint_.left = ramp(setpoint_.left, power_.left * def_.max_wheel_speed);
  setpoint_.right = ramp(setpoint_.right, power_.right * def_.max_wheel_speed);
  return setpoint_;
}

void Drive::fault(DriveResult result) {
  ++faults_;
  if (result == DriveResult::Disabled) {
    if (disabled_fault_reported_) return;
    disabled_fault_reported_ = true;
  }
  if (result == DriveResult::NoResponse) {
    if (hung_fault_reported_) return;
    hung_fault_reported_ = true;
  }
  WorldEvent e{.t = context_->now, .kind = WorldEventKind::DriveFault, .robot = robot_};
  e.fault = result;
  context_->events.push_back(e);
}

}  // namespace formica::sim
