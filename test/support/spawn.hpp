#pragma once
// Starts a child process (the `glassfuse` binary, in the two-process test and bench_system) with
// stdout and stderr sent to a file.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace glassfuse::test {

// The child's pid, or -1 if it could not be started.
inline pid_t spawn_process(std::vector<std::string> args, const std::string& output = "/dev/null") {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args.front().c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// Stops and reaps a child that a test no longer waits for: SIGTERM, `grace` to exit, then SIGKILL.
// SIGKILL first would leave a DDS child's shared-memory port locked for every later participant
// (docs/shm.md); the status is in `status` when given.
inline void terminate_then_kill(pid_t pid, int* status = nullptr,
                                std::chrono::milliseconds grace = std::chrono::milliseconds(3000)) {
  if (pid <= 0) return;
  int local = 0;
  int* out = status ? status : &local;
  ::kill(pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < until) {
    if (::waitpid(pid, out, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, out, 0);
}

// Waits up to `timeout` for the child to exit: true, its raw wait status in `status`; false if it
// had not, and then it is stopped as above (its status after that in `status`).
inline bool wait_or_stop(pid_t pid, std::chrono::milliseconds timeout, int& status) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return true;
    if (std::chrono::steady_clock::now() >= until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  terminate_then_kill(pid, &status);
  return false;
}

}  // namespace glassfuse::test
