#include "cli/run_console.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace formica::cli {

namespace {

// Written by the handler, read by the run: a lock-free atomic is async-signal-safe.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void remember_signal(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal, std::memory_order_relaxed);
}

// On a terminal the line is rewritten ten times a second; in a log, once a second is plenty.
constexpr auto kTerminalInterval = std::chrono::milliseconds(100);
constexpr auto kLogInterval = std::chrono::seconds(1);

// "\r" to the line's start, then erase to its end (ANSI, which every terminal reads).
constexpr const char* kEraseLine = "\r\x1b[K";

std::string format(const char* pattern, double a, double b = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, pattern, a, b);
  return buf;
}

std::string time_left(double seconds) {
  if (seconds < 60) return format("%.1f s left", seconds);
  const double minutes = std::floor(seconds / 60);
  return format("%.0f min %02.0f s left", minutes, std::floor(seconds - 60 * minutes));
}

}  // namespace

StopSignals::StopSignals() {
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = remember_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a write to a file or a pipe is not cut short
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

int StopSignals::received() {
  return g_signal.load(std::memory_order_relaxed);
}

int StopSignals::exit_code(int signal) {
  return 128 + signal;
}

RunConsole::RunConsole(std::ostream& err, sim::ScenarioRunner& runner, ConsoleOptions options)
    : err_(err), runner_(runner), options_(options) {}

void RunConsole::begin(const sim::RunHeader& header) {
  duration_ = to_seconds(header.duration);
  start_ = Clock::now();
  next_show_ = start_ + kTerminalInterval;
}

void RunConsole::row(const sim::TrajectoryRow& row) {
  if (StopSignals::received() != 0) runner_.request_stop();
  if (!options_.progress || row.t == last_t_) return;  // one look at the clock a tick
  last_t_ = row.t;
  // The first line at the first tick after the start, so that every run shows one.
  if (Clock::now() >= next_show_ || (shown_t_ < 0 && row.t > 0)) show(to_seconds(row.t));
}

void RunConsole::event(const sim::RunEvent& event) {
  if (!options_.verbose) return;
  clear();
  err_ << "event " << event.json.dump() << "\n";
  err_.flush();
}

void RunConsole::end() {
  if (options_.progress && !options_.rewrite && last_t_ >= 0 && to_seconds(last_t_) != shown_t_) {
    show(to_seconds(last_t_));
  }
  clear();
}

void RunConsole::clear() {
  if (!showing_) return;
  err_ << kEraseLine;
  err_.flush();
  showing_ = false;
}

void RunConsole::show(double t) {
  const auto now = Clock::now();
  const double wall = std::chrono::duration<double>(now - start_).count();
  const std::string line = progress_line(t, duration_, wall);
  shown_t_ = t;
  if (options_.rewrite) {
    err_ << kEraseLine << line;
    showing_ = true;
  } else {
    err_ << line << "\n";
  }
  err_.flush();
  next_show_ = now + (options_.rewrite ? kTerminalInterval : kLogInterval);
}

std::string RunConsole::progress_line(double t, double duration, double wall) {
  std::string line = format("t = %.1f / %.1f s", t, duration);
  if (wall <= 0 || t <= 0) return line;
  const double factor = t / wall;
  line += format("  \u00d7%.1f real time", factor);
  line += "  " + time_left(std::max(0.0, duration - t) / factor);
  return line;
}

}  // namespace formica::cli
