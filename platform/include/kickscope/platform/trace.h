// Phase timestamps of a command, for finding where its time goes: printed to stderr only when the environment
// variable KICKSCOPE_TRACE is set (any value); otherwise a trace point costs one test of a flag read once.
#pragma once

namespace kickscope {

/// Whether KICKSCOPE_TRACE is set (read at the first call).
bool trace_enabled();

/// Prints one line to stderr: "kickscope trace: <wall ms since the first trace point> wall, <process CPU ms
/// since exec> cpu, <this thread's CPU ms> thread <Linux thread id>: <what>". Lines of several threads may
/// interleave; each is written with one call.
void trace_print(const char* what);

/// A trace point: prints `what` (see trace_print) when tracing is on.
inline void trace(const char* what) {
  if (trace_enabled()) trace_print(what);
}

}  // namespace kickscope
