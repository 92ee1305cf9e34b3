// Front bumper ring of a Pioneer 3-DX: five segments centred at +54, +27, 0, -27 and -54
// degrees from the heading. Positive bearings are on the robot's left (they turn towards
// +X for a robot facing +Z, the heading convention), so segment 0 is the leftmost and
// segment 4 the rightmost.
//
// A segment is pressed while the chassis touches something (from ODE's collision pass) at
// a bearing, seen from the chassis centre, within half_arc of the segment's centre. Each
// touch is placed at the centroid of its contact points: flat against a wall, that is
// straight ahead, not at the corners ODE reports.
// Contacts on the sides and back, and with the ground, press nothing. A segment is released
// only after `release_steps` steps without contact, so contact jitter does not chatter.
#pragma once

#include <vector>

#include "blocks/services.h"
#include "sim/context.h"

namespace formica::sim {

struct BumperDef {
  bool fitted = true;  // false: RobotServices::bumpers is null
  std::vector<double> segment_angles = {deg(54), deg(27), 0.0, deg(-27), deg(-54)};
  double half_arc = deg(13.5);  // half the spacing: the ring covers +-67.5 degrees
  int release_steps = 2;
};

class Bumpers final : public BumperService {
 public:
  Bumpers(const BumperDef& def, int robot, WorldContext* context);

  int segment_count() const override { return static_cast<int>(segments_.size()); }
  bool pressed(int segment) const override;

  /// Segment whose arc holds `bearing` (rad from the heading, positive left), or -1.
  int segment_at(double bearing) const;

  /// A stuck segment (a jammed switch) reads pressed whatever touches it, from the next
  /// update() on, until it is freed; freed, it is released as after a contact. Throws
  /// std::out_of_range for a segment the ring does not have.
  void set_stuck(int segment, bool stuck);
  bool stuck(int segment) const;
  /// World side: a chassis contact at `point`, seen from the chassis centre and heading.
  void add_contact(Vec2 point, Vec2 chassis_center, double heading);
  /// World side: after a step's contacts, emits press and release events.
  void update();

 private:
  struct Segment {
    bool pressed = false;
    bool touched = false;  // this step
    bool stuck = false;    // a jammed switch: touched at every step
    int quiet_steps = 0;   // steps since the last contact
    Vec2 point;
  };
  BumperDef def_;
  int robot_;
  WorldContext* context_;
  std::vector<Segment> segments_;
  // Whether any segment is touched or pressed: most robots touch nothing most of the
  // time, and update() then skips the segments without reading them.
  bool active_ = false;
};

}  // namespace formica::sim
