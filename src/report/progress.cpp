#include "report/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace hevsim::report {

Progress::Progress(std::string what, int total)
    : what_(std::move(what)), total_(std::max(1, total)), tty_(isatty(STDERR_FILENO) == 1) {
  draw();
}

Progress::~Progress() { done(); }

void Progress::step(const std::string& label) {
  // The bar counts the units finished; the label names the one now under way.
  label_ = label;
  draw();
  done_ = std::min(total_, done_ + 1);
}

void Progress::draw() const {
  if (!tty_ || finished_) return;
  constexpr int width = 30;
  const int filled = done_ * width / total_;
  // \r and clear-to-end: redraw in place.
  std::fprintf(stderr, "\r%s [%s%s] %d/%d %s\x1b[K", what_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done_, total_, label_.c_str());
  std::fflush(stderr);
}

void Progress::done() {
  if (finished_) return;
  finished_ = true;
  if (tty_) {
    std::fprintf(stderr, "\r\x1b[K");
    std::fflush(stderr);
  }
}

}  // namespace hevsim::report
