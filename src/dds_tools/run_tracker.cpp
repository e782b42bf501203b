#include "glassfuse/dds_tools/run_tracker.hpp"

namespace glassfuse::dds_tools {

int64_t RunTracker::run_of(uint64_t seq, const std::string& writer) {
  const auto found = last_.find(writer);
  if (found == last_.end()) {
    last_.emplace(writer, WriterState{seq, next_run_});
    return next_run_++;
  }
  WriterState& state = found->second;
  if (seq <= state.last_seq) {  // a repeated seq is a restart too: its files must not collide
    state.run = next_run_++;
    ++restarts_;
  }
  state.last_seq = seq;
  return state.run;
}

std::string RunTracker::summary() const {
  std::string text = std::to_string(next_run_) + (next_run_ == 1 ? " run" : " runs");
  if (next_run_ <= 1) return text;
  text += " (" + std::to_string(writers()) + (writers() == 1 ? " writer" : " writers");
  if (restarts_ > 0) text += ", " + std::to_string(restarts_) + (restarts_ == 1 ? " sequence restart" : " sequence restarts");
  return text + ")";
}

}  // namespace glassfuse::dds_tools
