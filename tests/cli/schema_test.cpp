// `formica schema`: the JSON Schemas are made from the catalog and the loaders' key tables, the
// shipped copies in docs/schema/ are up to date, and each object of each schema allows exactly
// the keys its loader accepts. scripts/validate-schemas.py (ctest schema_validates_shipped_files)
// validates every shipped file against them with a real validator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>

#include "blocks/library.h"
#include "cli/formica_process.h"
#include "engine/load/loader.h"
#include "engine/run/cases.h"
#include "sim/scenario.h"

namespace formica {
namespace {

using json = nlohmann::ordered_json;
using testing::Ran;
using testing::read_text;
using testing::run_formica;
using testing::source_dir;

const json& def_of(const json& schema, const std::string& pointer) {
  return schema.at(json::json_pointer(pointer));
}

std::vector<std::string> keys_of(const json& object) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : object.items()) keys.push_back(k);
  return keys;
}

TEST(Schema, ShippedFilesAreUpToDate) {
  for (const auto& f : cli::schema_files()) {
    EXPECT_EQ(read_text(source_dir() / "docs" / "schema" / f.file), cli::schema_text(f.schema))
        << "docs/schema/" << f.file << " is stale: run build/cli/formica schema --out docs/schema";
  }
}

TEST(Schema, EachSaysItsFormatAndAnIdOfOurs) {
  for (const auto& f : cli::schema_files()) {
    EXPECT_EQ(f.schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
    EXPECT_EQ(f.schema["$id"], std::string(cli::kSchemaIdBase) + f.file);
    EXPECT_EQ(f.schema["properties"]["format"]["const"], f.schema["title"]);
  }
  EXPECT_EQ(cli::diagram_schema()["title"], kDiagramFormat);
  EXPECT_EQ(cli::scenario_schema()["title"], sim::kScenarioFormat);
}

// What JSON Schema calls the type of a literal of kind k ("" for any).
std::string json_type(Kind k) {
  switch (k) {
    case Kind::Bool:
      return "boolean";
    case Kind::Int:
      return "integer";
    case Kind::Number:
      return "number";
    case Kind::String:
      return "string";
    case Kind::List:
      return "array";
    case Kind::Record:
      return "object";
    case Kind::Any:
      break;
  }
  return "";
}

// A block parameter's schema: its doc and unit, its type and range, and "$name" unless it
// is text anyway.
void expect_param(const ParamInfo& p, json s, const std::string& where) {
  const std::string doc = s["description"];
  EXPECT_TRUE(doc.starts_with(p.doc)) << where << ": " << doc;
  if (!p.unit.empty()) {
    EXPECT_NE(doc.find("(" + p.unit + ")"), std::string::npos) << where << ": " << doc;
  }
  const bool textual = p.type.kind() == Kind::String || p.type.is_any();
  json literal = textual ? s : s["anyOf"][0];
  if (!textual) {
    EXPECT_EQ(s["anyOf"][1]["$ref"], "#/$defs/parameter_reference") << where;
  }
  if (!p.type.is_any()) {
    EXPECT_EQ(literal["type"], json_type(p.type.kind())) << where;
  }
  if (std::isfinite(p.min) && p.type.is_numeric()) {
    EXPECT_EQ(literal[p.min_exclusive ? "exclusiveMinimum" : "minimum"], p.min) << where;
  }
  if (std::isfinite(p.max) && p.type.is_numeric()) {
    EXPECT_EQ(literal[p.max_exclusive ? "exclusiveMaximum" : "maximum"], p.max) << where;
  }
}

// Each library block: its type among the choices, an if/then that gives its parameters, and
// each parameter with its type, range, unit, doc and whether it is required.
TEST(Schema, EveryLibraryBlockHasItsParametersWithTypesRangesUnitsAndDocs) {
  const json schema = cli::diagram_schema();
  json block = def_of(schema, "/$defs/block");  // a copy: operator[] on it is safe
  std::vector<std::string> types = block["properties"]["type"]["anyOf"][0]["enum"];
  EXPECT_EQ(types, standard_library().names());
  ASSERT_EQ(block["allOf"].size(), standard_library().all().size() + 1);  // + sub-diagrams
  size_t i = 0;
  for (const auto& b : standard_library().all()) {
    json rule = block["allOf"][i++];
    EXPECT_EQ(rule["if"]["properties"]["type"]["const"], b.type);
    EXPECT_EQ(rule["then"]["properties"]["params"]["$ref"], "#/$defs/params." + b.type);
    json params = def_of(schema, "/$defs/params." + b.type);
    EXPECT_EQ(params["additionalProperties"], false) << b.type;
    std::vector<std::string> names;
    std::vector<std::string> required;
    for (const auto& p : b.params) {
      names.push_back(p.name);
      if (p.required()) required.push_back(p.name);
      expect_param(p, params["properties"][p.name], b.type + "." + p.name);
    }
    EXPECT_EQ(keys_of(params["properties"]), names) << b.type;
    EXPECT_EQ(params.value("required", std::vector<std::string>{}), required) << b.type;
  }
}

// How many E009 the loader reports for `key`.
int unknown_key_reports(const Diagnostics& diags, const std::string& key) {
  int n = 0;
  for (const auto& d : diags.items()) {
    n += d.code == "E009" && d.message.find("'" + key + "'") != std::string::npos;
  }
  return n;
}

// An object of `base` (at `at`) and its schema (at `def`): every key the schema allows loads
// without E009, and a key it does not gives E009.
struct ObjectAt {
  std::string at;
  std::string def;
};

void expect_keys_match(const json& base, const json& schema, const std::vector<ObjectAt>& objects,
                       const std::function<Diagnostics(const json&)>& load) {
  ASSERT_FALSE(load(base).contains("E009")) << format_diagnostics(load(base));
  for (const auto& o : objects) {
    const json& allowed = def_of(schema, o.def).at("properties");
    ASSERT_FALSE(allowed.empty()) << o.def;
    for (const auto& [key, s] : allowed.items()) {
      json doc = base;
      json& object = doc.at(json::json_pointer(o.at));
      if (!object.contains(key)) object[key] = 0;
      EXPECT_EQ(unknown_key_reports(load(doc), key), 0) << o.at << ": '" << key << "'";
    }
    json doc = base;
    doc.at(json::json_pointer(o.at))["zz_not_a_key"] = 0;
    EXPECT_EQ(unknown_key_reports(load(doc), "zz_not_a_key"), 1) << o.at;
  }
}

const json kDiagram = json::parse(R"({
  "format": "formica-diagram/1",
  "params": {"p": {"type": "number", "default": 1}},
  "inputs": {"i": {"type": "number"}},
  "outputs": {"o": {"type": "number"}},
  "variables": {"v": {"type": "int", "initial": 0}},
  "blocks": [{"id": "b", "type": "flow.clock"}],
  "wires": [{"from": "b.tick", "to": "outputs.o"}]
})");

TEST(Schema, EveryKeyOfADiagramSchemaIsOneTheLoaderAcceptsAndNoOther) {
  expect_keys_match(kDiagram, cli::diagram_schema(),
                    {{"", ""},
                     {"/blocks/0", "/$defs/block"},
                     {"/wires/0", "/$defs/wire"},
                     {"/params/p", "/$defs/param_declaration"},
                     {"/inputs/i", "/$defs/port_declaration"},
                     {"/outputs/o", "/$defs/port_declaration"},
                     {"/variables/v", "/$defs/variable_declaration"}},
                    [](const json& doc) {
                      Diagnostics diags;
                      load_diagram_text(doc.dump(), "keys.diagram.json", diags);
                      return diags;
                    });
}

// Loads a file written into a scratch folder.
Diagnostics load_written(const json& doc, const std::string& name,
                         const std::function<void(const std::string&, Diagnostics&)>& load) {
  const auto path = testing::scratch_dir("schema-keys") / name;
  std::ofstream(path) << doc.dump(2);
  Diagnostics diags;
  load(path.string(), diags);
  return diags;
}

TEST(Schema, EveryKeyOfAScenarioSchemaIsOneTheLoaderAcceptsAndNoOther) {
  const json base = json::parse(R"({
    "format": "formica-scenario/1", "duration": 1,
    "world": {"obstacles": [{"name": "crate", "pose": {"x": 3, "z": 3}}]},
    "robots": [{"name": "r1", "start": {"x": 0},
                "sensors": {"gps": {}, "compass": {}, "laser": {}, "bumpers": {}, "drive": {}}}],
    "operator": {"robot": "r1", "timeline": [{"at": 0}]},
    "events": [{"at": 0, "do": "move_obstacle", "obstacle": "crate", "pose": {"x": 1}}],
    "expect": {"reach": [{"robot": "r1", "x": 0, "z": 0, "within": 1}]}
  })");
  const std::string sensors = "/$defs/sensors/properties/";
  expect_keys_match(base, cli::scenario_schema(),
                    {{"", ""},
                     {"/world", "/$defs/world"},
                     {"/world/obstacles/0", "/$defs/obstacle"},
                     {"/world/obstacles/0/pose", "/$defs/pose"},
                     {"/robots/0", "/$defs/robot"},
                     {"/robots/0/start", "/$defs/pose"},
                     {"/robots/0/sensors", "/$defs/sensors"},
                     {"/robots/0/sensors/gps", sensors + "gps"},
                     {"/robots/0/sensors/compass", sensors + "compass"},
                     {"/robots/0/sensors/laser", sensors + "laser"},
                     {"/robots/0/sensors/bumpers", sensors + "bumpers"},
                     {"/robots/0/sensors/drive", sensors + "drive"},
                     {"/operator", "/$defs/operator"},
                     {"/operator/timeline/0", "/$defs/operator/properties/timeline/items"},
                     {"/events/0", "/$defs/event"},
                     {"/expect", "/$defs/expect"},
                     {"/expect/reach/0", "/$defs/expect/properties/reach/items"}},
                    [](const json& doc) {
                      return load_written(doc, "keys.scenario.json",
                                          [](const std::string& path, Diagnostics& diags) {
                                            sim::load_scenario_file(path, diags);
                                          });
                    });
}

TEST(Schema, EveryKeyOfACaseFileSchemaIsOneTheLoaderAcceptsAndNoOther) {
  json base = {{"format", "formica-cases/1"},
               {"diagram", kDiagram},
               {"cases", json::array({{{"name", "c"}, {"steps", json::array({{{"at", 0}}})}}})}};
  expect_keys_match(base, cli::cases_schema(),
                    {{"", ""},
                     {"/cases/0", "/properties/cases/items"},
                     {"/cases/0/steps/0", "/properties/cases/items/properties/steps/items"},
                     {"/diagram", "/$defs/diagram"},
                     {"/diagram/blocks/0", "/$defs/block"}},
                    [](const json& doc) {
                      return load_written(doc, "keys.cases.json",
                                          [](const std::string& path, Diagnostics& diags) {
                                            check_case_file(path, standard_library(), diags);
                                          });
                    });
}

TEST(Schema, TheScenarioSchemaNamesTheShapesModelsAndEventsTheLoaderKnows) {
  const json schema = cli::scenario_schema();
  std::vector<std::string> events = def_of(schema, "/$defs/event/properties/do/enum");
  std::vector<std::string> known;
  for (const auto& e : sim::event_targets()) known.emplace_back(e.name);
  EXPECT_EQ(events, known);
  EXPECT_EQ(def_of(schema, "/$defs/obstacle/properties/shape/enum"),
            json::array({"box", "cylinder"}));
  EXPECT_EQ(def_of(schema, "/$defs/robot/properties/model/enum"), json::array({"pioneer3dx"}));
}

// Before the case loader checked its keys, a misspelt "expect" expected nothing and passed.
TEST(CaseFile, AMisspeltKeyIsE009NotACaseThatPasses) {
  Diagnostics diags;
  auto results = run_case_file(
      (testing::data_dir() / "bad" / "E009-unknown-key-in-a-case.cases.json").string(),
      standard_library(), diags);
  EXPECT_TRUE(results.empty());
  ASSERT_EQ(unknown_key_reports(diags, "expcet"), 1) << format_diagnostics(diags);
  const Diagnostic& d = diags.items().front();
  EXPECT_EQ(d.loc.line, 20);
  EXPECT_NE(d.hint.find("'expect'"), std::string::npos) << d.hint;
}

// The command ------------------------------------------------------------------------------

TEST(CliSchema, OutWritesTheThreeFilesAsShipped) {
  const auto dir = testing::scratch_dir("schema-out");
  Ran r = run_formica({"schema", "--out", dir.string()});
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  for (const char* file : {"formica-diagram-1.schema.json", "formica-scenario-1.schema.json",
                           "formica-cases-1.schema.json"}) {
    EXPECT_NE(r.out.find((dir / file).string()), std::string::npos) << r.out;
    EXPECT_EQ(read_text(dir / file), read_text(source_dir() / "docs" / "schema" / file)) << file;
  }
}

TEST(CliSchema, WithoutOutPrintsTheDiagramsOrTheKindAsked) {
  Ran diagram = run_formica({"schema"});
  ASSERT_EQ(diagram.code, cli::kExitOk) << diagram.err;
  EXPECT_EQ(diagram.out, read_text(source_dir() / "docs/schema/formica-diagram-1.schema.json"));
  Ran cases = run_formica({"schema", "cases"});
  EXPECT_EQ(cases.out, read_text(source_dir() / "docs/schema/formica-cases-1.schema.json"));
  const auto dir = testing::scratch_dir("schema-one");
  Ran one = run_formica({"schema", "scenario", "--out", dir.string()});
  ASSERT_EQ(one.code, cli::kExitOk) << one.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "formica-scenario-1.schema.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "formica-diagram-1.schema.json"));
}

TEST(CliSchema, AFolderThatCannotBeWrittenFailsWithOneNotTwo) {
  const auto dir = testing::scratch_dir("schema-unwritable");
  std::ofstream(dir / "a-file") << "not a folder";
  Ran r = run_formica({"schema", "--out", (dir / "a-file" / "schema").string()});
  EXPECT_EQ(r.code, cli::kExitFailed);
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
}

TEST(CliSchema, AnUnknownKindIsBadUsage) {
  Ran r = run_formica({"schema", "scenarios"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("'scenarios' is not diagram, scenario or cases"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("see 'formica schema --help'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace formica
