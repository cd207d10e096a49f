// Robot telemetry from a raw captured byte stream (UART or Bluetooth capture with host timestamps), decoded with
// the default COBS + CRC-16 framing (core/control/wire.h). Corrupt frames are counted and skipped, never fatal.
//
// Capture file: the 8 bytes "KSTCAP01", then chunks of { int64 host time in microseconds (Unix), uint32 byte
// count n, n captured bytes }, little-endian, as a capture tool writes whatever the port delivered at once.
// A frame's host time is that of the chunk holding its final delimiter.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"

namespace kickscope::telemetry {

inline constexpr char kCaptureMagic[] = "KSTCAP01";

struct CaptureChunk {
  double host_t_s = 0.0;
  std::vector<uint8_t> bytes;
};

struct StreamStats {
  uint64_t frames = 0;             ///< valid frames of any message id
  uint64_t telemetry = 0;          ///< valid telemetry messages decoded
  uint64_t corrupt_frames = 0;     ///< delimited chunks that were not valid frames
  uint64_t other_messages = 0;     ///< valid frames with another message id (skipped)
  uint64_t bad_payloads = 0;       ///< telemetry frames whose payload did not parse
  bool truncated_capture = false;  ///< the file ended inside a chunk (its bytes present were used)
};

struct TelemetryStream {
  std::vector<RobotTelemetry> samples;  ///< in arrival order; t_s = host time
  StreamStats stats;
};

/// Decodes the chunks in order; a frame still open at the end is counted as corrupt.
TelemetryStream decode_telemetry_stream(std::span<const CaptureChunk> chunks, TeamColor team = TeamColor::kUnknown);

/// Reads and decodes a capture file. Errors: "path: cannot open: reason", "path:0: not a telemetry capture (no
/// KSTCAP01 header)"; a chunk cut short by the end of the file is not an error (stats.truncated_capture).
Result<TelemetryStream> read_telemetry_capture(const std::string& path, TeamColor team = TeamColor::kUnknown);

/// Writes a capture file (tests, simulator). Exceptions only for I/O failures (std::runtime_error).
void write_telemetry_capture(const std::string& path, std::span<const CaptureChunk> chunks);

}  // namespace kickscope::telemetry
