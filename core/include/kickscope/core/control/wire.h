// Byte framings for robot <-> host links (UART, Bluetooth): the lossless COBS + CRC-16 default and the legacy
// RoboCupJunior framing, as allocation-free encoders and streaming decoders that run in firmware.
//
// Default frame on the wire:  0x00, COBS(version, message id, sequence, length, payload..., crc_hi, crc_lo), 0x00
//   * COBS: consistent overhead byte stuffing (Cheshire and Baker, IEEE/ACM Trans. Networking 7(2), 1999):
//     the stuffed bytes contain no 0x00, so 0x00 delimits frames unambiguously.
//   * CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor; check value 0x29B1 for the
//     ASCII bytes "123456789") over version, id, sequence, length and payload, sent big-endian. The payload
//     length byte is checked too: without it, a frame followed by one extra 0x00 byte (a delimiter flipped to
//     0x01 decodes as a trailing zero) would still pass the CRC, since crc(data, crc_hi) is always crc_lo << 8.
//   * A delimiter on both sides: garbage before a frame ends at the frame's leading 0x00, and a lost or
//     corrupted delimiter is covered by the other one, so one corruption costs at most the frame it hits.
//
// Legacy frame (the RoboCupJunior robot, "Communication"; docs/sources.md): 0x00 start byte, address byte,
// value bytes with 0 sent as 1, and a checksum byte. Ambiguities of that description, and what we chose:
//   1. The frame length is not on the wire: the receiver must know the number of values per address
//      (LegacyLayout). An unknown address is a corrupt frame.
//   2. "0 is sent as 1" makes 0 and 1 indistinguishable: the codec is lossy for value 0 (decoded as 1).
//   3. The checksum is "the sum brought into 0..255 by subtracting 255" (300 -> 45). We subtract 255 while the
//      sum exceeds 255, so a non-empty frame's checksum is in 1..255 and never looks like a start byte; it is
//      the sum modulo 255 except that multiples of 255 give 255 (e.g. 510 -> 255), and 255 + 0 values is
//      indistinguishable from a value shifted by 255. Whether the sum is over the values as sent (zeros as 1)
//      or as meant is not said; we sum the bytes as sent, so the receiver can check what it received.
//   4. The address byte may be 0 in the description; a 0 address would read as a new start byte, so we
//      reject address 0 when encoding and treat it as a start byte when decoding.
//   5. The sum detects no reordering of values and misses two errors that cancel; it is a weak check.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace kickscope::wire {

/// CRC-16/CCITT-FALSE of `data` (poly 0x1021, init 0xFFFF, MSB first, no final xor).
uint16_t crc16_ccitt_false(std::span<const uint8_t> data);

/// Bytes COBS needs at most to encode `n` bytes (one code byte per started block of 254 bytes).
constexpr size_t cobs_max_encoded_size(size_t n) {
  return n + n / 254 + 1;
}

/// COBS-encodes `in` into `out` (no delimiter). Returns the encoded size, or 0 when `out` is too small.
size_t cobs_encode(std::span<const uint8_t> in, std::span<uint8_t> out);
/// Decodes COBS bytes (no delimiter) into `out`. Returns the decoded size, or -1 when `in` is not valid COBS
/// (a 0x00 byte, or a code that runs past the end) or `out` is too small.
int cobs_decode(std::span<const uint8_t> in, std::span<uint8_t> out);

inline constexpr uint8_t kFrameVersion = 1;
inline constexpr size_t kMaxPayload = 200;
/// Header (version, id, sequence, payload length) + payload + CRC.
inline constexpr size_t kFrameHeader = 4;
inline constexpr size_t kMaxRawFrame = kFrameHeader + kMaxPayload + 2;
/// A whole frame on the wire including both delimiters.
inline constexpr size_t kMaxWireFrame = cobs_max_encoded_size(kMaxRawFrame) + 2;

/// Encodes one default frame (both delimiters included) into `out`; returns its size, or 0 when the payload is
/// longer than kMaxPayload or `out` is smaller than the frame.
size_t encode_frame(uint8_t message_id, uint8_t sequence, std::span<const uint8_t> payload, std::span<uint8_t> out);

/// A decoded default frame; `payload` points into the decoder's buffer and is valid until the next push().
struct Frame {
  uint8_t version = 0;
  uint8_t message_id = 0;
  uint8_t sequence = 0;
  std::span<const uint8_t> payload;
};

enum class DecodeEvent : uint8_t {
  kNone,     ///< byte consumed, no frame completed
  kFrame,    ///< a valid frame is available from frame()
  kCorrupt,  ///< a delimited chunk was not a valid frame (bad COBS, CRC, version or length)
};

/// Streaming decoder for default frames: push bytes in arrival order. Fixed-size state, no allocation.
/// Empty chunks (two delimiters in a row) are not frames and not corruption.
class FrameDecoder {
 public:
  DecodeEvent push(uint8_t byte);
  const Frame& frame() const { return frame_; }
  /// Ends the current chunk at the end of a stream, as a delimiter would.
  DecodeEvent flush() { return finish_chunk(); }
  /// Drops a partly received chunk (e.g. after a link reset); counters are kept.
  void reset() {
    size_ = 0;
    overflow_ = false;
  }

  uint64_t frames() const { return frames_; }
  uint64_t corrupt() const { return corrupt_; }

 private:
  DecodeEvent finish_chunk();

  std::array<uint8_t, cobs_max_encoded_size(kMaxRawFrame)> chunk_{};
  std::array<uint8_t, kMaxRawFrame> raw_{};
  size_t size_ = 0;
  bool overflow_ = false;
  Frame frame_;
  uint64_t frames_ = 0;
  uint64_t corrupt_ = 0;
};

// ---- Telemetry message (message id 1 of the default framing) ---------------------------------------------

inline constexpr uint8_t kTelemetryMessageId = 1;

/// Status bits sent in telemetry (KIKS 2024 TDP section 3.1 status-LED table, plus the controller's own).
inline constexpr uint8_t kWireStatusLowBattery = 1u << 0;
inline constexpr uint8_t kWireStatusInternalCommError = 1u << 1;
inline constexpr uint8_t kWireStatusNoAiLink = 1u << 2;
inline constexpr uint8_t kWireStatusWheelLimited = 1u << 3;

/// One telemetry sample as the firmware sends it. Local frame: x forward, y left, CCW positive. Floats are sent
/// as IEEE-754 binary32 little-endian, so the round trip is exact.
struct TelemetryMessage {
  uint32_t t_us = 0;  ///< robot clock, microseconds (wraps after 71.6 minutes)
  uint8_t robot_id = 0;
  uint8_t num_wheels = 4;
  uint8_t status = 0;  ///< kWireStatus* bits
  float cmd_vx_mps = 0.0f, cmd_vy_mps = 0.0f, cmd_omega_radps = 0.0f;
  std::array<float, 4> wheel_speed_radps{};
  float gyro_z_radps = 0.0f;
  float accel_x_mps2 = 0.0f, accel_y_mps2 = 0.0f;
  std::array<float, 4> motor_current_a{};
  float battery_v = 0.0f;
  float est_vx_mps = 0.0f, est_vy_mps = 0.0f, est_omega_radps = 0.0f;
  bool operator==(const TelemetryMessage&) const = default;
};

inline constexpr size_t kTelemetryPayloadSize = 4 + 3 + 4 * (3 + 4 + 3 + 4 + 1 + 3);

/// Serialises `msg` into `out` (at least kTelemetryPayloadSize bytes); returns the size, or 0 when too small.
size_t encode_telemetry_payload(const TelemetryMessage& msg, std::span<uint8_t> out);
/// Parses a telemetry payload; false when its size is not kTelemetryPayloadSize or num_wheels is not 3 or 4.
bool decode_telemetry_payload(std::span<const uint8_t> payload, TelemetryMessage* msg);
/// Convenience: a whole telemetry frame (delimiters included) into `out`; returns its size or 0.
size_t encode_telemetry_frame(const TelemetryMessage& msg, uint8_t sequence, std::span<uint8_t> out);

// ---- Legacy RoboCupJunior framing -------------------------------------------------------------------------

inline constexpr size_t kLegacyMaxValues = 32;

/// Number of value bytes for each address (0: the address is not used). See ambiguity 1 above.
struct LegacyLayout {
  std::array<uint8_t, 256> values_per_address{};
};

/// The checksum byte of values as sent: their sum, reduced by subtracting 255 while above 255.
uint8_t legacy_checksum(std::span<const uint8_t> sent_values);

/// Encodes start byte, address, values (0 sent as 1) and checksum into `out`; returns the size, or 0 when
/// address is 0, there are no values or more than kLegacyMaxValues, or `out` is too small.
size_t encode_legacy(uint8_t address, std::span<const uint8_t> values, std::span<uint8_t> out);

struct LegacyFrame {
  uint8_t address = 0;
  std::span<const uint8_t> values;  ///< as received (0 was sent as 1); valid until the next push()
};

/// Streaming decoder for the legacy framing. A 0x00 always starts a new frame (values and checksums are never
/// 0), so a corrupt frame costs nothing after the next start byte.
class LegacyDecoder {
 public:
  explicit LegacyDecoder(const LegacyLayout& layout) : layout_(layout) {}
  DecodeEvent push(uint8_t byte);
  const LegacyFrame& frame() const { return frame_; }

  uint64_t frames() const { return frames_; }
  uint64_t corrupt() const { return corrupt_; }

 private:
  enum class State : uint8_t { kIdle, kAddress, kValues, kChecksum };

  LegacyLayout layout_;
  State state_ = State::kIdle;
  uint8_t address_ = 0;
  size_t expected_ = 0;
  size_t count_ = 0;
  std::array<uint8_t, kLegacyMaxValues> values_{};
  LegacyFrame frame_;
  uint64_t frames_ = 0;
  uint64_t corrupt_ = 0;
};

}  // namespace kickscope::wire
