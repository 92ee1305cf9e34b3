// Obstacles: boxes and upright cylinders standing on the ground, either static (a geom with
// no body: it never moves) or movable (a rigid body with mass and friction that robots can
// push).
#pragma once

#include <string>

#include "sim/geometry2d.h"
#include "sim/types.h"

struct dxBody;
struct dxGeom;
struct dxSpace;
struct dxWorld;

namespace formica::sim {

enum class ObstacleShape : uint8_t { Box, Cylinder };

struct ObstacleDef {
  std::string name;
  ObstacleShape shape = ObstacleShape::Box;
  // Box: `length` along the obstacle's heading (its local +Z), `width` across it.
  double length = 1;
  double width = 1;
  double height = 1;
  double radius = 0.5;   // cylinder
  Pose pose;             // centre of the base; heading turns a box
  double elevation = 0;  // base above the ground (m); a floating static beam, say
  bool movable = false;
  double mass = 20;       // kg, movable only
  double friction = 0.6;  // Coulomb coefficient, combined with the other side's by sqrt(a b)
};

/// Empty if the definition is usable, else what is wrong with it.
std::string validate(const ObstacleDef& def);

/// One obstacle's ODE objects. World owns these in slots addressed by ObstacleId.
class Obstacle {
 public:
  Obstacle(const ObstacleDef& def, uint32_t slot, uint32_t generation, dxWorld* world,
           dxSpace* space);
  ~Obstacle();
  Obstacle(const Obstacle&) = delete;
  Obstacle& operator=(const Obstacle&) = delete;

  ObstacleId id() const { return {slot_, generation_}; }
  const ObstacleDef& def() const { return def_; }
  /// Current pose of the base centre (a pushed obstacle has moved).
  Pose pose() const;
  Footprint footprint() const;
  /// Teleports to `pose` and stops it moving.
  void move_to(Pose pose);
  dxBody* body() const { return body_; }
  dxGeom* geom() const { return geom_; }

 private:
  void place(Pose pose);

  ObstacleDef def_;
  uint32_t slot_;
  uint32_t generation_;
  dxBody* body_ = nullptr;  // null for a static obstacle
  dxGeom* geom_ = nullptr;
};

}  // namespace formica::sim
