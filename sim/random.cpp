#include "sim/random.h"

#include <cmath>
#include <numbers>

namespace formica::sim {

namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

uint64_t derive_seed(uint64_t world_seed, int robot, ServiceId service) {
  uint64_t h = splitmix64(world_seed);
  h = splitmix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(robot)));
  return splitmix64(h ^ static_cast<uint64_t>(service));
}

double Rng::uniform() {
  // 53 random bits, shifted by one so the result lies in (0, 1].
  return static_cast<double>((engine_() >> 11) + 1) * 0x1.0p-53;
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double theta = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(theta);
  has_spare_ = true;
  return r * std::cos(theta);
}

}  // namespace formica::sim
