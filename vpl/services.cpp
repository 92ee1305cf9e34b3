#include "vpl/services.h"

namespace formica::vpl {
namespace {

constexpr std::string_view kDrive = "http://schemas.microsoft.com/robotics/2006/05/drive.html";
constexpr std::string_view kMotor = "http://schemas.microsoft.com/robotics/2006/05/motor.html";
constexpr std::string_view kContact = "http://schemas.microsoft.com/2006/06/contactsensor.html";
constexpr std::string_view kLaser = "http://schemas.microsoft.com/xw/2005/12/sicklrf.html";
constexpr std::string_view kTimer = "http://schemas.microsoft.com/robotics/2006/08/timer.html";
constexpr std::string_view kDialog = "http://schemas.microsoft.com/robotics/2006/08/dialog.html";
constexpr std::string_view kSpeech = "http://schemas.microsoft.com/2006/05/texttospeech.html";
constexpr std::string_view kMath = "http://schemas.microsoft.com/robotics/2006/08/math.html";
constexpr std::string_view kGame =
    "http://schemas.microsoft.com/robotics/2006/09/gamecontroller.html";
constexpr std::string_view kXInput =
    "http://schemas.microsoft.com/robotics/2006/09/xinputgamepad.html";
constexpr std::string_view kWaitDrive =
    "http://schemas.microsoft.com/robotics/2008/09/waitfordrivecompletion.html";
constexpr std::string_view kNxtBrick =
    "http://schemas.microsoft.com/robotics/2007/07/lego/nxt/brick.html";
constexpr std::string_view kNxtSonar =
    "http://schemas.microsoft.com/robotics/2007/07/lego/nxt/sonarsensor.html";
constexpr std::string_view kIRobotDrive =
    "http://schemas.microsoft.com/robotics/2006/12/irobot/drive.html";
constexpr std::string_view kNxtDrive =
    "http://schemas.microsoft.com/robotics/2007/07/lego/nxt/drive.html";
constexpr std::string_view kRoomba = "http://schemas.microsoft.com/robotics/2007/01/irobot.html";
constexpr std::string_view kJoystick =
    "http://schemas.microsoft.com/robotics/2007/08/joystickform.html";
constexpr std::string_view kDirection =
    "http://schemas.microsoft.com/robotics/2006/08/directiondialog.html";
constexpr std::string_view kSimLaser =
    "http://schemas.microsoft.com/robotics/simulation/services/2006/05/simulatedlrf.html";

}  // namespace

const std::vector<ServiceOperation>& service_operations() {
  static const std::vector<ServiceOperation> ops = {
      // clang-format off
      // Generic Differential Drive
      {kDrive, "SetDrivePower", false, "actuator.set_power", "{}", {{"LeftWheelPower", "left", "0.0"}, {"RightWheelPower", "right", "0.0"}}, "", "done"},
      {kDrive, "AllStop", false, "actuator.stop", "{}", {}, "in", "done"},
      {kDrive, "EnableDrive", false, "actuator.enable", "{}", {{"Enable", "enable", "true"}}, "", "done"},
      {kDrive, "DriveDistance", false, "actuator.drive_distance", "{}", {{"Distance", "distance", "0.0", "x * sign(${Power})"}, {"Power", "power", "", "abs(x)"}}, "", "done", "{DriveDistanceStage: \"Completed\", RotateDegreesStage: \"InitialRequest\", Distance: value, Degrees: 0.0}"},
      {kDrive, "RotateDegrees", false, "actuator.rotate_degrees", "{}", {{"Degrees", "degrees", "0.0", "x * sign(${Power})"}, {"Power", "power", "", "abs(x)"}}, "", "done", "{DriveDistanceStage: \"InitialRequest\", RotateDegreesStage: \"Completed\", Distance: 0.0, Degrees: value}"},
      {kDrive, "DriveDistance", true, "flow.merge", "{}", {}, "", "out", "{DriveDistanceStage: \"Completed\", RotateDegreesStage: \"InitialRequest\", Distance: value, Degrees: 0.0}", {"actuator.drive_distance", "done"}},
      {kDrive, "RotateDegrees", true, "flow.merge", "{}", {}, "", "out", "{DriveDistanceStage: \"InitialRequest\", RotateDegreesStage: \"Completed\", Distance: 0.0, Degrees: value}", {"actuator.rotate_degrees", "done"}},
      // Generic Motor: onto both wheels of the drive
      {kMotor, "SetMotorPower", false, "actuator.set_power", "{}", {{"TargetPower", "left", "0.0"}, {"TargetPower", "right", "0.0"}}, "", "done", "", {}, "the generic motor drives both wheels of the robot's drive at the same power"},
      // Contact sensors
      {kContact, "Update", true, "vpl/contact_update.diagram.json", "{}", {}, "", "Update"},
      {kContact, "Get", false, "sensor.bumpers", "{}", {}, "read", "pressed"},
      // The SICK laser, as VPL saw it (millimetres)
      {kLaser, "Replace", true, "vpl/laser_replace.diagram.json", "{}", {}, "", "Replace"},
      {kLaser, "Get", false, "vpl/laser_get.diagram.json", "{}", {}, "read", "Replace"},
      // Timer (milliseconds in VPL, seconds in Formica)
      {kTimer, "Wait", false, "flow.wait", R"({"duration": ${Timeout/1000}})", {}, "in", "out"},
      {kTimer, "SetTimer", false, "flow.timer", R"({"interval": ${Interval/1000}})", {}, "set", "out"},
      {kTimer, "FireTimer", true, "flow.merge", "{}", {}, "", "out", "", {"flow.timer", "out"}},
      {kTimer, "TimerComplete", true, "flow.merge", "{}", {}, "", "out", "", {"flow.timer", "out"}},
      {kTimer, "Get", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the timer's state: nothing to read"},
      {kTimer, "Tick", true, "flow.clock", R"({"period": 1.0})", {}, "", "tick"},
      // Simple Dialog, Text To Speech: messages in events.jsonl
      {kDialog, "Alert", false, "ui.alert", "{}", {{"Message", "in", "\"\""}}, "", "out"},
      {kDialog, "Prompt", false, "ui.prompt", "{}", {{"Message", "in", "\"\""}}, "", "answer", "{TextData: value, Confirmed: true}"},
      {kSpeech, "SayText", false, "ui.say", "{}", {{"SpeechText", "in", "\"\""}}, "", "done"},
      // Math Functions
      {kMath, "Sqrt", false, "math.sqrt", "{}", {{"A", "x", "0.0"}}, "", "out", "{Result: value}"},
      {kMath, "Pow", false, "math.pow", "{}", {{"A", "a", "0.0"}, {"B", "b", "0.0"}}, "", "out", "{Result: value}"},
      {kMath, "Atan2", false, "math.atan2", "{}", {{"A", "y", "0.0"}, {"B", "x", "0.0"}}, "", "out", "{Result: deg(value)}"},
      {kMath, "Sin", false, "math.sin", "{}", {{"A", "x", "0.0", "rad(x)"}}, "", "out", "{Result: value}"},
      {kMath, "Cos", false, "math.cos", "{}", {{"A", "x", "0.0", "rad(x)"}}, "", "out", "{Result: value}"},
      {kMath, "Round", false, "flow.calculate", R"({"expression": "{Result: round(A)}"})", {}, "in", "out"},
      {kMath, "Random", false, "math.random", R"({"min": 0.0, "max": 1.0})", {}, "trigger", "out", "{Result: value}"},
      // Game controllers: the scenario's operator, with the controller's own axis names
      {kGame, "UpdateAxes", true, "vpl/gamecontroller_axes.diagram.json", "{}", {}, "", "Axes"},
      {kGame, "Get", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the controller's state comes with its notifications: the message passes on"},
      {kXInput, "ThumbsticksChanged", true, "vpl/xinput_thumbsticks.diagram.json", "{}", {}, "", "Thumbsticks"},
      {kXInput, "TriggersChanged", true, "vpl/xinput_triggers.diagram.json", "{}", {}, "", "Triggers"},
      {kXInput, "ButtonsChanged", true, "vpl/xinput_buttons.diagram.json", "{}", {}, "", "Buttons"},
      {kXInput, "Get", false, "vpl/xinput_state.diagram.json", "{}", {}, "read", "State"},
      {kXInput, "SetVibration", false, "flow.noop", "{}", {}, "in", "out", "", {}, "a gamepad's vibration has no effect in the simulation: the message passes on"},
      // Wait for drive completion: Formica's DriveDistance and RotateDegrees answer on
      // completion, so the wait has nothing left to wait for.
      {kWaitDrive, "Replace", true, "flow.merge", "{}", {}, "", "out", "{LastStatus: \"Completed\"}", {"actuator.drive_distance", "done", "actuator.rotate_degrees"}},
      // iRobot Create / Roomba hardware: its drive command onto the differential drive
      {kRoomba, "RoombaDrive", false, "vpl/roomba_drive.diagram.json", "{}", {{"Velocity", "Velocity", "0"}, {"Radius", "Radius", "32768"}}, "", "done"},
      {kRoomba, "UpdateBumpsCliffsAndWalls", true, "vpl/irobot_bumps.diagram.json", "{}", {}, "", "Update"},
      {kRoomba, "UpdateMode", true, "flow.start", "{}", {}, "", "out", "{RoombaMode: \"Safe\"}", {}, "the simulated Create is in Safe mode from the start"},
      {kRoomba, "RoombaSetMode", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the simulated Create is in Safe mode from the start: nothing to set"},
      {kRoomba, "Connect", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the simulated Create is connected from the start"},
      // The desktop joystick form and the direction dialog: the scenario's operator
      {kJoystick, "UpdateAxes", true, "vpl/gamecontroller_axes.diagram.json", "{}", {}, "", "Axes"},
      {kJoystick, "Get", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the joystick's state comes with its notifications: the message passes on"},
      {kDirection, "ButtonPress", true, "vpl/direction_buttons.diagram.json", "{}", {}, "", "Pressed"},
      {kDirection, "ButtonRelease", true, "vpl/direction_buttons.diagram.json", "{}", {}, "", "Released"},
      {kDirection, "Get", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the dialog's state comes with its notifications: the message passes on"},
      {kWaitDrive, "Wait", false, "flow.noop", "{}", {}, "in", "out", "2", {}, "DriveDistance and RotateDegrees answer when the motion is complete: nothing to wait for"},
      // LEGO NXT
      {kNxtBrick, "Get", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the brick's state: nothing to read in the simulation"},
      {kNxtSonar, "ConnectToBrick", false, "flow.noop", "{}", {}, "in", "out", "", {}, "the simulated sensor is connected from the start"},
      {kNxtSonar, "SonarSensorUpdate", true, "vpl/nxt_sonar.diagram.json", "{}", {}, "", "Update"},
      // clang-format on
  };
  return ops;
}

const std::vector<ServiceContract>& service_contracts() {
  static const std::vector<ServiceContract> contracts = {
      {kDrive, "Generic Differential Drive", true},
      {kMotor, "Generic Motor", true},
      {kContact, "Generic Contact Sensors", true},
      {kLaser, "SICK Laser Range Finder", true},
      {kSimLaser, "Simulated Laser Range Finder", true, "the laser's simulated partner"},
      {kTimer, "Timer", false},
      {kDialog, "Simple Dialog", false},
      {kSpeech, "Text To Speech", false},
      {kMath, "Math Functions", false},
      {kGame, "Game Controller", false},
      {kXInput, "XInput Controller", false},
      {kWaitDrive, "Wait For Drive Completion", true},
      {kNxtBrick, "LEGO NXT Brick", true},
      {kNxtSonar, "LEGO NXT Ultrasonic Sensor", true},
      {kIRobotDrive, "iRobot Generic Drive", true},
      {kNxtDrive, "LEGO NXT Drive", true},
      {kRoomba, "iRobot Create / Roomba", true},
      {kJoystick, "Desktop Joystick", false},
      {kDirection, "Direction Dialog", false},
  };
  return contracts;
}

const ServiceOperation* find_operation(std::string_view contract, std::string_view operation,
                                       bool notification) {
  // Other robots' drives speak the generic drive's contract: the same operations, mapped
  // onto the robot's differential drive.
  if (contract == kIRobotDrive || contract == kNxtDrive) contract = kDrive;
  for (const auto& op : service_operations()) {
    if (op.contract == contract && op.operation == operation && op.notification == notification)
      return &op;
  }
  return nullptr;
}

const ServiceContract* find_contract(std::string_view contract) {
  for (const auto& c : service_contracts()) {
    if (c.contract == contract) return &c;
  }
  return nullptr;
}

const std::vector<std::pair<std::string_view, std::string_view>>& enum_constants() {
  static const std::vector<std::pair<std::string_view, std::string_view>> constants = {
      {"DriveStage.InitialRequest", "\"InitialRequest\""},
      {"DriveStage.Started", "\"Started\""},
      {"DriveStage.Completed", "\"Completed\""},
      {"DriveStage.Canceled", "\"Canceled\""},
      {"ButtonDirection.Forwards", "\"Forwards\""},
      {"ButtonDirection.Backwards", "\"Backwards\""},
      {"ButtonDirection.Left", "\"Left\""},
      {"ButtonDirection.Right", "\"Right\""},
      {"ButtonDirection.Stop", "\"Stop\""},
      {"BumpsWheeldrops.BumpRight", "1"},
      {"BumpsWheeldrops.BumpLeft", "2"},
      {"BumpsWheeldrops.WheelDropRight", "4"},
      {"BumpsWheeldrops.WheelDropLeft", "8"},
      {"BumpsWheeldrops.WheelDropCaster", "16"},
      {"RoombaMode.Off", "\"Off\""},
      {"RoombaMode.Passive", "\"Passive\""},
      {"RoombaMode.Safe", "\"Safe\""},
      {"RoombaMode.Full", "\"Full\""},
  };
  return constants;
}

}  // namespace formica::vpl
