// Running the `formica` command in the tests: the program itself (FORMICA_BINARY_DIR/cli/
// formica, from the source folder, so that relative paths are the README's) to its end, in
// the background (to send it a signal) or on a pseudo-terminal; or the same command line in
// process through cli::run_command_line.
#pragma once

#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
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

/// A folder of its own for one test's files, emptied first. The process id keeps tests that
/// share a name (ctest -j runs each test in a process of its own) out of each other's way.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("formica-cli-" + name + "-" + std::to_string(::getpid()));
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

inline std::filesystem::path formica_binary() {
  return std::filesystem::path(FORMICA_BINARY_DIR) / "cli" / "formica";
}

/// `formica` with these arguments, started in the background from the source folder, its
/// stdout and stderr into these files. Returns its pid; wait_for() it.
inline pid_t start_formica(const std::vector<std::string>& args,
                           const std::filesystem::path& out_file,
                           const std::filesystem::path& err_file) {
  const std::string binary = formica_binary().string();
  std::vector<std::string> argv_text = {binary};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (::chdir(source_dir().c_str()) != 0 || !std::freopen(out_file.c_str(), "w", stdout) ||
        !std::freopen(err_file.c_str(), "w", stderr)) {
      ::_exit(126);
    }
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits for a process start_formica() started: its exit code, or -1 when a signal killed it.
inline int wait_for(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// `formica` with these arguments on a pseudo-terminal (its stdin, stdout and stderr, as in
/// a shell): the exit code and everything the terminal received, in `out`.
inline Ran run_formica_on_terminal(const std::vector<std::string>& args) {
  const std::string binary = formica_binary().string();
  std::vector<std::string> argv_text = {binary};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  int terminal = -1;
  struct winsize size {};
  size.ws_col = 120;
  size.ws_row = 40;
  pid_t pid = ::forkpty(&terminal, nullptr, nullptr, &size);
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (::chdir(source_dir().c_str()) != 0) ::_exit(126);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  Ran r;
  if (pid < 0) return r;
  char buf[4096];
  for (;;) {
    ssize_t n = ::read(terminal, buf, sizeof buf);
    if (n > 0) {
      r.out.append(buf, static_cast<size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the program has closed the terminal's other end
    }
  }
  ::close(terminal);
  r.code = wait_for(pid);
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
