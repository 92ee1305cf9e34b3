// A studio server on a free port over a scratch copy of the project's diagrams, and an
// HTTP client that holds its token.
#pragma once

#include <httplib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "cli/formica_process.h"  // read_text
#include "studio/server/studio_server.h"
#include "support/paths.h"

namespace formica::testing {

/// A folder of its own, emptied first, holding a copy of diagrams/.
inline std::filesystem::path studio_project(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path dir =
      fs::temp_directory_path() / ("formica-studio-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(source_dir() / "diagrams", dir / "diagrams", fs::copy_options::recursive);
  return dir;
}

class LiveStudio {
 public:
  explicit LiveStudio(const std::filesystem::path& dir)
      : server_({.dir = dir, .port = 0, .token = "t0k3n"}) {
    std::string error;
    ok_ = server_.listen(error);
    if (ok_) thread_ = std::thread([this] { server_.serve(); });
  }
  ~LiveStudio() {
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return ok_; }
  int port() const { return server_.port(); }
  studio::StudioServer& server() { return server_; }

  /// A client that sends the token (or not) as the page's scripts do.
  std::unique_ptr<httplib::Client> client(bool with_token = true) const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", server_.port());
    c->set_read_timeout(10, 0);
    if (with_token) c->set_default_headers({{"X-Formica-Token", "t0k3n"}});
    return c;
  }

 private:
  studio::StudioServer server_;
  bool ok_ = false;
  std::thread thread_;
};

inline nlohmann::json json_of(const httplib::Result& r) {
  return r ? nlohmann::json::parse(r->body, nullptr, false) : nlohmann::json();
}

}  // namespace formica::testing
