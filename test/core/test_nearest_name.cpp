// "Did you mean": the nearest known name within typo distance, nothing for another word.
#include <gtest/gtest.h>

#include "glassfuse/nearest_name.hpp"

namespace glassfuse {
namespace {

TEST(NearestName, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("process", "process"), 0u);
  EXPECT_EQ(edit_distance("proces", "process"), 1u);
  EXPECT_EQ(edit_distance("porcess", "process"), 1u);  // two neighbours swapped
  EXPECT_EQ(edit_distance("prucess", "process"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST(NearestName, SuggestsATypoOrACutOffNameAndNothingForAnotherWord) {
  const std::vector<std::string> commands{"simulate", "process", "eval", "echo", "export", "import"};
  EXPECT_EQ(nearest_name("proces", commands), "process");
  EXPECT_EQ(nearest_name("ecoh", commands), "echo");
  EXPECT_EQ(nearest_name("simul", commands), "simulate");  // a prefix, 3 edits away
  EXPECT_EQ(nearest_name("frobnicate", commands), "");
  EXPECT_EQ(nearest_name("", commands), "");
  EXPECT_EQ(did_you_mean("speckle.r_inn", {"speckle.r_in", "speckle.r_out"}), "; did you mean 'speckle.r_in'?");
  EXPECT_EQ(did_you_mean("zzzz", {"speckle.r_in"}), "");
}

}  // namespace
}  // namespace glassfuse
