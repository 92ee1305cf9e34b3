// What `formica run` shows on stderr while it runs (docs/cli.md, "Progress, --quiet and
// --verbose"), and how it stops on SIGINT or SIGTERM (docs/runs.md).
//
//   StopSignals signals;                        // SIGINT and SIGTERM caught from here
//   RunConsole console(err, runner, {.progress = true, .rewrite = true});
//   runner.add_sink(console);                   // stops the runner when a signal came
//   runner.run();
//   console.clear();                            // the progress line is gone
//   return signals.received() ? StopSignals::exit_code(signals.received()) : kExitOk;
#pragma once

#include <chrono>
#include <csignal>
#include <iosfwd>
#include <string>

#include "sim/run_sink.h"
#include "sim/runner.h"

namespace formica::cli {

/// Catches SIGINT and SIGTERM while it lives, with sigaction; the handler only stores the
/// signal's number (an atomic store, async-signal-safe). The destructor puts the previous
/// handlers back. One at a time.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// The first signal caught since construction (SIGINT or SIGTERM), or 0.
  static int received();
  /// What a run stopped by `signal` exits with: 128 + its number (130, 143).
  static int exit_code(int signal);

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

struct ConsoleOptions {
  bool progress = false;  // the progress line
  bool rewrite = true;    // rewrite it in place with \r (a terminal), or a line each second
  bool verbose = false;   // every event as it happens
};

/// A sink for the person watching: the progress line ("t = 12.3 / 70.0 s  ×41.2 real time
/// 1.4 s left"), at most ten times a wall second; the events, with verbose; and the stop
/// when StopSignals caught one. It reads only what the rows carry and the wall clock, so
/// the run's results do not depend on it.
class RunConsole : public sim::RunSink {
 public:
  RunConsole(std::ostream& err, sim::ScenarioRunner& runner, ConsoleOptions options);

  void begin(const sim::RunHeader& header) override;
  void row(const sim::TrajectoryRow& row) override;
  void event(const sim::RunEvent& event) override;
  /// On a terminal, erases the line; in a log, writes the last one (the time reached and
  /// the run's real-time factor), so that even a run shorter than a second leaves one.
  void end() override;

  /// Erases the progress line, if one is showing.
  void clear();
  /// The line for simulated `t` of `duration`, `wall` seconds after the start.
  static std::string progress_line(double t, double duration, double wall);

 private:
  using Clock = std::chrono::steady_clock;
  void show(double t);

  std::ostream& err_;
  sim::ScenarioRunner& runner_;
  ConsoleOptions options_;
  double duration_ = 0;
  Time last_t_ = -1;
  double shown_t_ = -1;  // the time of the last line written
  Clock::time_point start_;
  Clock::time_point next_show_;
  bool showing_ = false;
};

}  // namespace formica::cli
