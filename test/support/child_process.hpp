#pragma once
// A child process (spawn.hpp) with bounded waits: its exit status, a clean stop (SIGTERM), its log.
// Stopped (SIGTERM, then SIGKILL) and reaped when the object goes, so a failed assertion leaves no
// process behind.
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/spawn.hpp"

namespace glassfuse::test {

class ChildProcess {
 public:
  ChildProcess(std::vector<std::string> args, std::string log) : log_(std::move(log)), pid_(spawn_process(std::move(args), log_)) {}
  ~ChildProcess() {
    if (pid_ > 0 && !reaped_) terminate_then_kill(pid_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }

  // The exit status within `timeout`; -1 if it was killed by a signal or had to be (then it is).
  int wait_exit(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return -1;
    if (reaped_) return status_;
    int status = 0;
    const bool exited = wait_or_stop(pid_, timeout, status);
    reaped_ = true;
    return status_ = exited && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // SIGTERM, then the exit status within `timeout` (-1 if it had to be killed).
  int stop(std::chrono::milliseconds timeout) {
    if (pid_ > 0 && !reaped_) ::kill(pid_, SIGTERM);
    return wait_exit(timeout);
  }

  std::string output() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // Waits until the log holds `text`; false after `timeout` or if the child exited first.
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (output().find(text) == std::string::npos) {
      int status = 0;
      if (reaped_ || std::chrono::steady_clock::now() >= until) return false;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return output().find(text) != std::string::npos;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  std::string log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = -1;
};

}  // namespace glassfuse::test
