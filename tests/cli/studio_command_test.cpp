// `formica studio` as a program: the address it prints, Ctrl-C, a busy port, --host.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "formica_process.h"

namespace formica::testing {
namespace {

using namespace std::chrono_literals;

// Waits for the line with the address; returns it ("" after 20 s).
std::string wait_for_url(const std::filesystem::path& out) {
  for (int i = 0; i < 400; ++i) {
    std::string text = read_text(out);
    size_t at = text.find("http://");
    if (at != std::string::npos && text.find('\n', at) != std::string::npos) {
      return text.substr(at, text.find('\n', at) - at);
    }
    std::this_thread::sleep_for(50ms);
  }
  return "";
}

TEST(CliStudio, PrintsItsAddressWithATokenAnswersItAndStopsCleanlyOnCtrlC) {
  auto dir = scratch_dir("studio-url");
  pid_t pid = start_formica({"studio", "diagrams", "--port", "0", "--no-open"}, dir / "out.txt",
                            dir / "err.txt");
  std::string url = wait_for_url(dir / "out.txt");
  ASSERT_FALSE(url.empty()) << read_text(dir / "err.txt");
  ASSERT_TRUE(url.starts_with("http://127.0.0.1:")) << url;
  size_t token_at = url.find("/?token=");
  ASSERT_NE(token_at, std::string::npos) << url;
  std::string token = url.substr(token_at + 8);
  EXPECT_EQ(token.size(), 32u);
  int port = std::stoi(url.substr(17, token_at - 17));
  httplib::Client client("127.0.0.1", port);
  EXPECT_EQ(client.Get("/api/project")->status, 403);
  auto project = client.Get("/api/project", {{"X-Formica-Token", token}});
  ASSERT_TRUE(project);
  EXPECT_EQ(project->status, 200);
  EXPECT_NE(project->body.find("paper.scenario.json"), std::string::npos);
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_for(pid), 0) << read_text(dir / "err.txt");
  EXPECT_NE(read_text(dir / "err.txt").find("studio stopped"), std::string::npos);
}

TEST(CliStudio, ABusyPortAndANonFolderAreClearErrors) {
  httplib::Server holder;
  int port = holder.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  Ran busy = run_formica({"studio", "--port", std::to_string(port), "--no-open"});
  EXPECT_EQ(busy.code, 1);
  EXPECT_NE(busy.err.find(std::to_string(port)), std::string::npos) << busy.err;
  EXPECT_NE(busy.err.find("--port 0"), std::string::npos) << busy.err;
  Ran nowhere = run_formica({"studio", "no/such/folder", "--no-open"});
  EXPECT_EQ(nowhere.code, 2);
  EXPECT_NE(nowhere.err.find("not a folder"), std::string::npos) << nowhere.err;
}

TEST(CliStudio, AnyOtherHostThanLoopbackIsWarnedAbout) {
  auto dir = scratch_dir("studio-host");
  pid_t pid = start_formica({"studio", "diagrams", "--port", "0", "--host", "0.0.0.0", "--no-open"},
                            dir / "out.txt", dir / "err.txt");
  ASSERT_FALSE(wait_for_url(dir / "out.txt").empty());
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_for(pid), 0);
  EXPECT_NE(read_text(dir / "err.txt").find("warning: listening on 0.0.0.0"), std::string::npos)
      << read_text(dir / "err.txt");
}

}  // namespace
}  // namespace formica::testing
