// `formica test`: scenarios (their "expect" section, checked by sim/expectations.h) and
// table-driven case files, one line a check, grouped by file, and a count at the end;
// JUnit XML for CI; several files at once on threads, reported in the order given.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <ostream>
#include <thread>

#include "blocks/library.h"
#include "cli/commands.h"
#include "engine/core/xml.h"
#include "engine/run/cases.h"
#include "sim/expectations.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica::cli {

namespace {

enum class Verdict { Pass, Fail, Error, Skip };

// One line of the report and one JUnit testcase: an expectation, a case, or a file that
// could not be tested at all (Error).
struct Check {
  std::string name;  // stable: the JUnit testcase name
  Verdict verdict = Verdict::Fail;
  std::string text;                 // the report line after the verdict
  std::vector<std::string> detail;  // printed under a failure or a skip
};

struct FileResult {
  std::string file;
  std::string heading;      // "scenario 'waypoint', 30 s simulated"
  std::string diagnostics;  // as the loader printed them
  std::vector<Check> checks;
  double seconds = 0;  // wall time, for JUnit only: the report stays the same run to run
};

Check error_check(std::string name, std::string text) {
  Check c;
  c.text = name + ": " + text;
  c.name = std::move(name);
  c.verdict = Verdict::Error;
  return c;
}

Check expectation_check(const sim::ExpectationResult& r) {
  Check c;
  c.name = r.name;
  c.verdict = r.skipped ? Verdict::Skip : r.passed ? Verdict::Pass : Verdict::Fail;
  c.text = r.text();
  if (!r.message.empty()) c.detail.push_back(r.message);
  return c;
}

void test_scenario(const TestOptions& options, FileResult& result) {
  Diagnostics diags;
  auto spec = sim::load_scenario_file(result.file, diags);
  if (!spec || diags.has_errors()) {
    result.diagnostics = format_diagnostics(diags);
    result.checks.push_back(error_check("load", "the scenario does not load (diagnostics above)"));
    return;
  }
  if (options.duration) spec->duration = from_seconds(*options.duration);
  result.heading = "scenario '" + spec->name + "', " +
                   sim::report_number(to_seconds(spec->duration)) + " s simulated";
  if (!spec->expect.declared) {
    result.heading = "scenario '" + spec->name + "', not run";
    result.checks.push_back(
        error_check("expect",
                    "the scenario has no \"expect\" section, so there is nothing to check "
                    "(docs/runs.md lists the keys)"));
    return;
  }
  sim::ScenarioRunner runner(*spec, standard_library(), diags);
  result.diagnostics = format_diagnostics(diags);
  if (!runner.ok()) {
    result.checks.push_back(error_check("load", "the robots' diagrams do not build"));
    return;
  }
  sim::ExpectationSink measure(*spec);
  runner.add_sink(measure);
  runner.run();
  runner.finish();
  for (const auto& r : sim::check_expectations(spec->expect, measure.measures())) {
    result.checks.push_back(expectation_check(r));
  }
}

void test_case_file(FileResult& result) {
  Diagnostics diags;
  auto cases = run_case_file(result.file, standard_library(), diags);
  result.diagnostics = format_diagnostics(diags);
  result.heading = std::to_string(cases.size()) + (cases.size() == 1 ? " case" : " cases");
  if (diags.has_errors()) {
    result.checks.push_back(error_check("load", "the case file does not load (diagnostics above)"));
  }
  for (const auto& r : cases) {
    Check c;
    c.name = r.name;
    c.verdict = r.passed ? Verdict::Pass : Verdict::Fail;
    c.text = r.name;
    c.detail = r.failures;
    result.checks.push_back(std::move(c));
  }
}

FileResult test_file(const TestOptions& options, const std::string& file) {
  FileResult result;
  result.file = file;
  const auto start = std::chrono::steady_clock::now();
  try {
    switch (file_kind(file)) {
      case FileKind::Scenario:
        test_scenario(options, result);
        break;
      case FileKind::Cases:
        test_case_file(result);
        break;
      case FileKind::Diagram:
        result.heading = "a diagram";
        result.checks.push_back(
            error_check("kind",
                        "a diagram has nothing to test on its own: formica test runs scenarios and "
                        "case files (formica check checks a diagram)"));
        break;
    }
  } catch (const std::exception& e) {
    result.checks.push_back(error_check("run", std::string("stopped by an error: ") + e.what()));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

const char* verdict_word(Verdict v) {
  switch (v) {
    case Verdict::Pass:
      return "ok  ";
    case Verdict::Skip:
      return "skip";
    case Verdict::Fail:
    case Verdict::Error:
      break;
  }
  return "FAIL";
}

void print(const FileResult& r, std::ostream& out) {
  out << r.file << (r.heading.empty() ? "" : ": " + r.heading) << "\n";
  out << r.diagnostics;
  for (const Check& c : r.checks) {
    out << "  " << verdict_word(c.verdict) << " " << c.text << "\n";
    if (c.verdict == Verdict::Pass) continue;
    for (const auto& line : c.detail) out << "       " << line << "\n";
  }
}

struct Counts {
  size_t passed = 0;
  size_t failed = 0;
  size_t skipped = 0;
};

Counts count(const std::vector<FileResult>& results) {
  Counts n;
  for (const auto& r : results) {
    for (const Check& c : r.checks) {
      if (c.verdict == Verdict::Pass) ++n.passed;
      if (c.verdict == Verdict::Fail || c.verdict == Verdict::Error) ++n.failed;
      if (c.verdict == Verdict::Skip) ++n.skipped;
    }
  }
  return n;
}

// After many files, the failures again, a line each, so that a batch's report ends with what
// to look at: "failed in 3 of 500 files:", then "  FILE: REPORT LINE" for every check that
// failed.
void print_failures(const std::vector<FileResult>& results, std::ostream& out) {
  if (results.size() < 2) return;
  std::vector<std::string> lines;
  size_t files = 0;
  for (const auto& r : results) {
    bool any = false;
    for (const Check& c : r.checks) {
      if (c.verdict != Verdict::Fail && c.verdict != Verdict::Error) continue;
      lines.push_back("  " + r.file + ": " + c.text);
      any = true;
    }
    files += any;
  }
  if (lines.empty()) return;
  out << "failed in " << files << " of " << results.size() << " files:\n";
  for (const auto& l : lines) out << l << "\n";
}

// Runs every file, `jobs` at a time, and prints each result as soon as it and every file
// before it are done: the report is in the order given, whatever order they finish in.
std::vector<FileResult> test_files(const TestOptions& options, std::ostream& out) {
  const size_t n = options.files.size();
  std::vector<FileResult> results(n);
  const size_t workers = std::min<size_t>(std::max(options.jobs, 1u), n);
  if (workers <= 1) {
    for (size_t i = 0; i < n; ++i) {
      results[i] = test_file(options, options.files[i]);
      print(results[i], out);
    }
    return results;
  }
  std::mutex mutex;
  std::condition_variable finished;
  std::vector<bool> done(n, false);
  std::atomic<size_t> next{0};
  std::vector<std::thread> threads;
  for (size_t w = 0; w < workers; ++w) {
    threads.emplace_back([&] {
      for (size_t i = next++; i < n; i = next++) {
        FileResult r = test_file(options, options.files[i]);
        std::lock_guard lock(mutex);
        results[i] = std::move(r);
        done[i] = true;
        finished.notify_all();
      }
    });
  }
  for (size_t i = 0; i < n; ++i) {
    std::unique_lock lock(mutex);
    finished.wait(lock, [&] { return done[i]; });
    print(results[i], out);
  }
  for (auto& t : threads) t.join();
  return results;
}

// JUnit XML -------------------------------------------------------------------------------

std::string junit_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

std::string junit_counts(const std::vector<FileResult>& results, double seconds) {
  size_t tests = 0, failures = 0, errors = 0, skipped = 0;
  for (const auto& r : results) {
    for (const Check& c : r.checks) {
      ++tests;
      failures += c.verdict == Verdict::Fail;
      errors += c.verdict == Verdict::Error;
      skipped += c.verdict == Verdict::Skip;
    }
  }
  return " tests=\"" + std::to_string(tests) + "\" failures=\"" + std::to_string(failures) +
         "\" errors=\"" + std::to_string(errors) + "\" skipped=\"" + std::to_string(skipped) +
         "\" time=\"" + junit_seconds(seconds) + "\"";
}

std::string junit_testcase(const FileResult& r, const Check& c) {
  std::string x = "    <testcase classname=\"" + xml_escaped(r.file) + "\" name=\"" +
                  xml_escaped(c.name) + "\" time=\"0.000\">\n";
  std::string detail = c.text;
  for (const auto& line : c.detail) detail += "\n" + line;
  if (!r.diagnostics.empty() && c.verdict == Verdict::Error) detail += "\n" + r.diagnostics;
  const char* element = c.verdict == Verdict::Fail    ? "failure"
                        : c.verdict == Verdict::Error ? "error"
                        : c.verdict == Verdict::Skip  ? "skipped"
                                                      : nullptr;
  if (element) {
    x += std::string("      <") + element + " message=\"" + xml_escaped(c.text) + "\">" +
         xml_escaped(detail) + "</" + element + ">\n";
  } else {
    x += "      <system-out>" + xml_escaped(detail) + "</system-out>\n";
  }
  return x + "    </testcase>\n";
}

// Every file a testsuite (its wall time; the checks themselves take none), every check a
// testcase.
std::string junit_xml(const std::vector<FileResult>& results) {
  double total = 0;
  for (const auto& r : results) total += r.seconds;
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"formica test\"" +
                  junit_counts(results, total) + ">\n";
  for (const auto& r : results) {
    x += "  <testsuite name=\"" + xml_escaped(r.file) + "\"" + junit_counts({r}, r.seconds) + ">\n";
    for (const Check& c : r.checks) x += junit_testcase(r, c);
    x += "  </testsuite>\n";
  }
  return x + "</testsuites>\n";
}

}  // namespace

int test(const TestOptions& options, std::ostream& out, std::ostream& err) {
  const auto results = test_files(options, out);
  const Counts n = count(results);
  print_failures(results, out);
  out << n.passed << " passed, " << n.failed << " failed";
  if (n.skipped > 0) out << ", " << n.skipped << " skipped";
  out << "\n";
  if (!options.junit_path.empty()) {
    if (std::string why; !sim::write_file_atomically(options.junit_path, junit_xml(results), why)) {
      err << "formica: " << why << "\n";
      return kExitFailed;
    }
  }
  return n.failed > 0 ? kExitFailed : kExitOk;
}

int test_cases(const std::vector<std::string>& files, std::ostream& out) {
  TestOptions options;
  options.files = files;
  return test(options, out, out);
}

}  // namespace formica::cli
