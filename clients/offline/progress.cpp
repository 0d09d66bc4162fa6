#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace jointflow::offline {

namespace {
constexpr std::size_t kLongInput = 100000;
}

Progress::Progress(std::size_t total_rows, bool forced, bool quiet) : total_(total_rows) {
  tty_ = ::isatty(STDERR_FILENO) == 1;
  enabled_ = !quiet && total_ > 0 && (forced || (total_ > kLongInput && tty_));
  next_ = total_ / 10;
  percent_ = 10;
  if (next_ == 0) next_ = 1;
}

void Progress::report(std::size_t rows_done) {
  // On a terminal one line is rewritten; in a log file each step is its own line.
  std::fprintf(stderr, "%sjointflow-offline: %3d%% (%zu / %zu rows)%s", tty_ ? "\r" : "", percent_,
               rows_done, total_, tty_ ? "" : "\n");
  std::fflush(stderr);
  percent_ += 10;
  next_ = total_ * static_cast<std::size_t>(percent_) / 100;
  if (percent_ > 100) enabled_ = false;
}

void Progress::done() {
  if (tty_ && percent_ > 10) std::fputc('\n', stderr);
}

}  // namespace jointflow::offline
