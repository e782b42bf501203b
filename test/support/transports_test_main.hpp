#pragma once
// The main() of a test binary whose participants must go through the transports (shared memory,
// UDP), not Fast DDS's intraprocess delivery.
#include <gtest/gtest.h>

#include "support/intraprocess.hpp"

namespace glassfuse::test {

inline int run_all_tests_through_the_transports(int argc, char** argv) {
  switch_off_intraprocess_delivery();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

}  // namespace glassfuse::test
