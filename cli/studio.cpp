// `formica studio`: the studio server for a folder, until Ctrl-C (docs/studio.md).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <ostream>
#include <thread>

#include "cli/commands.h"
#include "cli/run_console.h"
#include "studio/server/studio_server.h"

extern char** environ;

namespace formica::cli {

namespace {

bool loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1";
}

// xdg-open URL, not waited for; nothing happens where there is no desktop.
void open_browser(const std::string& url) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) return;
  std::string program = "xdg-open";
  std::string arg = url;
  char* argv[] = {program.data(), arg.data(), nullptr};
  pid_t pid = -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  if (posix_spawnp(&pid, "xdg-open", &actions, nullptr, argv, environ) == 0) {
    std::thread([pid] { waitpid(pid, nullptr, 0); }).detach();
  }
  posix_spawn_file_actions_destroy(&actions);
}

}  // namespace

int studio(const StudioCommandOptions& options, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  if (!std::filesystem::is_directory(options.dir, ec)) {
    return usage_error(err, "studio", "'" + options.dir + "' is not a folder");
  }
  studio::StudioServer server({.dir = options.dir, .host = options.host, .port = options.port});
  std::string error;
  if (!server.listen(error)) {
    err << "formica: " << error << "\n";
    return kExitFailed;
  }
  if (!loopback(options.host)) {
    err << "formica: warning: listening on " << options.host
        << ", not only this machine: anyone who can reach it and has the token can run "
           "scenarios and read the project's files\n";
  }
  if (!server.has_web_app()) {
    err << "formica: warning: the web application was not built (scripts/build-studio.sh); "
           "the API works, the page says what is missing\n";
  }
  out << "Formica Studio for " << std::filesystem::canonical(options.dir).string() << "\n"
      << "  " << server.url() << "\n"
      << "Ctrl-C stops it.\n"
      << std::flush;
  if (options.open) open_browser(server.url());
  StopSignals signals;
  std::thread watcher([&] {
    while (!StopSignals::received()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    server.stop();
  });
  server.serve();
  if (!StopSignals::received()) raise(SIGTERM);  // serve() ended on its own: end the watcher
  watcher.join();
  err << "formica: studio stopped\n";
  return kExitOk;
}

}  // namespace formica::cli
