// Deterministic random sources for sensor noise. Each sensor owns one, seeded from
// (world seed, robot index, service id), so adding a robot or a sensor never shifts the
// noise another sensor sees (docs/world.md, "Sensors"; docs/semantics.md, rule 9).
#pragma once

#include <cstdint>
#include <random>

namespace formica::sim {

/// Which service a random stream belongs to; part of its seed, so never renumber these.
enum class ServiceId : uint64_t {
  Drive = 1,
  Gps = 2,
  Compass = 3,
  Laser = 4,
  Bumpers = 5,
  Odometry = 6,
};

/// Seed for one robot's service, mixed with SplitMix64 so that nearby inputs give
/// unrelated streams.
uint64_t derive_seed(uint64_t world_seed, int robot, ServiceId service);

/// mt19937_64 plus our own Box-Muller transform: std::normal_distribution is not
/// specified bit for bit, so two standard libraries would give different runs.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0) : engine_(seed) {}

  /// Uniform in (0, 1]: never 0, so log() in normal() is finite.
  double uniform();
  /// Standard normal deviate (mean 0, sigma 1).
  double normal();
  /// Normal deviate with the given sigma; sigma == 0 draws nothing, so a noise-free
  /// sensor leaves the stream untouched.
  double normal(double sigma) { return sigma == 0 ? 0.0 : sigma * normal(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace formica::sim
