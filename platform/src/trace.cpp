// Phase timestamps under KICKSCOPE_TRACE (see kickscope/platform/trace.h).
#include "kickscope/platform/trace.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace kickscope {

namespace {

double ms_of(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

bool trace_enabled() {
  static const bool enabled = std::getenv("KICKSCOPE_TRACE") != nullptr;
  return enabled;
}

void trace_print(const char* what) {
  static const double start_ms = ms_of(CLOCK_MONOTONIC);
  char line[256];
  const int n = std::snprintf(line, sizeof line, "kickscope trace: %8.2f wall, %8.2f cpu, %8.2f thread %d: %s\n",
                              ms_of(CLOCK_MONOTONIC) - start_ms, ms_of(CLOCK_PROCESS_CPUTIME_ID),
                              ms_of(CLOCK_THREAD_CPUTIME_ID), static_cast<int>(::gettid()), what);
  if (n > 0)
    (void)!::write(STDERR_FILENO, line, static_cast<size_t>(n < static_cast<int>(sizeof line) ? n : sizeof line - 1));
}

}  // namespace kickscope
