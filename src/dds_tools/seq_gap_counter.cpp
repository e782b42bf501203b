#include "glassfuse/dds_tools/seq_gap_counter.hpp"

#include <algorithm>
#include <cstdio>

namespace glassfuse::dds_tools {

SeqGapCounter::SeqGapCounter(uint64_t window) : window_(std::max<uint64_t>(window, 1)), missing_(window_, 0) {}

bool SeqGapCounter::is_missing(uint64_t seq) const { return missing_[seq % window_] != 0; }

void SeqGapCounter::set_missing(uint64_t seq, bool missing) { missing_[seq % window_] = missing ? 1 : 0; }

void SeqGapCounter::add(uint64_t seq) {
  if (!started_ || (seq < next_ && next_ - seq > window_)) {
    if (started_) ++totals_.restarts;
    started_ = true;
    std::fill(missing_.begin(), missing_.end(), 0);
    next_ = seq + 1;
    ++totals_.received;
    return;
  }
  if (seq >= next_) {
    const uint64_t gap = seq - next_;
    totals_.missing += gap;
    // Gaps older than the window are forgotten (their loss stays counted); every slot the window
    // moves over is rewritten, so nothing stale survives in the ring.
    const uint64_t marked = std::min(gap, window_ - 1);
    for (uint64_t s = seq - marked; s < seq; ++s) set_missing(s, true);
    set_missing(seq, false);
    next_ = seq + 1;
    ++totals_.received;
    return;
  }
  if (is_missing(seq)) {  // a gap filling in
    set_missing(seq, false);
    --totals_.missing;
    ++totals_.late;
    ++totals_.received;
    return;
  }
  ++totals_.duplicates;
}

void SeqGapCounter::add_before_first(uint64_t count) {
  totals_.missing += count;
  totals_.before_first += count;
}

SeqGapCounter::Interval SeqGapCounter::take_interval() {
  Interval i;
  i.received = totals_.received - reported_.received;
  i.late = totals_.late - reported_.late;
  i.duplicates = totals_.duplicates - reported_.duplicates;
  i.missing = static_cast<int64_t>(totals_.missing) - static_cast<int64_t>(reported_.missing);
  reported_ = totals_;
  return i;
}

std::string describe_loss(const SeqGapTotals& t) {
  const uint64_t expected = t.received + t.missing;
  char text[200];
  std::snprintf(text, sizeof text, "received %llu, missing %llu (%.1f %%), late %llu", static_cast<unsigned long long>(t.received),
                static_cast<unsigned long long>(t.missing), expected ? 100.0 * static_cast<double>(t.missing) / static_cast<double>(expected) : 0.0,
                static_cast<unsigned long long>(t.late));
  std::string out = text;
  if (t.before_first > 0) out += " (" + std::to_string(t.before_first) + " of them sent before the first received)";
  if (t.duplicates > 0) out += ", duplicates " + std::to_string(t.duplicates);
  if (t.restarts > 0) out += ", publisher restarts " + std::to_string(t.restarts);
  return out;
}

std::string describe_interval(const SeqGapCounter::Interval& i) {
  char text[160];
  std::snprintf(text, sizeof text, "+%llu received, %+lld missing, +%llu late", static_cast<unsigned long long>(i.received),
                static_cast<long long>(i.missing), static_cast<unsigned long long>(i.late));
  return text;
}

}  // namespace glassfuse::dds_tools
