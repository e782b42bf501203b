#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "glassfuse/depth_image.hpp"

namespace glassfuse::test {
namespace {

// The conversion as it was written with branches, before it was made branch-free to vectorise.
uint16_t branching_from_metres(float metres) {
  if (!(metres > 0.f)) return 0;
  const float mm = metres * 1000.f + 0.5f;
  return mm >= 65535.f ? uint16_t{0} : static_cast<uint16_t>(mm);
}

TEST(DepthTraits, MillimetresRoundHalfUpAndNoReturnIsZero) {
  using T = DepthTraits<uint16_t>;
  EXPECT_EQ(T::from_metres(1.2345f), 1235);  // 1234.5 mm rounds up
  EXPECT_EQ(T::from_metres(0.0004f), 0);     // under half a millimetre
  EXPECT_EQ(T::from_metres(0.0006f), 1);
  EXPECT_EQ(T::from_metres(65.534f), 65534);
  EXPECT_EQ(T::from_metres(65.535f), 0);  // beyond 65.5 m: no return
  EXPECT_EQ(T::from_metres(0.f), 0);
  EXPECT_EQ(T::from_metres(-1.f), 0);
  EXPECT_EQ(T::from_metres(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(T::from_metres(std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(T::from_metres(-std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(T::from_metres(std::numeric_limits<float>::max()), 0);
  EXPECT_EQ(T::from_metres(std::numeric_limits<float>::denorm_min()), 0);
}

TEST(DepthTraits, BranchFreeMillimetresEqualTheBranchingConversion) {
  // Every float bit pattern class: 2^20 random patterns (NaNs, infinities, subnormals, negatives)
  // and a dense sweep over 0-70 m around every millimetre step.
  std::mt19937 rng(7);
  for (int i = 0; i < (1 << 20); ++i) {
    const uint32_t bits = static_cast<uint32_t>(rng());
    float metres;
    std::memcpy(&metres, &bits, sizeof metres);
    ASSERT_EQ(DepthTraits<uint16_t>::from_metres(metres), branching_from_metres(metres)) << "bits " << bits;
  }
  for (float metres = 0.f; metres < 70.f; metres = std::nextafter(metres + 0.00025f, 100.f)) {
    ASSERT_EQ(DepthTraits<uint16_t>::from_metres(metres), branching_from_metres(metres)) << metres << " m";
  }
}

}  // namespace
}  // namespace glassfuse::test
