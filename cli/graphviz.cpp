// run_graphviz: posix_spawnp with three pipes, fed and drained together through poll so that
// neither side waits on a full pipe.
#include "cli/graphviz.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

extern char** environ;

namespace formica::cli {

namespace {

// The pipes to one child: ours to write its stdin, ours to read its stdout and stderr.
struct Pipes {
  int in[2] = {-1, -1};
  int out[2] = {-1, -1};
  int err[2] = {-1, -1};

  bool open() {
    return ::pipe2(in, O_CLOEXEC) == 0 && ::pipe2(out, O_CLOEXEC) == 0 &&
           ::pipe2(err, O_CLOEXEC) == 0;
  }
  void close_all() {
    for (int* p : {in, out, err}) {
      for (int k = 0; k < 2; ++k) {
        if (p[k] >= 0) ::close(p[k]);
        p[k] = -1;
      }
    }
  }
};

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Writes `text` to fd `to` and reads fds `from_out`, `from_err` to their end.
void exchange(const std::string& text, int& to, int& from_out, int& from_err, GraphvizRun& r) {
  size_t written = 0;
  if (text.empty()) close_fd(to);
  char buffer[65536];
  while (from_out >= 0 || from_err >= 0) {
    pollfd fds[3] = {{to, POLLOUT, 0}, {from_out, POLLIN, 0}, {from_err, POLLIN, 0}};
    if (::poll(fds, 3, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (to >= 0 && fds[0].revents) {
      ssize_t n = ::write(to, text.data() + written, text.size() - written);
      if (n > 0) written += static_cast<size_t>(n);
      if (n < 0 || written == text.size()) close_fd(to);  // done, or dot stopped reading
    }
    for (int k : {1, 2}) {
      int& fd = k == 1 ? from_out : from_err;
      if (fd < 0 || !fds[k].revents) continue;
      ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n > 0) {
        (k == 1 ? r.output : r.error).append(buffer, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close_fd(fd);
      }
    }
  }
  close_fd(to);
}

}  // namespace

GraphvizRun run_graphviz(const std::string& dot_text, const std::vector<std::string>& args) {
  GraphvizRun r;
  Pipes p;
  if (!p.open()) {
    p.close_all();
    r.error = std::string("cannot make a pipe: ") + std::strerror(errno);
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, p.in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, p.out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, p.err[1], 2);
  std::vector<std::string> line{"dot"};
  line.insert(line.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : line) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, "dot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close_fd(p.in[0]);
  close_fd(p.out[1]);
  close_fd(p.err[1]);
  if (spawned != 0) {
    p.close_all();
    r.missing = spawned == ENOENT;
    r.error = std::string("cannot run dot: ") + std::strerror(spawned);
    return r;
  }
  // dot may stop reading early (a syntax error); a SIGPIPE must not end the program then.
  auto old_pipe = std::signal(SIGPIPE, SIG_IGN);
  exchange(dot_text, p.in[1], p.out[0], p.err[0], r);
  std::signal(SIGPIPE, old_pipe);
  p.close_all();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return r;
}

}  // namespace formica::cli
