// A log whose clock goes back (a tracker reset, two logs joined): the frames that lie before the latest analysed
// one are skipped and counted, the analysis of the rest is that of the log without them, and a frame a few
// milliseconds out of order is still analysed. A single frame or referee message with a time far in the future
// (a bad timestamp) does not make the rest of the log a step back, and a real jump of the clock (a pause) is
// analysed as before.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kickscope/analyzer/match_analyzer.h"

namespace kickscope::analysis {
namespace {

/// A tracker frame at `t_s`: the ball circling the centre, two robots per team standing near it.
TrackedFrame frame_at(double t_s) {
  TrackedFrame f;
  f.uuid = "tracker-1";
  f.source_name = "test";
  f.t_s = t_s;
  const double a = 0.2 * t_s;
  TrackedBall b;
  b.pos_m = Vec3(1.5 * std::cos(a), 1.5 * std::sin(a), 0.0);
  b.vel_mps = Vec3(-0.3 * std::sin(a), 0.3 * std::cos(a), 0.0);
  f.balls.push_back(b);
  for (int i = 0; i < 4; ++i) {
    TrackedRobot r;
    r.team = i < 2 ? TeamColor::kYellow : TeamColor::kBlue;
    r.id = static_cast<uint32_t>(i % 2);
    r.pos_m = Vec2(i < 2 ? -2.0 : 2.0, i % 2 == 0 ? -1.0 : 1.0);
    r.vel_mps = Vec2::Zero();
    f.robots.push_back(r);
  }
  return f;
}

/// Frames every 10 ms over [from_s, to_s).
void add_frames(std::vector<TrackedFrame>& frames, double from_s, double to_s) {
  for (int k = 0; from_s + 0.01 * k < to_s - 1e-9; ++k) frames.push_back(frame_at(from_s + 0.01 * k));
}

MatchResult analyse(const std::vector<TrackedFrame>& frames) {
  MatchAnalyzer analyzer{AnalysisConfig{}};
  for (const auto& f : frames) analyzer.add_tracked(f);
  return analyzer.finish();
}

TEST(clock_step_back, frames_before_the_latest_are_skipped_until_the_clock_has_caught_up) {
  std::vector<TrackedFrame> reference;
  add_frames(reference, 1000.0, 1020.0);
  std::vector<TrackedFrame> stepped = reference;
  add_frames(stepped, 990.0, 1019.5);  // the clock went back by 30 s; all of these lie before 1019.99 - 0.25
  const size_t back = stepped.size() - reference.size();
  add_frames(reference, 1020.0, 1040.0);
  add_frames(stepped, 1020.0, 1040.0);

  const MatchResult a = analyse(reference);
  const MatchResult b = analyse(stepped);
  EXPECT_EQ(a.stats.frames_back_in_time, 0u);
  EXPECT_EQ(b.stats.frames_back_in_time, back);
  EXPECT_NEAR(b.stats.first_step_back_t_s, 1019.99, 1e-6);
  EXPECT_NEAR(b.stats.largest_step_back_s, 29.99, 1e-6);
  EXPECT_EQ(b.stats.ball_estimates, a.stats.ball_estimates);
  ASSERT_EQ(b.tracked.size(), a.tracked.size());
  ASSERT_GT(a.tracked.size(), 1000u);
  for (size_t i = 0; i < a.tracked.size(); ++i) {
    EXPECT_EQ(b.tracked[i].t_s, a.tracked[i].t_s) << i;
    EXPECT_EQ(b.tracked[i].pos_m, a.tracked[i].pos_m) << i;
    if (i > 0) {
      EXPECT_GE(b.tracked[i].t_s, b.tracked[i - 1].t_s) << "a stored sample went back in time";
    }
  }
  EXPECT_EQ(b.touches.size(), a.touches.size());
  EXPECT_EQ(b.info.t_last_s, a.info.t_last_s);
}

TEST(clock_step_back, a_frame_a_few_milliseconds_out_of_order_is_analysed) {
  std::vector<TrackedFrame> frames;
  add_frames(frames, 1000.0, 1010.0);
  frames.push_back(frame_at(1009.95));  // 40 ms before the latest: out of order, not a clock reset
  add_frames(frames, 1010.0, 1020.0);
  const MatchResult r = analyse(frames);
  EXPECT_EQ(r.stats.frames_back_in_time, 0u);
  EXPECT_EQ(r.stats.ball_estimates, frames.size());
}

/// The tracked samples and touches of two results are the same.
void expect_same_analysis(const MatchResult& a, const MatchResult& b) {
  EXPECT_EQ(b.stats.ball_estimates, a.stats.ball_estimates);
  ASSERT_EQ(b.tracked.size(), a.tracked.size());
  for (size_t i = 0; i < a.tracked.size(); ++i) {
    EXPECT_EQ(b.tracked[i].t_s, a.tracked[i].t_s) << i;
    EXPECT_EQ(b.tracked[i].pos_m, a.tracked[i].pos_m) << i;
  }
  EXPECT_EQ(b.touches.size(), a.touches.size());
  EXPECT_EQ(b.info.t_first_s, a.info.t_first_s);
  EXPECT_EQ(b.info.t_last_s, a.info.t_last_s);
}

TEST(clock_step_back, a_single_frame_far_in_the_future_is_dropped_and_the_rest_analysed) {
  std::vector<TrackedFrame> reference;
  add_frames(reference, 1000.0, 1030.0);
  std::vector<TrackedFrame> bad = reference;
  bad.insert(bad.begin() + 1000, frame_at(2e9));  // a bad timestamp among the frames of 1010 s
  const MatchResult a = analyse(reference);
  const MatchResult b = analyse(bad);
  EXPECT_EQ(b.stats.frames_far_ahead, 1u);
  EXPECT_NEAR(b.stats.first_far_ahead_t_s, 1009.99, 1e-6);
  EXPECT_NEAR(b.stats.largest_far_ahead_s, 2e9 - 1009.99, 1e-3);
  EXPECT_EQ(b.stats.frames_back_in_time, 0u) << "the bad frame made the later ones a step back";
  expect_same_analysis(a, b);
}

TEST(clock_step_back, a_pause_of_the_tracker_is_analysed_as_a_jump_of_the_clock) {
  std::vector<TrackedFrame> frames;
  add_frames(frames, 1000.0, 1010.0);
  add_frames(frames, 1015.0, 1025.0);  // five seconds without tracker frames
  const MatchResult r = analyse(frames);
  EXPECT_EQ(r.stats.frames_far_ahead, 0u);
  EXPECT_EQ(r.stats.frames_back_in_time, 0u);
  EXPECT_EQ(r.stats.ball_estimates, frames.size());
  EXPECT_NEAR(r.info.t_last_s, 1024.99, 1e-6);
}

TEST(clock_step_back, a_frame_far_ahead_at_the_end_of_the_log_is_dropped) {
  std::vector<TrackedFrame> frames;
  add_frames(frames, 1000.0, 1010.0);
  const MatchResult a = analyse(frames);
  frames.push_back(frame_at(1e9));
  const MatchResult b = analyse(frames);
  EXPECT_EQ(b.stats.frames_far_ahead, 1u);
  expect_same_analysis(a, b);
}

/// A camera frame at `t_s` with the ball at the centre moving along x.
DetectionFrame detection_at(double t_s) {
  DetectionFrame f;
  f.t_capture_s = t_s;
  f.t_sent_s = t_s;
  BallDetection b;
  b.confidence = 0.9;
  b.pos_m = Vec2(0.2 * (t_s - 1000.0), 0.0);
  f.balls.push_back(b);
  return f;
}

TEST(clock_step_back, a_single_detection_far_in_the_future_is_dropped_and_the_rest_analysed) {
  const auto run = [](bool with_bad_frame) {
    MatchAnalyzer analyzer{AnalysisConfig{}};
    for (int k = 0; k < 1200; ++k) {
      analyzer.add_detection(detection_at(1000.0 + k / 60.0));
      if (with_bad_frame && k == 600) analyzer.add_detection(detection_at(3e9));
    }
    return analyzer.finish();
  };
  const MatchResult a = run(false);
  const MatchResult b = run(true);
  ASSERT_GT(a.stats.ball_estimates, 1000u);
  EXPECT_EQ(b.stats.frames_far_ahead, 1u);
  EXPECT_EQ(b.stats.frames_back_in_time, 0u);
  expect_same_analysis(a, b);
}

TEST(clock_step_back, a_referee_message_far_in_the_future_is_used_but_does_not_set_the_referees_clock) {
  MatchAnalyzer analyzer{AnalysisConfig{}};
  std::vector<TrackedFrame> frames;
  add_frames(frames, 1000.0, 1020.0);
  RefereeMessage msg;
  msg.command = Command::kForceStart;
  msg.yellow.name = "Yellows";
  msg.blue.name = "Blues";
  int used = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    analyzer.add_tracked(frames[k]);
    if (k % 10 != 0) continue;
    msg.packet_t_s = frames[k].t_s;
    if (k == 500) msg.packet_t_s = 4e9;  // a bad timestamp
    if (k == 1500) msg.yellow.score = 1;
    used += analyzer.add_referee(msg) ? 1 : 0;
  }
  const MatchResult r = analyzer.finish();
  EXPECT_EQ(used, 200) << "messages after the bad one were skipped";
  EXPECT_EQ(r.stats.referee_far_ahead, 1u);
  EXPECT_EQ(r.stats.referee_back_in_time, 0u);
  EXPECT_EQ(r.info.yellow_score, 1u);
}

}  // namespace
}  // namespace kickscope::analysis
