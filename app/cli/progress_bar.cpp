#include "app/cli/progress_bar.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace rad::app {
namespace {
constexpr double kLogInterval = 5.0;
}  // namespace

ProgressBar::ProgressBar(double stop_unshot)
    : stop_unshot_(stop_unshot), terminal_(::isatty(STDERR_FILENO) != 0) {
  // In a log file a line every few seconds is enough, and a quick bake needs none.
  next_draw_ = terminal_ ? 0.0 : kLogInterval;
}

double ProgressBar::estimate_seconds_left(double unshot_fraction, double seconds) const {
  // The unshot fraction falls roughly exponentially, so extrapolate its logarithm.
  if (unshot_fraction <= stop_unshot_ || seconds <= 0.0) return 0.0;
  const double done = -std::log(unshot_fraction);  // the fraction starts at 1
  const double remaining = std::log(unshot_fraction / std::max(stop_unshot_, 1e-300));
  if (done <= 0.0) return NAN;
  return seconds * remaining / done;
}

void ProgressBar::update(std::uint64_t shots, double unshot_fraction, std::uint64_t hemicubes,
                         double seconds) {
  if (seconds < next_draw_) return;
  next_draw_ = seconds + (terminal_ ? 0.1 : kLogInterval);
  const double progress =
      stop_unshot_ > 0.0 && unshot_fraction > 0.0
          ? std::clamp(std::log(unshot_fraction) / std::log(stop_unshot_), 0.0, 1.0)
          : 0.0;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(progress * kWidth);
  const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
  const double rate = seconds > 0.0 ? hemicubes / seconds : 0.0;
  const double left = estimate_seconds_left(unshot_fraction, seconds);
  char eta[32];
  if (std::isfinite(left)) {
    std::snprintf(eta, sizeof eta, "%.1fs", left);
  } else {
    std::snprintf(eta, sizeof eta, "?");
  }
  std::fprintf(stderr, "%s[%s] %llu shots, unshot %.2e, %.0f hemicubes/s, ETA %s%s",
               terminal_ ? "\r" : "", bar.c_str(), static_cast<unsigned long long>(shots),
               unshot_fraction, rate, eta, terminal_ ? "\033[K" : "\n");
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::phase(const char* what) {
  if (!terminal_) return;
  std::fprintf(stderr, "\r%s...\033[K", what);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (terminal_ && drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

}  // namespace rad::app
