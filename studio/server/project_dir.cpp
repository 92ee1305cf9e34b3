#include "studio/server/project_dir.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "sim/file_check.h"

namespace formica::studio {

namespace fs = std::filesystem;

namespace {

bool skipped_folder(const fs::path& name) {
  std::string n = name.string();
  return n.starts_with(".") || n.starts_with("build") || n == "out" || n == "node_modules";
}

// Every .json under root, and every README.md (a folder's text for people: a tutorial's
// step), in path order, with the folders above left out.
struct Found {
  std::vector<fs::path> json;
  std::vector<fs::path> readmes;
};

Found found_files(const fs::path& root) {
  Found found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_directory(ec) && skipped_folder(it->path().filename())) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(ec)) continue;
    if (it->path().extension() == ".json") found.json.push_back(it->path());
    if (it->path().filename() == "README.md") found.readmes.push_back(it->path());
  }
  std::sort(found.json.begin(), found.json.end());
  std::sort(found.readmes.begin(), found.readmes.end());
  return found;
}

std::vector<fs::path> json_files(const fs::path& root) {
  return found_files(root).json;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The file's "format", "name" and "doc", if it is a Formica file.
std::optional<nlohmann::json> formica_header(const fs::path& path) {
  auto doc = nlohmann::json::parse(read_text(path), nullptr, false);
  if (doc.is_discarded()) {
    // A file that does not parse may still be one of ours: its name says so.
    std::string n = path.filename().string();
    if (n.ends_with(".diagram.json") || n.ends_with(".scenario.json") ||
        n.ends_with(".cases.json")) {
      return nlohmann::json::object();
    }
    return std::nullopt;
  }
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string()) {
    return std::nullopt;
  }
  const std::string format = doc["format"].get<std::string>();
  if (!format.starts_with("formica-")) return std::nullopt;
  // A tutorial's changes file is the tests' data (docs/tutorials.md), not a file to open.
  if (format.starts_with("formica-changes/")) return std::nullopt;
  return doc;
}

std::string text_of(const nlohmann::json& doc, const char* key) {
  auto it = doc.find(key);
  return it != doc.end() && it->is_string() ? it->get<std::string>() : "";
}

}  // namespace

ProjectDir::ProjectDir(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    throw std::invalid_argument("'" + root.string() + "' is not a folder");
  }
  root_ = fs::canonical(root);
}

std::optional<fs::path> ProjectDir::resolve(std::string_view relative) const {
  if (relative.empty() || relative.find('\0') != std::string_view::npos) return std::nullopt;
  fs::path rel(relative);
  if (rel.is_absolute() || rel.has_root_name() || rel.has_root_directory()) return std::nullopt;
  for (const auto& part : rel) {
    if (part == "..") return std::nullopt;
  }
  std::error_code ec;
  fs::path full = fs::weakly_canonical(root_ / rel, ec);  // follows every symlink that exists
  if (ec) return std::nullopt;
  auto [end, _] = std::mismatch(root_.begin(), root_.end(), full.begin(), full.end());
  if (end != root_.end()) return std::nullopt;
  return full;
}

std::string ProjectDir::relative(const fs::path& path) const {
  return path.lexically_relative(root_).generic_string();
}

std::vector<fs::path> ProjectDir::files(std::string_view suffix) const {
  std::vector<fs::path> found;
  for (auto& f : json_files(root_)) {
    if (f.filename().string().ends_with(suffix)) found.push_back(std::move(f));
  }
  return found;
}

nlohmann::ordered_json ProjectDir::listing() {
  Found found = found_files(root_);
  const std::vector<fs::path>& files = found.json;
  std::string stamp;
  std::error_code ec;
  for (const auto& f : found.readmes) stamp += f.string() + "\n";
  for (const auto& f : files) {
    stamp += f.string() + ":" +
             std::to_string(fs::last_write_time(f, ec).time_since_epoch().count()) + ":" +
             std::to_string(fs::file_size(f, ec)) + "\n";
  }
  std::lock_guard lock(mutex_);
  if (stamp == stamp_) return cached_;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& f : files) {
    auto header = formica_header(f);
    if (!header) continue;
    Diagnostics diags = sim::check_file(f.string());
    nlohmann::ordered_json items = nlohmann::ordered_json::array();
    for (const auto& d : diags.items()) {
      auto item = sim::diagnostic_json(d);
      if (!d.loc.file.empty()) item["file"] = relative(fs::weakly_canonical(d.loc.file, ec));
      items.push_back(std::move(item));
    }
    list.push_back({{"path", relative(f)},
                    {"kind", sim::to_string(sim::file_kind(f.string()))},
                    {"name", text_of(*header, "name")},
                    {"doc", text_of(*header, "doc")},
                    {"errors", diags.error_count()},
                    {"warnings", diags.warning_count()},
                    {"diagnostics", std::move(items)}});
  }
  nlohmann::ordered_json readmes = nlohmann::ordered_json::array();
  for (const auto& f : found.readmes) readmes.push_back(relative(f));
  cached_ = {{"dir", root_.string()}, {"files", std::move(list)}, {"readmes", std::move(readmes)}};
  stamp_ = std::move(stamp);
  return cached_;
}

nlohmann::ordered_json ProjectDir::run_folders() const {
  std::vector<std::pair<fs::file_time_type, fs::path>> runs;
  std::error_code ec;
  fs::path out = root_ / "out";
  for (auto it = fs::recursive_directory_iterator(out, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_regular_file(ec) && it->path().filename() == "trajectory.csv") {
      runs.emplace_back(fs::last_write_time(it->path(), ec), it->path().parent_path());
    }
  }
  std::sort(runs.begin(), runs.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& [time, dir] : runs) {
    std::string scenario;
    auto run = nlohmann::json::parse(read_text(dir / "run.json"), nullptr, false);
    if (run.is_object()) scenario = text_of(run, "scenario");
    list.push_back({{"path", relative(dir)},
                    {"finished", fs::exists(dir / "summary.json", ec)},
                    {"scenario", scenario}});
  }
  return list;
}

}  // namespace formica::studio
