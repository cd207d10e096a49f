// Tests for the wire codecs: CRC check value, COBS and frame round trips, telemetry payloads, resynchronisation
// after every kind of corruption, and the legacy RoboCupJunior framing.
#include "kickscope/core/control/wire.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace kickscope::wire {
namespace {

using Bytes = std::vector<uint8_t>;

TelemetryMessage sample_message(uint32_t i) {
  TelemetryMessage m;
  m.t_us = 1000u * i + 7u;
  m.robot_id = static_cast<uint8_t>(i % 16);
  m.num_wheels = 4;
  m.status = static_cast<uint8_t>(i % 8);
  m.cmd_vx_mps = 0.5f + 0.01f * static_cast<float>(i);
  m.cmd_vy_mps = -0.25f;
  m.cmd_omega_radps = 0.0f;  // zeros exercise COBS
  m.wheel_speed_radps = {10.5f, -10.5f, 3.25f, -1e-7f};
  m.gyro_z_radps = 0.125f;
  m.accel_x_mps2 = 2.0f;
  m.accel_y_mps2 = -0.0f;
  m.motor_current_a = {1.0f, 1.5f, 0.0f, 2.75f};
  m.battery_v = 16.2f;
  m.est_vx_mps = 0.49f;
  m.est_vy_mps = -0.26f;
  m.est_omega_radps = 0.01f;
  return m;
}

Bytes frame_bytes(uint32_t i) {
  std::array<uint8_t, kMaxWireFrame> buf{};
  const size_t n = encode_telemetry_frame(sample_message(i), static_cast<uint8_t>(i), buf);
  EXPECT_GT(n, 0u);
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

/// Frames 0..count-1 back to back, with the offset where each one starts.
Bytes stream_of(uint32_t count, std::vector<size_t>* starts) {
  Bytes s;
  for (uint32_t i = 0; i < count; ++i) {
    if (starts != nullptr) starts->push_back(s.size());
    const Bytes f = frame_bytes(i);
    s.insert(s.end(), f.begin(), f.end());
  }
  return s;
}

struct Decoded {
  std::vector<uint32_t> sequences;
  uint64_t corrupt = 0;
};

Decoded decode_all(const Bytes& s) {
  FrameDecoder d;
  Decoded out;
  for (uint8_t b : s) {
    if (d.push(b) == DecodeEvent::kFrame) {
      TelemetryMessage m;
      EXPECT_TRUE(decode_telemetry_payload(d.frame().payload, &m));
      EXPECT_EQ(m, sample_message(d.frame().sequence));
      out.sequences.push_back(d.frame().sequence);
    }
  }
  if (d.flush() == DecodeEvent::kFrame) out.sequences.push_back(d.frame().sequence);
  out.corrupt = d.corrupt();
  return out;
}

std::vector<uint32_t> all_but(uint32_t count, uint32_t missing) {
  std::vector<uint32_t> v;
  for (uint32_t i = 0; i < count; ++i) {
    if (i != missing) v.push_back(i);
  }
  return v;
}

/// Index of the frame that byte `pos` belongs to.
uint32_t frame_of(const std::vector<size_t>& starts, size_t pos) {
  uint32_t k = 0;
  while (k + 1 < starts.size() && starts[k + 1] <= pos) ++k;
  return k;
}

TEST(wire_test, crc16_ccitt_false_check_value) {
  constexpr std::string_view kCheck = "123456789";
  const Bytes data(kCheck.begin(), kCheck.end());
  EXPECT_EQ(crc16_ccitt_false(data), 0x29B1);
  EXPECT_EQ(crc16_ccitt_false({}), 0xFFFF);
}

TEST(wire_test, cobs_round_trip_sizes_and_zero_patterns) {
  std::mt19937 rng(5);
  for (size_t n : {0u, 1u, 2u, 253u, 254u, 255u, 256u, 508u, 600u}) {
    for (int pattern = 0; pattern < 3; ++pattern) {
      Bytes in(n);
      for (size_t i = 0; i < n; ++i) {
        in[i] = pattern == 0 ? uint8_t{0} : pattern == 1 ? uint8_t{0x11} : static_cast<uint8_t>(rng() % 4);
      }
      Bytes enc(cobs_max_encoded_size(n));
      const size_t m = cobs_encode(in, enc);
      ASSERT_GT(m, 0u);
      enc.resize(m);
      for (uint8_t b : enc) ASSERT_NE(b, 0);
      Bytes dec(n + 1);
      const int k = cobs_decode(enc, dec);
      ASSERT_EQ(k, static_cast<int>(n)) << "n " << n << " pattern " << pattern;
      dec.resize(n);
      EXPECT_EQ(dec, in);
    }
  }
}

TEST(wire_test, cobs_known_vectors) {
  const Bytes in = {0x11, 0x22, 0x00, 0x33};
  Bytes enc(8);
  enc.resize(cobs_encode(in, enc));
  EXPECT_EQ(enc, (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  Bytes out(8);
  EXPECT_EQ(cobs_decode(Bytes{0x05, 0x11}, out), -1);        // code runs past the end
  EXPECT_EQ(cobs_decode(Bytes{0x02, 0x00, 0x01}, out), -1);  // a zero inside
  Bytes small(1);
  EXPECT_EQ(cobs_encode(in, small), 0u);
}

TEST(wire_test, telemetry_frame_round_trip_is_exact) {
  const Decoded d = decode_all(stream_of(5, nullptr));
  EXPECT_EQ(d.sequences, (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(d.corrupt, 0u);
  EXPECT_EQ(frame_bytes(0).size(), cobs_max_encoded_size(kFrameHeader + kTelemetryPayloadSize + 2) + 2);
}

TEST(wire_test, payload_of_wrong_size_or_wheels_is_rejected) {
  std::array<uint8_t, kTelemetryPayloadSize> p{};
  TelemetryMessage m = sample_message(1);
  ASSERT_EQ(encode_telemetry_payload(m, p), kTelemetryPayloadSize);
  TelemetryMessage out;
  EXPECT_FALSE(decode_telemetry_payload(std::span<const uint8_t>(p.data(), p.size() - 1), &out));
  p[5] = 5;  // num_wheels
  EXPECT_FALSE(decode_telemetry_payload(p, &out));
  std::array<uint8_t, kMaxWireFrame> big{};
  EXPECT_EQ(encode_frame(1, 0, std::span<const uint8_t>(big.data(), kMaxPayload + 1), big), 0u);
}

TEST(wire_test, every_flipped_byte_loses_only_its_frame) {
  std::vector<size_t> starts;
  const Bytes s = stream_of(4, &starts);
  for (size_t pos = 0; pos < s.size(); ++pos) {
    for (uint8_t mask : {uint8_t{0x01}, uint8_t{0x80}, uint8_t{0xFF}}) {
      Bytes c = s;
      c[pos] = static_cast<uint8_t>(c[pos] ^ mask);
      const Decoded d = decode_all(c);
      const uint32_t hit = frame_of(starts, pos);
      ASSERT_EQ(d.sequences, all_but(4, hit)) << "byte " << pos << " mask " << int{mask};
      ASSERT_LE(d.sequences.size() + d.corrupt, 5u);
      ASSERT_GE(d.sequences.size(), 3u);
    }
  }
}

TEST(wire_test, every_dropped_byte_loses_at_most_its_frame) {
  std::vector<size_t> starts;
  const Bytes s = stream_of(4, &starts);
  for (size_t pos = 0; pos < s.size(); ++pos) {
    Bytes c = s;
    c.erase(c.begin() + static_cast<std::ptrdiff_t>(pos));
    const Decoded d = decode_all(c);
    const uint32_t hit = frame_of(starts, pos);
    const bool delimiter = s[pos] == 0;
    if (delimiter) {
      EXPECT_EQ(d.sequences, all_but(4, 99)) << "byte " << pos;  // the other delimiter (or the end) covers it
    } else {
      EXPECT_EQ(d.sequences, all_but(4, hit)) << "byte " << pos;
      EXPECT_EQ(d.corrupt, 1u);
    }
  }
}

TEST(wire_test, truncated_frame_is_counted_and_the_next_one_decoded) {
  std::vector<size_t> starts;
  const Bytes s = stream_of(4, &starts);
  for (size_t keep : {2u, 10u, 40u}) {
    Bytes c(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(starts[2] + keep));  // frame 2 cut short
    c.insert(c.end(), s.begin() + static_cast<std::ptrdiff_t>(starts[3]), s.end());
    const Decoded d = decode_all(c);
    EXPECT_EQ(d.sequences, all_but(4, 2));
    EXPECT_EQ(d.corrupt, 1u);
  }
}

TEST(wire_test, garbage_between_frames_is_skipped) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    Bytes c;
    for (uint32_t i = 0; i < 6; ++i) {
      const Bytes f = frame_bytes(i);
      c.insert(c.end(), f.begin(), f.end());
      const size_t garbage = rng() % 300;
      for (size_t k = 0; k < garbage; ++k) c.push_back(static_cast<uint8_t>(rng()));
    }
    const Decoded d = decode_all(c);
    EXPECT_EQ(d.sequences, all_but(6, 99)) << "trial " << trial;
  }
  // Garbage longer than any frame overflows the chunk buffer: one corrupt chunk, then the next frame.
  Bytes c(1000, 0x55);
  const Bytes f = frame_bytes(3);
  c.insert(c.end(), f.begin(), f.end());
  const Decoded d = decode_all(c);
  EXPECT_EQ(d.sequences, (std::vector<uint32_t>{3}));
  EXPECT_EQ(d.corrupt, 1u);
}

TEST(wire_test, legacy_checksum_subtracts_255) {
  EXPECT_EQ(legacy_checksum(Bytes{200, 100}), 45);  // 300 -> 45 (the seed document's example)
  EXPECT_EQ(legacy_checksum(Bytes{255}), 255);
  EXPECT_EQ(legacy_checksum(Bytes{255, 255}), 255);  // 510 -> 255: multiples of 255 stay 255, never 0
  EXPECT_EQ(legacy_checksum(Bytes{255, 255, 1}), 1);
  EXPECT_EQ(legacy_checksum(Bytes{}), 0);
}

TEST(wire_test, legacy_round_trip_and_zero_sent_as_one) {
  Bytes out(16);
  const size_t n = encode_legacy(7, Bytes{0, 5, 255}, out);
  out.resize(n);
  EXPECT_EQ(out, (Bytes{0, 7, 1, 5, 255, 6}));  // 1 + 5 + 255 = 261 -> 6
  Bytes bad(16);
  EXPECT_EQ(encode_legacy(0, Bytes{1}, bad), 0u);  // address 0 would read as a start byte

  LegacyLayout layout;
  layout.values_per_address[7] = 3;
  LegacyDecoder d(layout);
  DecodeEvent last = DecodeEvent::kNone;
  for (uint8_t b : out) last = d.push(b);
  ASSERT_EQ(last, DecodeEvent::kFrame);
  EXPECT_EQ(d.frame().address, 7);
  EXPECT_EQ(Bytes(d.frame().values.begin(), d.frame().values.end()), (Bytes{1, 5, 255}));  // 0 decodes as 1
}

TEST(wire_test, legacy_decoder_resynchronises_at_the_next_start_byte) {
  LegacyLayout layout;
  layout.values_per_address[3] = 2;
  layout.values_per_address[9] = 4;
  auto frame = [](uint8_t addr, const Bytes& values) {
    Bytes out(16);
    out.resize(encode_legacy(addr, values, out));
    return out;
  };
  Bytes s;
  auto append = [&s](const Bytes& b) { s.insert(s.end(), b.begin(), b.end()); };
  append(frame(3, {10, 20}));
  append(Bytes{0x42, 0x17});           // garbage between frames
  Bytes cut = frame(9, {1, 2, 3, 4});  // truncated
  cut.resize(4);
  append(cut);
  Bytes flipped = frame(9, {1, 2, 3, 4});  // bad checksum
  flipped[3] = 99;
  append(flipped);
  append(Bytes{0, 5, 1, 1});  // unknown address
  append(frame(9, {5, 6, 7, 8}));
  LegacyDecoder d(layout);
  std::vector<uint8_t> addresses;
  for (uint8_t b : s) {
    if (d.push(b) == DecodeEvent::kFrame) addresses.push_back(d.frame().address);
  }
  EXPECT_EQ(addresses, (std::vector<uint8_t>{3, 9}));
  EXPECT_EQ(d.corrupt(), 3u);
}

}  // namespace
}  // namespace kickscope::wire
