// Fuzz target: every protobuf payload decoder (vision current and legacy, referee, tracker, telemetry) on
// arbitrary bytes, and a re-encode of whatever decoded. The frame-only vision decoder must agree with the full
// one (same error, or the same frame without its objects), so must the vision and tracker wire scans and
// protobuf's parser, and the reusing MessageEncoder must give the bytes of the free encoders: a difference traps.
#include <bit>
#include <cstdint>
#include <span>

#include "kickscope/importers/ssl_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kickscope;
  using namespace kickscope::ssl_log;
  const std::span<const uint8_t> bytes(data, size);
  static MessageDecoder decoder;
  VisionPacket vision;
  const Status full = decoder.decode_vision(bytes, false, vision);
  if (full) (void)encode_vision(vision);
  // The vision scan must give what protobuf's parser gives: the same packet or the same error.
  // (Compared by encoding: a NaN pixel, which the parser takes, is not equal to itself.)
  VisionPacket vision_parsed;
  const Status vision_parsed_status = decoder.decode_vision_parsed(bytes, vision_parsed);
  if (full.ok() != vision_parsed_status.ok()) __builtin_trap();
  if (!full.ok() && full.error().message != vision_parsed_status.error().message) __builtin_trap();
  if (full.ok() && encode_vision(vision) != encode_vision(vision_parsed)) __builtin_trap();
  VisionPacket quick;
  const Status frame_only = decoder.decode_vision_frame_only(bytes, quick);
  if (full.ok() != frame_only.ok()) __builtin_trap();
  if (!full.ok() && full.error().message != frame_only.error().message) __builtin_trap();
  if (full.ok()) {
    if (vision.source != quick.source || vision.geometry.has_value() != quick.geometry.has_value() ||
        vision.detection.has_value() != quick.detection.has_value()) {
      __builtin_trap();
    }
    if (vision.detection) {
      // The same frame header (bit for bit: NaN times too); the objects dropped, or (when the quick scan handed
      // over to the full decoder) all there.
      const DetectionFrame& a = *vision.detection;
      const DetectionFrame& b = *quick.detection;
      const auto same = [](double x, double y) { return std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y); };
      if (a.camera_id != b.camera_id || a.frame_number != b.frame_number || !same(a.t_capture_s, b.t_capture_s) ||
          !same(a.t_sent_s, b.t_sent_s) || a.t_capture_camera_s.has_value() != b.t_capture_camera_s.has_value() ||
          (a.t_capture_camera_s && !same(*a.t_capture_camera_s, *b.t_capture_camera_s))) {
        __builtin_trap();
      }
      const bool dropped = b.balls.empty() && b.robots.empty();
      if (!dropped && (a.balls.size() != b.balls.size() || a.robots.size() != b.robots.size())) __builtin_trap();
    }
    static MessageEncoder encoder;
    if (encoder.vision(vision) != encode_vision(vision)) __builtin_trap();
  }
  if (decoder.decode_vision(bytes, true, vision)) (void)encode_vision(vision, true);
  RefereeMessage referee;
  if (decoder.decode_referee(bytes, referee)) (void)encode_referee(referee);
  TrackedFrame tracked;
  const Status tracker = decoder.decode_tracker(bytes, tracked);
  if (tracker) (void)encode_tracker(tracked);
  // The tracker's wire scan must give what protobuf's parser gives: the same frame or the same error.
  TrackedFrame parsed;
  const Status tracker_parsed = decoder.decode_tracker_parsed(bytes, parsed);
  if (tracker.ok() != tracker_parsed.ok()) __builtin_trap();
  if (!tracker.ok() && tracker.error().message != tracker_parsed.error().message) __builtin_trap();
  if (tracker.ok() && encode_tracker(tracked) != encode_tracker(parsed)) __builtin_trap();
  std::vector<RobotTelemetry> telemetry;
  if (decoder.decode_telemetry(bytes, telemetry)) {
    static MessageEncoder encoder;
    if (encoder.telemetry(telemetry) != encode_telemetry(telemetry)) __builtin_trap();
  }
  return 0;
}
