// Fuzz target: every protobuf payload decoder (vision current and legacy, referee, tracker, telemetry) on
// arbitrary bytes, and a re-encode of whatever decoded.
#include <cstdint>
#include <span>

#include "kickscope/importers/ssl_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kickscope;
  using namespace kickscope::ssl_log;
  const std::span<const uint8_t> bytes(data, size);
  static MessageDecoder decoder;
  VisionPacket vision;
  if (decoder.decode_vision(bytes, false, vision)) (void)encode_vision(vision);
  if (decoder.decode_vision(bytes, true, vision)) (void)encode_vision(vision, true);
  RefereeMessage referee;
  if (decoder.decode_referee(bytes, referee)) (void)encode_referee(referee);
  TrackedFrame tracked;
  if (decoder.decode_tracker(bytes, tracked)) (void)encode_tracker(tracked);
  std::vector<RobotTelemetry> telemetry;
  if (decoder.decode_telemetry(bytes, telemetry)) (void)encode_telemetry(telemetry);
  return 0;
}
