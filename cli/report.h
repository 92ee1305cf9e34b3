// report.html: a finished run folder as one self-contained page (docs/runs.md). The studio's
// viewer bundle (assets/studio.js and assets/studio.css, built into the build folder) and
// the run's texts are inlined, with a picture (SVG, drawn by Graphviz) of every diagram the
// run used; nothing is loaded from the network. `formica run --out` writes it after
// summary.json.
//
//   ReportResult r = write_report("out/paper", diagrams_used(spec), {});
//   for (const auto& w : r.warnings) err << "formica: warning: " << w << "\n";
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace formica::sim {
struct ScenarioSpec;
}

namespace formica::cli {

/// The default budget of trajectory rows in the page: a 600 s, 64-robot run at 10 Hz has
/// 384 000 rows, which the page keeps every second tick of.
inline constexpr size_t kReportMaxRows = 200000;

struct ReportOptions {
  std::filesystem::path web_dir;  // the viewer bundle; empty: the studio's default_web_dir()
  size_t max_rows = kReportMaxRows;
};

struct ReportResult {
  bool written = false;
  std::vector<std::string> warnings;  // one line each: no bundle, no dot, decimated
  std::string error;                  // the file could not be written
};

/// Writes RUN_DIR/report.html from the run folder's files. No bundle: no page, and one
/// warning. No `dot`: the page and a warning say so; the run does not fail for it.
ReportResult write_report(const std::filesystem::path& run_dir,
                          const std::vector<std::string>& diagram_files,
                          const ReportOptions& options = {});

/// A CSV whose first column is the time, cut to at most max_rows data rows: every k-th
/// time (all the rows of it), the first and always the last. `every` is k (1: all kept).
struct Decimated {
  std::string text;
  size_t rows_in = 0;
  size_t rows_out = 0;
  size_t every = 1;
};
Decimated decimate_rows(std::string_view csv, size_t max_rows);
/// The same k for a second CSV of the same run (obstacles.csv beside trajectory.csv).
Decimated decimate_rows_every(std::string_view csv, size_t every);

/// The diagram files a scenario's robots run: each robot's diagram, then the sub-diagram
/// files each uses (found as the compiler finds them), each once, in that order.
std::vector<std::string> diagrams_used(const sim::ScenarioSpec& spec);

/// `text` safe inside a <script> or <style> element: "</script" and "</style" (any case)
/// become "<\/script" and "<\/style", which JavaScript strings and CSS read the same.
std::string escape_script_text(std::string_view text);

}  // namespace formica::cli
