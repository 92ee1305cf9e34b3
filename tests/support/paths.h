// Where the tests find their data.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace formica::testing {

inline std::filesystem::path source_dir() {
  return FORMICA_SOURCE_DIR;
}
inline std::filesystem::path data_dir() {
  return source_dir() / "tests" / "data";
}

/// Files in a folder whose names end with `suffix`, sorted.
inline std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir,
                                                   const std::string& suffix) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Every shipped diagram, scenario and case file, sorted: the *.json under diagrams/ and
/// tests/data/, without the deliberately broken ones under tests/data/bad*/ (which keep the
/// line and column their tests name; docs/diagram-format.md, "Canonical form").
inline std::vector<std::filesystem::path> shipped_json_files() {
  std::vector<std::filesystem::path> out;
  for (const char* dir : {"diagrams", "tests/data"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(source_dir() / dir)) {
      const auto relative = e.path().lexically_relative(data_dir()).string();
      if (!e.is_regular_file() || e.path().extension() != ".json") continue;
      if (relative.starts_with("bad")) continue;
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace formica::testing
