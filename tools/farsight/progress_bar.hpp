#pragma once
// A one-line progress bar on stderr for long offline commands (label, train):
// redrawn in place on a terminal, a line per 10 % otherwise (logs, CI).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace farsight::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), tty_(isatty(STDERR_FILENO) != 0) {}

  // fraction in [0, 1] (clamped); detail is shown after the bar.
  void update(double fraction, const std::string& detail) {
    fraction = std::clamp(fraction, 0.0, 1.0);
    const int percent = static_cast<int>(fraction * 100.0);
    if (tty_) {
      const int filled = static_cast<int>(fraction * kWidth);
      std::fprintf(stderr, "\r%s [%s%s] %3d%% %s\x1b[K", label_.c_str(), std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, ' ').c_str(), percent, detail.c_str());
    } else if (percent / 10 != last_decile_) {
      last_decile_ = percent / 10;
      std::fprintf(stderr, "%s %3d%% %s\n", label_.c_str(), percent, detail.c_str());
    }
  }
  void finish() {
    if (tty_) std::fprintf(stderr, "\n");
  }

 private:
  static constexpr int kWidth = 30;
  std::string label_;
  bool tty_;
  int last_decile_ = -1;
};

}  // namespace farsight::cli
