#pragma once
// Says once, on a stream, that a start-up step is taking too long, while that step still runs.
// Fast DDS 2.9 waits without end for a shared-memory port that a process killed with SIGKILL left
// locked (docs/shm.md); a node that hangs at start-up without a word is the worst way to learn it.
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

namespace glassfuse::dds {

class SlowStartWarning {
 public:
  // Writes `message` (and a newline) to `out` if this object still lives `after` from now; `out`
  // must outlive this object and take writes from another thread (std::cerr does).
  SlowStartWarning(std::chrono::milliseconds after, std::string message, std::ostream& out = std::cerr);
  ~SlowStartWarning();  // the step ended: no warning from now on
  SlowStartWarning(const SlowStartWarning&) = delete;
  SlowStartWarning& operator=(const SlowStartWarning&) = delete;

  bool warned() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable done_changed_;
  bool done_ = false;
  bool warned_ = false;
  std::thread thread_;
};

// What the participant's start-up says after kSlowParticipantStart.
inline constexpr std::chrono::seconds kSlowParticipantStart{10};
std::string slow_participant_start_message(int domain_id, std::chrono::seconds waited);

}  // namespace glassfuse::dds
