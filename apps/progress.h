#pragma once

// Progress of long jobs on stderr: a bar with rate and ETA on a terminal, plain lines (about
// every 5 % or 10 s) when stderr is a file or a pipe, as in CI logs and batch jobs.

#include <chrono>
#include <string>

namespace radcam::apps {

class Progress {
 public:
  Progress(std::string label, long total, std::string unit);
  // `done` items of `total` so far (items skipped on resume count as done, not in the rate).
  void Update(long done, long skipped = 0);
  void Finish(long done);

 private:
  void Print(long done, bool final);
  std::string label_, unit_;
  long total_;
  bool tty_;
  long skipped_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
  long last_printed_ = -1;
};

}  // namespace radcam::apps
