// Running the `formica` command in the tests: the program itself (FORMICA_BINARY_DIR/cli/
// formica, from the source folder, so that relative paths are the README's), or the same
// command line in process through cli::run_command_line.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "support/paths.h"

namespace formica::testing {

struct Ran {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string shell_quoted(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A folder of its own for one test's files, emptied first.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("formica-cli-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The program `formica` with these arguments, run from the source folder.
inline Ran run_formica(const std::vector<std::string>& args) {
  const std::filesystem::path binary =
      std::filesystem::path(FORMICA_BINARY_DIR) / "cli" / "formica";
  static int calls = 0;
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("formica-cli-run-" + std::to_string(::getpid()) + "-" + std::to_string(calls++));
  std::filesystem::create_directories(dir);
  std::string line =
      "cd " + shell_quoted(source_dir().string()) + " && " + shell_quoted(binary.string());
  for (const auto& a : args) line += " " + shell_quoted(a);
  line +=
      " >" + shell_quoted((dir / "out").string()) + " 2>" + shell_quoted((dir / "err").string());
  int status = std::system(line.c_str());
  Ran r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(dir / "out");
  r.err = read_text(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

/// The same command line in process.
inline Ran run_line(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  Ran r;
  r.code = cli::run_command_line(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace formica::testing
