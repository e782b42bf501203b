// The tools' median (median_in_place): the upper one of an even count, any order in.
#include <gtest/gtest.h>

#include <vector>

#include "glassfuse/median.hpp"

namespace glassfuse {
namespace {

TEST(MedianInPlace, OddEvenAndSingleCounts) {
  std::vector<int> odd{9, 1, 5, 3, 7};
  EXPECT_EQ(median_in_place(odd), 5);
  std::vector<double> even{4.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(median_in_place(even), 3.0);  // the upper of 2 and 3
  std::vector<float> one{2.5f};
  EXPECT_EQ(median_in_place(one), 2.5f);
  std::vector<unsigned> repeated{7, 7, 1, 7};
  EXPECT_EQ(median_in_place(repeated), 7u);
}

}  // namespace
}  // namespace glassfuse
