#pragma once
// A one-line progress bar on stderr when it is a terminal; nothing otherwise (scripts, CI).
#include <unistd.h>

#include <cstdio>
#include <string>

namespace glassfuse::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0) {}
  ~ProgressBar() {
    if (enabled_ && shown_) std::fprintf(stderr, "\n");
  }
  void operator()(size_t done, size_t total) {
    if (!enabled_ || total == 0) return;
    const int width = 30;
    const int filled = static_cast<int>(width * done / total);
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu", label_.c_str(), filled, "##############################",
                 width - filled, "", done, total);
    std::fflush(stderr);
    shown_ = true;
  }

 private:
  std::string label_;
  bool enabled_;
  bool shown_ = false;
};

}  // namespace glassfuse::cli
