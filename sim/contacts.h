// Collision episodes: the world reports that two bodies touched once per episode, not once
// per step. An episode ends when the pair has not touched for `gap_steps` steps, so a
// robot scraping along a wall or bouncing on contact gives one begin and one end.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "sim/context.h"

namespace formica::sim {

/// One contact point between a robot's chassis and another robot or an obstacle, seen in
/// a step's collision pass. For two robots, `robot` is the lower index.
struct ChassisContact {
  int robot = 0;
  BodyRef other;
  Vec2 point;
};

class CollisionEpisodes {
 public:
  explicit CollisionEpisodes(int gap_steps) : gap_steps_(gap_steps) {}

  /// Opens episodes for new pairs among `contacts` and closes those quiet for too long,
  /// pushing CollisionBegan / CollisionEnded events at the context's time.
  void update(std::span<const ChassisContact> contacts, int64_t step, WorldContext* context);
  /// Number of pairs currently in contact episodes.
  size_t active() const { return active_.size(); }

 private:
  struct Key {
    int robot;
    BodyRef other;
    auto operator<=>(const Key&) const = default;
  };
  struct Episode {
    int64_t last_step;
    Vec2 point;
  };
  int gap_steps_;
  std::map<Key, Episode> active_;  // ordered, so events come out in a fixed order
};

}  // namespace formica::sim
