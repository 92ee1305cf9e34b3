// The blocks VPL programs need (actuator.drive_distance, actuator.rotate_degrees, ui.alert,
// ui.say, ui.prompt, math.random, vpl.unsupported) against fake services
// (tests/blocks/fakes.h). The world's side of the motions is tested in
// tests/sim/drive_motion_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/harness.h"
#include "engine/run/runtime.h"
#include "fakes.h"

namespace formica {
namespace {

using formica::testing::FakeRobot;
using json = nlohmann::ordered_json;

Value motion_end(uint64_t id, bool completed, double amount) {
  return DriveMotionEvent{static_cast<int64_t>(id), completed, amount}.to_value();
}

// ---------------------------------------------------------------------------------------
// Motions.

TEST(ActuatorDriveDistance, StartsTheMotionAndReportsItsCompletion) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.drive_distance");
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  auto out = h.fire({{"distance", Value(1.25)}}, 0.1);
  EXPECT_TRUE(out.empty()) << "nothing until the drive says it got there";
  ASSERT_EQ(robot.drive.motions.size(), 1u);
  EXPECT_EQ(robot.drive.motions[0].kind, "distance");
  EXPECT_EQ(robot.drive.motions[0].amount, 1.25);
  EXPECT_EQ(robot.drive.motions[0].power, 0.5);  // the parameter's default
  out = h.notify(kChannelDriveMotion, motion_end(robot.drive.motions[0].id, true, 1.24), 2.0);
  ASSERT_TRUE(out.count("done"));
  EXPECT_EQ(out["done"], Value(1.24));
  EXPECT_FALSE(out.count("cancelled"));
}

TEST(ActuatorDriveDistance, PowerInputOverridesTheParameter) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.drive_distance", json{{"power", 0.8}});
  h.set_services(&robot.hub);
  h.fire({{"distance", Value(-0.5)}}, 0.1);
  h.fire({{"distance", Value(2.0)}, {"power", Value(0.25)}}, 0.2);
  ASSERT_EQ(robot.drive.motions.size(), 2u);
  EXPECT_EQ(robot.drive.motions[0].power, 0.8);
  EXPECT_EQ(robot.drive.motions[0].amount, -0.5);
  EXPECT_EQ(robot.drive.motions[1].power, 0.25);
}

TEST(ActuatorDriveDistance, ASecondCommandReportsTheFirstAsCancelled) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.drive_distance");
  h.set_services(&robot.hub);
  h.fire({{"distance", Value(3.0)}}, 0.1);
  h.fire({{"distance", Value(1.0)}}, 0.5);
  ASSERT_EQ(robot.drive.cancelled, std::vector<uint64_t>{1});
  auto out = h.notify(kChannelDriveMotion, motion_end(1, false, 0.4), 0.6);
  EXPECT_EQ(out["cancelled"], Value(0.4));
  EXPECT_FALSE(out.count("done"));
  // Another block's motion, and one already reported, are not this block's to report.
  EXPECT_TRUE(h.notify(kChannelDriveMotion, motion_end(7, true, 1.0), 0.7).empty());
  EXPECT_TRUE(h.notify(kChannelDriveMotion, motion_end(1, true, 1.0), 0.8).empty());
  EXPECT_EQ(h.notify(kChannelDriveMotion, motion_end(2, true, 0.99), 1.5)["done"], Value(0.99));
}

TEST(ActuatorDriveDistance, RefusalsAreFaults) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.drive_distance");
  h.set_services(&robot.hub);
  h.fire({{"distance", Value(1.0)}, {"power", Value(1.5)}}, 0.1);
  EXPECT_TRUE(h.faulted("drive.out_of_range"));
  robot.drive.set_enabled(false);
  h.fire({{"distance", Value(1.0)}}, 0.2);
  EXPECT_TRUE(h.faulted("drive.disabled"));
  EXPECT_TRUE(robot.drive.motions.empty());

  BlockHarness alone(standard_library(), "actuator.drive_distance");
  alone.fire({{"distance", Value(1.0)}}, 0.1);
  EXPECT_TRUE(alone.faulted("service.missing"));
}

TEST(ActuatorDriveDistance, PowerOutsideItsRangeDoesNotLoad) {
  BlockHarness h(standard_library(), "actuator.drive_distance", json{{"power", 0.0}});
  EXPECT_FALSE(h.ok());
  EXPECT_TRUE(h.diagnostics().contains("E032")) << format_diagnostics(h.diagnostics());
}

TEST(ActuatorRotateDegrees, AsksForARotationAndReportsDegrees) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.rotate_degrees", json{{"power", 0.3}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  h.fire({{"degrees", Value(90.0)}}, 0.1);
  ASSERT_EQ(robot.drive.motions.size(), 1u);
  EXPECT_EQ(robot.drive.motions[0].kind, "rotation");
  EXPECT_EQ(robot.drive.motions[0].amount, 90.0);
  EXPECT_EQ(robot.drive.motions[0].power, 0.3);
  auto out = h.notify(kChannelDriveMotion, motion_end(1, true, 89.7), 1.0);
  EXPECT_EQ(out["done"], Value(89.7));
}

TEST(ActuatorRotateDegrees, OtherDriveCommandsCancelIt) {
  for (const char* command : {"set_power", "stop", "disable"}) {
    FakeRobot robot;
    BlockHarness h(standard_library(), "actuator.rotate_degrees");
    h.set_services(&robot.hub);
    h.fire({{"degrees", Value(-45.0)}}, 0.1);
    if (std::string(command) == "set_power") robot.drive.set_power(0, 0);
    if (std::string(command) == "stop") robot.drive.stop();
    if (std::string(command) == "disable") robot.drive.set_enabled(false);
    ASSERT_EQ(robot.drive.cancelled.size(), 1u) << command;
    auto out = h.notify(kChannelDriveMotion, motion_end(robot.drive.cancelled[0], false, -20), 0.5);
    EXPECT_EQ(out["cancelled"], Value(-20.0)) << command;
  }
}

// ---------------------------------------------------------------------------------------
// Dialogs and speech.

TEST(UiAlert, ShowsTheTextAndPassesItOnWhenOkIsPressed) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "ui.alert");
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  auto out = h.fire({{"in", Value("Hello")}}, 0.1);
  ASSERT_EQ(robot.dialog.shown.size(), 1u);
  EXPECT_EQ(robot.dialog.shown[0].first, DialogKind::Alert);
  EXPECT_EQ(robot.dialog.shown[0].second, "Hello");  // a string as it is, not quoted
  EXPECT_EQ(out["out"], Value("Hello"));
  h.fire({{"in", Value(2.5)}}, 0.2);
  EXPECT_EQ(robot.dialog.shown[1].second, "2.5");  // other values as their text
}

// A Join of the alert's text and the alert's `out` would complete if OK came in the same
// wave; it comes in the next microstep, a wave of its own, so the Join never completes.
TEST(UiAlert, OkComesInTheNextMicrostepNotTheSameWave) {
  constexpr const char* kDiagram = R"({
    "format": "formica-diagram/1",
    "name": "ok_later",
    "outputs": { "both": { "type": "any" }, "ok": { "type": "string" } },
    "blocks": [
      { "id": "begin", "type": "flow.start" },
      { "id": "text", "type": "flow.data", "params": { "value": "hi" } },
      { "id": "show", "type": "ui.alert" },
      { "id": "pair", "type": "flow.join", "params": { "inputs": ["shown", "ok"] } }
    ],
    "wires": [
      { "from": "begin.out", "to": "text.trigger" },
      { "from": "text.out", "to": "show.in" },
      { "from": "text.out", "to": "pair.shown" },
      { "from": "show.out", "to": "pair.ok" },
      { "from": "show.out", "to": "outputs.ok" },
      { "from": "pair.out", "to": "outputs.both" }
    ]
  })";
  Diagnostics diags;
  auto spec = load_diagram_text(kDiagram, "ok_later.diagram.json", diags);
  auto schedule = spec ? compile(*spec, standard_library(), diags) : nullptr;
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  FakeRobot robot;
  Runtime runtime;
  runtime.add(schedule, "r", &robot.hub);
  std::vector<std::pair<std::string, Instant>> seen;
  runtime.on_output([&](InstanceId, const std::string& output, Instant at, const Value&) {
    seen.emplace_back(output, at);
  });
  runtime.start();
  runtime.run_until(kSecond);
  ASSERT_EQ(seen.size(), 1u) << "only `ok`, never the join";
  EXPECT_EQ(seen[0].first, "ok");
  EXPECT_EQ(seen[0].second.t, 0);
  ASSERT_EQ(robot.dialog.shown.size(), 1u);
}

TEST(UiSay, SpeaksAndReportsDone) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "ui.say");
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  auto out = h.fire({{"in", Value("Turning left")}}, 0.1);
  ASSERT_EQ(robot.dialog.shown.size(), 1u);
  EXPECT_EQ(robot.dialog.shown[0].first, DialogKind::Speech);
  EXPECT_EQ(out["done"], Value("Turning left"));
}

TEST(UiDialogs, WithoutTheServiceTheyFault) {
  for (const char* type : {"ui.alert", "ui.say", "ui.prompt"}) {
    BlockHarness h(standard_library(), type);
    auto out = h.fire({{"in", Value("hi")}}, 0.1);
    for (const char* port : {"out", "done", "answer"}) EXPECT_FALSE(out.count(port)) << type;
    EXPECT_TRUE(h.faulted("service.missing")) << type;
  }
}

TEST(UiPrompt, WaitsForItsAnswer) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "ui.prompt", json{{"default", "5"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  EXPECT_TRUE(h.fire({{"in", Value("How many?")}}, 0.1).empty());
  EXPECT_TRUE(h.fire({{"in", Value("And now?")}}, 0.2).empty());
  ASSERT_EQ(robot.dialog.shown.size(), 2u);
  EXPECT_EQ(robot.dialog.shown[0], std::make_pair(DialogKind::Prompt, std::string("How many?")));
  // Another prompt's answer is not this block's.
  EXPECT_TRUE(h.notify(kChannelPromptAnswer, PromptAnswer{9, "no"}.to_value(), 0.5).empty());
  auto out = h.notify(kChannelPromptAnswer, PromptAnswer{2, "7"}.to_value(), 1.0);
  EXPECT_EQ(out["answer"], Value("7"));
  // An empty answer is OK pressed on the default.
  out = h.notify(kChannelPromptAnswer, PromptAnswer{1, ""}.to_value(), 2.0);
  EXPECT_EQ(out["answer"], Value("5"));
  EXPECT_EQ(robot.dialog.shown.back(), std::make_pair(DialogKind::Answer, std::string("5")));
  // Each ticket is answered once.
  EXPECT_TRUE(h.notify(kChannelPromptAnswer, PromptAnswer{1, "8"}.to_value(), 3.0).empty());
}

TEST(PromptAnswers, EachPromptTakesTheEarliestAnswerNotYetUsed) {
  PromptAnswers answers({{from_seconds(1), "a"}, {from_seconds(5), "b"}});
  auto first = answers.take(from_seconds(3));  // asked after the first answer's time
  ASSERT_TRUE(first);
  EXPECT_EQ(first->text, "a");
  EXPECT_EQ(first->at, from_seconds(3));  // at once
  auto second = answers.take(from_seconds(3));
  ASSERT_TRUE(second);
  EXPECT_EQ(second->text, "b");
  EXPECT_EQ(second->at, from_seconds(5));  // it waits for the answer's time
  EXPECT_FALSE(answers.take(from_seconds(9)));
  EXPECT_EQ(answers.next_ticket(), 1);
  EXPECT_EQ(answers.next_ticket(), 2);
}

// ---------------------------------------------------------------------------------------
// Random numbers.

constexpr const char* kRandomDiagram = R"({
  "format": "formica-diagram/1",
  "name": "dice",
  "outputs": { "a": { "type": "number" }, "b": { "type": "number" } },
  "blocks": [
    { "id": "tick", "type": "flow.clock", "params": { "period": 0.01 } },
    { "id": "one", "type": "math.random", "params": { "min": -2, "max": 3 } },
    { "id": "two", "type": "math.random", "params": { "min": -2, "max": 3 } }
  ],
  "wires": [
    { "from": "tick.tick", "to": "one.trigger" },
    { "from": "tick.tick", "to": "two.trigger" },
    { "from": "one.out", "to": "outputs.a" },
    { "from": "two.out", "to": "outputs.b" }
  ]
})";

// Every number each output of each instance drew in 10 s, for instance seeds `seeds`.
std::vector<std::map<std::string, std::vector<double>>> draws(std::vector<uint64_t> seeds) {
  Diagnostics diags;
  auto spec = load_diagram_text(kRandomDiagram, "dice.diagram.json", diags);
  auto schedule = spec ? compile(*spec, standard_library(), diags) : nullptr;
  EXPECT_NE(schedule, nullptr) << format_diagnostics(diags);
  std::vector<std::map<std::string, std::vector<double>>> out(seeds.size());
  if (!schedule) return out;
  Runtime runtime;
  for (size_t i = 0; i < seeds.size(); ++i) {
    runtime.add(schedule, "robot" + std::to_string(i), nullptr, seeds[i]);
  }
  runtime.on_output([&](InstanceId id, const std::string& output, Instant, const Value& v) {
    out[id][output].push_back(v.as_number());
  });
  runtime.start();
  runtime.run_until(10 * kSecond);
  return out;
}

TEST(MathRandom, UniformInItsRangeAndRepeatableFromTheSeed) {
  auto runs = draws({11, 12});
  auto again = draws({11});
  const auto& a = runs[0].at("a");
  ASSERT_GE(a.size(), 1000u);
  EXPECT_EQ(again[0].at("a"), a) << "the same seed gives the same numbers";
  EXPECT_NE(runs[1].at("a"), a) << "another robot's seed gives others";
  EXPECT_NE(runs[0].at("b"), a) << "so does another block of the same diagram";
  double sum = 0;
  std::set<double> distinct;
  int low_half = 0;
  for (double v : a) {
    EXPECT_GE(v, -2.0);
    EXPECT_LT(v, 3.0);
    sum += v;
    distinct.insert(v);
    low_half += v < 0.5;
  }
  const double n = static_cast<double>(a.size());
  EXPECT_NEAR(sum / n, 0.5, 0.15);  // uniform on [-2, 3): mean 0.5, sd of the mean 0.046
  EXPECT_NEAR(low_half / n, 0.5, 0.05);
  EXPECT_EQ(distinct.size(), a.size());
}

TEST(MathRandom, MaxMustBeAboveMin) {
  BlockHarness h(standard_library(), "math.random", json{{"min", 2.0}, {"max", 2.0}});
  EXPECT_FALSE(h.ok());
  EXPECT_TRUE(h.diagnostics().contains("E032")) << format_diagnostics(h.diagnostics());
}

// ---------------------------------------------------------------------------------------
// Unsupported VPL operations.

constexpr const char* kHalfImported = R"({
  "format": "formica-diagram/1",
  "name": "half_imported",
  "blocks": [
    { "id": "begin", "type": "flow.start" },
    { "id": "tone", "type": "vpl.unsupported",
      "params": { "service": "LEGO NXT Brick", "contract": "http://example.org/nxt/brick",
                  "operation": "PlayTone", "note": "works on the LEGO NXT only" } },
    { "id": "sound", "type": "vpl.unsupported",
      "params": { "service": "Sound Player", "operation": "Play" } }
  ],
  "wires": [
    { "from": "begin.out", "to": "tone.in" },
    { "from": "tone.out", "to": "sound.in" }
  ]
})";

std::vector<const Diagnostic*> with_code(const Diagnostics& diags, const std::string& code) {
  std::vector<const Diagnostic*> out;
  for (const auto& d : diags.items()) {
    if (d.code == code) out.push_back(&d);
  }
  return out;
}

TEST(VplUnsupported, CheckingWarnsAndNamesTheOperation) {
  Diagnostics diags;
  auto spec = load_diagram_text(kHalfImported, "half.diagram.json", diags);
  ASSERT_TRUE(spec);
  auto schedule = compile(*spec, standard_library(), diags);
  EXPECT_NE(schedule, nullptr) << format_diagnostics(diags);
  EXPECT_FALSE(diags.has_errors());
  auto w = with_code(diags, "W080");
  ASSERT_EQ(w.size(), 2u) << format_diagnostics(diags);
  EXPECT_EQ(w[0]->block, "tone");
  for (const char* part : {"'tone'", "LEGO NXT Brick", "http://example.org/nxt/brick", "PlayTone",
                           "works on the LEGO NXT only"}) {
    EXPECT_NE(w[0]->message.find(part), std::string::npos) << part << " in " << w[0]->message;
  }
  EXPECT_NE(w[1]->message.find("contract unknown"), std::string::npos) << w[1]->message;
  EXPECT_GT(w[0]->loc.line, 0);
}

TEST(VplUnsupported, RunningRefusesNamingEveryBlock) {
  Diagnostics diags;
  auto spec = load_diagram_text(kHalfImported, "half.diagram.json", diags);
  ASSERT_TRUE(spec);
  CompileOptions options;
  options.for_running = true;
  EXPECT_EQ(compile(*spec, standard_library(), diags, options), nullptr);
  auto e = with_code(diags, "E081");
  ASSERT_EQ(e.size(), 2u) << format_diagnostics(diags);
  EXPECT_EQ(e[0]->block, "tone");
  EXPECT_EQ(e[1]->block, "sound");
  EXPECT_NE(e[1]->message.find("Sound Player"), std::string::npos) << e[1]->message;
  EXPECT_NE(e[1]->message.find("'Play'"), std::string::npos) << e[1]->message;
}

// A speech recognizer's notification, read as VPL read it: `Confidence > 0.7` on its message.
// Untyped (the default), the If cannot check the field; given the message's type, it can,
// and a field the type does not have is named.
std::string speech(const std::string& message) {
  return R"({"format": "formica-diagram/1", "name": "speech", "blocks": [
    {"id": "heard", "type": "vpl.unsupported", "params": {"service": "SpeechRecognizer",
     "operation": "SpeechRecognized")" +
         message + R"(}},
    {"id": "sure", "type": "flow.if", "params": {"condition": "Confidence > 0.7"}}],
    "wires": [{"from": "heard.out", "to": "sure.in"}]})";
}

std::vector<std::string> codes_of(const std::string& text) {
  Diagnostics diags;
  auto spec = load_diagram_text(text, "speech.diagram.json", diags);
  if (spec) compile(*spec, standard_library(), diags);
  std::vector<std::string> codes;
  for (const auto& d : diags.items()) codes.push_back(d.code);
  return codes;
}

TEST(VplUnsupported, ItsMessageTypeLetsTheBlocksAfterItBeChecked) {
  EXPECT_EQ(codes_of(speech("")), (std::vector<std::string>{"W080", "E051"}));
  // Checked, and warned of only: the If never fires here, for the notification never comes.
  EXPECT_EQ(codes_of(speech(R"(, "message": "{Confidence: number, Text: string}")")),
            (std::vector<std::string>{"W080", "W044"}));
  EXPECT_EQ(codes_of(speech(R"(, "message": "{Text: string}")")),
            (std::vector<std::string>{"W080", "E051"}));
  EXPECT_EQ(codes_of(speech(R"(, "message": "{Confidence: numbr}")"))[0], "E037");
}

TEST(VplUnsupported, NeverEmits) {
  BlockHarness h(standard_library(), "vpl.unsupported",
                 json{{"service", "Sound Player"}, {"operation", "Play"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  EXPECT_TRUE(h.fire({{"in", Value(1.0)}}, 0.1).empty());
}

}  // namespace
}  // namespace formica
