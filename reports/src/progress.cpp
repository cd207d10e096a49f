// A one-line progress bar on stderr (see progress.h).
#include "kickscope/reports/progress.h"

#include <unistd.h>

#include <algorithm>

namespace kickscope::reports {

ProgressBar::ProgressBar(std::string label, std::FILE* out)
    : ProgressBar(std::move(label), out, out != nullptr && isatty(fileno(out)) == 1) {}

ProgressBar::ProgressBar(std::string label, std::FILE* out, bool enabled)
    : label_(std::move(label)), out_(out), enabled_(enabled && out != nullptr) {}

ProgressBar::~ProgressBar() {
  finish();
}

std::string ProgressBar::render(const std::string& label, size_t done, size_t total, int width) {
  const double frac = total == 0 ? 1.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
  const int filled = static_cast<int>(frac * width);
  std::string s = "\r" + label + " [";
  s.append(static_cast<size_t>(filled), '#');
  s.append(static_cast<size_t>(width - filled), '-');
  char tail[64];
  std::snprintf(tail, sizeof tail, "] %3d%% (%zu/%zu)", static_cast<int>(frac * 100.0), done, total);
  return s + tail;
}

void ProgressBar::update(size_t done, size_t total) {
  if (!enabled_) return;
  const int permille = total == 0 ? 1000 : static_cast<int>(std::min<size_t>(done, total) * 1000 / total);
  if (permille / 10 == last_permille_ / 10 && drawn_) return;
  last_permille_ = permille;
  const std::string s = render(label_, done, total, 30);
  std::fputs(s.c_str(), out_);
  std::fflush(out_);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (!enabled_ || !drawn_) return;
  std::fputc('\n', out_);
  std::fflush(out_);
  drawn_ = false;
}

}  // namespace kickscope::reports
