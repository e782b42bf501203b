// The start-up watchdog: a participant whose creation hangs (Fast DDS 2.9 on a shared-memory port a
// killed process left locked) says so instead of hanging without a word.
#include <gtest/gtest.h>

#include <sstream>
#include <thread>

#include "glassfuse/dds/slow_start_warning.hpp"

namespace glassfuse::test {
namespace {

using namespace std::chrono_literals;

TEST(SlowStartWarning, SaysOnceWhileAStepOutlastsItsTime) {
  std::ostringstream out;
  {
    dds::SlowStartWarning slow(20ms, "still starting", out);
    std::this_thread::sleep_for(300ms);  // the step: fifteen times the warning's time
    EXPECT_TRUE(slow.warned());
  }
  EXPECT_EQ(out.str(), "still starting\n");
}

TEST(SlowStartWarning, SaysNothingWhenTheStepEndsInTime) {
  std::ostringstream out;
  {
    dds::SlowStartWarning slow(std::chrono::hours(1), "still starting", out);
    EXPECT_FALSE(slow.warned());
  }  // ends long before its hour: the destructor wakes the watchdog instead of waiting it out
  EXPECT_EQ(out.str(), "");
}

TEST(SlowStartWarning, ParticipantMessageSaysWhatToDo) {
  const std::string said = dds::slow_participant_start_message(137, 10s);
  EXPECT_NE(said.find("domain 137"), std::string::npos) << said;
  EXPECT_NE(said.find("10 s"), std::string::npos) << said;
  EXPECT_NE(said.find("glassfuse shm-clean"), std::string::npos) << said;
  EXPECT_NE(said.find("--no-shm"), std::string::npos) << said;
}

}  // namespace
}  // namespace glassfuse::test
