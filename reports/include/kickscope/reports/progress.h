// A one-line progress bar on stderr for long operations, drawn only when the stream is a terminal.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace kickscope::reports {

class ProgressBar {
 public:
  /// Draws on `out` only when `out` is a terminal (isatty); otherwise every call does nothing.
  explicit ProgressBar(std::string label, std::FILE* out = stderr);
  /// Forces drawing on or off (tests).
  ProgressBar(std::string label, std::FILE* out, bool enabled);
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  /// Ends the line if anything was drawn.
  ~ProgressBar();

  /// Redraws the bar for `done` of `total` (only when the shown percentage changes).
  void update(size_t done, size_t total);
  void finish();
  bool enabled() const { return enabled_; }

  /// The text drawn for `done` of `total`: "label [#####-----]  50% (5/10)" after a carriage return.
  static std::string render(const std::string& label, size_t done, size_t total, int width);

 private:
  std::string label_;
  std::FILE* out_;
  bool enabled_;
  bool drawn_ = false;
  int last_permille_ = -1;
};

}  // namespace kickscope::reports
