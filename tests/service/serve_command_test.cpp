// `opapack serve` as a process: it prints where it listens, answers, and stops gracefully on
// SIGTERM with exit code 0.
#include <csignal>
#include <cstdio>
#include <regex>
#include <string>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#define CPPHTTPLIB_OPENSSL_SUPPORT
#include <httplib.h>

extern char** environ;

namespace opapack::service {
namespace {

// Reads the child's stdout until `pattern` matches what it printed, for up to `seconds`.
std::string read_until(int fd, const std::regex& pattern, int seconds) {
  std::string text;
  for (int waited_ms = 0; waited_ms < seconds * 1000 && !std::regex_search(text, pattern);) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) {
      waited_ms += 100;
      continue;
    }
    char buffer[4096];
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return text;
}

TEST(ServeCommand, AnswersAndStopsGracefullyOnSigterm) {
  if (std::string(OPAPACK_BINARY).empty()) GTEST_SKIP() << "built without the opapack command";
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  const std::string binary = OPAPACK_BINARY;
  std::vector<std::string> args = {binary, "serve", "--port", "0", "--threads", "2", "--time-limit", "3600"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  const std::string started = read_until(out[0], std::regex("listening on http://127\\.0\\.0\\.1:(\\d+)"), 120);
  std::smatch match;
  ASSERT_TRUE(std::regex_search(started, match, std::regex("listening on http://127\\.0\\.0\\.1:(\\d+)"))) << started;
  const int port = std::stoi(match[1]);
  struct KillOnExit {  // an assertion that returns early leaves no server running
    pid_t pid;
    bool waited = false;
    ~KillOnExit() {
      if (!waited) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  } kill_on_exit{pid};
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(600);  // the first plan builds the model: slow under the sanitizers
  const auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  const auto plan = client.Post("/v1/plan", R"({"container_cm": [32, 32, 30], "method": "hm", "buffer": ["soup_can_01"]})", "application/json");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200);
  EXPECT_EQ(nlohmann::json::parse(plan->body)["object"], "soup_can_01");
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  const std::string stopped = read_until(out[0], std::regex("stopped after \\d+ requests"), 30);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  kill_on_exit.waited = true;
  close(out[0]);
  ASSERT_TRUE(WIFEXITED(status)) << "the server did not exit by itself (signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0) << ")";
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NE(stopped.find("stopped after 2 requests"), std::string::npos) << stopped;
}

}  // namespace
}  // namespace opapack::service
