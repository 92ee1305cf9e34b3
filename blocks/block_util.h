// Small helpers shared by the block families: finiteness checks (no block passes NaN or
// infinity on silently), reading records, elapsed time, and parameter checks at setup.
#pragma once

#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

#include "blocks/geometry.h"
#include "engine/block/block.h"

namespace formica::blocks {

/// Every number inside a value (record fields and list items included) is finite.
inline bool value_finite(const Value& v) {
  return v.finite();
}

/// Checks every present input; on the first non-finite one raises `code` naming the port
/// and returns false, so that the block emits nothing. The engine already refuses to send a
/// non-finite value on a wire (value.non_finite at the producer), so this is an assertion of
/// that invariant in debug builds only.
inline bool inputs_finite(FireContext& c, std::string_view code) {
#ifdef NDEBUG
  // Release builds rely on the engine: FireContext::emit never lets a non-finite value
  // onto a wire (docs/semantics.md rule 10), so every input is finite by construction and
  // this check would cost a scan of the inputs on every firing of every block.
  (void)c;
  (void)code;
#else
  for (int i = 0; i < c.input_count(); ++i) {
    if (c.has(i) && !value_finite(c.in(i))) {
      const auto& ports = c.instance().schedule->meta[c.block_index()].inputs;
      c.fault(code,
              "input '" + ports[static_cast<size_t>(i)].name + "' is not finite: " + c.in(i).str());
      return false;
    }
  }
#endif
  return true;
}

inline bool all_finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

/// Emits a number if it is finite; otherwise raises `code` (the inputs were finite, so the
/// computation overflowed) and emits nothing.
[[gnu::cold, gnu::noinline]] inline void result_not_finite(FireContext& c, double v,
                                                           std::string_view code) {
  c.fault(code, "result is not finite (" + Value(v).str() + ")");
}
inline bool emit_finite(FireContext& c, int output, double v, std::string_view code) {
  if (!std::isfinite(v)) [[unlikely]] {
    result_not_finite(c, v, code);
    return false;
  }
  c.emit_number(output, v);
  return true;
}

/// Raises `code` for results that overflowed; for blocks computing several outputs, which
/// check all of them before emitting any.
inline void fault_result(FireContext& c, std::string_view code) {
  c.fault(code, "result is not finite: the inputs are too large");
}

inline geometry::Vec2 vec2_of(const Value& v) {
  return {v.field(0).as_number(), v.field(1).as_number()};
}
inline Value value_of(geometry::Vec2 v) {
  return Value::vec2(v.x, v.z);
}

/// Elapsed seconds since `then`, in the block's current wave.
inline double seconds_since(const FireContext& c, Time then) {
  return to_seconds(c.now().t - then);
}

/// A load-time error about parameter i (E032 "parameter out of range" and friends).
inline bool param_error(SetupContext& s, int i, std::string_view code, std::string message,
                        std::string hint = {}) {
  SourceLoc loc = s.param_loc(i);
  s.error(code, std::move(message), std::move(hint), &loc);
  return false;
}

}  // namespace formica::blocks
