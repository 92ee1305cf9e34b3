// A VPL program as its diagram file holds it (docs/vpl-import.md, "The file"): activities,
// their actions with nodes, nested snippets and connections, the services they use, and
// the layout of the ProgramView. Read from the XML once; the translation works on this.
#pragma once

#include <map>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "vpl/source.h"

namespace formica::vpl {

/// A typed field: of an activity's state, a request, a response or a notification.
struct Field {
  std::string name;
  std::string clr_type;  // "System.Double", "bool", "System.Int32[]", ... ("" when not given)
};

/// One node of an action: Calculate (also Data), NoOp, Choice, Join, Merge, Set, Get,
/// Reply, Notify or Invoke.
struct Node {
  std::string kind;
  std::string name;
  std::string path;        // its dotted model path: "program.activity.Start.__use__1.snippet.call"
  std::string expression;  // Calculate, NoOp
  struct Condition {
    std::string name;  // "cond", "else"
    std::string test;
    bool is_else = false;
  };
  std::vector<Condition> conditions;  // Choice
  std::vector<std::string> inputs;    // Join: message names; Merge: sink names
  bool skip = false;                  // a node of a request's transformation (Markers/Skip)
  std::string field;                  // Set, Get: "program.activity.StateType.Count"
  std::string target;                 // Reply: the response; Notify: the notification
  // Invoke
  std::string peer;       // "program.Motor.GenericMotor", "program.activity0.Worker"
  std::string operation;  // the DssType's last part: "SetDrivePower"
  std::string contract;
  std::string action;                       // a custom activity's action: "program.activity0.Drive"
  std::vector<std::string> responses;       // the response pins: "out", "fault", ...
  std::string response_choice;              // the pins' parent: "iftype" (call.iftype.out)
  std::vector<std::string> response_types;  // each pin's message: "Fault", "PromptResponse"
  // List (also CreateList), ListFunctions (also ListFunction): no corpus file has one, so
  // these are read from every child the editor may have written them in (docs/vpl-import.md)
  std::string function;   // "Append", "Insert", "Remove", ... (Function, Operation, Kind)
  std::string item_type;  // the list's items' CLR type (ItemType, Type, CreateKind/Type)
  pugi::xml_node xml;
};

/// Is a node kind VPL's List activity (makes a list) or its List Functions activity?
bool is_list_kind(std::string_view kind);
bool is_list_functions_kind(std::string_view kind);

struct Connection {
  std::string from, to;
  pugi::xml_node xml;
};

/// A notification source of a service or custom activity on the canvas.
struct Subscription {
  std::string path;  // "program.activity.Start.__use__.subscribe"
  std::string peer;
  std::string notification;  // "Update", "Replace"; "" for a custom activity's (all of them)
  std::string contract;
  pugi::xml_node xml;
};

/// A snippet and everything nested in it, flattened: the nodes, connections and
/// subscriptions of an action with their full paths.
struct Body {
  std::vector<Node> nodes;
  std::vector<Connection> connections;
  std::vector<Subscription> subscriptions;
};

struct Action {
  std::string name;
  std::string path;  // "program.activity0.Drive"
  bool is_start = false;
  std::vector<Field> request;
  struct Response {
    std::string name;  // "Result"
    std::vector<Field> fields;
  };
  std::vector<Response> responses;
  Body body;
  pugi::xml_node xml;
};

struct Notification {
  std::string name;
  std::vector<Field> fields;
};

struct Activity {
  std::string name;  // "activity", "activity0"
  bool is_root = false;
  std::vector<Field> state;
  std::vector<Notification> notifications;
  std::vector<Action> actions;
  std::vector<std::string> instances;  // "Worker", "TurningRadiusToWheelPowers"
  pugi::xml_node xml;
};

struct Service {
  std::string name;  // "DriveDifferentialTwoWheel"
  std::string friendly_name;
  std::string contract;
  std::vector<std::string> instances;  // "GenericDifferentialDrive"
  pugi::xml_node xml;
};

/// A box of the ProgramView: where a node was on the canvas, and a comment's text.
struct Box {
  double left = 0, top = 0;
  std::string kind;         // "Calculate", "Variable", "UseActivity", "Comment", ...
  std::string view_kind;    // Calculate's Kind: "Default" or "Create" (Data); Choice's
  std::string create_type;  // a Data box's type: "System.Double"
  std::string function;     // a List Functions box's function, if the view holds it
  std::string text;         // a comment's text
};

struct Program {
  std::vector<Activity> activities;
  std::vector<Service> services;
  std::map<std::string, Box> boxes;  // by model path
  struct Comment {
    std::string action;  // the action's model path it lies on
    Box box;
  };
  std::vector<Comment> comments;

  const Activity* activity(std::string_view name) const;
  const Service* service(std::string_view name) const;
};

/// The program of a parsed ViewModel document. Malformed parts are diagnostics (E307 and
/// up) with the element's path; what can still be read is returned.
std::optional<Program> read_program(const XmlFile& xml, Diagnostics& diags);

}  // namespace formica::vpl
