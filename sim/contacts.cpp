#include "sim/contacts.h"

namespace formica::sim {

void CollisionEpisodes::update(std::span<const ChassisContact> contacts, int64_t step,
                               WorldContext* context) {
  for (const ChassisContact& c : contacts) {
    const auto [it, fresh] = active_.try_emplace(Key{c.robot, c.other}, Episode{step, c.point});
    it->second.last_step = step;
    if (!fresh) continue;
    WorldEvent e{.t = context->now, .kind = WorldEventKind::CollisionBegan, .robot = c.robot};
    e.other = c.other;
    e.position = c.point;
    context->events.push_back(e);
  }
  for (auto it = active_.begin(); it != active_.end();) {
    if (step - it->second.last_step < gap_steps_) {
      ++it;
      continue;
    }
    WorldEvent e{
        .t = context->now, .kind = WorldEventKind::CollisionEnded, .robot = it->first.robot};
    e.other = it->first.other;
    e.position = it->second.point;
    context->events.push_back(e);
    it = active_.erase(it);
  }
}

}  // namespace formica::sim
