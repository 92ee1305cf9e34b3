// report.html (cli/report.h): the page the studio's viewer makes of one run folder with no
// server (studio/web/src/main.tsx reads window.__FORMICA_REPORT__ = {run, files}).
#include "cli/report.h"

#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "blocks/library.h"
#include "cli/graphviz.h"
#include "engine/compile/compiler.h"
#include "engine/compile/diagram_dot.h"
#include "engine/load/loader.h"
#include "sim/run_files.h"
#include "sim/scenario.h"
#include "studio/server/studio_server.h"

namespace formica::cli {

namespace fs = std::filesystem;

namespace {

std::optional<std::string> read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The lines of `text` after its header line, as views, and the header.
struct Lines {
  std::string_view header;
  std::vector<std::string_view> rows;
};

Lines split_lines(std::string_view text) {
  Lines l;
  bool first = true;
  while (!text.empty()) {
    size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    if (first) {
      l.header = line;
      first = false;
    } else if (!line.empty()) {
      l.rows.push_back(line);
    }
  }
  return l;
}

std::string_view time_of(std::string_view row) {
  return row.substr(0, row.find(','));
}

size_t count_times(const Lines& l) {
  size_t n = 0;
  std::string_view last;
  for (auto row : l.rows) {
    if (n == 0 || time_of(row) != last) ++n;
    last = time_of(row);
  }
  return n;
}

Decimated keep_every(const Lines& l, size_t every) {
  Decimated d;
  d.every = every;
  d.rows_in = l.rows.size();
  d.text = std::string(l.header) + "\n";
  const size_t times = count_times(l);
  size_t index = 0;  // of the time of `row`
  std::string_view last;
  for (size_t i = 0; i < l.rows.size(); ++i) {
    std::string_view t = time_of(l.rows[i]);
    if (i > 0 && t != last) ++index;
    last = t;
    if (index % every != 0 && index + 1 != times) continue;
    d.text.append(l.rows[i]).push_back('\n');
    ++d.rows_out;
  }
  return d;
}

}  // namespace

Decimated decimate_rows(std::string_view csv, size_t max_rows) {
  Lines l = split_lines(csv);
  const size_t times = count_times(l);
  size_t every = 1;
  if (max_rows > 0 && l.rows.size() > max_rows && times > 1) {
    const size_t per_time = (l.rows.size() + times - 1) / times;
    // Times kept: ceil(times / every), plus the last; each of at most per_time rows.
    const size_t budget_times = std::max<size_t>(2, max_rows / std::max<size_t>(1, per_time));
    every = (times + budget_times - 2) / (budget_times - 1);
  }
  return keep_every(l, std::max<size_t>(1, every));
}

Decimated decimate_rows_every(std::string_view csv, size_t every) {
  return keep_every(split_lines(csv), std::max<size_t>(1, every));
}

std::vector<std::string> diagrams_used(const sim::ScenarioSpec& spec) {
  std::vector<std::string> order;
  std::set<std::string> seen;
  std::vector<std::string> todo;
  for (const auto& r : spec.robots) {
    if (!r.diagram.empty()) todo.push_back(r.diagram);
  }
  for (size_t i = 0; i < todo.size(); ++i) {
    if (!seen.insert(todo[i]).second) continue;
    order.push_back(todo[i]);
    Diagnostics ignored;  // the runner has reported what does not load
    auto d = load_diagram_file(todo[i], ignored);
    if (!d) continue;
    for (const auto& b : d->blocks) {
      std::string sub = find_sub_diagram_file(b.type, todo[i]);
      if (!sub.empty()) todo.push_back(sub);
    }
  }
  return order;
}

std::string escape_script_text(std::string_view text) {
  auto closes = [&](size_t i) {
    for (std::string_view tag : {"</script", "</style"}) {
      if (i + tag.size() > text.size()) continue;
      bool same = true;
      for (size_t k = 0; k < tag.size() && same; ++k) {
        same = std::tolower(static_cast<unsigned char>(text[i + k])) == tag[k];
      }
      if (same) return true;
    }
    return false;
  };
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    out.push_back(text[i]);
    if (text[i] == '<' && closes(i)) out.push_back('\\');
  }
  return out;
}

namespace {

std::string html_text(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out.push_back(c);
  }
  return out;
}

// The SVG of one diagram file, or why there is none. An SVG's XML prologue and DOCTYPE are
// cut, so that it is an element of the page.
struct Picture {
  std::string svg;
  std::string problem;
  bool no_dot = false;
};

Picture draw(const std::string& file) {
  Diagnostics diags;
  DiagramDot d = diagram_file_to_dot(file, standard_library(), diags, {});
  if (d.dot.empty()) return {"", "cannot be read", false};
  GraphvizRun r = run_graphviz(d.dot, {"-Tsvg"});
  if (r.missing) return {"", "no picture: Graphviz's dot program is not installed", true};
  if (!r.ok) return {"", "Graphviz failed: " + r.error, false};
  size_t at = r.output.find("<svg");
  return {at == std::string::npos ? std::string() : r.output.substr(at), "", false};
}

// The section after the viewer: a note on what the page leaves out, and the pictures.
std::string pictures_section(const std::vector<std::string>& files,
                             std::vector<std::string>& warnings) {
  std::string s = "<section id=\"report-diagrams\" class=\"report-diagrams\">\n<h2>Diagrams</h2>\n";
  bool no_dot = false;
  for (const auto& f : files) {
    Picture p = draw(f);
    no_dot = no_dot || p.no_dot;
    s += "<figure data-diagram=\"" + html_text(f) + "\"><figcaption>" + html_text(f) +
         "</figcaption>\n";
    s += p.svg.empty() ? "<p class=\"report-note\">" + html_text(p.problem) + "</p>" : p.svg;
    s += "</figure>\n";
  }
  if (no_dot) {
    warnings.push_back(
        "report.html has no pictures of the diagrams: Graphviz's dot program is not installed "
        "(apt-get install graphviz)");
  }
  return s + "</section>\n";
}

constexpr std::string_view kReportCss =
    "body{overflow:auto}.report-notes{font:13px sans-serif;background:#fff6d5;"
    "padding:4px 8px;border-bottom:1px solid #d9c77a}.report-diagrams{font:13px "
    "sans-serif;padding:8px 16px}.report-diagrams figure{margin:0 0 24px}.report-diagrams "
    "svg{max-width:100%;height:auto}";

// The run's texts, as studio/web/src/replay.ts's RunTexts; trajectory and obstacles cut to
// the budget (the notes say so).
nlohmann::json run_texts(const fs::path& dir, const std::string& name, size_t max_rows,
                         std::vector<std::string>& notes) {
  auto text = [&](const char* name) -> nlohmann::json {
    auto t = read_text(dir / name);
    return t ? nlohmann::json(*t) : nlohmann::json();
  };
  nlohmann::json run = {{"name", name},
                        {"run", text("run.json")},
                        {"events", text("events.jsonl")},
                        {"summary", text("summary.json")},
                        {"inputs", text("inputs.jsonl")}};
  Decimated traj = decimate_rows(read_text(dir / "trajectory.csv").value_or(""), max_rows);
  run["trajectory"] = traj.text;
  if (auto obstacles = read_text(dir / "obstacles.csv")) {
    run["obstacles"] = decimate_rows_every(*obstacles, traj.every).text;
  }
  if (traj.every > 1) {
    notes.push_back("The trajectory is decimated: " + std::to_string(traj.rows_out) + " of its " +
                    std::to_string(traj.rows_in) + " rows: one control tick in " +
                    std::to_string(traj.every) +
                    ", and the last (trajectory.csv in the run folder has them all).");
  }
  return run;
}

nlohmann::json diagram_texts(const std::vector<std::string>& files) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& f : files) {
    if (auto t = read_text(f)) out[f] = *t;
  }
  return out;
}

std::string page(const std::string& name, const nlohmann::json& data, const std::string& js,
                 const std::string& css, const std::vector<std::string>& notes,
                 const std::string& pictures) {
  std::string inlined = data.dump();
  std::string safe;  // "<" as \u003c: no text of the run can close the script element
  for (char c : inlined) safe += c == '<' ? std::string("\\u003c") : std::string(1, c);
  std::string s =
      "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>Formica run: " +
      html_text(name) + "</title>\n<style>" + escape_script_text(css) + "</style>\n<style>" +
      std::string(kReportCss) + "</style></head>\n<body>\n";
  if (!notes.empty()) {
    s += "<div class=\"report-notes\" data-testid=\"report-notes\">";
    for (const auto& n : notes) s += "<p>" + html_text(n) + "</p>";
    s += "</div>\n";
  }
  s += "<div id=\"root\"></div>\n" + pictures;
  s += "<script>window.__FORMICA_REPORT__ = " + safe + ";</script>\n";
  s += "<script type=\"module\">" + escape_script_text(js) + "</script>\n</body></html>\n";
  return s;
}

}  // namespace

ReportResult write_report(const fs::path& run_dir, const std::vector<std::string>& diagram_files,
                          const ReportOptions& options) {
  ReportResult result;
  const fs::path web = options.web_dir.empty() ? studio::default_web_dir() : options.web_dir;
  std::optional<std::string> js, css;
  if (!web.empty()) {
    js = read_text(web / "assets" / "studio.js");
    css = read_text(web / "assets" / "studio.css");
  }
  if (!js || !css) {
    const std::string where = web.empty() ? std::string("this build has no bundle folder")
                                          : (web / "assets").string() + " has no studio.js";
    result.warnings.push_back("no report.html: the studio's viewer is not built (" + where +
                              "; build the project with npm present)");
    return result;
  }
  std::string name = run_dir.filename().string();
  if (name.empty()) name = run_dir.parent_path().filename().string();
  std::vector<std::string> notes;
  nlohmann::json data = {{"run", run_texts(run_dir, name, options.max_rows, notes)},
                         {"files", diagram_texts(diagram_files)}};
  std::vector<std::string> picture_warnings;
  std::string pictures = pictures_section(diagram_files, picture_warnings);
  for (const auto& w : picture_warnings) notes.push_back(w);
  result.warnings.insert(result.warnings.end(), picture_warnings.begin(), picture_warnings.end());
  std::string text = page(name, data, *js, *css, notes, pictures);
  if (!sim::write_file_atomically((run_dir / "report.html").string(), text, result.error)) {
    return result;
  }
  result.written = true;
  return result;
}

}  // namespace formica::cli
