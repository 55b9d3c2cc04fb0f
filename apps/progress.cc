#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace radcam::apps {
namespace {

std::string Duration(double seconds) {
  char buffer[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%ldm%02lds", s / 60, s % 60);
  }
  return buffer;
}

}  // namespace

Progress::Progress(std::string label, long total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void Progress::Update(long done, long skipped) {
  skipped_ = skipped;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (tty_) {
    if (since < 0.2 && done != total_) return;
  } else {
    const long step = std::max(1L, total_ / 20);
    if (done - last_printed_ < step && since < 10 && done != total_) return;
  }
  Print(done, false);
}

void Progress::Finish(long done) { Print(done, true); }

void Progress::Print(long done, bool final) {
  const auto now = std::chrono::steady_clock::now();
  last_print_ = now;
  last_printed_ = done;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const long worked = done - skipped_;
  const double rate = elapsed > 0 ? worked / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0;
  char line[256];
  if (tty_) {
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done / total_) : width;
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::snprintf(line, sizeof(line), "\r%s [%s] %ld/%ld %s  %.1f %s/s  %s %s", label_.c_str(),
                  bar.c_str(), done, total_, unit_.c_str(), rate, unit_.c_str(),
                  final ? "took" : "ETA", Duration(final ? elapsed : eta).c_str());
    std::fprintf(stderr, "%s\033[K%s", line, final ? "\n" : "");
  } else {
    std::snprintf(line, sizeof(line), "%s: %ld/%ld %s (%.0f%%), %.1f %s/s, %s %s\n", label_.c_str(),
                  done, total_, unit_.c_str(), total_ > 0 ? 100.0 * done / total_ : 100.0, rate,
                  unit_.c_str(), final ? "took" : "ETA", Duration(final ? elapsed : eta).c_str());
    std::fputs(line, stderr);
  }
  std::fflush(stderr);
}

}  // namespace radcam::apps
