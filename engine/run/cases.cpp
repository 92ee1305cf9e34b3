#include "engine/run/cases.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "engine/compile/compiler.h"
#include "engine/core/format_version.h"
#include "engine/json/json_reader.h"
#include "engine/json/json_source.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"

namespace formica {

namespace {

using json = nlohmann::ordered_json;

bool values_match(const Value& got, const Value& want, double tolerance) {
  if (got.is_numeric() && want.is_numeric()) {
    double a = got.as_number();
    double b = want.as_number();
    if (a == b) return true;
    return std::fabs(a - b) <= tolerance * std::max({1.0, std::fabs(a), std::fabs(b)});
  }
  if (got.is_list() && want.is_list()) {
    const auto& a = got.as_list();
    const auto& b = want.as_list();
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!values_match(a[i], b[i], tolerance)) return false;
    }
    return true;
  }
  if (got.is_record() && want.is_record()) {
    // Expected records name their fields; compare by name so the order in the file is free.
    const auto& g = got.as_record();
    const auto& w = want.as_record();
    if (g.fields.size() != w.fields.size()) return false;
    for (size_t i = 0; i < w.fields.size(); ++i) {
      int k = g.type.field_index(w.type.fields()[i].name);
      if (k < 0 || !values_match(g.fields[static_cast<size_t>(k)], w.fields[i], tolerance)) {
        return false;
      }
    }
    return true;
  }
  return got == want;
}

// E009 for every key of the file, its cases and their steps that the tables do not name (a
// misspelt "expect" would otherwise expect nothing, and pass).
// A step's members: known keys (E009) and the kind of each (E008).
void check_step(JsonReader& r, const JsonNode& step, const std::string& at) {
  if (!r.expect(step, JsonKind::Object, at, "a step")) return;
  const auto [time, send, expect, expect_all, tolerance, doc] =
      r.check_keys(step, at, kCaseStepKeys, "a step");
  if (auto t = r.number(time, at, "at"); t && !(*t >= 0 && *t <= kMaxFileSeconds)) {
    r.diags().add("E104", r.at(at + "/at"),
                  "'at' is " + Value(*t).str() + "; it must be zero or more, and at most 1e6 s");
  }
  r.number(tolerance, at, "tolerance");
  r.string(doc, at, "doc");
  if (send) r.expect(*send, JsonKind::Object, at + "/send", "'send'");
  if (expect) r.expect(*expect, JsonKind::Object, at + "/expect", "'expect'");
  if (expect_all && r.expect(*expect_all, JsonKind::Object, at + "/expect_all", "'expect_all'")) {
    for (size_t i = 0; i < expect_all->size(); ++i) {
      const JsonNode each = (*expect_all)[i];
      r.expect(each, JsonKind::List, at + "/expect_all/" + std::string(each.key()),
               "an output's messages");
    }
  }
}

// The file's shape: known keys (E009) and the kind of every member the runner reads (E008),
// so that running the cases never meets a value of another kind.
void check_case_shape(const JsonDocument& doc, Diagnostics& diags) {
  JsonReader r(doc, diags);
  const JsonNode root = doc.node();
  const auto [format, file_doc, diagram, params, cases] =
      r.check_keys(root, "", kCaseFileKeys, "a case file");
  r.string(file_doc, "", "doc");
  if (params) r.expect(*params, JsonKind::Object, "/params", "'params'");
  if (!cases) return;
  if (!r.expect(*cases, JsonKind::List, "/cases", "'cases'")) return;
  for (size_t i = 0; i < cases->size(); ++i) {
    const JsonNode c = (*cases)[i];
    const std::string at = "/cases/" + std::to_string(i);
    if (!r.expect(c, JsonKind::Object, at, "a case")) continue;
    const auto [name, case_doc, steps] = r.check_keys(c, at, kCaseKeys, "a case");
    r.string(name, at, "name");
    r.string(case_doc, at, "doc");
    if (!steps || !r.expect(*steps, JsonKind::List, at + "/steps", "'steps'")) continue;
    for (size_t k = 0; k < steps->size(); ++k) {
      check_step(r, (*steps)[k], at + "/steps/" + std::to_string(k));
    }
  }
}

// A case file read and its diagram compiled; no schedule when there were errors.
struct CaseFile {
  std::optional<JsonDocument> doc;
  std::shared_ptr<const Schedule> schedule;
};

// `text`: the file's text when read already, else nullptr.
CaseFile load_case_file(const std::string& path, const std::string_view* text,
                        const BlockRegistry& registry, Diagnostics& diags) {
  CaseFile loaded;
  loaded.doc = text ? parse_json(*text, path, diags) : read_json_file(path, diags);
  if (!loaded.doc) return loaded;
  const JsonDocument* doc = &*loaded.doc;
  const json& root = doc->root;
  const bool tagged = root.is_object() && root.contains("format") && root["format"].is_string();
  if (!tagged || root["format"].get<std::string>() != "formica-cases/1") {
    if (root.is_object() && root.contains("format") && root["format"].is_string()) {
      FormatProblem why = format_problem(root["format"].get<std::string>(), "formica-cases/1");
      diags.add("E003", doc->loc("/format"), why.message, why.hint);
    } else {
      diags.add("E003", doc->loc(""), "not a case file",
                "start it with \"format\": \"formica-cases/1\"");
    }
    return loaded;
  }
  const size_t errors = diags.error_count();
  check_case_shape(*doc, diags);
  if (diags.error_count() > errors) return loaded;  // the runner reads these members
  std::optional<DiagramSpec> spec;
  if (root.contains("diagram") && root["diagram"].is_string()) {
    auto file = std::filesystem::path(path).parent_path() / root["diagram"].get<std::string>();
    spec = load_diagram_file(file.string(), diags);
  } else if (root.contains("diagram") && root["diagram"].is_object()) {
    spec = diagram_from_json(*doc, "/diagram", diags);
  } else {
    diags.add("E008", doc->loc(""), "a case file needs a \"diagram\": an object or a file name");
  }
  if (!spec || diags.has_errors()) return loaded;
  CompileOptions options;
  options.for_running = true;  // cases run the diagram (vpl.unsupported refuses: E081)
  if (root.contains("params") && root["params"].is_object()) {
    for (const auto& [name, v] : root["params"].items()) {
      if (auto value = value_from_json(v)) options.params[name] = *value;
    }
    options.params_loc = doc->loc("/params");
  }
  loaded.schedule = compile(*spec, registry, diags, options);
  return loaded;
}

}  // namespace

bool check_case_file(const std::string& path, const BlockRegistry& registry, Diagnostics& diags) {
  return load_case_file(path, nullptr, registry, diags).schedule != nullptr;
}

bool check_case_text(std::string_view text, const std::string& path, const BlockRegistry& registry,
                     Diagnostics& diags) {
  return load_case_file(path, &text, registry, diags).schedule != nullptr;
}

namespace {

std::vector<CaseResult> run_cases(const std::string& path, const std::string_view* text,
                                  const BlockRegistry& registry, Diagnostics& diags) {
  std::vector<CaseResult> results;
  CaseFile loaded = load_case_file(path, text, registry, diags);
  if (!loaded.schedule) return results;
  const std::shared_ptr<const Schedule>& schedule = loaded.schedule;
  const json& root = loaded.doc->root;

  const json& cases = root.value("cases", json::array());
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const json& c = cases[ci];
    CaseResult result;
    result.file = path;
    result.name = c.value("name", "case " + std::to_string(ci + 1));
    Runtime runtime;
    InstanceId id = runtime.add(schedule, "main");
    std::map<std::string, std::vector<Value>> sent;
    runtime.on_output([&](InstanceId, const std::string& output, Instant, const Value& v) {
      sent[output].push_back(v);
    });
    runtime.start();
    const json& steps = c.value("steps", json::array());
    for (size_t si = 0; si < steps.size(); ++si) {
      const json& step = steps[si];
      double at = step.value("at", 0.0);
      double tolerance = step.value("tolerance", 1e-9);
      std::string where = "step " + std::to_string(si + 1) + " (t=" + Value(at).str() + " s)";
      // Everything since the previous step belongs to this one: events due before `at`
      // run first, then the messages sent at `at`.
      sent.clear();
      if (from_seconds(at) < runtime.now().t) {
        result.failures.push_back(where + ": earlier than the step before it");
        break;
      }
      if (from_seconds(at) > runtime.now().t) runtime.run_until(from_seconds(at) - 1);
      if (step.contains("send")) {
        for (const auto& [input, v] : step["send"].items()) {
          auto value = value_from_json(v);
          if (!value || schedule->find_input(input) < 0) {
            result.failures.push_back(where + ": the diagram has no input '" + input + "'");
            continue;
          }
          try {
            runtime.post_input(id, input, from_seconds(at), *value);
          } catch (const std::invalid_argument& e) {
            result.failures.push_back(where + ": " + e.what());
          }
        }
      }
      runtime.run_until(from_seconds(at));
      std::map<std::string, std::vector<Value>> expected;
      for (const char* key : {"expect", "expect_all"}) {
        if (!step.contains(key)) continue;
        for (const auto& [output, v] : step[key].items()) {
          if (std::string_view(key) == "expect") {
            expected[output].push_back(value_from_json(v).value_or(Value()));
          } else {
            for (const auto& e : v)
              expected[output].push_back(value_from_json(e).value_or(Value()));
          }
        }
      }
      for (const auto& [output, want] : expected) {
        const auto& got = sent[output];
        bool ok = got.size() == want.size();
        for (size_t k = 0; ok && k < got.size(); ++k) ok = values_match(got[k], want[k], tolerance);
        if (!ok) {
          std::string g;
          for (const auto& v : got) g += (g.empty() ? "" : ", ") + v.str();
          std::string w;
          for (const auto& v : want) w += (w.empty() ? "" : ", ") + v.str();
          result.failures.push_back(where + ": output '" + output + "' sent [" + g +
                                    "], expected [" + w + "]");
        }
      }
      for (const auto& [output, got] : sent) {
        if (!expected.count(output) && !got.empty()) {
          result.failures.push_back(where + ": output '" + output + "' sent " + got.front().str() +
                                    (got.size() > 1 ? " (and more)" : "") + ", expected nothing");
        }
      }
    }
    result.passed = result.failures.empty();
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace

std::vector<CaseResult> run_case_file(const std::string& path, const BlockRegistry& registry,
                                      Diagnostics& diags) {
  return run_cases(path, nullptr, registry, diags);
}

std::vector<CaseResult> run_case_text(std::string_view text, const std::string& path,
                                      const BlockRegistry& registry, Diagnostics& diags) {
  return run_cases(path, &text, registry, diags);
}

}  // namespace formica
