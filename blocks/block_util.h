// Small helpers shared by the block families: finiteness checks (no block passes NaN or
// infinity on silently), elapsed time, and parameter checks at setup.
#pragma once

#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

#include "engine/block/block.h"

namespace formica::blocks {

/// Checks every present input; on the first non-finite one raises `code` naming the port
/// and returns false, so that the block emits nothing. The engine already refuses to send a
/// non-finite value on a wire (value.non_finite at the producer), so this is an assertion of
/// that invariant, compiled in FORMICA_CHECKED builds only.
inline bool inputs_finite([[maybe_unused]] FireContext& c, [[maybe_unused]] std::string_view code) {
#if defined(FORMICA_CHECKED) && FORMICA_CHECKED
  return c.inputs_finite(code);
#else
  // Elsewhere the engine's guarantee stands: FireContext::emit never lets a non-finite value
  // onto a wire (docs/semantics.md rule 10), so every input is finite by construction and
  // this check would cost a scan of the inputs on every firing of every block.
  return true;
#endif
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
inline bool emit_finite(FireContext& c, Out<double> output, double v, std::string_view code) {
  if (!std::isfinite(v)) [[unlikely]] {
    result_not_finite(c, v, code);
    return false;
  }
  c.emit(output, v);
  return true;
}

/// Raises `code` for results that overflowed; for blocks computing several outputs, which
/// check all of them before emitting any.
inline void fault_result(FireContext& c, std::string_view code) {
  c.fault(code, "result is not finite: the inputs are too large");
}

/// Elapsed seconds since `then`, in the block's current wave.
inline double seconds_since(const FireContext& c, Time then) {
  return to_seconds(c.now().t - then);
}

/// A load-time error about a parameter (E032 "parameter out of range" and friends).
template <class T>
bool param_error(SetupContext& s, Param<T> p, std::string_view code, std::string message,
                 std::string hint = {}) {
  SourceLoc loc = s.param_loc(p);
  s.error(code, std::move(message), std::move(hint), &loc);
  return false;
}

}  // namespace formica::blocks
