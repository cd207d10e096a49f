// A synthetic SSL log generator with the composition of a real match log (cameras, tracker, referee), for
// benchmarks, round-trip tests and the demo. Motion is smooth and plausible, not a simulated game: the
// simulator (sim/) makes matches; this makes bytes with the right shape quickly.
#pragma once

#include <cstdint>
#include <string>

#include "kickscope/core/result.h"
#include "kickscope/importers/ssl_log.h"

namespace kickscope::ssl_log {

struct SyntheticLogOptions {
  double duration_s = 60.0;
  int cameras = 4;  ///< 4: Division A quadrants, 2: Division B halves
  double camera_hz = 60.0;
  int robots_per_team = 11;
  double tracker_hz = 150.0;  ///< 0: no tracker packets
  double referee_hz = 60.0;
  /// 0: none; else kickscope telemetry records (type 10100) of every robot at this rate, as the simulator writes
  /// them: commanded velocity (the true one in the robot's frame), four wheel speeds, the firmware's estimate
  double telemetry_hz = 0.0;
  double geometry_period_s = 1.0;
  bool legacy_vision = false;    ///< also write type-2 packets (one per second)
  bool unknown_records = false;  ///< also write TIGERs-style private records (types 1002/1003)
  uint64_t seed = 1;
  double start_unix_s = 1782900000.0;  ///< 2026-07-01 10:00:00 UTC
  WriterOptions writer;
};

struct SyntheticLogStats {
  uint64_t records = 0;
  uint64_t bytes = 0;  ///< uncompressed log bytes
};

/// Writes the log to `path` (temporary file + rename, as LogWriter does).
Result<SyntheticLogStats> write_synthetic_log(const std::string& path, const SyntheticLogOptions& options);

}  // namespace kickscope::ssl_log
