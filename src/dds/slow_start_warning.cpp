#include "glassfuse/dds/slow_start_warning.hpp"

#include <system_error>

namespace glassfuse::dds {

SlowStartWarning::SlowStartWarning(std::chrono::milliseconds after, std::string message, std::ostream& out) {
  std::ostream* stream = &out;
  try {
    thread_ = std::thread([this, after, message = std::move(message), stream] {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (done_changed_.wait_for(lock, after, [this] { return done_; })) return;
        warned_ = true;
      }
      // Outside the lock: a stderr that blocks (a full pipe) must not block the step's end too.
      *stream << message << std::endl;
    });
  } catch (const std::system_error&) {
    // No thread to spare: the step runs without its watchdog rather than not at all.
  }
}

SlowStartWarning::~SlowStartWarning() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  done_changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool SlowStartWarning::warned() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warned_;
}

std::string slow_participant_start_message(int domain_id, std::chrono::seconds waited) {
  return "glassfuse: creating the DDS participant on domain " + std::to_string(domain_id) + " has taken " +
         std::to_string(waited.count()) +
         " s and goes on. Fast DDS 2.9 waits without end for a shared-memory port that a process killed with "
         "SIGKILL (or by the OOM killer) left locked. If so, `glassfuse shm-clean` removes the Fast DDS files in "
         "/dev/shm that no process uses (stop this one first); `--localhost --no-shm` runs without shared "
         "memory. See docs/shm.md.";
}

}  // namespace glassfuse::dds
