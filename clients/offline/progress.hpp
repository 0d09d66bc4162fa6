#pragma once
// Progress on stderr for long inputs: every 10% of the rows, when asked for (--progress) or
// when the input is long (> 100000 rows) and stderr is a terminal.
#include <cstddef>

namespace jointflow::offline {

class Progress {
 public:
  Progress(std::size_t total_rows, bool forced, bool quiet);
  void update(std::size_t rows_done) {
    if (enabled_ && rows_done >= next_) report(rows_done);
  }
  void done();

 private:
  void report(std::size_t rows_done);
  std::size_t total_;
  std::size_t next_ = 0;
  int percent_ = 0;
  bool enabled_ = false;
  bool tty_ = false;
};

}  // namespace jointflow::offline
