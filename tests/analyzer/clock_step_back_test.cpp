// A log whose clock goes back (a tracker reset, two logs joined): the frames that lie before the latest analysed
// one are skipped and counted, the analysis of the rest is that of the log without them, and a frame a few
// milliseconds out of order is still analysed.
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

}  // namespace
}  // namespace kickscope::analysis
