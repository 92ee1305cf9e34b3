// Table-driven diagram tests (format formica-cases/1): a diagram, and cases made of steps
// (messages sent to its inputs at a time, and the outputs expected by then). A teacher adds
// a case without writing C++; `formica test FILE` and tests/engine/firing_rules_test.cpp run
// them.
//
//   {
//     "format": "formica-cases/1",
//     "diagram": { ... an inline diagram ... }   or   "diagram": "follower.diagram.json",
//     "cases": [
//       { "name": "join waits for both inputs",
//         "steps": [ { "at": 0, "send": { "x": 1 }, "expect": { "out": { "a": 2, "b": 3 } } } ] }
//     ]
//   }
//
// A step runs every event since the previous step up to `at` (seconds), including the
// messages it sends at `at`. `expect`
// lists each output that must have sent exactly one message during the step, with its
// value; `expect_all` lists several messages in order. Every other output must stay silent.
// Numbers match within 1e-9 (relative), or within the step's `tolerance`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/core/diagnostics.h"

namespace formica {

/// The keys of a case file, of a case and of a step: the loader reports any other as E009,
/// and `formica schema` (cli/schema.cpp) allows exactly these.
inline constexpr std::string_view kCaseFileKeys[] = {"format", "doc", "diagram", "params", "cases"};
inline constexpr std::string_view kCaseKeys[] = {"name", "doc", "steps"};
inline constexpr std::string_view kCaseStepKeys[] = {"at",         "send",      "expect",
                                                     "expect_all", "tolerance", "doc"};

struct CaseResult {
  std::string file;
  std::string name;
  bool passed = false;
  std::vector<std::string> failures;  // one line per mismatch, with the step and time
};

/// Loads a case file and compiles its diagram without running a case (`formica check`).
/// Problems are added to `diags`; returns whether the cases could run.
bool check_case_file(const std::string& path, const BlockRegistry& registry, Diagnostics& diags);
/// The same for text read from `path` already: its diagram file resolves beside `path`.
bool check_case_text(std::string_view text, const std::string& path, const BlockRegistry& registry,
                     Diagnostics& diags);

/// Runs every case of a case file. Load or compile problems are added to `diags`.
std::vector<CaseResult> run_case_file(const std::string& path, const BlockRegistry& registry,
                                      Diagnostics& diags);
/// The same for text read from `path` already (the case-file fuzz target runs it so).
std::vector<CaseResult> run_case_text(std::string_view text, const std::string& path,
                                      const BlockRegistry& registry, Diagnostics& diags);

}  // namespace formica
