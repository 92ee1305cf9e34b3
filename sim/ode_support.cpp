#include "sim/ode_support.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <mutex>

namespace formica::sim::ode {

namespace {

// ODE's code for "LCP internal error": the Dantzig solver met a degenerate pivot (typically
// a friction row bounded by a zero normal force when two boxes meet face to face), zeroed
// the remaining rows for that step and carried on. It is benign and deterministic, but it
// would print on every such step, so it is counted instead.
constexpr int kLcpMessage = 3;
std::atomic<int64_t> g_lcp_messages{0};

void on_message(int code, const char* msg, va_list ap) {
  if (code == kLcpMessage) {
    g_lcp_messages.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::fprintf(stderr, "ODE Message %d: ", code);
  std::vfprintf(stderr, msg, ap);
  std::fputc('\n', stderr);
}

}  // namespace

void ensure_initialized() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(&on_message);
  });
  // ODE's thread data is per thread; without it, collision on a new thread may touch
  // unallocated caches.
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

int64_t lcp_messages() {
  return g_lcp_messages.load(std::memory_order_relaxed);
}

}  // namespace formica::sim::ode
