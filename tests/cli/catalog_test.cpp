// The generated documents must match what the code says: docs/blocks.md from the block
// descriptors, docs/diagnostics.md from the code table. Regenerate with
//   build/cli/formica blocks --markdown > docs/blocks.md
//   build/cli/formica diagnostics --markdown > docs/diagnostics.md
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "blocks/library.h"
#include "cli/commands.h"
#include "engine/expr/expr.h"
#include "engine/load/loader.h"
#include "formica_process.h"
#include "support/paths.h"

namespace formica {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Catalog, BlocksDocIsUpToDate) {
  EXPECT_EQ(read(formica::testing::source_dir() / "docs" / "blocks.md"), cli::blocks_markdown())
      << "docs/blocks.md is stale: run build/cli/formica blocks --markdown > docs/blocks.md";
}

// Every row of the catalog's tables has its table's columns: a '|' in a doc or a type
// (an expression quoted, a record type) is escaped, never a cell border.
TEST(Catalog, EveryTableRowHasItsColumns) {
  std::stringstream in(cli::blocks_markdown());
  size_t columns = 0;
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with("|")) {
      columns = 0;
      continue;
    }
    size_t borders = 0;
    for (size_t i = 0; i < line.size(); ++i)
      borders += line[i] == '|' && (i == 0 || line[i - 1] != '\\');
    if (columns == 0) {
      columns = borders;  // the header row
      continue;
    }
    EXPECT_EQ(borders, columns) << line;
    ++rows;
  }
  EXPECT_GT(rows, 500);
}

TEST(Catalog, DiagnosticsDocIsUpToDate) {
  EXPECT_EQ(read(formica::testing::source_dir() / "docs" / "diagnostics.md"),
            cli::diagnostics_markdown())
      << "docs/diagnostics.md is stale: run build/cli/formica diagnostics --markdown > "
         "docs/diagnostics.md";
}

TEST(Catalog, EveryBlockPortAndParameterIsDocumented) {
  for (const auto& b : standard_library().all()) {
    EXPECT_FALSE(b.doc.empty()) << b.type;
    for (const auto& p : b.inputs) EXPECT_FALSE(p.doc.empty()) << b.type << " input " << p.name;
    for (const auto& p : b.outputs) EXPECT_FALSE(p.doc.empty()) << b.type << " output " << p.name;
    for (const auto& p : b.params) EXPECT_FALSE(p.doc.empty()) << b.type << " param " << p.name;
  }
}

TEST(Catalog, EveryFamilyIsThere) {
  std::set<std::string> families;
  for (const auto& b : standard_library().all()) families.insert(b.family);
  for (const char* f :
       {"flow", "math", "logic", "drive", "formation", "control", "sensor", "actuator", "comms"}) {
    EXPECT_TRUE(families.count(f)) << f;
  }
}

// `formica blocks --json`: every block of the registry with every port and parameter, as
// the descriptors say, checked field by field against the registry.
void expect_ports(const nlohmann::json& got, const std::vector<PortInfo>& want, bool input,
                  const std::string& where) {
  ASSERT_EQ(got.size(), want.size()) << where;
  for (size_t i = 0; i < want.size(); ++i) {
    const auto& g = got[i];
    const auto& w = want[i];
    EXPECT_EQ(g["name"], w.name) << where;
    EXPECT_EQ(g["type"], w.type.short_str()) << where << " " << w.name;
    EXPECT_EQ(g["doc"], w.doc) << where << " " << w.name;
    if (input) {
      EXPECT_EQ(g["optional"], w.optional) << where << " " << w.name;
      EXPECT_EQ(g["deferred"], w.deferred) << where << " " << w.name;
    } else {
      EXPECT_EQ(g["fault"], w.is_fault) << where << " " << w.name;
    }
  }
}

void expect_param(const nlohmann::json& g, const ParamInfo& w, const std::string& where) {
  EXPECT_EQ(g["name"], w.name) << where;
  EXPECT_EQ(g["type"], w.type.short_str()) << where;
  EXPECT_EQ(g["required"], w.required()) << where;
  EXPECT_EQ(g["default_text"], w.required() ? "" : w.default_value.str()) << where;
  if (w.required() ||
      (w.default_value.is_numeric() && !std::isfinite(w.default_value.as_number()))) {
    EXPECT_TRUE(g["default"].is_null()) << where;
  } else {
    // The default as JSON reads back as the default (an int stays an int).
    auto back = value_from_json(nlohmann::ordered_json::parse(g["default"].dump()));
    ASSERT_TRUE(back) << where;
    EXPECT_EQ(*back, w.default_value) << where << ": " << g["default"].dump();
  }
  EXPECT_EQ(g["unit"], w.unit) << where;
  EXPECT_EQ(g["doc"], w.doc) << where;
  EXPECT_EQ(g["expression"], w.expression) << where;
  if (!w.has_range()) {
    EXPECT_TRUE(g["range"].is_null()) << where;
    return;
  }
  const auto& r = g["range"];
  ASSERT_TRUE(r.is_object()) << where;
  auto bound = [](const nlohmann::json& b, double inf) {
    return b.is_null() ? inf : b.get<double>();
  };
  EXPECT_EQ(bound(r["min"], -std::numeric_limits<double>::infinity()), w.min) << where;
  EXPECT_EQ(bound(r["max"], std::numeric_limits<double>::infinity()), w.max) << where;
  EXPECT_EQ(r["min_exclusive"], w.min_exclusive) << where;
  EXPECT_EQ(r["max_exclusive"], w.max_exclusive) << where;
  EXPECT_EQ(r["text"], w.range_str()) << where;
}

TEST(CatalogJson, HoldsEveryBlockOfTheRegistryWithItsPortsAndParameters) {
  testing::Ran r = testing::run_formica({"blocks", "--json"});
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  auto catalog = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(catalog.is_object()) << r.out.substr(0, 200);
  EXPECT_EQ(catalog["format"], "formica-catalog/1");
  const auto& blocks = catalog["blocks"];
  const auto& all = standard_library().all();
  ASSERT_EQ(blocks.size(), all.size());
  size_t expressions = 0;
  size_t ranges = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    const BlockInfo& b = all[i];
    const auto& j = blocks[i];
    EXPECT_EQ(j["type"], b.type);  // in the registry's order, by type name
    EXPECT_EQ(j["family"], b.family) << b.type;
    EXPECT_EQ(j["doc"], b.doc) << b.type;
    EXPECT_EQ(j["fires"], b.rule == FireRule::Any ? "any" : "all") << b.type;
    EXPECT_EQ(j["layout_only"], b.is_layout_only) << b.type;
    EXPECT_EQ(j["role"], b.block_role == BlockRole::Notify  ? "notify"
                         : b.block_role == BlockRole::Reply ? "reply"
                                                            : "ordinary")
        << b.type;
    expect_ports(j["inputs"], b.inputs, true, b.type + " inputs");
    expect_ports(j["outputs"], b.outputs, false, b.type + " outputs");
    ASSERT_EQ(j["params"].size(), b.params.size()) << b.type;
    for (size_t k = 0; k < b.params.size(); ++k) {
      expect_param(j["params"][k], b.params[k], b.type + " param " + b.params[k].name);
      expressions += b.params[k].expression;
      ranges += b.params[k].has_range();
    }
    if (b.ports) {
      ASSERT_TRUE(j["dynamic_ports"].is_object()) << b.type;
      EXPECT_EQ(j["dynamic_ports"]["from"], b.ports_params) << b.type;
    } else {
      EXPECT_TRUE(j["dynamic_ports"].is_null()) << b.type;
    }
  }
  // The catalog exercises what it describes.
  EXPECT_GT(expressions, 0u);
  EXPECT_GT(ranges, 0u);

  // Every type named in the catalog is one Formica reads, or a record defined in "types".
  std::map<std::string, nlohmann::json> types;
  for (const auto& t : catalog["types"]) types[t["name"]] = t;
  EXPECT_TRUE(types.count("pose") && types.count("vec2") && types.count("fault"));
  std::function<void(const Type&)> defined = [&](const Type& t) {
    if (t.kind() == Kind::List) return defined(t.element());
    if (t.kind() != Kind::Record || t.record_name().empty()) {
      EXPECT_EQ(Type::parse(t.short_str()), t) << t.str();
      return;
    }
    ASSERT_TRUE(types.count(t.record_name())) << t.str();
    const auto& fields = types[t.record_name()]["fields"];
    ASSERT_EQ(fields.size(), t.fields().size()) << t.str();
    for (size_t k = 0; k < fields.size(); ++k) {
      EXPECT_EQ(fields[k]["name"], t.fields()[k].name) << t.str();
      EXPECT_EQ(fields[k]["type"], t.fields()[k].type->short_str()) << t.str();
      defined(*t.fields()[k].type);
    }
  };
  for (const auto& b : all) {
    for (const auto& p : b.inputs) defined(p.type);
    for (const auto& p : b.outputs) defined(p.type);
    for (const auto& p : b.params) defined(p.type);
  }

  const auto& functions = catalog["functions"];
  ASSERT_EQ(functions.size(), expr::function_signatures().size());
  for (size_t i = 0; i < functions.size(); ++i) {
    const std::string& s = expr::function_signatures()[i];
    EXPECT_EQ(functions[i]["signature"], s);
    EXPECT_EQ(functions[i]["name"], s.substr(0, s.find('(')));
  }
}

TEST(CatalogJson, EveryBlockWithParameterPortsNamesTheParametersThatMakeThem) {
  for (const auto& b : standard_library().all()) {
    if (b.ports) {
      EXPECT_FALSE(b.ports_params.empty())
          << b.type << " makes ports in on_ports: name the parameters with .ports_from({...})";
    }
  }
  // Join with its default inputs ["a", "b"]: the ports the compiler makes.
  auto catalog = cli::blocks_json();
  for (const auto& j : catalog["blocks"]) {
    if (j["type"] != "flow.join") continue;
    const auto& ports = j["dynamic_ports"]["with_defaults"];
    ASSERT_TRUE(ports.is_object()) << j.dump(2);
    std::vector<std::string> names;
    for (const auto& p : ports["inputs"]) names.push_back(p["name"]);
    EXPECT_EQ(names, (std::vector<std::string>{"a", "b"}));
    return;
  }
  FAIL() << "flow.join is not in the catalog";
}

TEST(CatalogJson, PortsFromMustNameAParameterOfABlockWithPorts) {
  auto block = [](std::vector<std::string> from, bool ports) {
    BlockInfo b("test.ports", "makes an input per name");
    b.param("names", Type::list(Type::string()), Value::list({}), "", "input names")
        .on_fire([](FireContext&) {})
        .ports_from(std::move(from));
    if (ports) b.on_ports([](PortsContext&) {});
    return b;
  };
  BlockRegistry r;
  EXPECT_NO_THROW(r.add(block({"names"}, true)));
  BlockRegistry typo;
  EXPECT_THROW(typo.add(block({"nmaes"}, true)), std::logic_error);
  BlockRegistry no_ports;
  EXPECT_THROW(no_ports.add(block({"names"}, false)), std::logic_error);
}

TEST(CatalogJson, IsTheSameEveryTime) {
  EXPECT_EQ(cli::blocks_json().dump(), cli::blocks_json().dump());
}

TEST(CliDiagnostics, PlainForATerminalMarkdownOnlyWhenAsked) {
  testing::Ran plain = testing::run_formica({"diagnostics"});
  ASSERT_EQ(plain.code, cli::kExitOk);
  EXPECT_EQ(plain.out, cli::diagnostics_text());
  EXPECT_EQ(plain.out.find('|'), std::string::npos) << "a Markdown table";
  EXPECT_EQ(plain.out.find('#'), std::string::npos) << "a Markdown heading";
  // One aligned line a code: code, severity, title.
  std::istringstream lines(plain.out);
  size_t n = 0;
  size_t title_column = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    ASSERT_LT(n, diagnostic_codes().size());
    const auto& c = diagnostic_codes()[n];
    EXPECT_TRUE(line.starts_with(std::string(c.code) + " ")) << line;
    EXPECT_NE(line.find(std::string(severity_name(c.severity))), std::string::npos) << line;
    EXPECT_TRUE(line.ends_with(std::string(c.title))) << line;
    size_t column = line.size() - c.title.size();
    if (n == 0) title_column = column;
    EXPECT_EQ(column, title_column) << "not aligned: " << line;
  }
  EXPECT_EQ(n, diagnostic_codes().size());

  testing::Ran markdown = testing::run_formica({"diagnostics", "--markdown"});
  ASSERT_EQ(markdown.code, cli::kExitOk);
  EXPECT_EQ(markdown.out, cli::diagnostics_markdown());
  EXPECT_TRUE(markdown.out.starts_with("# Diagnostics\n"));
  EXPECT_NE(markdown.out.find("| E001 | error | malformed JSON |"), std::string::npos);
}

}  // namespace
}  // namespace formica
