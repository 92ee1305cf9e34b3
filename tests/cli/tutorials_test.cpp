// The tutorials (diagrams/tutorials/NN-name/, docs/tutorials.md): every step's scenario
// passes `formica test`, its pictures are what scripts/tutorial-pictures.sh writes, its
// README proposes exactly the changes of its changes.json and links blocks that exist, and
// every change, made on a copy of the step's folder, moves the measured outcome the way the
// README says. The steps are found by their folders, so a new one is tested without a line
// of C++.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "formica_process.h"
#include "support/paths.h"

namespace formica {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::read_text;
using testing::run_formica;

constexpr double kPi = 3.14159265358979323846;

fs::path tutorials_dir() {
  return testing::source_dir() / "diagrams" / "tutorials";
}

// "01-drive-straight": two digits, a dash, a name.
bool is_step_name(const std::string& n) {
  return n.size() > 3 && std::isdigit(static_cast<unsigned char>(n[0])) &&
         std::isdigit(static_cast<unsigned char>(n[1])) && n[2] == '-';
}

std::vector<std::string> steps() {
  std::vector<std::string> out;
  if (!fs::is_directory(tutorials_dir())) return out;
  for (const auto& e : fs::directory_iterator(tutorials_dir())) {
    if (e.is_directory() && is_step_name(e.path().filename().string()))
      out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

json changes_of(const std::string& step) {
  return json::parse(read_text(tutorials_dir() / step / "changes.json"));
}

// "01-drive-straight/double-power", for every change of every step.
std::vector<std::string> all_changes() {
  std::vector<std::string> out;
  for (const auto& s : steps()) {
    const json file = changes_of(s);
    for (const auto& c : file.value("changes", json::array()))
      out.push_back(s + "/" + c.value("id", ""));
  }
  return out;
}

std::string test_name(const std::string& key) {
  std::string name = "t" + key;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

std::vector<std::string> files_of(const std::string& step, const std::string& suffix) {
  std::vector<std::string> out;
  for (const auto& p : testing::files_in(tutorials_dir() / step, suffix))
    out.push_back(p.filename().string());
  return out;
}

// A step's diagrams, as paths from its folder: those in the folder, and those its
// scenario's robots name outside it (a shipped diagram that the step shows as it is).
std::vector<std::string> diagrams_of(const std::string& step) {
  auto out = files_of(step, ".diagram.json");
  for (const auto& s : files_of(step, ".scenario.json")) {
    const json scenario = json::parse(read_text(tutorials_dir() / step / s));
    for (const auto& r : scenario.value("robots", json::array())) {
      const std::string d = r.value("diagram", "");
      if (!d.empty() && std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
    }
  }
  return out;
}

// A diagram's pictures are in the step's folder, named after its path from the step's
// folder without the leading "../" and the ".json", folders joined by '-': the shipped
// leader gives "leader.diagram", the paper's literal follower
// "paper-literal-follower.diagram" (scripts/tutorial-pictures.sh names them so).
std::string picture_stem(const std::string& diagram) {
  std::string name = diagram;
  while (name.starts_with("../")) name.erase(0, 3);
  std::replace(name.begin(), name.end(), '/', '-');
  return name.substr(0, name.size() - 5);
}

// ------------------------------------------------------------------------------------------
// A run of a step's scenario, and what the changes measure on it.

struct Row {
  double t = 0, x = 0, z = 0, heading = 0;
  std::string robot;
};

struct Outcome {
  bool ok = false;
  std::string why;  // when not ok
  json summary;
  std::vector<Row> rows;
  std::vector<Row> obstacle_rows;  // obstacles.csv, the obstacle's name in Row::robot
  std::vector<json> events;
  std::string trajectory_svg;
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, sep)) out.push_back(cell);
  return out;
}

// trajectory.csv's rows, or obstacles.csv's with `who` = "obstacle".
std::vector<Row> read_rows(const fs::path& csv, const std::string& who = "robot") {
  std::stringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);
  std::map<std::string, size_t> col;
  auto head = split(line, ',');
  for (size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    auto c = split(line, ',');
    if (c.size() < head.size() - 3) continue;
    rows.push_back(Row{std::stod(c[col["t"]]), std::stod(c[col["x"]]), std::stod(c[col["z"]]),
                       std::stod(c[col["heading"]]), c[col[who]]});
  }
  return rows;
}

// Each edit replaces text that occurs exactly once in a file of the copied folder.
bool apply_edits(const fs::path& dir, const json& edits, std::string& why) {
  for (const auto& e : edits) {
    const fs::path file = dir / e.at("file").get<std::string>();
    std::string text = read_text(file);
    const std::string from = e.at("replace"), to = e.at("with");
    const size_t at = text.find(from);
    if (from.empty() || at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
      why = "edit of " + file.filename().string() + ": the text to replace occurs " +
            (at == std::string::npos ? "nowhere" : "more than once") + ": " + from;
      return false;
    }
    text.replace(at, from.size(), to);
    std::ofstream(file, std::ios::binary) << text;
  }
  return true;
}

// The step's folder copied to DIR/diagrams/tutorials/STEP, beside a copy of the shipped
// diagrams (diagrams/ but the tutorials), so that a scenario naming a shipped diagram two
// folders up runs in the copy, and an edit may change that diagram too.
fs::path copy_of_step(const std::string& step, const fs::path& dir) {
  const fs::path diagrams = tutorials_dir().parent_path();
  fs::create_directories(dir / "diagrams" / "tutorials");
  for (const auto& e : fs::directory_iterator(diagrams)) {
    if (e.path().filename() != "tutorials")
      fs::copy(e.path(), dir / "diagrams" / e.path().filename(), fs::copy_options::recursive);
  }
  const fs::path copy = dir / "diagrams" / "tutorials" / step;
  fs::copy(tutorials_dir() / step, copy, fs::copy_options::recursive);
  return copy;
}

// The step's scenario run by `formica run`, as a student runs it, from a copy of its folder
// with the change's edits and parameters (none for the unchanged run).
Outcome run_step(const std::string& step, const json& change) {
  Outcome o;
  const std::string key = step + "-" + change.value("id", std::string("unchanged"));
  const fs::path dir = testing::scratch_dir("tutorial-" + key);
  const fs::path copy = copy_of_step(step, dir);
  if (!apply_edits(copy, change.value("edits", json::array()), o.why)) return o;
  const fs::path out = dir / "out";
  std::vector<std::string> args = {"run",     (copy / changes_of(step).at("scenario")).string(),
                                   "--out",   out.string(),
                                   "--quiet", "--no-report"};
  const json params = change.value("params", json::object());
  for (const auto& [name, value] : params.items()) {
    args.push_back("--param");
    args.push_back(name + "=" + value.dump());
  }
  const auto ran = run_formica(args);
  if (ran.code != 0) {
    o.why = "formica run exited " + std::to_string(ran.code) + ": " + ran.err;
    return o;
  }
  o.summary = json::parse(read_text(out / "summary.json"));
  o.rows = read_rows(out / "trajectory.csv");
  o.obstacle_rows = read_rows(out / "obstacles.csv", "obstacle");
  std::stringstream events(read_text(out / "events.jsonl"));
  for (std::string line; std::getline(events, line);) {
    if (!line.empty()) o.events.push_back(json::parse(line));
  }
  o.trajectory_svg = read_text(out / "trajectory.svg");
  fs::remove_all(dir);
  o.ok = true;
  return o;
}

// The unchanged run of each step, made once however many tests read it.
const Outcome& unchanged(const std::string& step) {
  static std::map<std::string, Outcome> runs;
  auto it = runs.find(step);
  if (it == runs.end()) it = runs.emplace(step, run_step(step, json::object())).first;
  return it->second;
}

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

std::vector<const Row*> rows_of(const Outcome& o, const std::string& robot) {
  std::vector<const Row*> out;
  for (const auto& r : o.rows) {
    if (r.robot == robot) out.push_back(&r);
  }
  return out;
}

// The measures a change may name (docs/tutorials.md, "The changes file").
std::optional<double> measure(const json& m, const Outcome& o, std::string& why) {
  const std::string what = m.at("what");
  if (what == "collisions") return o.summary.at("collisions").get<double>();
  if (what == "min_clearance") {
    const json& c = o.summary.at("min_clearance").at("overall");
    if (c.is_null()) why = "nothing came near anything";
    return c.is_null() ? std::nullopt : std::optional<double>(c.get<double>());
  }
  if (what == "events") {
    return static_cast<double>(std::count_if(o.events.begin(), o.events.end(), [&](const json& e) {
      return e.value("kind", "") == m.at("kind") &&
             (!m.contains("robot") || e.value("robot", "") == m.at("robot"));
    }));
  }
  if (what == "obstacle_distance") {
    const std::string name = m.at("obstacle");
    auto last = std::find_if(o.obstacle_rows.rbegin(), o.obstacle_rows.rend(),
                             [&](const Row& r) { return r.robot == name; });
    if (last == o.obstacle_rows.rend()) {
      why = "no obstacles.csv rows of " + name;
      return std::nullopt;
    }
    return std::hypot(last->x - m.at("x").get<double>(), last->z - m.at("z").get<double>());
  }
  const auto rows = rows_of(o, m.at("robot"));
  if (rows.empty()) {
    why = "no trajectory rows of " + m.at("robot").get<std::string>();
    return std::nullopt;
  }
  if (what == "distance") {
    const Row* r = rows.back();
    if (m.contains("at")) {
      auto at = std::find_if(rows.begin(), rows.end(), [&](const Row* row) {
        return row->t >= m.at("at").get<double>() - 1e-9;
      });
      if (at != rows.end()) r = *at;
    }
    return std::hypot(r->x - m.at("x").get<double>(), r->z - m.at("z").get<double>());
  }
  if (what == "travel") {
    double sum = 0;
    for (size_t i = 1; i < rows.size(); ++i)
      sum += std::hypot(rows[i]->x - rows[i - 1]->x, rows[i]->z - rows[i - 1]->z);
    return sum;
  }
  if (what == "heading_overshoot") {
    const double target = m.at("heading_deg").get<double>() * kPi / 180;
    const double sense = wrap(target - rows.front()->heading) >= 0 ? 1 : -1;
    double worst = 0;
    for (const Row* r : rows) worst = std::max(worst, sense * wrap(r->heading - target));
    return worst * 180 / kPi;
  }
  why = "unknown measure '" + what + "'";
  return std::nullopt;
}

// What the change's "expect" says of before and after; empty when it holds.
std::vector<std::string> judge(const json& expect, double before, double after) {
  std::vector<std::string> failed;
  auto need = [&](bool holds, const std::string& what) {
    if (!holds) failed.push_back(what);
  };
  for (const auto& [key, value] : expect.items()) {
    const double v = value.get<double>();
    if (key == "grows_by") {
      need(before > 0 && after >= before * (1 + v), "grows by at least " + value.dump());
    } else if (key == "shrinks_by") {
      need(before > 0 && after <= before * (1 - v), "shrinks by at least " + value.dump());
    } else if (key == "at_least") {
      need(after >= v, "at least " + value.dump());
    } else if (key == "at_most") {
      need(after <= v, "at most " + value.dump());
    } else if (key == "within") {
      need(std::abs(after - before) <= v, "within " + value.dump() + " of before");
    } else {
      failed.push_back("unknown expectation '" + key + "'");
    }
  }
  if (expect.empty()) failed.push_back("an empty \"expect\" checks nothing");
  return failed;
}

// ------------------------------------------------------------------------------------------
// The path as a whole.

TEST(Tutorials, AreNumberedStepsEachWithItsFiles) {
  const auto all = steps();
  ASSERT_GE(all.size(), 5u) << tutorials_dir();
  for (size_t i = 0; i < all.size(); ++i) {
    const std::string& s = all[i];
    EXPECT_EQ(std::stoi(s.substr(0, 2)), static_cast<int>(i + 1))
        << s << ": the steps count 01, 02, ...";
    EXPECT_TRUE(fs::exists(tutorials_dir() / s / "README.md")) << s;
    EXPECT_FALSE(diagrams_of(s).empty()) << s;
    ASSERT_TRUE(fs::exists(tutorials_dir() / s / "changes.json")) << s;
    const json c = changes_of(s);
    EXPECT_EQ(c.value("format", ""), "formica-changes/1") << s;
    EXPECT_TRUE(fs::exists(tutorials_dir() / s / c.value("scenario", "?"))) << s;
  }
}

// The check itself fails when it should: a change that does not move the outcome as
// promised is caught, whichever way it is written.
TEST(Tutorials, TheJudgeRefusesAnOutcomeThatDidNotMove) {
  EXPECT_TRUE(judge({{"grows_by", 0.2}}, 1.0, 1.25).empty());
  EXPECT_FALSE(judge({{"grows_by", 0.2}}, 1.0, 1.1).empty());
  EXPECT_FALSE(judge({{"grows_by", 0.2}}, 0.0, 5.0).empty()) << "a relative change of nothing";
  EXPECT_TRUE(judge({{"shrinks_by", 0.5}}, 2.0, 0.9).empty());
  EXPECT_FALSE(judge({{"shrinks_by", 0.5}}, 2.0, 1.1).empty());
  EXPECT_FALSE(judge({{"at_least", 1}}, 0.0, 0.0).empty());
  EXPECT_FALSE(judge({{"at_most", 0.05}}, 0.0, 0.06).empty());
  EXPECT_FALSE(judge({{"within", 0.05}}, 2.0, 2.1).empty());
  EXPECT_FALSE(judge(json::object(), 1.0, 2.0).empty());
  EXPECT_FALSE(judge({{"grows", 1}}, 1.0, 2.0).empty());
}

TEST(Tutorials, AnEditWhoseTextIsNotThereIsRefused) {
  const fs::path dir = testing::scratch_dir("tutorial-edit");
  std::ofstream(dir / "a.diagram.json") << "one two two";
  std::string why;
  EXPECT_FALSE(apply_edits(
      dir, json::parse(R"([{"file": "a.diagram.json", "replace": "three", "with": "x"}])"), why));
  EXPECT_FALSE(apply_edits(
      dir, json::parse(R"([{"file": "a.diagram.json", "replace": "two", "with": "x"}])"), why));
  EXPECT_TRUE(apply_edits(
      dir, json::parse(R"([{"file": "a.diagram.json", "replace": "one", "with": "1"}])"), why));
  EXPECT_EQ(read_text(dir / "a.diagram.json"), "1 two two");
  fs::remove_all(dir);
}

// ------------------------------------------------------------------------------------------
// Each step.

class TutorialStep : public ::testing::TestWithParam<std::string> {};

TEST_P(TutorialStep, ScenarioPassesFormicaTest) {
  const std::string scenario = "diagrams/tutorials/" + GetParam() + "/" +
                               changes_of(GetParam()).at("scenario").get<std::string>();
  const auto ran = run_formica({"test", scenario});
  std::cout << ran.out;
  EXPECT_EQ(ran.code, 0) << ran.out << ran.err;
}

TEST_P(TutorialStep, ChangesFileSaysWhatToChangeMeasureAndExpect) {
  const json c = changes_of(GetParam());
  const std::set<std::string> top = {"format", "name", "doc", "scenario", "changes"};
  const std::set<std::string> keys = {"id", "doc", "params", "edits", "measure", "expect"};
  for (const auto& [k, v] : c.items()) EXPECT_TRUE(top.count(k)) << "unknown key " << k;
  ASSERT_TRUE(c.contains("changes") && c["changes"].is_array() && !c["changes"].empty());
  std::set<std::string> ids;
  for (const auto& ch : c["changes"]) {
    for (const auto& [k, v] : ch.items()) EXPECT_TRUE(keys.count(k)) << "unknown key " << k;
    EXPECT_TRUE(ids.insert(ch.value("id", "")).second) << "id twice: " << ch.value("id", "");
    EXPECT_FALSE(ch.value("doc", "").empty()) << ch.dump();
    EXPECT_TRUE(ch.contains("params") || ch.contains("edits")) << "a change changes something";
    EXPECT_TRUE(ch.contains("measure") && ch.contains("expect")) << ch.dump();
  }
}

// The README's changes are marked <!-- change: ID -->, one mark per entry of changes.json.
std::set<std::string> readme_change_ids(const std::string& readme) {
  std::set<std::string> ids;
  const std::string mark = "<!-- change: ";
  for (size_t at = readme.find(mark); at != std::string::npos; at = readme.find(mark, at + 1)) {
    const size_t b = at + mark.size();
    ids.insert(readme.substr(b, readme.find(' ', b) - b));
  }
  return ids;
}

// A heading's anchor as GitHub makes it: lower case, punctuation dropped, blanks as dashes.
std::string anchor_of(const std::string& heading) {
  std::string out;
  for (char c : heading) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '_' || c == '-') out += static_cast<char>(std::tolower(u));
    if (c == ' ') out += '-';
  }
  return out;
}

std::set<std::string> block_anchors() {
  std::set<std::string> out;
  std::stringstream in(read_text(testing::source_dir() / "docs" / "blocks.md"));
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("#")) out.insert(anchor_of(line.substr(line.find(' ') + 1)));
  }
  return out;
}

std::set<std::string> block_types_of(const std::string& step) {
  std::set<std::string> out;
  for (const auto& f : diagrams_of(step)) {
    const json diagram = json::parse(read_text(tutorials_dir() / step / f));
    for (const auto& b : diagram.value("blocks", json::array())) out.insert(b.value("type", ""));
  }
  return out;
}

TEST_P(TutorialStep, ReadmeProposesTheChangesAndLinksTheBlocksAndPictures) {
  const std::string readme = read_text(tutorials_dir() / GetParam() / "README.md");
  std::set<std::string> listed;
  const json changes = changes_of(GetParam());
  for (const auto& c : changes.value("changes", json::array())) listed.insert(c.value("id", ""));
  EXPECT_EQ(readme_change_ids(readme), listed) << "README.md's <!-- change: ID --> marks";
  // [type](...docs/blocks.md#anchor), the path from the step's folder: the anchor is the
  // type's heading there, and the step's diagrams use the type.
  const auto anchors = block_anchors();
  const auto used = block_types_of(GetParam());
  const std::string link = "](../../../docs/blocks.md#";
  size_t links = 0;
  for (size_t at = readme.find(link); at != std::string::npos; at = readme.find(link, at + 1)) {
    const std::string type =
        readme.substr(readme.rfind('[', at) + 1, at - readme.rfind('[', at) - 1);
    const size_t b = at + link.size();
    const std::string anchor = readme.substr(b, readme.find(')', b) - b);
    EXPECT_TRUE(anchors.count(anchor)) << "docs/blocks.md has no #" << anchor;
    EXPECT_EQ(anchor, anchor_of("`" + type + "`")) << type;
    EXPECT_TRUE(used.count(type)) << type << " is linked but not in the step's diagrams";
    ++links;
  }
  EXPECT_GT(links, 0u) << "the README links the blocks it introduces";
  for (const auto& d : diagrams_of(GetParam())) {
    const std::string svg = picture_stem(d) + ".svg";
    EXPECT_NE(readme.find("(" + svg + ")"), std::string::npos) << "README shows " << svg;
  }
  for (const auto& s : files_of(GetParam(), ".scenario.json")) {
    const std::string svg = s.substr(0, s.find(".scenario.json")) + ".trajectory.svg";
    EXPECT_NE(readme.find("(" + svg + ")"), std::string::npos) << "README shows " << svg;
    // A link to the scenario: in the studio's README tab, a click runs it.
    EXPECT_NE(readme.find("](" + s + ")"), std::string::npos) << "README links " << s;
  }
}

TEST_P(TutorialStep, EveryBlockHasADocAndAPlaceInTheView) {
  for (const auto& f : diagrams_of(GetParam())) {
    const json d = json::parse(read_text(tutorials_dir() / GetParam() / f));
    EXPECT_FALSE(d.value("doc", "").empty()) << f;
    for (const auto& b : d["blocks"]) {
      EXPECT_FALSE(b.value("doc", "").empty()) << f << ": block " << b.value("id", "");
      EXPECT_TRUE(d["view"].contains(b.value("id", ""))) << f << ": block " << b.value("id", "");
    }
  }
}

// The Graphviz version a picture was drawn with ("2.43.0"), from its comment, or from `dot -V`.
std::string graphviz_version(const std::string& text) {
  const std::string key = "graphviz version ";
  const size_t at = text.find(key);
  if (at == std::string::npos) return "";
  const size_t b = at + key.size();
  return text.substr(b, text.find_first_of(" \n", b) - b);
}

TEST_P(TutorialStep, PicturesAreWhatTheScriptWrites) {
  const std::string folder = "diagrams/tutorials/" + GetParam() + "/";
  const auto& run = unchanged(GetParam());
  ASSERT_TRUE(run.ok) << run.why;
  const std::string stale = ": stale, run scripts/tutorial-pictures.sh";
  const std::string scenario = changes_of(GetParam()).at("scenario");
  const std::string trajectory =
      scenario.substr(0, scenario.find(".scenario.json")) + ".trajectory.svg";
  EXPECT_TRUE(read_text(testing::source_dir() / folder / trajectory) == run.trajectory_svg)
      << folder << trajectory << stale;
  for (const auto& d : diagrams_of(GetParam())) {
    const std::string stem = folder + picture_stem(d);
    // The DOT is Formica's own text: compared everywhere.
    const auto dot = run_formica({"graph", folder + d, "--format", "dot"});
    ASSERT_EQ(dot.code, 0) << dot.err;
    EXPECT_TRUE(read_text(testing::source_dir() / (stem + ".dot")) == dot.out)
        << stem << ".dot" << stale;
    // The SVG is Graphviz's drawing of it: compared where Graphviz is the version that drew it.
    const std::string committed = read_text(testing::source_dir() / (stem + ".svg"));
    const auto svg = run_formica({"graph", folder + d, "--format", "svg"});
    if (svg.code != 0 || graphviz_version(svg.out) != graphviz_version(committed)) {
      std::cout << stem << ".svg not compared: drawn by Graphviz " << graphviz_version(committed)
                << ", here " << (svg.code ? "none" : graphviz_version(svg.out)) << "\n";
      continue;
    }
    EXPECT_TRUE(committed == svg.out) << stem << ".svg" << stale;
  }
}

INSTANTIATE_TEST_SUITE_P(Steps, TutorialStep, ::testing::ValuesIn(steps()),
                         [](const auto& info) { return test_name(info.param); });

// ------------------------------------------------------------------------------------------
// Each change the READMEs propose.

class TutorialChange : public ::testing::TestWithParam<std::string> {};

TEST_P(TutorialChange, MovesTheOutcomeAsTheReadmeSays) {
  const std::string step = GetParam().substr(0, GetParam().find('/'));
  const std::string id = GetParam().substr(step.size() + 1);
  json change;
  const json changes = changes_of(step);
  for (const auto& c : changes.value("changes", json::array())) {
    if (c.value("id", "") == id) change = c;
  }
  const Outcome& before = unchanged(step);
  ASSERT_TRUE(before.ok) << before.why;
  const Outcome after = run_step(step, change);
  ASSERT_TRUE(after.ok) << after.why;
  std::string why;
  const auto b = measure(change.at("measure"), before, why);
  const auto a = measure(change.at("measure"), after, why);
  ASSERT_TRUE(a && b) << why;
  std::cout << GetParam() << ": " << change["measure"]["what"].get<std::string>() << " " << *b
            << " -> " << *a << " (expect " << change["expect"].dump() << ")\n";
  for (const auto& f : judge(change.at("expect"), *b, *a))
    ADD_FAILURE() << GetParam() << ": " << *b << " -> " << *a << " does not " << f << ": "
                  << change.value("doc", "");
}

INSTANTIATE_TEST_SUITE_P(Changes, TutorialChange, ::testing::ValuesIn(all_changes()),
                         [](const auto& info) { return test_name(info.param); });

}  // namespace
}  // namespace formica
