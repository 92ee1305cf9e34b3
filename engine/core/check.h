// FORMICA_ASSERT: an invariant of ours, checked in a FORMICA_CHECKED build (the Debug build
// that test.sh runs the suite with) and compiled out otherwise. Misuse of the public API by
// a caller is not an assertion: it throws, in every build (see engine/README.md).
#pragma once

namespace formica {

/// Prints where the invariant broke and aborts: an assertion is a bug of ours, never a
/// condition to recover from.
[[noreturn]] void assertion_failed(const char* condition, const char* message, const char* file,
                                   int line);

}  // namespace formica

#if defined(FORMICA_CHECKED) && FORMICA_CHECKED
#define FORMICA_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0)      \
               : ::formica::assertion_failed(#condition, message, __FILE__, __LINE__))
#else
#define FORMICA_ASSERT(condition, message) static_cast<void>(0)
#endif
