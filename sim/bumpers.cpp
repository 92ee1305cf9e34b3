#include "sim/bumpers.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formica::sim {

Bumpers::Bumpers(const BumperDef& def, int robot, WorldContext* context)
    : def_(def), robot_(robot), context_(context), segments_(def.segment_angles.size()) {}

bool Bumpers::pressed(int segment) const {
  return segment >= 0 && segment < segment_count() && segments_[segment].pressed;
}

int Bumpers::segment_at(double bearing) const {
  int best = -1;
  double best_gap = def_.half_arc;
  for (int i = 0; i < segment_count(); ++i) {
    const double gap = std::abs(wrap_angle(bearing - def_.segment_angles[i]));
    if (gap <= best_gap) {
      best = i;
      best_gap = gap;
    }
  }
  return best;
}

void Bumpers::add_contact(Vec2 point, Vec2 chassis_center, double heading) {
  const int s = segment_at(wrap_angle(heading_of(point - chassis_center) - heading));
  if (s < 0 || segments_[s].touched) return;
  segments_[s].touched = true;
  segments_[s].point = point;
  active_ = true;
}

void Bumpers::set_stuck(int segment, bool stuck) {
  if (segment < 0 || segment >= segment_count()) {
    throw std::out_of_range("Bumpers::set_stuck: no segment " + std::to_string(segment) +
                            " (the ring has " + std::to_string(segment_count()) + ")");
  }
  segments_[segment].stuck = stuck;
  active_ = true;
}

bool Bumpers::stuck(int segment) const {
  return segment >= 0 && segment < segment_count() && segments_[segment].stuck;
}

void Bumpers::update() {
  if (!active_) return;
  active_ = false;
  for (int i = 0; i < segment_count(); ++i) {
    Segment& s = segments_[i];
    if (s.touched || s.stuck) {
      s.quiet_steps = 0;
      if (!s.pressed) {
        s.pressed = true;
        WorldEvent e{.t = context_->now, .kind = WorldEventKind::BumperPressed, .robot = robot_};
        e.segment = i;
        e.position = s.point;
        context_->events.push_back(e);
      }
    } else if (s.pressed && ++s.quiet_steps >= def_.release_steps) {
      s.pressed = false;
      WorldEvent e{.t = context_->now, .kind = WorldEventKind::BumperReleased, .robot = robot_};
      e.segment = i;
      e.position = s.point;
      context_->events.push_back(e);
    }
    s.touched = false;
    active_ = active_ || s.pressed || s.stuck;
  }
}

}  // namespace formica::sim
