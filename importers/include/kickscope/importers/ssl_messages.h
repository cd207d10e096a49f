// Protobuf payloads of SSL log records <-> core types. Converts units at this boundary: mm -> m,
// microseconds -> seconds. The only place outside importers/src that touches protobuf is none: .pb.h stay here.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "kickscope/core/referee.h"
#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"
#include "kickscope/core/world.h"

namespace kickscope::ssl_log {

/// Decodes record payloads into reusable core objects (the protobuf messages are reused across calls, and
/// `out`'s vectors keep their capacity). Errors name the message type that failed; the caller adds
/// "path:offset: ".
class MessageDecoder {
 public:
  MessageDecoder();
  ~MessageDecoder();
  MessageDecoder(MessageDecoder&&) noexcept;
  MessageDecoder& operator=(MessageDecoder&&) noexcept;

  /// Type 4 (`legacy` false) or type 2 (`legacy` true, 2010 geometry layout). The type-4 packets a vision
  /// system sends (a detection frame, no geometry) are read by a scan of their wire format; anything that scan
  /// does not take (geometry, unknown fields, a value that is not finite, damage) goes through protobuf's
  /// parser, so the packet and the errors are always those of decode_vision_parsed. After an error `out` is
  /// unspecified.
  Status decode_vision(std::span<const uint8_t> payload, bool legacy, VisionPacket& out);
  /// Type 4 through protobuf's generated parser only: what decode_vision must give (tests and the fuzzer).
  Status decode_vision_parsed(std::span<const uint8_t> payload, VisionPacket& out);
  /// Type 4 with the detection's balls and robots checked but not built (`out.detection` gets the frame's
  /// number, camera and times, and no objects): for a consumer that uses none of them. Damaged objects are
  /// still errors: a packet with geometry, or anything the quick scan does not accept (a malformed or
  /// incomplete ball or robot included), goes through decode_vision, so geometry and errors come out exactly as
  /// there.
  Status decode_vision_frame_only(std::span<const uint8_t> payload, VisionPacket& out);
  /// Type 3. A packet that differs from the last one decoded only in the clock's values (packet_timestamp,
  /// stage_time_left, current_action_time_remaining) is not parsed again: that one's decoding with the new
  /// clock is exactly what the parser would give. Anything else goes through protobuf's parser.
  Status decode_referee(std::span<const uint8_t> payload, RefereeMessage& out);
  /// Type 3 through protobuf's parser, always (what decode_referee must equal).
  Status decode_referee_in_full(std::span<const uint8_t> payload, RefereeMessage& out);
  /// Type 5. The packets a tracker sends are read by a scan of their wire format; anything that scan does not
  /// take (a kicked ball, a field twice, unknown fields, damage) goes through protobuf's parser, so the frame and
  /// the errors are always those of decode_tracker_parsed. After an error `out` is unspecified.
  Status decode_tracker(std::span<const uint8_t> payload, TrackedFrame& out);
  /// Type 5 through protobuf's generated parser only: what decode_tracker must give (tests and the fuzzer).
  Status decode_tracker_parsed(std::span<const uint8_t> payload, TrackedFrame& out);
  /// kickscope's private type 10100.
  Status decode_telemetry(std::span<const uint8_t> payload, std::vector<RobotTelemetry>& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Encoders for the simulator and for tests; the output parses back to the same core values (up to the
/// float precision of the wire format).
std::string encode_vision(const VisionPacket& packet, bool legacy = false);
std::string encode_referee(const RefereeMessage& message);
std::string encode_tracker(const TrackedFrame& frame);
std::string encode_telemetry(std::span<const RobotTelemetry> samples);

/// The same encoders over protobuf messages kept from call to call, so that a long stream of packets (the
/// simulator's) allocates little more than its output strings. Output is byte-identical to the free functions.
class MessageEncoder {
 public:
  MessageEncoder();
  ~MessageEncoder();
  MessageEncoder(MessageEncoder&&) noexcept;
  MessageEncoder& operator=(MessageEncoder&&) noexcept;

  std::string vision(const VisionPacket& packet);  ///< current layout (type 4)
  std::string telemetry(std::span<const RobotTelemetry> samples);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Geometry from a current-layout geometry packet; FieldGeometry::kind is kFromLog unless it matches a
/// known field (SSL Division A or B, RoboCupJunior) within 10 % (the rules' tolerance).
FieldKind classify_field(const FieldGeometry& field);

}  // namespace kickscope::ssl_log
