// Real VPL programs, imported and run: each does what its author wrote (docs/vpl-import.md,
// "The corpus"), read from the run's trajectory.csv and events.jsonl. The corpus is third-party
// and read from ../shared/vpl-corpus at test time only; these tests skip when it is absent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "scenario_edits.h"
#include "vpl/import.h"

namespace formica::vpl {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path corpus_dir() {
  if (const char* env = std::getenv("FORMICA_VPL_CORPUS"); env && *env) return env;
  return FORMICA_VPL_CORPUS;
}

struct Row {
  double t, x, z, heading, left, right;
};

struct RunResult {
  fs::path dir;
  std::vector<Row> rows;
  std::vector<json> events;
  json summary;
  std::string out;  // what `formica run` printed
};

// The first row of the trajectory at or after `t`, else the last.
const Row& row_at(const RunResult& r, double t) {
  for (const auto& row : r.rows) {
    if (row.t >= t) return row;
  }
  return r.rows.back();
}

// The project imported into a fresh folder; nullopt (and the test skipped) without a corpus.
std::optional<fs::path> import(const std::string& project) {
  fs::path src = corpus_dir() / project;
  if (!fs::exists(src)) return std::nullopt;
  fs::path dir =
      fs::temp_directory_path() / ("formica-vplrun-" + project + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Diagnostics diags;
  auto p = import_project(src.string(), diags);
  EXPECT_TRUE(p.has_value()) << format_diagnostics(diags);
  if (!p) return std::nullopt;
  for (const auto& [path, text] : p->files) {
    fs::create_directories((dir / path).parent_path());
    std::ofstream(dir / path, std::ios::binary) << text;
  }
  return dir;
}

std::string scenario_of(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().string().ends_with(".scenario.json")) return e.path().string();
  }
  return {};
}

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The scenario (edited by `edit`) run headless for `duration` seconds.
RunResult run_scenario(const fs::path& dir, double duration,
                       const std::function<void(json&)>& edit = {}) {
  RunResult r{dir};
  std::string file = scenario_of(dir);
  EXPECT_FALSE(file.empty()) << "no scenario in " << dir;
  json s = json::parse(std::ifstream(file));
  if (edit) edit(s);
  std::ofstream(file) << s.dump(2);
  std::ostringstream out, err;
  int code = cli::run_command_line({"run", file, "--out", (dir / "out").string(), "--duration",
                                    std::to_string(duration), "--no-report", "-q"},
                                   out, err);
  EXPECT_EQ(code, cli::kExitOk) << err.str();
  auto csv = lines(dir / "out/trajectory.csv");
  for (size_t i = 1; i < csv.size(); ++i) {
    Row row{};
    std::string robot;
    std::istringstream f(csv[i]);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(f, cell, ',')) cells.push_back(cell);
    row = {std::stod(cells[0]), std::stod(cells[2]), std::stod(cells[3]),
           std::stod(cells[4]), std::stod(cells[5]), std::stod(cells[6])};
    r.rows.push_back(row);
  }
  for (const auto& l : lines(dir / "out/events.jsonl")) r.events.push_back(json::parse(l));
  r.summary = json::parse(std::ifstream(dir / "out/summary.json"));
  return r;
}

double wrap(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a <= -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

// The path as straight legs (their lengths, m) and turns in place (degrees, positive left)
// between them.
struct Path {
  std::vector<double> legs, turns;
};
Path legs_and_turns(const std::vector<Row>& rows) {
  Path p;
  double leg = 0, turn = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    double dt = rows[i].t - rows[i - 1].t;
    double d = std::hypot(rows[i].x - rows[i - 1].x, rows[i].z - rows[i - 1].z);
    double dh = wrap(rows[i].heading - rows[i - 1].heading);
    bool turning = std::abs(dh) / dt > 0.3 && d / dt < 0.05;
    bool moving = d / dt > 0.05 && !turning;
    if (!turning && std::abs(turn) > 0) {
      if (std::abs(turn) > 0.35) p.turns.push_back(turn * 180 / std::numbers::pi);
      turn = 0;
    }
    if (!moving && leg > 0) {
      if (leg > 0.05) p.legs.push_back(leg);
      leg = 0;
    }
    if (turning) turn += dh;
    if (moving) leg += d;
  }
  if (leg > 0.05) p.legs.push_back(leg);
  if (std::abs(turn) > 0.35) p.turns.push_back(turn * 180 / std::numbers::pi);
  return p;
}

std::string show(const std::vector<double>& v) {
  std::string s;
  for (double d : v) s += std::to_string(d) + " ";
  return s;
}

#define IMPORT_OR_SKIP(dir, project)                                   \
  auto dir##_opt = import(project);                                    \
  if (!dir##_opt) GTEST_SKIP() << "no VPL corpus at " << corpus_dir(); \
  const fs::path& dir = *dir##_opt

// Lab4-DrawSquare: four turns of about 90 degrees, sides within 10 % of each other, and the
// path closes.
TEST(VplPrograms, DrawSquareDrivesASquare) {
  IMPORT_OR_SKIP(dir, "Lab4-DrawSquare");
  RunResult r = run_scenario(dir, 30);
  Path p = legs_and_turns(r.rows);
  ASSERT_EQ(p.turns.size(), 4u) << show(p.turns);
  for (double t : p.turns) EXPECT_NEAR(std::abs(t), 90, 9) << show(p.turns);
  ASSERT_EQ(p.legs.size(), 4u) << show(p.legs);
  auto [lo, hi] = std::minmax_element(p.legs.begin(), p.legs.end());
  EXPECT_LE(*hi, *lo * 1.1) << show(p.legs);
  const Row& end = r.rows.back();
  EXPECT_LT(std::hypot(end.x - r.rows.front().x, end.z - r.rows.front().z), 0.3);
  EXPECT_EQ(r.summary["collisions"], 0);
}

// DriveInTriangle: three turns of about 120 degrees, through its custom activity and the
// wait-for-drive-completion service.
TEST(VplPrograms, DriveInTriangleTurnsThreeTimesBy120Degrees) {
  IMPORT_OR_SKIP(dir, "DriveInTriangle");
  RunResult r = run_scenario(dir, 30);
  Path p = legs_and_turns(r.rows);
  ASSERT_EQ(p.turns.size(), 3u) << show(p.turns);
  for (double t : p.turns) EXPECT_NEAR(std::abs(t), 120, 10) << show(p.turns);
  EXPECT_EQ(p.legs.size(), 3u) << show(p.legs);
}

// Lab2-DriveInArcs: a SetTimer of 5 s ends each arc; the next turns the other way
// (TurnRight = !TurnRight) on a radius 1.1 times larger, so the inner wheel's power
// (R - 0.5) / (R + 0.5), from its custom activity, grows while the outer wheel stays at 1.
TEST(VplPrograms, DriveInArcsChangesItsArcAtEveryTimerFiring) {
  IMPORT_OR_SKIP(dir, "Lab2-DriveInArcs");
  RunResult r = run_scenario(dir, 21);
  std::vector<Row> arcs{r.rows.front()};
  for (size_t i = 1; i < r.rows.size(); ++i) {
    if (std::abs(r.rows[i].right - r.rows[i - 1].right) > 1e-6) arcs.push_back(r.rows[i]);
  }
  ASSERT_GE(arcs.size(), 4u);
  for (size_t i = 1; i < arcs.size(); ++i) {
    EXPECT_NEAR(arcs[i].t - arcs[i - 1].t, 5.0, 0.2) << i;
    EXPECT_DOUBLE_EQ(std::max(arcs[i].left, arcs[i].right), 1.0) << i;
    EXPECT_GT(std::min(arcs[i].left, arcs[i].right), std::min(arcs[i - 1].left, arcs[i - 1].right))
        << i;
    EXPECT_NE(arcs[i].left > arcs[i].right, arcs[i - 1].left > arcs[i - 1].right) << i;
  }
  // The radius behind each inner power: 1 m at first, then 1.1 times the last.
  for (size_t i = 0; i < 3; ++i) {
    double inner = std::min(arcs[i].left, arcs[i].right);
    EXPECT_NEAR(0.5 * (1 + inner) / (1 - inner), std::pow(1.1, static_cast<double>(i)), 0.01) << i;
  }
}

// QuadraticEquation (no robot): the roots it reports for the answers its prompts get.
TEST(VplPrograms, QuadraticEquationReportsTheRootsOfItsAnswers) {
  IMPORT_OR_SKIP(dir, "QuadraticEquation");
  std::ofstream(dir / "answers.jsonl") << R"({"t": 0, "kind": "answer", "text": "2"}
{"t": 0, "kind": "answer", "text": "-3"}
{"t": 0, "kind": "answer", "text": "1"}
)";
  std::ostringstream out, err;
  int code = cli::run_command_line({"run", (dir / "quadratic_equation.diagram.json").string(),
                                    "--inputs", (dir / "answers.jsonl").string()},
                                   out, err);
  ASSERT_EQ(code, cli::kExitOk) << err.str();
  // 2x^2 - 3x + 1 = 0 has the roots 1 and 0.5.
  EXPECT_NE(out.str().find("= 1\n"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("= 0.5"), std::string::npos) << out.str();
}

// VPLTutorial3 (no robot): its custom activity counts to ten and says every number.
TEST(VplPrograms, VplTutorial3CountsToTen) {
  IMPORT_OR_SKIP(dir, "VPLTutorial3");
  std::ostringstream out, err;
  int code = cli::run_command_line({"run", (dir / "VPLTutorial3.diagram.json").string()}, out, err);
  ASSERT_EQ(code, cli::kExitOk) << err.str();
  EXPECT_NE(out.str().find("\"The number is 10\""), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("\"The number is 11\""), std::string::npos) << out.str();
}

// VplExplorer: with its gamepad idle it wanders the arena on its laser for 60 s and never
// touches a wall.
TEST(VplPrograms, VplExplorerWandersWithoutTouchingAWall) {
  IMPORT_OR_SKIP(dir, "VplExplorer");
  RunResult r = run_scenario(dir, 60);
  EXPECT_EQ(r.summary["collisions"], 0);
  double travelled = 0;
  for (size_t i = 1; i < r.rows.size(); ++i) {
    travelled += std::hypot(r.rows[i].x - r.rows[i - 1].x, r.rows[i].z - r.rows[i - 1].z);
  }
  EXPECT_GT(travelled, 5.0);
}

// The joystick programs: the operator's axes drive the wheels as their expressions say,
// left = (-Y + X) / 1000 and right = (-Y - X) / 1000 on the stick's [-1000, 1000].
void expect_joystick_drive(const std::string& project) {
  IMPORT_OR_SKIP(dir, project);
  RunResult r = run_scenario(dir, 4, [](json& s) {
    s["operator"]["timeline"] = json::array({{{"at", 0.0}, {"axes", {{"X", 0.0}, {"Y", -0.5}}}},
                                             {{"at", 2.0}, {"axes", {{"X", 0.4}, {"Y", 0.0}}}}});
  });
  auto at = [&](double t) { return row_at(r, t); };
  EXPECT_NEAR(at(1.0).left, 0.5, 1e-9);
  EXPECT_NEAR(at(1.0).right, 0.5, 1e-9);
  EXPECT_NEAR(at(3.0).left, 0.4, 1e-9);
  EXPECT_NEAR(at(3.0).right, -0.4, 1e-9);
}
TEST(VplPrograms, JoystickControlIRobotDrivesAsItsExpressionsSay) {
  expect_joystick_drive("JoystickControl-iRobot");
}
TEST(VplPrograms, Lab1JoystickControlDrivesAsItsExpressionsSay) {
  expect_joystick_drive("Lab1-JoystickControl");
}

// xcud-Application2: a LEGO NXT driven from the Direction Dialog. Its messages, the dialog's
// ButtonPress and ButtonRelease, come from the operator's buttons: Forwards drives both wheels
// at 0.3, Left spins (-0.3, 0.3), and a release stops (null powers: 0).
TEST(VplPrograms, XcudApplication2RunsOnItsDirectionDialogsMessages) {
  IMPORT_OR_SKIP(dir, "xcud-Application2");
  RunResult r = run_scenario(dir, 5, [](json& s) {
    s["operator"]["timeline"] = json::array({{{"at", 0.0}, {"buttons", json::object()}},
                                             {{"at", 1.0}, {"buttons", {{"Forwards", true}}}},
                                             {{"at", 1.5}, {"buttons", {{"Forwards", false}}}},
                                             {{"at", 3.0}, {"buttons", {{"Left", true}}}},
                                             {{"at", 3.5}, {"buttons", {{"Left", false}}}}});
  });
  auto at = [&](double t) { return row_at(r, t); };
  EXPECT_NEAR(at(1.2).left, 0.3, 1e-9);
  EXPECT_NEAR(at(1.2).right, 0.3, 1e-9);
  EXPECT_NEAR(at(2.0).left, 0.0, 1e-9);
  EXPECT_NEAR(at(3.2).left, -0.3, 1e-9);
  EXPECT_NEAR(at(3.2).right, 0.3, 1e-9);
  EXPECT_NEAR(at(4.5).right, 0.0, 1e-9);
  EXPECT_GT(at(5.0).z, 0.1);  // it drove forwards
}

using formica::vpl::testing::push_a_crate_against_the_bumper;

// RoboticsTutorial2: its MotorOn variable follows the bumper (MotorOn = Pressed): a press
// turns the motor on ("Motor On", power 1 on the drive), the release turns it off.
TEST(VplPrograms, RoboticsTutorial2RunsItsMotorWhileTheBumperIsPressed) {
  IMPORT_OR_SKIP(dir, "RoboticsTutorial2");
  RunResult r = run_scenario(dir, 4, push_a_crate_against_the_bumper);
  double pressed = -1, released = -1, on = -1, off = -1;
  for (const auto& e : r.events) {
    if (e["kind"] == "bumper_pressed" && pressed < 0) pressed = e["t"];
    if (e["kind"] == "bumper_released" && released < 0) released = e["t"];
    if (e["kind"] == "dialog" && e["message"] == "Motor On" && on < 0) on = e["t"];
    if (e["kind"] == "dialog" && e["message"] == "Motor Off" && off < 0) off = e["t"];
  }
  ASSERT_GT(pressed, 0) << "the crate never pressed the bumper";
  EXPECT_NEAR(on, pressed, 0.02);
  ASSERT_GT(released, pressed);
  EXPECT_NEAR(off, released, 0.02);
  for (const auto& row : r.rows) {
    double want = row.t < pressed ? 0.0 : row.t > pressed + 0.05 && row.t < released ? 1.0 : -1;
    if (row.t > released + 0.05) want = 0.0;
    if (want >= 0) {
      EXPECT_EQ(row.left, want) << row.t;
      EXPECT_EQ(row.right, want) << row.t;
    }
  }
}

// RoboticsTutorial3: a bumper press makes it back up, wait and turn. Nothing moves it
// before a press, so a crate is pushed against its front bumper at 1 s and taken away.
TEST(VplPrograms, RoboticsTutorial3BacksUpAndTurnsWhenItsBumperIsPressed) {
  IMPORT_OR_SKIP(dir, "RoboticsTutorial3");
  RunResult r = run_scenario(dir, 6, push_a_crate_against_the_bumper);
  double pressed = -1;
  for (const auto& e : r.events) {
    if (e["kind"] == "bumper_pressed" && pressed < 0) pressed = e["t"];
  }
  ASSERT_GT(pressed, 0.9) << "the crate never pressed the bumper";
  double backed = -1, turned = -1;
  for (const auto& row : r.rows) {
    if (row.t < pressed) {
      EXPECT_EQ(row.left, 0.0) << row.t;  // still before the press
      continue;
    }
    if (backed < 0 && row.left < 0 && row.right < 0) backed = row.t;
    if (backed > 0 && turned < 0 && row.left * row.right < 0) turned = row.t;
  }
  EXPECT_GT(backed, 0) << "it never backed up";
  EXPECT_LT(backed - pressed, 0.5);
  EXPECT_GT(turned, backed) << "it never turned after backing up";
  const Row& end = r.rows.back();
  EXPECT_GT(std::abs(wrap(end.heading - r.rows.front().heading)), 0.35);
}

// Lab3-DriveAndRotate: the Direction Dialog's buttons drive 0.5 m forwards, turn 90 degrees
// left and drive 0.5 m backwards (DriveDistance at a negative power, as MRDS did), each
// answered with its stage "Completed".
TEST(VplPrograms, Lab3DrivesAndRotatesOnItsButtons) {
  IMPORT_OR_SKIP(dir, "Lab3-DriveAndRotate");
  RunResult r = run_scenario(dir, 13, [](json& s) {
    auto press = [](double at, const char* button) {
      return json::array({{{"at", at}, {"buttons", {{button, true}}}},
                          {{"at", at + 0.2}, {"buttons", {{button, false}}}}});
    };
    json t = json::array({{{"at", 0.0}, {"buttons", json::object()}}});
    for (auto& step : press(1.0, "Forwards")) t.push_back(step);
    for (auto& step : press(5.0, "Left")) t.push_back(step);
    for (auto& step : press(9.0, "Backwards")) t.push_back(step);
    s["operator"]["timeline"] = t;
  });
  auto at = [&](double t) { return row_at(r, t); };
  EXPECT_NEAR(at(4.5).z, 0.5, 0.03);                         // forwards 0.5 m
  EXPECT_NEAR(at(8.5).heading, std::numbers::pi / 2, 0.05);  // 90 degrees left
  EXPECT_NEAR(at(12.5).x - at(8.5).x, -0.5, 0.03);           // backwards 0.5 m
  int completed = 0;
  for (const auto& e : r.events) completed += e["kind"] == "dialog" && e["message"] == "Completed";
  EXPECT_EQ(completed, 3);
}

}  // namespace
}  // namespace formica::vpl
