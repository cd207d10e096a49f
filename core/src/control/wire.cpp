// COBS + CRC-16 default framing, telemetry payload layout and the legacy RoboCupJunior framing (see wire.h).
#include "kickscope/core/control/wire.h"

#include <bit>
#include <cstring>

namespace kickscope::wire {

uint16_t crc16_ccitt_false(std::span<const uint8_t> data) {
  uint16_t crc = 0xFFFF;
  for (uint8_t byte : data) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(byte) << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) != 0 ? static_cast<uint16_t>((crc << 1) ^ 0x1021u) : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

size_t cobs_encode(std::span<const uint8_t> in, std::span<uint8_t> out) {
  if (out.size() < cobs_max_encoded_size(in.size())) return 0;
  size_t code_pos = 0;
  size_t w = 1;
  uint8_t code = 1;
  for (uint8_t byte : in) {
    if (byte == 0) {
      out[code_pos] = code;
      code_pos = w++;
      code = 1;
      continue;
    }
    out[w++] = byte;
    if (++code == 0xFF) {
      out[code_pos] = code;
      code_pos = w++;
      code = 1;
    }
  }
  out[code_pos] = code;
  return w;
}

int cobs_decode(std::span<const uint8_t> in, std::span<uint8_t> out) {
  size_t r = 0;
  size_t w = 0;
  while (r < in.size()) {
    const uint8_t code = in[r++];
    if (code == 0) return -1;
    const size_t block = code - 1u;
    if (r + block > in.size() || w + block > out.size()) return -1;
    for (size_t i = 0; i < block; ++i) {
      if (in[r] == 0) return -1;
      out[w++] = in[r++];
    }
    // A code below 0xFF stands for a zero after its block, except at the very end of the data.
    if (code != 0xFF && r < in.size()) {
      if (w >= out.size()) return -1;
      out[w++] = 0;
    }
  }
  return static_cast<int>(w);
}

size_t encode_frame(uint8_t message_id, uint8_t sequence, std::span<const uint8_t> payload, std::span<uint8_t> out) {
  if (payload.size() > kMaxPayload) return 0;
  std::array<uint8_t, kMaxRawFrame> raw{};
  raw[0] = kFrameVersion;
  raw[1] = message_id;
  raw[2] = sequence;
  raw[3] = static_cast<uint8_t>(payload.size());
  std::memcpy(raw.data() + kFrameHeader, payload.data(), payload.size());
  const size_t body = kFrameHeader + payload.size();
  const uint16_t crc = crc16_ccitt_false(std::span<const uint8_t>(raw.data(), body));
  raw[body] = static_cast<uint8_t>(crc >> 8);
  raw[body + 1] = static_cast<uint8_t>(crc & 0xFFu);
  const size_t raw_size = body + 2;
  if (out.size() < cobs_max_encoded_size(raw_size) + 2) return 0;
  out[0] = 0;
  const size_t n = cobs_encode(std::span<const uint8_t>(raw.data(), raw_size), out.subspan(1));
  out[n + 1] = 0;
  return n + 2;
}

DecodeEvent FrameDecoder::push(uint8_t byte) {
  if (byte != 0) {
    if (size_ < chunk_.size()) {
      chunk_[size_++] = byte;
    } else {
      overflow_ = true;
    }
    return DecodeEvent::kNone;
  }
  return finish_chunk();
}

DecodeEvent FrameDecoder::finish_chunk() {
  const size_t n = size_;
  const bool overflow = overflow_;
  size_ = 0;
  overflow_ = false;
  if (n == 0 && !overflow) return DecodeEvent::kNone;
  const int decoded = overflow ? -1 : cobs_decode(std::span<const uint8_t>(chunk_.data(), n), raw_);
  if (decoded < static_cast<int>(kFrameHeader + 2)) {
    ++corrupt_;
    return DecodeEvent::kCorrupt;
  }
  const auto m = static_cast<size_t>(decoded);
  const uint16_t crc = crc16_ccitt_false(std::span<const uint8_t>(raw_.data(), m - 2));
  const auto sent = static_cast<uint16_t>((raw_[m - 2] << 8) | raw_[m - 1]);
  if (crc != sent || raw_[0] != kFrameVersion || raw_[3] != m - kFrameHeader - 2) {
    ++corrupt_;
    return DecodeEvent::kCorrupt;
  }
  frame_.version = raw_[0];
  frame_.message_id = raw_[1];
  frame_.sequence = raw_[2];
  frame_.payload = std::span<const uint8_t>(raw_.data() + kFrameHeader, m - kFrameHeader - 2);
  ++frames_;
  return DecodeEvent::kFrame;
}

namespace {

/// Little-endian writer/reader over a fixed span; the callers check the total size first.
struct Writer {
  std::span<uint8_t> out;
  size_t pos = 0;
  void u8(uint8_t v) { out[pos++] = v; }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out[pos++] = static_cast<uint8_t>(v >> (8 * i));
  }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
};

struct Reader {
  std::span<const uint8_t> in;
  size_t pos = 0;
  uint8_t u8() { return in[pos++]; }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(in[pos++]) << (8 * i);
    return v;
  }
  float f32() { return std::bit_cast<float>(u32()); }
};

}  // namespace

size_t encode_telemetry_payload(const TelemetryMessage& msg, std::span<uint8_t> out) {
  if (out.size() < kTelemetryPayloadSize) return 0;
  Writer w{out};
  w.u32(msg.t_us);
  w.u8(msg.robot_id);
  w.u8(msg.num_wheels);
  w.u8(msg.status);
  w.f32(msg.cmd_vx_mps);
  w.f32(msg.cmd_vy_mps);
  w.f32(msg.cmd_omega_radps);
  for (float v : msg.wheel_speed_radps) w.f32(v);
  w.f32(msg.gyro_z_radps);
  w.f32(msg.accel_x_mps2);
  w.f32(msg.accel_y_mps2);
  for (float v : msg.motor_current_a) w.f32(v);
  w.f32(msg.battery_v);
  w.f32(msg.est_vx_mps);
  w.f32(msg.est_vy_mps);
  w.f32(msg.est_omega_radps);
  return w.pos;
}

bool decode_telemetry_payload(std::span<const uint8_t> payload, TelemetryMessage* msg) {
  if (payload.size() != kTelemetryPayloadSize) return false;
  Reader r{payload};
  TelemetryMessage m;
  m.t_us = r.u32();
  m.robot_id = r.u8();
  m.num_wheels = r.u8();
  m.status = r.u8();
  if (m.num_wheels != 3 && m.num_wheels != 4) return false;
  m.cmd_vx_mps = r.f32();
  m.cmd_vy_mps = r.f32();
  m.cmd_omega_radps = r.f32();
  for (float& v : m.wheel_speed_radps) v = r.f32();
  m.gyro_z_radps = r.f32();
  m.accel_x_mps2 = r.f32();
  m.accel_y_mps2 = r.f32();
  for (float& v : m.motor_current_a) v = r.f32();
  m.battery_v = r.f32();
  m.est_vx_mps = r.f32();
  m.est_vy_mps = r.f32();
  m.est_omega_radps = r.f32();
  *msg = m;
  return true;
}

size_t encode_telemetry_frame(const TelemetryMessage& msg, uint8_t sequence, std::span<uint8_t> out) {
  std::array<uint8_t, kTelemetryPayloadSize> payload{};
  encode_telemetry_payload(msg, payload);
  return encode_frame(kTelemetryMessageId, sequence, payload, out);
}

uint8_t legacy_checksum(std::span<const uint8_t> sent_values) {
  uint32_t sum = 0;
  for (uint8_t v : sent_values) sum += v;
  while (sum > 255) sum -= 255;
  return static_cast<uint8_t>(sum);
}

size_t encode_legacy(uint8_t address, std::span<const uint8_t> values, std::span<uint8_t> out) {
  if (address == 0 || values.empty() || values.size() > kLegacyMaxValues || out.size() < values.size() + 3) return 0;
  out[0] = 0;
  out[1] = address;
  for (size_t i = 0; i < values.size(); ++i) out[2 + i] = values[i] == 0 ? uint8_t{1} : values[i];
  out[2 + values.size()] = legacy_checksum(out.subspan(2, values.size()));
  return values.size() + 3;
}

DecodeEvent LegacyDecoder::push(uint8_t byte) {
  if (byte == 0) {
    // A start byte inside a frame means that frame was cut short.
    const bool cut = state_ != State::kIdle && state_ != State::kAddress;
    state_ = State::kAddress;
    if (cut) {
      ++corrupt_;
      return DecodeEvent::kCorrupt;
    }
    return DecodeEvent::kNone;
  }
  switch (state_) {
    case State::kIdle:
      return DecodeEvent::kNone;  // garbage between frames
    case State::kAddress:
      address_ = byte;
      expected_ = layout_.values_per_address[byte];
      count_ = 0;
      if (expected_ == 0 || expected_ > kLegacyMaxValues) {
        state_ = State::kIdle;
        ++corrupt_;
        return DecodeEvent::kCorrupt;
      }
      state_ = State::kValues;
      return DecodeEvent::kNone;
    case State::kValues:
      values_[count_++] = byte;
      if (count_ == expected_) state_ = State::kChecksum;
      return DecodeEvent::kNone;
    case State::kChecksum:
      state_ = State::kIdle;
      if (byte != legacy_checksum(std::span<const uint8_t>(values_.data(), count_))) {
        ++corrupt_;
        return DecodeEvent::kCorrupt;
      }
      frame_.address = address_;
      frame_.values = std::span<const uint8_t>(values_.data(), count_);
      ++frames_;
      return DecodeEvent::kFrame;
  }
  return DecodeEvent::kNone;
}

}  // namespace kickscope::wire
