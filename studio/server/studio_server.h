// The studio's HTTP server (cpp-httplib): the web application's files, the project API and
// the runs' event streams, for one project folder, on loopback (docs/studio-api.md).
//
//   StudioServer server({.dir = ".", .port = 0});
//   if (!server.listen(error)) ...;          // binds; the port is known from here on
//   std::cout << server.url() << "\n";        // http://127.0.0.1:PORT/?token=T
//   server.serve();                           // until stop(), from any thread
#pragma once

#include <filesystem>
#include <memory>
#include <string>

namespace formica::studio {

struct StudioOptions {
  std::filesystem::path dir = ".";
  std::string host = "127.0.0.1";
  int port = 8765;  // 0: any free port
  /// The built web application (index.html and assets/); empty: the one built with Formica.
  std::filesystem::path web_dir;
  /// Empty: a random one.
  std::string token;
};

/// Where the build put the web application (FORMICA_STUDIO_WEB_DIR, or the environment's
/// FORMICA_STUDIO_WEB).
std::filesystem::path default_web_dir();

class StudioServer {
 public:
  /// Throws std::invalid_argument if options.dir is not a folder.
  explicit StudioServer(StudioOptions options);
  ~StudioServer();
  StudioServer(const StudioServer&) = delete;
  StudioServer& operator=(const StudioServer&) = delete;

  /// Binds the socket. False, with `error` saying why (a busy port), if it cannot.
  bool listen(std::string& error);
  int port() const;
  const std::string& token() const;
  /// http://HOST:PORT/?token=T
  std::string url() const;
  /// Answers requests until stop().
  void serve();
  /// From any thread: serve() returns, every run is stopped and its files closed.
  void stop();
  /// Whether the web application's index.html is where the server looks for it.
  bool has_web_app() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formica::studio
