#pragma once
// Tells the runs of a recording apart: a FusedDepth stream whose seq goes back (the node or the
// sensor driver restarted) or that comes from a second writer (another node, a second replay) starts
// a new run. The recorder numbers its rows itself and writes seq, run and writer as columns, so
// nothing is overwritten; the summary names what happened.
#include <cstdint>
#include <map>
#include <string>

namespace glassfuse::dds_tools {

class RunTracker {
 public:
  // The run of a message with `seq` from `writer` (any stable name of the DDS writer, e.g. its GUID).
  // Runs are numbered from 0 in order of appearance; a writer keeps its run until its seq goes back.
  int64_t run_of(uint64_t seq, const std::string& writer);

  int64_t runs() const { return next_run_; }
  int64_t sequence_restarts() const { return restarts_; }  // seq went back within one writer
  int64_t writers() const { return static_cast<int64_t>(last_.size()); }
  std::string summary() const;  // e.g. "1 run" or "3 runs (2 writers, 1 sequence restart)"

 private:
  struct WriterState {
    uint64_t last_seq;
    int64_t run;
  };
  std::map<std::string, WriterState> last_;
  int64_t next_run_ = 0;
  int64_t restarts_ = 0;
};

}  // namespace glassfuse::dds_tools
