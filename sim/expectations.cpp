#include "sim/expectations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/geometry.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

std::string metres(double v) {
  return report_number(v) + " m";
}
std::string secs(double v) {
  return report_number(v) + " s";
}

std::string joined(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& s : list) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "(none)" : out;
}

// A bound on a figure: measured <= limit (at_most) or >= limit.
ExpectationResult bound(std::string name, double measured, double limit, bool at_most,
                        const char* unit) {
  ExpectationResult r;
  r.name = std::move(name);
  r.passed = at_most ? measured <= limit : measured >= limit;
  r.relation = at_most ? (r.passed ? "<=" : ">") : (r.passed ? ">=" : "<");
  r.measured = report_number(measured) + unit;
  r.limit = report_number(limit) + unit;
  return r;
}

ExpectationResult no_summary(std::string name) {
  ExpectationResult r;
  r.name = std::move(name);
  r.measured = "not measured";
  r.message = "the run has no summary (it never finished)";
  return r;
}

ExpectationResult clearance(double limit, const RunSummary& s) {
  const double measured = std::min(s.min_robot_clearance, s.min_obstacle_clearance);
  if (std::isinf(measured)) {
    ExpectationResult r;
    r.name = "min_clearance";
    r.passed = true;
    r.measured = "nothing near";
    r.message = "a lone robot in a world without obstacles has nothing to keep clear of";
    return r;
  }
  return bound("min_clearance", measured, limit, false, " m");
}

ExpectationResult formation_error(const char* name, std::optional<double> measured, double limit,
                                  const RunSummary& s) {
  if (!measured) {
    ExpectationResult r;
    r.name = name;
    r.measured = "no samples";
    r.limit = metres(limit);
    r.message = "no robot said a formation_error after steady_after (" + secs(s.steady_after) +
                ") outside the settle_after_switch windows";
    return r;
  }
  ExpectationResult r = bound(name, *measured, limit, true, " m");
  size_t samples = 0;
  for (const auto& p : s.per_robot) samples += p.samples;
  r.message = std::to_string(samples) + " samples after " + secs(s.steady_after);
  return r;
}

ExpectationResult formations(const std::vector<std::string>& expected, const RunMeasures& m) {
  ExpectationResult r;
  r.name = "formations_seen";
  r.passed = m.leader_formations == expected;
  r.measured = joined(m.leader_formations);
  r.relation = r.passed ? "==" : "!=";
  r.limit = joined(expected);
  r.message = "the formations " + m.leader + " announced, in order";
  return r;
}

ExpectationResult reach(const ReachExpectation& e, const RunMeasures::Reach& m,
                        const RunMeasures& run) {
  std::string name = "reach " + e.robot + " (" + report_number(e.x) + ", " + report_number(e.z) +
                     ") within " + metres(e.within) + " by " + secs(e.by);
  if (m.rows == 0) {
    ExpectationResult r;
    r.name = std::move(name);
    r.measured = "no rows";
    r.message = "the run has no trajectory rows of " + e.robot + " from " + secs(e.by) +
                " on (it ended at " + secs(to_seconds(run.last_row)) + ")";
    return r;
  }
  ExpectationResult r = bound(std::move(name), m.farthest, e.within, true, " m");
  r.message = "the largest distance of " + e.robot + " from (" + report_number(e.x) + ", " +
              report_number(e.z) + ") in its rows from " + secs(e.by) + " on";
  return r;
}

int robot_index(const RunMeasures& m, const std::string& name) {
  auto it = std::find(m.robots.begin(), m.robots.end(), name);
  return it == m.robots.end() ? -1 : static_cast<int>(it - m.robots.begin());
}

// One bound of a "during" window over the robots it lists: the worst of them decides.
ExpectationResult window_bound(const WindowExpectation& e, const RunMeasures::Window& w,
                               const RunMeasures& m, const char* key, double limit) {
  const std::string what = std::string(key);
  const bool at_most = what != "min_travel";
  const char* unit = what == "max_speed" ? " m/s" : " m";
  const std::string name = "during " + report_number(e.after) + "-" + report_number(e.by) + " s " +
                           what + (e.robots.empty() ? "" : " of " + joined(e.robots));
  double worst = at_most ? 0.0 : INFINITY;
  std::string who;
  for (size_t i = 0; i < m.robots.size() && i < w.rows.size(); ++i) {
    const bool listed =
        e.robots.empty() || std::count(e.robots.begin(), e.robots.end(), m.robots[i]) > 0;
    if (!listed || w.rows[i] == 0) continue;
    const double v = what == "max_speed" ? w.max_speed[i] : at_most ? w.max_error[i] : w.travel[i];
    if (std::isnan(v)) continue;
    if (who.empty() || (at_most ? v > worst : v < worst)) {
      worst = v;
      who = m.robots[i];
    }
  }
  if (who.empty()) {
    ExpectationResult r;
    r.name = name;
    r.measured = "no rows";
    r.message = "no robot it names has a row with that figure between " + secs(e.after) + " and " +
                secs(e.by);
    return r;
  }
  ExpectationResult r = bound(name, worst, limit, at_most, unit);
  r.message = "the worst is " + who;
  return r;
}

void windows(const Expectations& x, const RunMeasures& m, std::vector<ExpectationResult>& out) {
  for (size_t i = 0; i < x.during.size() && i < m.during.size(); ++i) {
    const WindowExpectation& e = x.during[i];
    if (e.max_formation_error) {
      out.push_back(window_bound(e, m.during[i], m, "max_formation_error", *e.max_formation_error));
    }
    if (e.max_speed) out.push_back(window_bound(e, m.during[i], m, "max_speed", *e.max_speed));
    if (e.min_travel) out.push_back(window_bound(e, m.during[i], m, "min_travel", *e.min_travel));
  }
}

ExpectationResult end_distance(const EndDistanceExpectation& e, const RunMeasures& m) {
  std::string name = "max_distance_at_end from " + e.from;
  const int from = robot_index(m, e.from);
  if (from < 0 || !m.last[static_cast<size_t>(from)]) {
    ExpectationResult r;
    r.name = std::move(name);
    r.measured = "no rows";
    r.message = "the run has no trajectory row of " + e.from;
    return r;
  }
  const Pose& centre = *m.last[static_cast<size_t>(from)];
  double farthest = 0;
  std::string who;
  for (size_t i = 0; i < m.robots.size(); ++i) {
    const bool listed = e.robots.empty()
                            ? static_cast<int>(i) != from
                            : std::count(e.robots.begin(), e.robots.end(), m.robots[i]) > 0;
    if (!listed || !m.last[i]) continue;
    const double d = std::hypot(m.last[i]->x - centre.x, m.last[i]->z - centre.z);
    if (who.empty() || d > farthest) {
      farthest = d;
      who = m.robots[i];
    }
  }
  ExpectationResult r = bound(std::move(name), farthest, e.within, true, " m");
  r.measured += who.empty() ? "" : " (" + who + ")";
  r.message = "the farthest robot from " + e.from + " at " + secs(to_seconds(m.last_row));
  return r;
}

ExpectationResult obstacle_end(const ObstacleEndExpectation& e, const RunMeasures& m) {
  std::string name =
      "obstacle_at_end " + e.obstacle + " (" + report_number(e.x) + ", " + report_number(e.z) + ")";
  auto it = std::find(m.obstacles.begin(), m.obstacles.end(), e.obstacle);
  const size_t i = static_cast<size_t>(it - m.obstacles.begin());
  if (it == m.obstacles.end() || i >= m.obstacle_last.size() || !m.obstacle_last[i]) {
    ExpectationResult r;
    r.name = std::move(name);
    r.measured = "no rows";
    r.message = "the run has no obstacles.csv row of " + e.obstacle +
                " (a static obstacle has none, a removed one none after its removal)";
    return r;
  }
  const Pose& at = *m.obstacle_last[i];
  ExpectationResult r =
      bound(std::move(name), std::hypot(at.x - e.x, at.z - e.z), e.within, true, " m");
  r.message = "the distance of " + e.obstacle + "'s centre from the point at its last row, (" +
              report_number(at.x) + ", " + report_number(at.z) + ")";
  return r;
}

ExpectationResult stopped(const StoppedExpectation& e, const RunMeasures::Stopped& m) {
  ExpectationResult r =
      bound("max_stopped while " + e.while_moving + " moves", m.longest, e.seconds, true, " s");
  if (!m.robot.empty()) r.measured += " (" + m.robot + " from " + secs(to_seconds(m.from)) + ")";
  r.message = "the longest spell a robot stood still (below " + report_number(e.speed) +
              " m/s) while " + e.while_moving + " moved";
  return r;
}

ExpectationResult recovers(const RecoveryExpectation& e, const RunMeasures& m) {
  ExpectationResult r;
  r.name = "formation_recovers " + e.formation + " under " + metres(e.within);
  r.limit = secs(e.by);
  double slowest = 0;
  size_t judged = 0;
  for (const auto& w : m.recoveries) {
    if (!w.judged) continue;
    ++judged;
    if (w.last_over > e.by) {
      r.relation = ">";
      r.measured = "still " + metres(w.worst_late) + " at " + secs(w.last_over) + " after " +
                   secs(to_seconds(w.from));
      r.message = "the largest formation_error later than " + secs(e.by) + " after switching to " +
                  e.formation;
      return r;
    }
    slowest = std::max(slowest, w.last_over);
  }
  r.passed = true;
  r.relation = "<=";
  r.measured = secs(slowest);
  r.message = "the last tick with an error at the bound or over it, after the slowest of the " +
              std::to_string(judged) + " switches to " + e.formation + " that lasted the limit";
  return r;
}

std::string event_name(const char* section, const EventExpectation& e) {
  std::string name = std::string(section) + " " + e.kind;
  for (const auto& [k, v] : e.fields.items()) {
    name += " " + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  }
  if (e.after) name += " after " + secs(*e.after);
  if (e.by) name += " by " + secs(*e.by);
  return name;
}

std::string times_seen(const EventMatches& m) {
  if (m.count == 0) return "never seen";
  const std::string first = secs(to_seconds(*m.first));
  if (m.count == 1) return "seen at " + first;
  return "seen " + std::to_string(m.count) + " times, first at " + first;
}

ExpectationResult event_seen(const EventExpectation& e, const EventMatches& m, bool wanted) {
  ExpectationResult r;
  r.name = event_name(wanted ? "events_seen" : "events_never", e);
  r.passed = wanted ? m.count > 0 : m.count == 0;
  r.measured = times_seen(m);
  return r;
}

ExpectationResult twin_run(const std::string& twin) {
  ExpectationResult r;
  r.name = "filter_improves " + twin;
  r.skipped = true;
  r.measured = "not checked";
  r.message = "compares this run's true formation error with " + twin +
              "'s; tests/sim/paper_scenarios_test.cpp checks it (PaperScenarioExpect); formica "
              "test does not";
  return r;
}

void summary_bounds(const Expectations& x, const RunSummary& s,
                    std::vector<ExpectationResult>& out) {
  if (x.max_collisions) {
    out.push_back(bound("max_collisions", s.collisions, *x.max_collisions, true, ""));
  }
  if (x.min_clearance) out.push_back(clearance(*x.min_clearance, s));
  if (x.max_formation_error) {
    out.push_back(formation_error("max_formation_error", s.error_max, *x.max_formation_error, s));
  }
  if (x.max_formation_rms) {
    out.push_back(formation_error("max_formation_rms", s.error_rms, *x.max_formation_rms, s));
  }
}

void summary_names(const Expectations& x, std::vector<ExpectationResult>& out) {
  if (x.max_collisions) out.push_back(no_summary("max_collisions"));
  if (x.min_clearance) out.push_back(no_summary("min_clearance"));
  if (x.max_formation_error) out.push_back(no_summary("max_formation_error"));
  if (x.max_formation_rms) out.push_back(no_summary("max_formation_rms"));
}

}  // namespace

std::string report_number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string ExpectationResult::text() const {
  std::string s = name + ": " + measured;
  if (!relation.empty()) s += " " + relation;
  if (!limit.empty()) s += " " + limit;
  return s;
}

ExpectationSink::ExpectationSink(const ScenarioSpec& spec) : expect_(spec.expect) {
  measures_.leader = spec.operator_robot;
  if (measures_.leader.empty() && !spec.robots.empty()) {
    measures_.leader = spec.robots.front().def.name;
  }
  measures_.reach.resize(expect_.reach.size());
  measures_.seen.resize(expect_.events_seen.size());
  measures_.never.resize(expect_.events_never.size());
}

void ExpectationSink::begin(const RunHeader& header) {
  measures_.robots.clear();
  for (const auto& r : header.robots) measures_.robots.push_back(r.name);
  measures_.last.assign(measures_.robots.size(), std::nullopt);
  measures_.last_t.assign(measures_.robots.size(), 0);
  measures_.obstacles.clear();
  for (const auto& o : header.obstacles) measures_.obstacles.push_back(o.name);
  measures_.obstacle_last.assign(measures_.obstacles.size(), std::nullopt);
  const size_t n = measures_.robots.size();
  measures_.during.assign(
      expect_.during.size(),
      RunMeasures::Window{std::vector<double>(n, NAN), std::vector<double>(n, 0.0),
                          std::vector<double>(n, 0.0), std::vector<size_t>(n, 0)});
  reach_robot_.clear();
  for (const auto& e : expect_.reach) reach_robot_.push_back(robot_index(measures_, e.robot));
  moving_robot_ =
      expect_.max_stopped ? robot_index(measures_, expect_.max_stopped->while_moving) : -1;
  previous_.assign(n, std::nullopt);
  moved_.assign(n, false);
  still_since_.assign(n, std::nullopt);
  killed_.assign(n, false);
}

void ExpectationSink::still(const TrajectoryRow& row) {
  const auto i = static_cast<size_t>(row.robot);
  std::optional<TrajectoryRow> before = previous_[i];
  previous_[i] = row;
  if (!before || row.t <= before->t) return;
  const double dt = to_seconds(row.t - before->t);
  const double v = std::hypot(row.pose.x - before->pose.x, row.pose.z - before->pose.z) / dt;
  const double w = std::abs(geometry::wrap_angle(row.pose.heading - before->pose.heading)) / dt;
  moved_[i] = v >= expect_.max_stopped->speed || w >= 0.1;
  const bool other_moves = moved_[static_cast<size_t>(moving_robot_)];
  if (row.robot == moving_robot_ || killed_[i] || moved_[i] || !other_moves) {
    still_since_[i].reset();
    return;
  }
  if (!still_since_[i]) still_since_[i] = before->t;
  const double spell = to_seconds(row.t - *still_since_[i]);
  if (spell > measures_.stopped.longest) {
    measures_.stopped = {spell, measures_.robots[i], *still_since_[i]};
  }
}

// The tick gathered so far is complete: the open recovery window notes it.
void ExpectationSink::recovery_tick() {
  if (!tick_ || !window_open_ || !tick_has_error_) return;
  RunMeasures::Recovery& w = measures_.recoveries.back();
  const double since = to_seconds(*tick_ - w.from);
  if (since < 0 || tick_worst_ < expect_.formation_recovers->within) return;
  w.last_over = since;
  if (since > expect_.formation_recovers->by) w.worst_late = std::max(w.worst_late, tick_worst_);
}

// The open window ends at t: judged when it lasted its `by` seconds.
void ExpectationSink::close_window(Time t) {
  if (!window_open_) return;
  RunMeasures::Recovery& w = measures_.recoveries.back();
  w.judged = to_seconds(t - w.from) >= expect_.formation_recovers->by;
  window_open_ = false;
}

void ExpectationSink::announced(const std::string& formation, Time t) {
  if (tick_ && *tick_ < t) recovery_tick();  // that tick is the old formation's last
  close_window(t);
  // A formation re-formed: the first announcement, at the start, is no switch.
  window_open_ =
      measures_.leader_formations.size() > 1 && formation == expect_.formation_recovers->formation;
  if (window_open_) measures_.recoveries.push_back({t, -1, 0, false});
}

void ExpectationSink::summary(const RunSummary& summary) {
  if (expect_.formation_recovers) {
    recovery_tick();
    close_window(measures_.last_row);
  }
  measures_.summary = summary;
}

void ExpectationSink::row(const TrajectoryRow& row) {
  if (row.robot < 0 || static_cast<size_t>(row.robot) >= measures_.last.size()) return;
  const size_t k = static_cast<size_t>(row.robot);
  for (size_t i = 0; i < expect_.during.size(); ++i) {
    const WindowExpectation& e = expect_.during[i];
    if (row.t < from_seconds(e.after) || row.t > from_seconds(e.by)) continue;
    RunMeasures::Window& w = measures_.during[i];
    ++w.rows[k];
    if (!std::isnan(row.formation_error)) {
      w.max_error[k] = std::isnan(w.max_error[k]) ? row.formation_error
                                                  : std::max(w.max_error[k], row.formation_error);
    }
    const auto& before = measures_.last[k];
    if (before && measures_.last_t[k] >= from_seconds(e.after) && row.t > measures_.last_t[k]) {
      const double d = std::hypot(row.pose.x - before->x, row.pose.z - before->z);
      w.travel[k] += d;
      w.max_speed[k] = std::max(w.max_speed[k], d / to_seconds(row.t - measures_.last_t[k]));
    }
  }
  measures_.last[k] = row.pose;
  measures_.last_t[k] = row.t;
  measures_.last_row = row.t;
  if (moving_robot_ >= 0) still(row);
  if (expect_.formation_recovers) {
    if (tick_ && row.t != *tick_) recovery_tick();
    if (!tick_ || row.t != *tick_) {
      tick_ = row.t;
      tick_worst_ = 0;
      tick_has_error_ = false;
    }
    if (!std::isnan(row.formation_error)) {
      tick_worst_ = std::max(tick_worst_, row.formation_error);
      tick_has_error_ = true;
    }
  }
  for (size_t i = 0; i < expect_.reach.size(); ++i) {
    const ReachExpectation& e = expect_.reach[i];
    if (reach_robot_[i] != row.robot || row.t < from_seconds(e.by)) continue;
    RunMeasures::Reach& m = measures_.reach[i];
    m.farthest = std::max(m.farthest, std::hypot(row.pose.x - e.x, row.pose.z - e.z));
    ++m.rows;
  }
}

void ExpectationSink::obstacle(const ObstacleRow& row) {
  if (row.obstacle < 0 || static_cast<size_t>(row.obstacle) >= measures_.obstacle_last.size()) {
    return;
  }
  measures_.obstacle_last[static_cast<size_t>(row.obstacle)] = row.pose;
}

void ExpectationSink::event(const RunEvent& event) {
  if (event.kind() == "formation" && event.json.value("robot", "") == measures_.leader) {
    measures_.leader_formations.push_back(event.json.value("formation", ""));
    if (expect_.formation_recovers) announced(measures_.leader_formations.back(), event.t);
  }
  if (event.kind() == "robot_killed") {
    const int i = robot_index(measures_, event.json.value("robot", ""));
    if (i >= 0 && static_cast<size_t>(i) < killed_.size()) killed_[static_cast<size_t>(i)] = true;
  }
  auto count = [&](const std::vector<EventExpectation>& list, std::vector<EventMatches>& into) {
    for (size_t i = 0; i < list.size(); ++i) {
      if (!event_matches(list[i], event)) continue;
      if (into[i].count++ == 0) into[i].first = event.t;
    }
  };
  count(expect_.events_seen, measures_.seen);
  count(expect_.events_never, measures_.never);
}

bool event_matches(const EventExpectation& e, const RunEvent& event) {
  if (event.kind() != e.kind) return false;
  const double t = to_seconds(event.t);
  if ((e.after && t < *e.after) || (e.by && t > *e.by)) return false;
  for (const auto& [key, want] : e.fields.items()) {
    auto got = event.json.find(key);
    if (got == event.json.end()) return false;
    if (key == "message" && want.is_string() && got->is_string()) {
      if (got->get<std::string>().find(want.get<std::string>()) == std::string::npos) return false;
    } else if (want.is_number() && got->is_number()) {
      if (want.get<double>() != got->get<double>()) return false;
    } else if (want != *got) {
      return false;
    }
  }
  return true;
}

std::vector<ExpectationResult> check_expectations(const Expectations& x, const RunMeasures& m) {
  std::vector<ExpectationResult> out;
  if (!x.declared) return out;
  if (m.summary) {
    summary_bounds(x, *m.summary, out);
  } else {
    summary_names(x, out);
  }
  if (!x.formations_seen.empty()) out.push_back(formations(x.formations_seen, m));
  for (size_t i = 0; i < x.reach.size() && i < m.reach.size(); ++i) {
    out.push_back(reach(x.reach[i], m.reach[i], m));
  }
  for (const auto& e : x.max_distance_at_end) out.push_back(end_distance(e, m));
  for (const auto& e : x.obstacle_at_end) out.push_back(obstacle_end(e, m));
  windows(x, m, out);
  if (x.max_stopped) out.push_back(stopped(*x.max_stopped, m.stopped));
  if (x.formation_recovers) out.push_back(recovers(*x.formation_recovers, m));
  for (size_t i = 0; i < x.events_seen.size() && i < m.seen.size(); ++i) {
    out.push_back(event_seen(x.events_seen[i], m.seen[i], true));
  }
  for (size_t i = 0; i < x.events_never.size() && i < m.never.size(); ++i) {
    out.push_back(event_seen(x.events_never[i], m.never[i], false));
  }
  if (m.summary) {
    out.push_back(bound("max_faults", m.summary->faults, x.max_faults, true, ""));
  } else {
    out.push_back(no_summary("max_faults"));
  }
  if (x.filter_improves) out.push_back(twin_run(*x.filter_improves));
  return out;
}

}  // namespace formica::sim
