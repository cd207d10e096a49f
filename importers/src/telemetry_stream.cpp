// Capture-file reader and stream decoder for robot telemetry frames (see telemetry_stream.h).
#include "kickscope/importers/telemetry_stream.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "kickscope/core/control/wire.h"

namespace kickscope::telemetry {

namespace {

RobotTelemetry to_core(const wire::TelemetryMessage& m, double host_t_s, TeamColor team) {
  RobotTelemetry t;
  t.t_s = host_t_s;
  t.team = team;
  t.id = m.robot_id;
  t.cmd_local_vel = Vec3(m.cmd_vx_mps, m.cmd_vy_mps, m.cmd_omega_radps);
  t.num_wheels = m.num_wheels;
  for (int i = 0; i < kMaxWheels; ++i) t.wheel_speed_radps[i] = m.wheel_speed_radps[i];
  t.gyro_z_radps = m.gyro_z_radps;
  t.accel_local_mps2 = Vec2(m.accel_x_mps2, m.accel_y_mps2);
  t.est_local_vel = Vec3(m.est_vx_mps, m.est_vy_mps, m.est_omega_radps);
  t.battery_v = m.battery_v;
  // One status for the record: the most severe bit (no AI link, internal error, low battery).
  if ((m.status & wire::kWireStatusNoAiLink) != 0) {
    t.status = RobotStatus::kNoAiLink;
  } else if ((m.status & wire::kWireStatusInternalCommError) != 0) {
    t.status = RobotStatus::kInternalCommError;
  } else if ((m.status & wire::kWireStatusLowBattery) != 0) {
    t.status = RobotStatus::kLowBattery;
  }
  return t;
}

uint64_t read_le(const std::vector<uint8_t>& d, size_t pos, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(d[pos + static_cast<size_t>(i)]) << (8 * i);
  return v;
}

}  // namespace

TelemetryStream decode_telemetry_stream(std::span<const CaptureChunk> chunks, TeamColor team) {
  TelemetryStream out;
  wire::FrameDecoder decoder;
  auto handle = [&](wire::DecodeEvent ev, double t_s) {
    if (ev != wire::DecodeEvent::kFrame) return;
    const wire::Frame& f = decoder.frame();
    if (f.message_id != wire::kTelemetryMessageId) {
      ++out.stats.other_messages;
      return;
    }
    wire::TelemetryMessage m;
    if (!wire::decode_telemetry_payload(f.payload, &m)) {
      ++out.stats.bad_payloads;
      return;
    }
    out.samples.push_back(to_core(m, t_s, team));
    ++out.stats.telemetry;
  };
  double last_t = 0.0;
  for (const CaptureChunk& c : chunks) {
    for (uint8_t b : c.bytes) handle(decoder.push(b), c.host_t_s);
    last_t = c.host_t_s;
  }
  handle(decoder.flush(), last_t);
  out.stats.frames = decoder.frames();
  out.stats.corrupt_frames = decoder.corrupt();
  return out;
}

Result<TelemetryStream> read_telemetry_capture(const std::string& path, TeamColor team) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open: " + std::strerror(errno)};
  const std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  constexpr size_t kMagic = sizeof(kCaptureMagic) - 1;
  if (data.size() < kMagic || std::memcmp(data.data(), kCaptureMagic, kMagic) != 0) {
    return Error{path + ":0: not a telemetry capture (no KSTCAP01 header)"};
  }
  std::vector<CaptureChunk> chunks;
  bool truncated = false;
  size_t pos = kMagic;
  while (pos < data.size()) {
    if (data.size() - pos < 12) {
      truncated = true;
      break;
    }
    CaptureChunk c;
    c.host_t_s = static_cast<double>(static_cast<int64_t>(read_le(data, pos, 8))) * 1e-6;
    const auto n = static_cast<size_t>(read_le(data, pos + 8, 4));
    pos += 12;
    const size_t avail = std::min(n, data.size() - pos);
    truncated = avail < n;
    c.bytes.assign(data.begin() + static_cast<std::ptrdiff_t>(pos),
                   data.begin() + static_cast<std::ptrdiff_t>(pos + avail));
    pos += avail;
    chunks.push_back(std::move(c));
  }
  TelemetryStream s = decode_telemetry_stream(chunks, team);
  s.stats.truncated_capture = truncated;
  return s;
}

void write_telemetry_capture(const std::string& path, std::span<const CaptureChunk> chunks) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  out.write(kCaptureMagic, sizeof(kCaptureMagic) - 1);
  for (const CaptureChunk& c : chunks) {
    uint8_t header[12];
    const auto t_us = static_cast<uint64_t>(std::llround(c.host_t_s * 1e6));
    for (int i = 0; i < 8; ++i) header[i] = static_cast<uint8_t>(t_us >> (8 * i));
    const auto n = static_cast<uint32_t>(c.bytes.size());
    for (int i = 0; i < 4; ++i) header[8 + i] = static_cast<uint8_t>(n >> (8 * i));
    out.write(reinterpret_cast<const char*>(header), sizeof header);
    out.write(reinterpret_cast<const char*>(c.bytes.data()), static_cast<std::streamsize>(c.bytes.size()));
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace kickscope::telemetry
