// Checking a scenario's "expect" section against what a run measured: the one mechanism
// behind `formica test` and PaperScenarioExpect.MeetsItsExpectations, so the two cannot
// disagree. The expectations are docs/runs.md's "expect" keys (sim/scenario.h).
//
//   ExpectationSink measure(spec);          // keeps only what the expectations need
//   runner.add_sink(measure);
//   runner.run();
//   runner.finish();
//   for (const auto& r : check_expectations(spec.expect, measure.measures()))
//     std::cout << (r.passed ? "ok   " : "FAIL ") << r.text() << "\n";
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/run_sink.h"
#include "sim/scenario.h"

namespace formica::sim {

/// How many events matched one "events_seen" or "events_never" entry, and the first time.
struct EventMatches {
  size_t count = 0;
  std::optional<Time> first;
};

/// Everything a run measured that its expectations read: the summary, and what a sink has
/// to see while the run goes (ExpectationSink). Fixed in size but for the leader's
/// formation sequence, which grows with the switches only.
struct RunMeasures {
  std::vector<std::string> robots;  // by index, as RunHeader::robots
  std::string leader;               // whose formations "formations_seen" reads
  std::optional<RunSummary> summary;
  struct Reach {
    double farthest = 0;  // m from the point, over the rows from `by` on
    size_t rows = 0;
  };
  std::vector<Reach> reach;                        // parallel to Expectations::reach
  std::vector<std::optional<Pose>> last;           // each robot's pose at its last row
  std::vector<Time> last_t;                        // and that row's time
  std::vector<std::string> obstacles;              // by index, as RunHeader::obstacles
  std::vector<std::optional<Pose>> obstacle_last;  // each movable one's last obstacles.csv row
  /// One "during" window, per robot (by index): what its rows in the window showed.
  struct Window {
    std::vector<double> max_error;  // m; NaN: no row with an error
    std::vector<double> max_speed;  // m/s
    std::vector<double> travel;     // m
    std::vector<size_t> rows;
  };
  std::vector<Window> during;  // parallel to Expectations::during
  Time last_row = 0;           // time of the last row
  std::vector<std::string> leader_formations;
  struct Stopped {
    double longest = 0;  // s, the longest spell of standing still while the other moved
    std::string robot;   // whose
    Time from = 0;       // when that spell began
  };
  Stopped stopped;  // for "max_stopped"
  struct Recovery {
    Time from = 0;          // the announcement
    double last_over = -1;  // s after it, the last tick with an error at or over the bound
    double worst_late = 0;  // m, the largest error later than `by` after it
    bool judged = false;    // the window lasted `by` s (no switch or end of run before)
  };
  std::vector<Recovery> recoveries;  // for "formation_recovers", one per announcement
  std::vector<EventMatches> seen;    // parallel to Expectations::events_seen
  std::vector<EventMatches> never;   // parallel to Expectations::events_never
};

/// Keeps, while a scenario runs, what its expectations need (RunMeasures), and nothing
/// that grows with the run's length. The spec must outlive the sink.
class ExpectationSink : public RunSink {
 public:
  explicit ExpectationSink(const ScenarioSpec& spec);
  void begin(const RunHeader& header) override;
  void row(const TrajectoryRow& row) override;
  void obstacle(const ObstacleRow& row) override;
  void event(const RunEvent& event) override;
  void summary(const RunSummary& summary) override;

  const RunMeasures& measures() const { return measures_; }

 private:
  void still(const TrajectoryRow& row);
  void recovery_tick();
  void close_window(Time t);
  void announced(const std::string& formation, Time t);

  const Expectations& expect_;
  RunMeasures measures_;
  std::vector<int> reach_robot_;  // parallel to Expectations::reach; -1 for none
  // "max_stopped": per robot, its previous row, whether it moved then, since when it stands
  // still while the other moves, and whether it was killed.
  int moving_robot_ = -1;
  std::vector<std::optional<TrajectoryRow>> previous_;
  std::vector<bool> moved_;
  std::vector<std::optional<Time>> still_since_;
  std::vector<bool> killed_;
  // "formation_recovers": the tick being gathered and its largest formation error.
  std::optional<Time> tick_;
  double tick_worst_ = 0;
  bool tick_has_error_ = false;
  bool window_open_ = false;
};

/// Whether an event matches an "events_seen"/"events_never" entry: its kind, each field
/// given (a message contains the text given), and its time within after and by.
bool event_matches(const EventExpectation& e, const RunEvent& event);

/// The outcome of one expectation. text() is the report line without its verdict:
/// "max_formation_error: 0.31 m > 0.25 m", "events_never collision: seen 2 times, first at
/// 14.3 s".
struct ExpectationResult {
  std::string name;  // "max_collisions", "reach r1 (3, 4) within 0.1 m by 20 s"
  bool passed = false;
  bool skipped = false;  // not checked here (message says where it is)
  std::string measured;  // "0.31 m"
  std::string relation;  // between measured and limit as they are: "<=", ">", "==", ...
  std::string limit;     // "0.25 m"; empty when the name says it all
  std::string message;   // why it failed, or a note

  std::string text() const;
};

/// Every declared expectation, in the order docs/runs.md lists the keys; empty when the
/// scenario declares none (Expectations::declared). A run without a summary (never
/// finished) fails every expectation that reads it.
std::vector<ExpectationResult> check_expectations(const Expectations& expect,
                                                  const RunMeasures& measured);

/// A number as reports print it: at most four decimals, no trailing zeros ("0.166", "3").
std::string report_number(double v);

}  // namespace formica::sim
