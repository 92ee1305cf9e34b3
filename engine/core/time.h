// Simulated time: integer nanoseconds, so that periods add up exactly and runs repeat.
#pragma once

#include <cmath>
#include <cstdint>

namespace formica {

using Time = int64_t;
constexpr Time kNanosecond = 1;
constexpr Time kMillisecond = 1'000'000;
constexpr Time kSecond = 1'000'000'000;

/// The longest time a scenario or case file may name (about 11.6 days): the loaders refuse a
/// time past it with a coded diagnostic instead of overflowing the nanosecond clock.
inline constexpr double kMaxFileSeconds = 1e6;

inline Time from_seconds(double s) {
  return static_cast<Time>(std::llround(s * 1e9));
}
inline double to_seconds(Time t) {
  return static_cast<double>(t) / 1e9;
}

/// Superdense time: events at the same instant are ordered by microstep.
struct Instant {
  Time t = 0;
  uint32_t microstep = 0;
  auto operator<=>(const Instant&) const = default;
};

}  // namespace formica
