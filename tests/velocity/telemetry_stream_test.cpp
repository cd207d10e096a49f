// Tests for the telemetry capture importer: frames split across chunks, garbage and corruption skipped, host
// times, file errors; and the velocity tables in the match database.
#include "kickscope/importers/telemetry_stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "kickscope/analyzer/velocity_db.h"
#include "kickscope/core/control/wire.h"
#include "support/temp_dir.h"

namespace kickscope::telemetry {
namespace {

wire::TelemetryMessage message(uint32_t i) {
  wire::TelemetryMessage m;
  m.t_us = 10000u * i;
  m.robot_id = 3;
  m.status = i == 2 ? wire::kWireStatusLowBattery : 0;
  m.cmd_vx_mps = 0.1f * static_cast<float>(i);
  m.wheel_speed_radps = {1.0f, 2.0f, 3.0f, 4.0f};
  m.battery_v = 15.5f;
  m.est_vx_mps = 0.09f * static_cast<float>(i);
  return m;
}

/// Ten frames with garbage, one flipped byte in frame 4, cut into chunks of random size at 1 ms steps.
std::vector<CaptureChunk> capture() {
  std::vector<uint8_t> bytes;
  std::mt19937 rng(3);
  for (uint32_t i = 0; i < 10; ++i) {
    std::array<uint8_t, wire::kMaxWireFrame> f{};
    const size_t n = wire::encode_telemetry_frame(message(i), static_cast<uint8_t>(i), f);
    if (i == 4) f[20] ^= 0x10;
    bytes.insert(bytes.end(), f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n));
    for (int k = 0; k < 17; ++k) bytes.push_back(static_cast<uint8_t>(rng()));
  }
  std::vector<CaptureChunk> chunks;
  size_t pos = 0;
  double t = 1782900000.0;
  while (pos < bytes.size()) {
    const size_t n = std::min<size_t>(1 + rng() % 40, bytes.size() - pos);
    chunks.push_back({t, std::vector<uint8_t>(bytes.begin() + static_cast<std::ptrdiff_t>(pos),
                                              bytes.begin() + static_cast<std::ptrdiff_t>(pos + n))});
    pos += n;
    t += 0.001;
  }
  return chunks;
}

TEST(telemetry_stream_test, decodes_across_chunks_and_skips_corruption) {
  const std::vector<CaptureChunk> chunks = capture();
  const TelemetryStream s = decode_telemetry_stream(chunks, TeamColor::kBlue);
  ASSERT_EQ(s.samples.size(), 9u);
  EXPECT_EQ(s.stats.telemetry, 9u);
  EXPECT_GE(s.stats.corrupt_frames, 1u);  // frame 4, plus garbage chunks that contain zeros
  std::vector<double> cmd;
  for (const RobotTelemetry& t : s.samples) {
    cmd.push_back(t.cmd_local_vel.x());
    EXPECT_EQ(t.id, 3u);
    EXPECT_EQ(t.team, TeamColor::kBlue);
  }
  EXPECT_NEAR(cmd[3], 0.3, 1e-6);
  EXPECT_NEAR(cmd[4], 0.5, 1e-6);  // frame 4 is gone, frame 5 follows
  EXPECT_EQ(s.samples[2].status, RobotStatus::kLowBattery);
  for (size_t i = 1; i < s.samples.size(); ++i) EXPECT_GE(s.samples[i].t_s, s.samples[i - 1].t_s);
}

TEST(telemetry_stream_test, file_round_trip_truncation_and_errors) {
  kickscope::testing::TempDir dir;
  const std::vector<CaptureChunk> chunks = capture();
  const std::string path = dir.file("cap.bin");
  write_telemetry_capture(path, chunks);
  auto s = read_telemetry_capture(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->samples.size(), 9u);
  EXPECT_FALSE(s->stats.truncated_capture);
  EXPECT_NEAR(s->samples.front().t_s, decode_telemetry_stream(chunks).samples.front().t_s, 1e-6);

  std::vector<uint8_t> bytes = kickscope::testing::read_bytes(path);
  bytes.resize(bytes.size() / 2 + 3);  // ends inside a chunk, half way through the stream
  {
    std::ofstream out(dir.file("cut.bin"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  auto cut = read_telemetry_capture(dir.file("cut.bin"));
  ASSERT_TRUE(cut.ok());
  EXPECT_TRUE(cut->stats.truncated_capture);
  EXPECT_GT(cut->samples.size(), 2u);  // what was there is kept
  EXPECT_LT(cut->samples.size(), 7u);

  {
    std::ofstream out(dir.file("bad.bin"), std::ios::binary);
    out << "NOTACAPTURE";
  }
  auto bad = read_telemetry_capture(dir.file("bad.bin"));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, dir.file("bad.bin") + ":0: not a telemetry capture (no KSTCAP01 header)");
  auto missing = read_telemetry_capture(dir.file("none.bin"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, dir.file("none.bin") + ": cannot open: No such file or directory");
}

TEST(velocity_db_test, store_replace_load_and_format) {
  kickscope::testing::TempDir dir;
  auto db = analysis::MatchDatabase::open(dir.file("m.db"));
  ASSERT_TRUE(db.ok()) << db.error().message;
  analysis::TrackingReport r;
  r.axes[0] = {100, 0.05, 0.2, 0.04, 0.99, 0.02, {}, false};
  r.axes[1] = {100, 0.01, 0.03, std::nan(""), std::nan(""), 0.01, {}, false};
  analysis::StepSegment seg;
  seg.t_start_s = 1.0;
  seg.to = 2.0;
  seg.rise_time_s = 0.8;
  seg.settling_time_s = std::nan("");
  r.segments.push_back(seg);
  ASSERT_TRUE(analysis::store_velocity(*db, 7, "blue", 3, "command", "vision", r).ok());
  r.axes[0].rmse = 0.06;
  ASSERT_TRUE(analysis::store_velocity(*db, 7, "blue", 3, "command", "vision", r).ok());  // replaces
  ASSERT_TRUE(analysis::store_velocity(*db, 8, "blue", 1, "vision", "fused", r).ok());
  auto all = analysis::load_velocity(*db, std::nullopt, std::nullopt);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->rows.size(), 6u);
  EXPECT_EQ(all->segments.size(), 1u);  // only command references have segments
  auto one = analysis::load_velocity(*db, 7, 3);
  ASSERT_TRUE(one.ok());
  ASSERT_EQ(one->rows.size(), 3u);
  EXPECT_DOUBLE_EQ(one->rows[0].metrics.rmse, 0.06);
  EXPECT_TRUE(std::isnan(one->rows[1].metrics.latency_s));
  EXPECT_TRUE(std::isnan(one->segments[0].segment.settling_time_s));
  const std::string text = analysis::format_velocity_tables(*one);
  EXPECT_NE(text.find("40.0ms"), std::string::npos) << text;
  EXPECT_NE(text.find("800.0"), std::string::npos) << text;
  EXPECT_TRUE(analysis::load_velocity(*db, 99, std::nullopt)->rows.empty());
}

}  // namespace
}  // namespace kickscope::telemetry
