// The table of every diagnostic code. Codes are stable: never renumber, only add.
// docs/diagnostics.md is generated from this table (`formica diagnostics --markdown`), and
// DiagnosticCodes.EveryCodeHasATest (tests/engine/diagnostics_test.cpp) fails if any code here
// has no test producing it: a file in tests/data/bad/ named after it, or a generated case.
#include "engine/core/diagnostics.h"

namespace formica {

namespace {

// VPL import (formica import-vpl, docs/vpl-import.md): a table of its own.
std::vector<DiagnosticCode> vpl_import_codes() {
  return {
      {"E300", Severity::Error, "cannot read VPL source",
       "The file or folder given to import-vpl does not exist, cannot be read, or holds no VPL "
       "project (*.mvpl) and no diagram (Diagrams.xml.compressed, Dataflow.xml.compressed)."},
      {"E301", Severity::Error, "not gzip",
       "A VPL diagram file (*.xml.compressed) is a gzip stream; this file does not start like "
       "one."},
      {"E302", Severity::Error, "truncated or corrupt gzip",
       "The gzip stream ends early or its data is damaged."},
      {"E303", Severity::Error, "VPL input too large",
       "A file is larger than 50 MiB, a gzip stream expands past 64 MiB, or the XML nests deeper "
       "than 256 elements or holds more than two million: the importer reads no further."},
      {"E304", Severity::Error, "malformed XML",
       "The project or diagram file is not well-formed XML; the position is where the parser "
       "stopped."},
      {"E305", Severity::Error, "wrong root element",
       "A VPL diagram's root element is <ViewModel>, a project file's <RoboticsProject>."},
      {"E306", Severity::Error, "document type declaration",
       "The XML declares a document type (<!DOCTYPE>). VPL files have none, and the importer "
       "reads no DTD and expands no entity, so an entity-expansion bomb never expands."},
      {"E307", Severity::Error, "no VPL program",
       "The diagram has no <Program> or no activity, or the project file names no diagram."},
      {"E308", Severity::Error, "unknown VPL activity",
       "A node calls an action of a custom activity that the program does not define."},
      {"E309", Severity::Error, "cycle of custom activities",
       "Custom activities call each other in a cycle. An activity calling itself is VPL's "
       "recursion and imports as a loop; a cycle through others cannot become sub-diagrams."},
      {"W310", Severity::Warning, "VPL part not imported",
       "A node of a kind the importer does not know, or a connection naming a pin it cannot "
       "find, is left out; the report lists it."},
      {"W311", Severity::Warning, "response of a recursive call",
       "A custom activity calls itself and uses the call's response. The importer turns the "
       "recursion into a loop, which delivers the response only to the outermost caller."},
      {"E312", Severity::Error, "VPL diagram file missing",
       "The project file names a diagram file that is not beside it."},
  };
}

// Scenarios (formica-scenario/1).
std::vector<DiagnosticCode> scenario_codes() {
  return {
      {"E100", Severity::Error, "unknown robot model",
       "The robot's \"model\" is not one the world provides (pioneer3dx)."},
      {"E101", Severity::Error, "robot inside an obstacle",
       "A robot's start pose overlaps an obstacle's footprint."},
      {"E102", Severity::Error, "overlapping robots",
       "Two robots start with overlapping footprints."},
      {"E103", Severity::Error, "robot diagram not found",
       "The file named by a robot's \"diagram\" does not exist."},
      {"E104", Severity::Error, "invalid world setting",
       "A physics step, duration or rate that is not positive, a time past 1e6 s (in a "
       "scenario or a case file's step), or a setting outside its range."},
      {"E105", Severity::Error, "unknown scenario event",
       "A timeline event whose \"do\" is not one the world knows, or an \"events_seen\" or "
       "\"events_never\" expectation on a kind of event that runs do not log."},
      {"E106", Severity::Error, "unknown robot or obstacle",
       "A timeline entry or expectation names a robot or obstacle the scenario does not have, "
       "or an \"obstacle_at_end\" names a static obstacle (only a movable one can be put "
       "back)."},
      {"E107", Severity::Error, "duplicate name", "Two robots, or two obstacles, share a name."},
      {"E108", Severity::Error, "invalid obstacle",
       "An obstacle with an unknown shape or a non-positive size or mass."},
      {"E109", Severity::Error, "robot diagram has errors",
       "The diagram of a robot does not compile; its own diagnostics follow."},
      {"E110", Severity::Error, "robot output of the wrong type",
       "A robot diagram declares a root output that the scenario runner reads (formation, target, "
       "formation_error, event) with a type the runner cannot read. The runner's table of outputs "
       "is in docs/runs.md."},
      {"W111", Severity::Warning, "retired robot output name",
       "A robot diagram declares a root output named error. The runner reads a robot's distance to "
       "its target from formation_error: error is the fault output of every block."},
  };
}

// The scenario codes, then the VPL import's, before N001 (the last).
std::vector<DiagnosticCode> with_scenario_and_vpl_import(std::vector<DiagnosticCode> codes) {
  auto scenario = scenario_codes();
  auto vpl = vpl_import_codes();
  codes.insert(codes.end() - 1, scenario.begin(), scenario.end());
  codes.insert(codes.end() - 1, vpl.begin(), vpl.end());
  return codes;
}

}  // namespace

const std::vector<DiagnosticCode>& diagnostic_codes() {
  static const std::vector<DiagnosticCode> codes = with_scenario_and_vpl_import({
      // Files
      {"E001", Severity::Error, "malformed JSON",
       "The file is not valid JSON. The position is where the parser stopped."},
      {"E002", Severity::Error, "empty file", "The file holds nothing but whitespace."},
      {"E003", Severity::Error, "missing or wrong format version",
       "Every file starts with \"format\": \"formica-diagram/1\" (or formica-scenario/1)."},
      {"E004", Severity::Error, "not a text file",
       "The file holds NUL bytes or is not valid UTF-8: probably a binary file."},
      {"E005", Severity::Error, "nesting too deep",
       "JSON nested deeper than the loader accepts (256 levels)."},
      {"E006", Severity::Error, "file too large",
       "The file is larger than the loader accepts (64 MiB)."},
      {"E007", Severity::Error, "cannot read file", "The file does not exist or cannot be opened."},
      {"E008", Severity::Error, "wrong shape",
       "A section has the wrong JSON type (an object where a list is expected, a number where a "
       "string is)."},
      {"E009", Severity::Error, "unknown key",
       "A key that the format does not define; probably a typo."},
      // Blocks
      {"E010", Severity::Error, "unknown block type",
       "The block's type is not in the library and names no diagram file."},
      {"E011", Severity::Error, "missing block id", "Every block needs an \"id\"."},
      {"E012", Severity::Error, "duplicate block id",
       "Two blocks in one diagram have the same id."},
      {"E013", Severity::Error, "invalid id",
       "Ids are letters, digits and underscores, starting with a letter or underscore; 'inputs' "
       "and 'outputs' are reserved."},
      {"E014", Severity::Error, "missing block type", "Every block needs a \"type\"."},
      {"E015", Severity::Error, "string too long",
       "A string or key longer than the loader accepts (1 MiB): the file is not read further."},
      {"E016", Severity::Error, "too many blocks",
       "A diagram file holds more than 200,000 blocks, or a diagram more than 500,000 once its "
       "sub-diagrams are flattened (each use counts): its blocks are not compiled."},
      {"E017", Severity::Error, "too many wires",
       "A diagram file holds more than 400,000 wires: its blocks and wires are not read."},
      // Wires
      {"E020", Severity::Error, "wire to an unknown block",
       "A wire names a block id that the diagram does not have."},
      {"E021", Severity::Error, "unknown input port",
       "A wire ends at an input the block does not have."},
      {"E022", Severity::Error, "unknown output port",
       "A wire starts at an output the block does not have."},
      {"E023", Severity::Error, "malformed wire end", "Wire ends are written \"block.port\"."},
      {"E024", Severity::Error, "input wired twice",
       "An input takes one wire. Combine streams with a flow.merge or flow.join first."},
      {"E025", Severity::Error, "duplicate port",
       "A block's parameters define the same port name twice."},
      {"W026", Severity::Warning, "input never connected",
       "A block with an unconnected input can never fire under the all-inputs rule; an "
       "unconnected input of flow.latest keeps its field at zero and `ready` false."},
      {"E027", Severity::Error, "unknown field on a wire end",
       "A wire's from end names a field (\"law.out.left\") that the record its port carries "
       "does not have, or the port carries no record: a number, or a value of type any, whose "
       "fields cannot be checked."},
      // Parameters
      {"E030", Severity::Error, "unknown parameter",
       "The block type has no parameter of that name; or a live edit "
       "(CompileOptions::block_params) "
       "names a block path the diagram does not have."},
      {"E031", Severity::Error, "wrong parameter type",
       "The parameter's value does not have the declared type, or is one its block cannot take "
       "(a flow.switch without cases, a flow.latest input named like its own ports or field)."},
      {"E032", Severity::Error, "parameter out of range",
       "A numeric parameter is outside the range its block declares."},
      {"E033", Severity::Error, "missing required parameter",
       "The block type has a parameter without default that was not given."},
      {"E034", Severity::Error, "undeclared diagram parameter",
       "A \"$name\" reference names no parameter declared in the diagram's \"params\"."},
      {"E035", Severity::Error, "invalid parameter declaration",
       "A diagram parameter needs a known \"type\" and a default of that type."},
      {"W036", Severity::Warning, "unused diagram parameter",
       "A declared diagram parameter is never referenced: a leftover, or a typo in a reference."},
      {"E037", Severity::Error, "unknown type",
       "A type name that is not bool, int, number, string, list<T>, a record or a known record "
       "name."},
      // Types and schedule
      {"E040", Severity::Error, "type mismatch",
       "A wire connects an output to an input of an incompatible type. int widens to number; "
       "nothing else converts."},
      {"E041", Severity::Error, "inputs of differing types",
       "A Merge's inputs must all carry the same type."},
      {"E042", Severity::Error, "cycle without state",
       "A cycle of wires within one wave. Break it with a state-holding block (flow.variable, "
       "flow.delay) or a flow.wait."},
      {"W043", Severity::Warning, "Join fed from independent sources",
       "A Join (or any block that needs all its inputs) completes only with messages of one "
       "wave; inputs reached from different sources will never meet. Combine independent "
       "streams with flow.latest, which keeps the latest message of each input and sends them "
       "all whenever one arrives (or on its trigger)."},
      {"W044", Severity::Warning, "block never fires",
       "No source reaches this block, so it can never fire."},
      // Expressions
      {"E050", Severity::Error, "expression syntax error", "The expression could not be parsed."},
      {"E051", Severity::Error, "unknown name in expression",
       "A name that is neither value, a field of the incoming message, state.X nor a function."},
      {"E052", Severity::Error, "expression type error",
       "An operator or function applied to operands of the wrong type."},
      {"E053", Severity::Error, "unknown function",
       "The expression calls a function that does not exist."},
      {"E054", Severity::Error, "wrong number of arguments",
       "A function was called with the wrong number of arguments."},
      {"E055", Severity::Error, "unknown field",
       "Member access to a field the record does not have."},
      {"E056", Severity::Error, "expression too complex",
       "The expression nests deeper than the parser accepts."},
      // Sub-diagrams
      {"E060", Severity::Error, "recursive diagram",
       "A diagram uses itself, directly or through others, or sub-diagrams nest more than 64 "
       "deep."},
      {"E061", Severity::Error, "invalid diagram interface",
       "A diagram's inputs or outputs declaration is malformed, or a wire uses one it does not "
       "declare."},
      {"E062", Severity::Error, "output never driven",
       "A declared diagram output has no wire feeding it."},
      // Variables
      {"E070", Severity::Error, "unknown variable",
       "A flow.variable block or a state.X reference names no declared variable."},
      {"E071", Severity::Error, "invalid variable declaration",
       "A variable needs a known type and an initial value of that type."},
      {"W080", Severity::Warning, "VPL operation without an equivalent",
       "A vpl.unsupported block (its VPL service, contract, operation): it loads, never runs."},
      {"E081", Severity::Error, "unsupported VPL operation in a run",
       "formica run, formica test and the studio refuse it, naming every vpl.unsupported block."},
      // Notes
      {"N001", Severity::Note, "too many diagnostics", "Collection stopped after 500 diagnostics."},
  });
  return codes;
}

}  // namespace formica
