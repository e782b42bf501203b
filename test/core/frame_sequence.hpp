#pragma once
// A still scene flown for a few frames: the stage tests that need the tracker's second sighting
// run the same frame at 10 Hz with one sonar reading, and count what became of the candidates.
#include "core/synthetic.hpp"
#include "glassfuse/pipeline.hpp"

namespace glassfuse::test {

constexpr double kNoEchoM = 6.45;  // the MB1020's reading when nothing echoes: not a usable range

// Frames 0..frames-1 of `depth`, each with a sonar reading of `sonar_m` at its stamp; the last
// frame's result.
inline const PipelineResult& process_frames(Pipeline& pipeline, const cv::Mat& depth, int frames, double sonar_m) {
  for (int i = 0; i + 1 < frames; ++i) pipeline.process(frame_of(depth, i * kFramePeriodNs), sonar_at(sonar_m, i * kFramePeriodNs));
  const int64_t last = (frames - 1) * kFramePeriodNs;
  return pipeline.process(frame_of(depth, last), sonar_at(sonar_m, last));
}

inline int count_outcomes(const PipelineResult& r, CandidateOutcome outcome) {
  int n = 0;
  for (const auto& c : r.candidates) n += c.outcome == outcome ? 1 : 0;
  return n;
}

}  // namespace glassfuse::test
