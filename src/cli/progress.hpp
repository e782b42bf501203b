#pragma once
// Progress of a long command on stderr: on a terminal one line that updates in place
// ("process [#####     ] 12/40 frames  30 %  ETA 4 s"); otherwise (a pipe, a log, CI) a plain line
// every kPlainPeriodS seconds, so a short run prints nothing and a long one shows it is alive. The
// bar ends its line when the work is done, so the command's summary starts on a line of its own.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace glassfuse::cli {

class ProgressBar {
 public:
  static constexpr double kPlainPeriodS = 10.0;

  // `unit`: what is counted ("frames"); empty for a fraction (shown as a percentage only).
  explicit ProgressBar(std::string label, std::string unit = "frames")
      : ProgressBar(std::move(label), std::move(unit), isatty(STDERR_FILENO) != 0) {}
  ProgressBar(std::string label, std::string unit, bool terminal, double plain_period_s = kPlainPeriodS)
      : label_(std::move(label)),
        unit_(std::move(unit)),
        terminal_(terminal),
        plain_period_s_(plain_period_s),
        start_(Clock::now()),
        last_plain_(start_) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void operator()(size_t done, size_t total) {
    if (total == 0 || finished_) return;
    const double fraction = static_cast<double>(done) / static_cast<double>(total);
    const std::string count = unit_.empty() ? "" : std::to_string(done) + "/" + std::to_string(total) + " " + unit_ + "  ";
    show(fraction, count);
    if (done >= total) finish();
  }
  // For work measured as a fraction 0..1 (a bag read by bytes).
  void fraction(double f) {
    if (finished_) return;
    show(f, "");
    if (f >= 1.0) finish();
  }
  // Ends the updating line (once), so what follows starts on its own line.
  void finish() {
    if (terminal_ && shown_ && !finished_) std::fprintf(stderr, "\n");
    finished_ = true;
  }

 private:
  using Clock = std::chrono::steady_clock;

  void show(double fraction, const std::string& count) {
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (!terminal_ && std::chrono::duration<double>(now - last_plain_).count() < plain_period_s_) return;
    last_plain_ = now;
    char eta[48] = "";
    if (fraction > 0.02 && fraction < 1.0 && elapsed > 1.0) {
      std::snprintf(eta, sizeof eta, "  ETA %s", duration_text(elapsed * (1.0 - fraction) / fraction).c_str());
    } else if (fraction >= 1.0) {
      std::snprintf(eta, sizeof eta, "  in %s", duration_text(elapsed).c_str());
    }
    const int percent = static_cast<int>(fraction * 100.0);
    if (terminal_) {
      const int width = 24;
      const int filled = static_cast<int>(width * std::min(fraction, 1.0));
      // \033[K clears what a longer previous line left.
      std::fprintf(stderr, "\r%s [%.*s%*s] %s%3d %%%s\033[K", label_.c_str(), filled, "########################",
                   width - filled, "", count.c_str(), percent, eta);
    } else {
      std::fprintf(stderr, "%s: %s%d %%%s\n", label_.c_str(), count.c_str(), percent, eta);
    }
    std::fflush(stderr);
    shown_ = true;
  }

  static std::string duration_text(double seconds) {
    char text[32];
    if (seconds < 60) {
      std::snprintf(text, sizeof text, "%.0f s", seconds);
    } else {
      std::snprintf(text, sizeof text, "%d min %02d s", static_cast<int>(seconds) / 60, static_cast<int>(seconds) % 60);
    }
    return text;
  }

  std::string label_, unit_;
  bool terminal_;
  double plain_period_s_;
  Clock::time_point start_, last_plain_;
  bool shown_ = false, finished_ = false;
};

}  // namespace glassfuse::cli
