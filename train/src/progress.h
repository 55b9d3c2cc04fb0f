#pragma once

// Progress lines of work that takes minutes: every interval, with the rate and the time left.

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>

namespace radcam::train {

// When a progress line is due: every `interval_s` seconds (0: never), none once the work is done
// (the step's own line follows); with the rate and the time left, counted from construction.
class ProgressClock {
 public:
  // `done`: work that resumes with that much of it already done; the rate counts from there.
  explicit ProgressClock(double interval_s, std::size_t done = 0)
      : interval_s_(interval_s), from_(done), t0_(std::chrono::steady_clock::now()), last_(t0_) {}
  bool Due(std::size_t done, std::size_t total, double* per_s, double* left_s) {
    const auto now = std::chrono::steady_clock::now();
    if (interval_s_ <= 0 || done >= total || done <= from_ ||
        std::chrono::duration<double>(now - last_).count() < interval_s_)
      return false;
    last_ = now;
    const double s = std::chrono::duration<double>(now - t0_).count();
    *per_s = (done - from_) / std::max(1e-9, s);
    *left_s = s * (total - done) / (done - from_);
    return true;
  }

 private:
  double interval_s_;
  std::size_t from_;
  std::chrono::steady_clock::time_point t0_, last_;
};

using FramesDone = std::function<void(std::size_t)>;

// A pass over `all` frames that takes minutes (caching features) logs progress lines, as the
// epochs do (EpochProgress).
inline FramesDone FramesProgress(const std::string& what, std::size_t all, double interval_s,
                                 const std::function<void(const std::string&)>& log) {
  return [what, all, &log, clock = ProgressClock(interval_s)](std::size_t done) mutable {
    double per_s = 0, left_s = 0;
    if (!clock.Due(done, all, &per_s, &left_s)) return;
    char line[96];
    std::snprintf(line, sizeof(line),
                  ": %zu of %zu frames (%.0f %%), %.0f frames/s, done in ~%.0f s", done, all,
                  100.0 * done / all, per_s, left_s);
    log(what + line);
  };
}

}  // namespace radcam::train
