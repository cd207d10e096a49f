// Fuzz target: the firmware wire decoders (COBS + CRC-16 frames with the telemetry payload, and the legacy
// RoboCupJunior framing) on arbitrary byte streams. Contract checked: no crash, every accepted frame re-encodes
// to bytes that decode to the same frame.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "kickscope/core/control/wire.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kickscope::wire;
  FrameDecoder dec;
  for (size_t i = 0; i < size; ++i) {
    if (dec.push(data[i]) != DecodeEvent::kFrame) continue;
    const Frame f = dec.frame();
    std::array<uint8_t, kMaxWireFrame> again{};
    const size_t n = encode_frame(f.message_id, f.sequence, f.payload, again);
    if (n == 0) std::abort();
    FrameDecoder check;
    bool found = false;
    for (size_t k = 0; k < n; ++k) {
      if (check.push(again[k]) == DecodeEvent::kFrame) {
        found = check.frame().payload.size() == f.payload.size() &&
                std::memcmp(check.frame().payload.data(), f.payload.data(), f.payload.size()) == 0;
      }
    }
    if (!found) std::abort();
    TelemetryMessage msg;
    if (f.message_id == kTelemetryMessageId) (void)decode_telemetry_payload(f.payload, &msg);
  }
  (void)dec.flush();

  LegacyLayout layout;
  for (size_t a = 1; a < 256; ++a) layout.values_per_address[a] = static_cast<uint8_t>(1 + a % 8);
  LegacyDecoder legacy(layout);
  for (size_t i = 0; i < size; ++i) (void)legacy.push(data[i]);
  return 0;
}
