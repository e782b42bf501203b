#pragma once
// Loss as a subscriber sees it: from the sequence numbers that arrive, how many were received, how
// many are missing (a gap that never filled), how many came late (after a higher one: they first
// counted as missing, then arrived) and how many were duplicates. The first seq seen is the start:
// what was sent before a subscriber joined is not a gap in the seqs. A jump back further than the window
// (a restarted publisher) starts counting afresh and is counted as a restart. What a publisher
// sent before a subscriber joined is missing only when the subscriber is told it (add_before_first).
#include <cstdint>
#include <string>
#include <vector>

namespace glassfuse::dds_tools {

struct SeqGapTotals {
  uint64_t received = 0;    // distinct seqs that arrived (late ones included)
  uint64_t missing = 0;     // seqs skipped over and not (yet) arrived
  uint64_t late = 0;        // arrived after a higher seq
  uint64_t duplicates = 0;  // arrived twice
  uint64_t restarts = 0;    // the publisher started again from a lower seq
  uint64_t before_first = 0;  // of `missing`: sent before the first one received (when known)
};

class SeqGapCounter {
 public:
  // How far back a late seq is still matched to its gap; a seq further back is a restart.
  explicit SeqGapCounter(uint64_t window = 4096);

  void add(uint64_t seq);
  // `count` frames a publisher sent before the first one received, when the subscriber knows it
  // (FusedSubscription: the DataWriter's RTPS sequence number of its first sample, less one).
  // Counted as missing, and as before_first.
  void add_before_first(uint64_t count);

  SeqGapTotals totals() const { return totals_; }
  // What changed since the previous call (for a once-a-second line); `missing` may be negative
  // when late frames filled earlier gaps, so it is returned signed.
  struct Interval {
    uint64_t received = 0, late = 0, duplicates = 0;
    int64_t missing = 0;
  };
  Interval take_interval();

 private:
  bool is_missing(uint64_t seq) const;
  void set_missing(uint64_t seq, bool missing);

  uint64_t window_;
  bool started_ = false;
  uint64_t next_ = 0;               // the seq expected next
  std::vector<uint8_t> missing_;    // ring over [next_ - window_, next_): 1 = skipped, not arrived
  SeqGapTotals totals_, reported_;
};

// "received 98, missing 2 (2.0 %), late 1": the summary line of echo and record.
std::string describe_loss(const SeqGapTotals& totals);
// "+10 received, +0 missing, +0 late": what a once-a-second line says.
std::string describe_interval(const SeqGapCounter::Interval& interval);

}  // namespace glassfuse::dds_tools
