// Loss counting from sequence numbers: exact counts for gaps, late arrivals, duplicates, restarts.
#include <gtest/gtest.h>

#include <random>

#include "glassfuse/dds_tools/seq_gap_counter.hpp"

namespace glassfuse::dds_tools {
namespace {

TEST(SeqGapCounter, StartsAtTheFirstSeqSeen) {
  SeqGapCounter c;
  for (uint64_t s = 1000; s < 1010; ++s) c.add(s);
  EXPECT_EQ(c.totals().received, 10u);
  EXPECT_EQ(c.totals().missing, 0u);  // 0..999 went out before we joined: not our loss
}

TEST(SeqGapCounter, CountsEachSkippedSeqAsMissing) {
  SeqGapCounter c;
  for (uint64_t s : {5, 6, 9, 10, 15}) c.add(s);  // 7, 8, 11..14 never come
  EXPECT_EQ(c.totals().received, 5u);
  EXPECT_EQ(c.totals().missing, 6u);
  EXPECT_EQ(c.totals().late, 0u);
}

TEST(SeqGapCounter, ALateSeqFillsItsGapAndCountsAsLate) {
  SeqGapCounter c;
  for (uint64_t s : {1, 2, 5, 3, 6}) c.add(s);
  EXPECT_EQ(c.totals().received, 5u);
  EXPECT_EQ(c.totals().missing, 1u);  // 4
  EXPECT_EQ(c.totals().late, 1u);     // 3
  c.add(3);                            // again: a duplicate, not a second late one
  c.add(6);
  EXPECT_EQ(c.totals().duplicates, 2u);
  EXPECT_EQ(c.totals().late, 1u);
}

TEST(SeqGapCounter, IntervalsReportWhatChangedSinceTheLastOne) {
  SeqGapCounter c;
  for (uint64_t s : {0, 1, 4}) c.add(s);
  auto first = c.take_interval();
  EXPECT_EQ(first.received, 3u);
  EXPECT_EQ(first.missing, 2);
  c.add(2);  // fills one gap of the previous second
  c.add(5);
  auto second = c.take_interval();
  EXPECT_EQ(second.received, 2u);
  EXPECT_EQ(second.late, 1u);
  EXPECT_EQ(second.missing, -1);
  EXPECT_EQ(c.totals().missing, 1u);
}

TEST(SeqGapCounter, AJumpBackBeyondTheWindowIsARestartNotLoss) {
  SeqGapCounter c(16);
  for (uint64_t s = 100; s < 110; ++s) c.add(s);
  for (uint64_t s = 0; s < 5; ++s) c.add(s);  // the publisher restarted
  EXPECT_EQ(c.totals().restarts, 1u);
  EXPECT_EQ(c.totals().received, 15u);
  EXPECT_EQ(c.totals().missing, 0u);
  EXPECT_EQ(c.totals().duplicates, 0u);
}

TEST(SeqGapCounter, AGapWiderThanTheWindowIsStillCountedInFull) {
  SeqGapCounter c(8);
  c.add(0);
  c.add(100);  // 99 missing, far more than the window holds
  EXPECT_EQ(c.totals().missing, 99u);
  c.add(97);  // inside the window: late
  EXPECT_EQ(c.totals().late, 1u);
  EXPECT_EQ(c.totals().missing, 98u);
  c.add(50);  // further back than the window: a restarted publisher, its gap stays counted
  EXPECT_EQ(c.totals().restarts, 1u);
  EXPECT_EQ(c.totals().missing, 98u);
}

// Against a plain set: a shuffled, thinned stream gives exactly the counts a set computes.
TEST(SeqGapCounter, MatchesAnExactCountOnARandomLossyReorderedStream) {
  std::mt19937 rng(7);
  std::vector<uint64_t> sent;
  for (uint64_t s = 10; s < 5010; ++s) {
    if (rng() % 10 != 0) sent.push_back(s);  // 10 % lost
  }
  // Local reordering: swap neighbours now and then (late by one).
  for (size_t i = 1; i + 1 < sent.size(); i += 7) std::swap(sent[i], sent[i + 1]);
  SeqGapCounter c;
  for (uint64_t s : sent) c.add(s);
  const uint64_t first = sent.front();
  uint64_t last = 0;
  for (uint64_t s : sent) last = std::max(last, s);
  const uint64_t expected_missing = (last - first + 1) - sent.size();
  EXPECT_EQ(c.totals().received, sent.size());
  EXPECT_EQ(c.totals().missing, expected_missing);
  EXPECT_GT(c.totals().late, 0u);
  EXPECT_EQ(c.totals().duplicates, 0u);
}

}  // namespace
}  // namespace glassfuse::dds_tools
