// The report figures, each drawn from one match's rows into an image (deterministic: same rows, same pixels).
#pragma once

#include <opencv2/core.hpp>

#include "match_data.h"

namespace kickscope::reports::detail {

/// Shots of both teams at their kick positions, fill by outcome, ring by team, a line to where the ball ended,
/// goals as stars; the attacking-third boundaries dashed.
cv::Mat shot_map(const MatchData& m);
/// Share of shots and of goals per zone (KIKS 2024 section 4.2 a), bars stacked by team with labels.
cv::Mat zone_chart(const MatchData& m);
/// Where the attacking possession phases of `team` began, marker shape by how they began.
cv::Mat attack_start_map(const MatchData& m, TeamColor team);
/// Each team's average offside line (and its interquartile band) on the field, orientation normalised.
cv::Mat offside_map(const MatchData& m);
/// Distribution of the offside line per defending team.
cv::Mat offside_histogram(const MatchData& m);
/// Which team had the ball over the match, with the goals.
cv::Mat possession_timeline(const MatchData& m);
/// The referee game phases over the log, coloured by command group, with the stages below.
cv::Mat phase_timeline(const MatchData& m);
/// Time the ball spent in each 0.25 m cell.
cv::Mat ball_heatmap(const MatchData& m);
/// Commanded against measured velocity of one robot, one plot per axis.
cv::Mat velocity_plot(const MatchData& m, const VelocityRobot& robot);
/// The velocity analysis' metrics (velocity_tracking): RMSE bars per robot, comparison and axis, with the latency.
cv::Mat velocity_metrics_chart(const MatchData& m);

/// A referee phase's command group (the groups of kickscope::analysis::CommandGroup): its label and its colour
/// (BGR), the same in the phase figure and in the replay's timeline.
struct PhaseStyle {
  const char* label;
  cv::Scalar color;
};
const PhaseStyle& phase_group(const PhaseRow& phase);

const char* team_label(TeamColor team);
const std::string& team_name(const MatchMeta& meta, TeamColor team);

}  // namespace kickscope::reports::detail
