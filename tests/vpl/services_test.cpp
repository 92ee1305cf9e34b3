// The services of issue 14 (docs/vpl-import.md, "Services"): the simulated GPS, the Simple
// Dashboard, the LEGO NXT motors and touch sensor. Each test imports a small VPL program
// written here, checks that nothing is left unsupported and that `formica check` finds no
// error, and runs it in the world to see it behave as the service did in MRDS.
#include "vpl/services.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "scenario_edits.h"
#include "sim/file_check.h"
#include "vpl/import.h"

namespace formica::vpl {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kDrive = "http://schemas.microsoft.com/robotics/2006/05/drive.html";
constexpr const char* kGps = "http://schemas.microsoft.com/2008/11/simgpssensor.user.html";
constexpr const char* kMotor = "http://schemas.microsoft.com/robotics/2007/07/lego/nxt/motor.html";
constexpr const char* kTouch =
    "http://schemas.microsoft.com/robotics/2007/07/lego/nxt/touchsensor.html";
constexpr const char* kDashboard =
    "http://schemas.microsoft.com/robotics/2006/01/simpledashboard.html";

// A VPL program of one start handler, as the VPL editor saved it (the parts the importer
// reads): its services, the nodes and subscriptions of its Start and their connections.
struct Program {
  std::string services, nodes, subscriptions, connections;

  void service(const std::string& name, const std::string& contract, const std::string& instance,
               const std::string& extra = "") {
    services += "<Service><Name>" + name + "</Name><FriendlyName>" + name +
                "</FriendlyName><Contract>" + contract +
                "</Contract><Instances><ServiceInstance><Name>" + instance +
                "</Name></ServiceInstance></Instances>" + extra + "</Service>";
  }
  void calculate(const std::string& name, const std::string& expression) {
    nodes += "<Calculate><Name>" + name + "</Name><Expression>" + expression +
             "</Expression></Calculate>";
  }
  void choice(const std::string& name, const std::string& test) {
    nodes += "<Choice><Name>" + name + "</Name><Conditions><Condition><Name>yes</Name><Test>" +
             test + "</Test></Condition></Conditions></Choice>";
  }
  void invoke(const std::string& name, const std::string& service, const std::string& instance,
              const std::string& operation, const std::string& contract) {
    nodes += "<Invoke><Name>" + name + "</Name><Peer>program." + service + "." + instance +
             "</Peer><Hint><DssType><Name>Vpl.Proxy." + operation + "</Name><Contract>" + contract +
             "</Contract></DssType></Hint></Invoke>";
  }
  void subscribe(const std::string& snippet, const std::string& service,
                 const std::string& instance, const std::string& notification,
                 const std::string& contract) {
    subscriptions += "<Snippet><Name>" + snippet +
                     "</Name><Subscriptions><Subscription><Name>subscribe</Name><Peer>program." +
                     service + "." + instance + "</Peer><Hint><DssType><Name>Vpl.Proxy." +
                     notification + "</Name><Contract>" + contract +
                     "</Contract></DssType></Hint></Subscription></Subscriptions></Snippet>";
  }
  // `from` and `to` are paths below the Start action: "request", "power.source", "call.in".
  void connect(const std::string& from, const std::string& to) {
    connections += "<Connection><From>program.activity.Start." + from +
                   "</From><To>program.activity.Start." + to + "</To></Connection>";
  }
  std::string xml() const {
    return "<ViewModel><Program><Name>program</Name><Activities>" + services +
           "<Activity><Name>activity</Name><IsRoot>true</IsRoot><Actions><Action><Name>Start"
           "</Name><IsStartHandler>true</IsStartHandler><Nodes>" +
           nodes + "</Nodes><Snippets>" + subscriptions + "</Snippets><Connections>" + connections +
           "</Connections></Action></Actions></Activity></Activities></Program>" + "</ViewModel>";
  }
};

struct Imported {
  fs::path dir;
  json report;
};

// The program imported into a fresh folder and checked: no error from the import nor from
// `formica check` on what it wrote.
Imported import_and_check(const Program& program, const std::string& name) {
  Diagnostics diags;
  auto p = import_bytes(program.xml(), name, diags);
  EXPECT_TRUE(p.has_value()) << format_diagnostics(diags);
  if (!p) return {};
  fs::path dir =
      fs::temp_directory_path() / ("formica-vplsvc-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const auto& [path, text] : p->files) {
    fs::create_directories((dir / path).parent_path());
    std::ofstream(dir / path, std::ios::binary) << text;
  }
  for (const auto& [path, text] : p->files) {
    if (!path.ends_with(".json") || path == "import-report.json") continue;
    Diagnostics check = sim::check_file((dir / path).string());
    EXPECT_EQ(check.error_count(), 0u) << path << ":\n" << format_diagnostics(check);
  }
  return {dir, p->report};
}

struct Row {
  double t, x, z, heading, left, right;
};

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

struct Trace {
  std::vector<Row> rows;
  std::vector<json> events;
  Row at(double t) const {
    for (const auto& r : rows) {
      if (r.t >= t) return r;
    }
    return rows.back();
  }
};

Trace run(const fs::path& dir, const std::string& name, double duration,
          const std::function<void(json&)>& edit = {}) {
  std::string file = (dir / (name + ".scenario.json")).string();
  EXPECT_TRUE(fs::exists(file)) << file;
  json s = json::parse(std::ifstream(file));
  if (edit) edit(s);
  std::ofstream(file) << s.dump(2);
  std::ostringstream out, err;
  int code = cli::run_command_line({"run", file, "--out", (dir / "out").string(), "--duration",
                                    std::to_string(duration), "--no-report", "-q"},
                                   out, err);
  EXPECT_EQ(code, cli::kExitOk) << err.str();
  Trace r;
  auto csv = lines(dir / "out/trajectory.csv");
  for (size_t i = 1; i < csv.size(); ++i) {
    std::istringstream f(csv[i]);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(f, cell, ',');) cells.push_back(cell);
    r.rows.push_back({std::stod(cells[0]), std::stod(cells[2]), std::stod(cells[3]),
                      std::stod(cells[4]), std::stod(cells[5]), std::stod(cells[6])});
  }
  for (const auto& l : lines(dir / "out/events.jsonl")) r.events.push_back(json::parse(l));
  return r;
}

// Drives both wheels at `power` from the start: Start -> Calculate -> SetDrivePower.
void drive_from_start(Program& p, const std::string& power) {
  p.service("GenericDifferentialDrive", kDrive, "Drive");
  p.calculate("go", "{LeftWheelPower: " + power + ", RightWheelPower: " + power + "}");
  p.invoke("drive", "GenericDifferentialDrive", "Drive", "SetDrivePower", kDrive);
  p.connect("request", "go.sink");
  p.connect("go.source", "drive.in");
}

// The simulated GPS's Replace gives the robot's position: a program driving forwards (+Z)
// that stops when Z passes 1 m stops just past it, not at the wall 5 m away.
TEST(VplServices, AProgramReadingTheGpsStopsWhereItsPositionSays) {
  Program p;
  drive_from_start(p, "0.5");
  p.service("SimulatedGPSSensor", kGps, "GPS");
  p.subscribe("__use__1", "SimulatedGPSSensor", "GPS", "Replace", kGps);
  p.choice("far", "Z &gt; 1.0");
  p.calculate("halt", "{LeftWheelPower: 0.0, RightWheelPower: 0.0}");
  p.connect("__use__1.subscribe", "far.sink");
  p.connect("far.yes.source", "halt.sink");
  p.connect("halt.source", "drive.in");
  Imported im = import_and_check(p, "gps");
  ASSERT_TRUE(im.report["unsupported"].empty()) << im.report.dump(2);
  Trace r = run(im.dir, "gps", 8);
  double stopped = -1;
  for (const auto& row : r.rows) {
    if (stopped < 0 && row.t > 0.5 && row.left == 0.0) stopped = row.t;
  }
  ASSERT_GT(stopped, 0) << "it never stopped";
  EXPECT_GT(r.at(stopped).z, 1.0);
  EXPECT_LT(r.at(stopped).z, 1.0 + 0.6 * 0.25);             // within one fix (200 ms) at 0.6 m/s
  EXPECT_NEAR(r.rows.back().z, r.at(stopped + 1).z, 1e-3);  // and stays there
  EXPECT_LT(r.rows.back().z, 1.3);
  EXPECT_NEAR(r.rows.back().x, 0.0, 0.02);
}

// A LEGO NXT motor drives the wheel its port names (the TriBot's: MotorB the right wheel,
// MotorC the left): right at 0.6 and left at 0.2 turn the robot left (heading grows).
TEST(VplServices, NxtMotorsDriveTheWheelsTheirPortsName) {
  Program p;
  p.service("RightMotor", kMotor, "MotorB1",
            "<Configuration><MotorPort>MotorB</MotorPort>"
            "</Configuration>");
  p.service("LeftMotor", kMotor, "MotorC1",
            "<Configuration><MotorPort>MotorC</MotorPort>"
            "</Configuration>");
  p.calculate("fast", "{TargetPower: 0.6}");
  p.calculate("slow", "{TargetPower: 0.2}");
  p.invoke("right", "RightMotor", "MotorB1", "SetMotorRotation", kMotor);
  p.invoke("left", "LeftMotor", "MotorC1", "SetMotorRotation", kMotor);
  p.connect("request", "fast.sink");
  p.connect("fast.source", "right.in");
  p.connect("request", "slow.sink");
  p.connect("slow.source", "left.in");
  Imported im = import_and_check(p, "nxtmotors");
  ASSERT_TRUE(im.report["unsupported"].empty()) << im.report.dump(2);
  Trace r = run(im.dir, "nxtmotors", 3);
  EXPECT_DOUBLE_EQ(r.at(2.0).right, 0.6);
  EXPECT_DOUBLE_EQ(r.at(2.0).left, 0.2);
  EXPECT_GT(r.at(1.0).heading, 0.3);  // left, counter-clockwise (before it wraps past pi)
}

// A motor whose declaration names no port (nor Left or Right) cannot be put on a wheel: it
// is a vpl.unsupported block that says why, and the report lists it.
TEST(VplServices, AnNxtMotorOfUnknownPortIsUnsupportedAndSaysWhy) {
  Program p;
  p.service("Motor", kMotor, "Motor");
  p.calculate("go", "{TargetPower: 0.5}");
  p.invoke("spin", "Motor", "Motor", "SetMotorRotation", kMotor);
  p.connect("request", "go.sink");
  p.connect("go.source", "spin.in");
  Diagnostics diags;
  auto project = import_bytes(p.xml(), "nxtunknown", diags);
  ASSERT_TRUE(project.has_value()) << format_diagnostics(diags);
  ASSERT_EQ(project->report["unsupported"].size(), 1u);
  std::string message = project->report["unsupported"][0]["message"];
  EXPECT_NE(message.find("which wheel"), std::string::npos) << message;
  json root = json::parse(project->files.front().second);
  bool noted = false;
  for (const auto& b : root["blocks"]) {
    if (b["type"] == "vpl.unsupported")
      noted = b["params"].value("note", "").find("wheel") != std::string::npos;
  }
  EXPECT_TRUE(noted) << root.dump(2);
}

// The NXT touch sensor's TouchSensorUpdate comes from the bumper ring: a crate pushed against
// the front at 1 s turns the drive on (TouchSensorOn), its removal at 1.5 s turns it off.
TEST(VplServices, TheNxtTouchSensorReactsToAPushedCrate) {
  Program p;
  p.service("GenericDifferentialDrive", kDrive, "Drive");
  p.service("TouchSensor", kTouch, "Touch");
  p.subscribe("__use__1", "TouchSensor", "Touch", "TouchSensorUpdate", kTouch);
  p.calculate("power",
              "{LeftWheelPower: TouchSensorOn ? 0.4 : 0.0, RightWheelPower: "
              "TouchSensorOn ? 0.4 : 0.0}");
  p.invoke("drive", "GenericDifferentialDrive", "Drive", "SetDrivePower", kDrive);
  p.connect("__use__1.subscribe", "power.sink");
  p.connect("power.source", "drive.in");
  Imported im = import_and_check(p, "touch");
  ASSERT_TRUE(im.report["unsupported"].empty()) << im.report.dump(2);
  Trace r = run(im.dir, "touch", 3, testing::push_a_crate_against_the_bumper);
  double pressed = -1, released = -1;
  for (const auto& e : r.events) {
    if (e["kind"] == "bumper_pressed" && pressed < 0) pressed = e["t"];
    if (e["kind"] == "bumper_released" && released < 0) released = e["t"];
  }
  ASSERT_GT(pressed, 0.9) << "the crate never pressed the bumper";
  ASSERT_GT(released, pressed);
  EXPECT_EQ(r.at(0.5).left, 0.0);
  EXPECT_EQ(r.at(pressed + 0.05).left, 0.4);
  EXPECT_EQ(r.at(released + 0.05).left, 0.0);
}

// The Simple Dashboard, declared and never sent a message, drives the robot from the
// operator's joystick as its window did: left = -Y + X / 4, right = -Y - X / 4.
TEST(VplServices, TheSimpleDashboardDrivesFromTheOperatorsJoystick) {
  Program p;
  p.service("SimpleDashboard", kDashboard, "SimpleDashboard");
  Imported im = import_and_check(p, "dashboard");
  ASSERT_TRUE(im.report["unsupported"].empty()) << im.report.dump(2);
  Trace r = run(im.dir, "dashboard", 4, [](json& s) {
    ASSERT_TRUE(s.contains("operator")) << s.dump(2);
    s["operator"]["timeline"] = json::array({{{"at", 0.0}, {"axes", {{"X", 0.0}, {"Y", 0.0}}}},
                                             {{"at", 1.0}, {"axes", {{"X", 0.4}, {"Y", -0.5}}}},
                                             {{"at", 2.5}, {"axes", {{"X", 0.0}, {"Y", 0.0}}}}});
  });
  EXPECT_NEAR(r.at(0.5).left, 0.0, 1e-9);
  EXPECT_NEAR(r.at(2.0).left, 0.6, 1e-9);
  EXPECT_NEAR(r.at(2.0).right, 0.4, 1e-9);
  EXPECT_NEAR(r.at(3.5).left, 0.0, 1e-9);
  EXPECT_GT(r.at(2.5).z, 0.3);  // it drove forwards
}

// The contracts as VPL files name them: a sample rebuilt by its user (".user.html") is the
// same service; the MRDS 1.0 NXT bumper speaks the contact sensors' contract; the Microsoft
// GPS-360 (a real receiver's latitude and longitude) is named as unsupported, with why.
TEST(VplServices, ContractVersionsAndTheRealGpsAreNamed) {
  EXPECT_NE(
      find_operation("http://schemas.microsoft.com/2008/11/simgpssensor.html", "Replace", true),
      nullptr);
  EXPECT_EQ(
      find_operation(kGps, "Replace", true),
      find_operation("http://schemas.microsoft.com/2008/11/simgpssensor.html", "Replace", true));
  const auto* bumper =
      find_operation("http://schemas.microsoft.com/2006/06/lego.nxt.bumper.html", "Update", true);
  ASSERT_NE(bumper, nullptr);
  EXPECT_EQ(bumper->block, "vpl/contact_update.diagram.json");
  EXPECT_NE(find_contract("http://schemas.microsoft.com/robotics/2007/07/lego/nxt/motor.user.html"),
            nullptr);

  Program p;
  const char* ms_gps = "http://schemas.microsoft.com/robotics/2007/03/microsoftgps.user.html";
  p.service("MicrosoftGps", ms_gps, "Gps");
  p.subscribe("__use__1", "MicrosoftGps", "Gps", "GpGgaNotification", ms_gps);
  p.calculate("show", "value");
  p.connect("__use__1.subscribe", "show.sink");
  Diagnostics diags;
  auto project = import_bytes(p.xml(), "realgps", diags);
  ASSERT_TRUE(project.has_value()) << format_diagnostics(diags);
  ASSERT_EQ(project->report["unsupported"].size(), 1u);
  std::string message = project->report["unsupported"][0]["message"];
  EXPECT_NE(message.find("geodetic"), std::string::npos) << message;
}

}  // namespace
}  // namespace formica::vpl
