// The project folder the studio serves: every path a request names is resolved here, and
// nothing outside the folder is ever read or written (docs/studio.md, "Security").
#pragma once

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace formica::studio {

class ProjectDir {
 public:
  /// Throws std::invalid_argument if `root` is not a folder.
  explicit ProjectDir(const std::filesystem::path& root);

  const std::filesystem::path& root() const { return root_; }

  /// The file `relative` names inside the folder, or nothing: an empty or absolute path, a
  /// `..` part, a NUL, or a path that leads out once symlinks are followed. The file need
  /// not exist (the folder it would be in must be inside).
  std::optional<std::filesystem::path> resolve(std::string_view relative) const;
  /// `path` (inside the folder) as the requests name it: relative, with '/'.
  std::string relative(const std::filesystem::path& path) const;

  /// Every file under the folder whose name ends with `suffix` (".diagram.json"), in path
  /// order, with the folders listing() leaves out left out.
  std::vector<std::filesystem::path> files(std::string_view suffix) const;

  /// {"dir", "files": [{path, kind, name, doc, errors, warnings, diagnostics}], "readmes":
  /// [path]}: every Formica file (a .json whose "format" is formica-*) under the folder, by
  /// path, checked by sim::check_file, and every README.md (the studio shows a folder's). Folders
  /// named build*, out, node_modules and hidden ones are left out. The checks are kept until a file
  /// under the folder changes.
  nlohmann::ordered_json listing();

  /// Folders under out/ that hold a run (a trajectory.csv), newest first:
  /// [{"path", "finished", "scenario"}].
  nlohmann::ordered_json run_folders() const;

 private:
  std::filesystem::path root_;  // canonical
  std::mutex mutex_;
  std::string stamp_;  // the files and times the cached listing was made from
  nlohmann::ordered_json cached_;
};

}  // namespace formica::studio
