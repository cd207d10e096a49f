// The report figures (see figures.h): field maps at true geometry, bar charts, histograms and time series.
#include "figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "canvas.h"
#include "kickscope/core/text.h"

namespace kickscope::reports::detail {
namespace {

constexpr TeamColor kTeams[] = {TeamColor::kBlue, TeamColor::kYellow};

std::string count_text(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

bool is_goal(const std::optional<analysis::ShotOutcome>& outcome) {
  return outcome == analysis::ShotOutcome::kGoal;
}

bool is_wide(const std::optional<analysis::ShotOutcome>& outcome) {
  return outcome == analysis::ShotOutcome::kWide;
}

cv::Scalar outcome_color(const std::optional<analysis::ShotOutcome>& outcome) {
  if (outcome == analysis::ShotOutcome::kGoal) return kGoalRed;
  if (outcome == analysis::ShotOutcome::kSaved) return kOrange;
  if (outcome == analysis::ShotOutcome::kBlocked) return kGrey;
  if (outcome == analysis::ShotOutcome::kWide) return kWidePurple;
  return kWhite;  // missed
}

LegendItem team_item(const MatchMeta& meta, TeamColor team, Marker shape = Marker::kCircle) {
  return {[team, shape](cv::Mat& img, cv::Point c) { team_marker(img, c, shape, 11, team); },
          team_name(meta, team) + " (" + team_label(team) + ")"};
}

std::string match_subtitle(const MatchMeta& meta) {
  return meta.yellow_team + " " + std::to_string(meta.yellow_score) + ":" + std::to_string(meta.blue_score) + " " +
         meta.blue_team + ", " + meta.file_name + ", match " + std::to_string(meta.id) + ", " +
         format_text("%.1f", meta.field.length_m) + " x " + format_text("%.1f", meta.field.width_m) + " m field (" +
         (meta.field_from_log ? "from the log" : meta.division) + ")";
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (v[j] - v[i]) * (pos - static_cast<double>(i));
}

/// A shot marker: team ring (yellow with a dark outline), outcome fill; goals as larger stars, wide shots as a
/// cross (distinct by shape, not only by colour).
void shot_marker(cv::Mat& img, cv::Point c, TeamColor team, const std::optional<analysis::ShotOutcome>& outcome) {
  if (is_goal(outcome)) {
    draw_marker(img, c, Marker::kCircle, 20, team_color(team), team == TeamColor::kBlue ? kWhite : kInk, 2);
    draw_marker(img, c, Marker::kStar, 11, kGoalRed, kWhite, 1);
    return;
  }
  draw_marker(img, c, Marker::kCircle, 13, team_color(team), team == TeamColor::kBlue ? kWhite : kInk, 2);
  if (is_wide(outcome)) {
    draw_marker(img, c, Marker::kCross, 9, outcome_color(outcome), kWhite, 1);
    return;
  }
  draw_marker(img, c, Marker::kCircle, 7, outcome_color(outcome), kInk, 1);
}

}  // namespace

const char* team_label(TeamColor team) {
  return team == TeamColor::kBlue ? "blue" : team == TeamColor::kYellow ? "yellow" : "unknown";
}

const std::string& team_name(const MatchMeta& meta, TeamColor team) {
  static const std::string kUnknown = "unknown team";
  return team == TeamColor::kBlue ? meta.blue_team : team == TeamColor::kYellow ? meta.yellow_team : kUnknown;
}

cv::Mat shot_map(const MatchData& m) {
  const FieldView v = make_field_view(m.meta.field);
  cv::Mat img = field_canvas(v, true);
  size_t goals = 0, wide = 0;
  for (const auto& s : m.shots) goals += is_goal(s.outcome), wide += is_wide(s.outcome);
  draw_title(img,
             "Shots: " + count_text(m.shots.size(), "shot", "shots") + " (" + std::to_string(wide) + " wide), " +
                 count_text(goals, "goal", "goals"),
             match_subtitle(m.meta));
  // Paths first, then markers, goals last so they stay on top.
  for (const auto& s : m.shots) {
    if (s.end_m) {
      cv::line(img, to_cv(v.to_px(s.pos_m)), to_cv(v.to_px(*s.end_m)), outcome_color(s.outcome),
               is_goal(s.outcome) ? 3 : 2, cv::LINE_AA);
    }
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& s : m.shots) {
      if (is_goal(s.outcome) != (pass == 1)) continue;
      shot_marker(img, to_cv(v.to_px(s.pos_m)), s.team, s.outcome);
    }
  }
  if (m.shots.empty()) {
    put_text(img, "no shots in this match", to_cv(v.to_px({0.0, 0.6})), 1.0, kWhite, 2, Align::kCenter);
  }
  std::vector<LegendItem> items = {team_item(m.meta, TeamColor::kBlue), team_item(m.meta, TeamColor::kYellow)};
  for (const analysis::ShotOutcome outcome : analysis::kShotOutcomes) {
    items.push_back({[outcome](cv::Mat& im, cv::Point c) {
                       if (outcome == analysis::ShotOutcome::kGoal) {
                         draw_marker(im, c, Marker::kStar, 11, kGoalRed, kInk, 1);
                       } else if (outcome == analysis::ShotOutcome::kWide) {
                         draw_marker(im, c, Marker::kCross, 9, outcome_color(outcome), kInk, 1);
                       } else {
                         draw_marker(im, c, Marker::kCircle, 8, outcome_color(outcome), kInk, 1);
                       }
                     },
                     std::string(to_string(outcome))});
  }
  items.push_back(
      {[](cv::Mat& im, cv::Point c) { cv::line(im, c - cv::Point(14, 0), c + cv::Point(14, 0), kInk, 2, cv::LINE_AA); },
       "kick to where the ball ended"});
  items.push_back(
      {[](cv::Mat& im, cv::Point c) { dashed_line(im, c - cv::Point(0, 16), c + cv::Point(0, 16), kInk, 2, 6, 4); },
       "attacking-third boundary"});
  draw_legend(img, items, v.height_px - kLegendBandPx);
  return img;
}

cv::Mat zone_chart(const MatchData& m) {
  // Every zone a shot can have, attacking third first (its near zones before the others), then zones of other
  // texts found in the database.
  std::vector<std::string> zones;
  for (const Third third : {Third::kAttacking, Third::kMiddle, Third::kDefensive}) {
    for (const bool near : {true, false}) {
      if (near && third != Third::kAttacking) continue;
      for (const Lane lane : {Lane::kLeft, Lane::kCenter, Lane::kRight}) {
        zones.push_back(analysis::zone_name(analysis::Zone{third, lane, near}));
      }
    }
  }
  for (const auto& s : m.shots) {
    if (std::find(zones.begin(), zones.end(), s.zone) == zones.end()) zones.push_back(s.zone);
  }
  struct Counts {
    std::map<TeamColor, size_t> shots, goals;
    size_t total_shots = 0, total_goals = 0;
  };
  std::map<std::string, Counts> per_zone;
  size_t all_shots = 0, all_goals = 0;
  for (const auto& s : m.shots) {
    Counts& c = per_zone[s.zone];
    ++c.shots[s.team];
    ++c.total_shots;
    ++all_shots;
    if (is_goal(s.outcome)) {
      ++c.goals[s.team];
      ++c.total_goals;
      ++all_goals;
    }
  }
  constexpr int kRowPx = 62, kLabelPx = 250, kBarPx = 22;
  const int width = kFieldMapWidthPx;
  const int top = kTitleBandPx + 40;
  const int height = top + static_cast<int>(zones.size()) * kRowPx + 80 + kLegendBandPx;
  cv::Mat img(height, width, CV_8UC3, kWhite);
  draw_title(img, "Shots and goals per zone", match_subtitle(m.meta) + "; share of all shots / all goals");
  Axes a;
  a.area = cv::Rect(kLabelPx, top, width - kLabelPx - 260, static_cast<int>(zones.size()) * kRowPx);
  a.x0 = 0.0;
  a.x1 = 100.0;
  a.y0 = 0.0;
  a.y1 = 1.0;
  const auto ticks = nice_ticks(0.0, 100.0, 10);
  draw_axes(img, a, ticks, {}, "share of the match's shots or goals (%)", "");
  for (size_t z = 0; z < zones.size(); ++z) {
    const int y = top + static_cast<int>(z) * kRowPx;
    put_text(img, zones[z], {kLabelPx - 20, y + kRowPx / 2 + 8}, 0.72, kInk, 1, Align::kRight);
    if (z > 0) cv::line(img, {a.area.x, y}, {a.area.x + a.area.width, y}, kGrid, 1);
    const Counts c = per_zone.count(zones[z]) ? per_zone[zones[z]] : Counts{};
    for (int bar = 0; bar < 2; ++bar) {
      const bool goals = bar == 1;
      const size_t all = goals ? all_goals : all_shots;
      const int by = y + 7 + bar * (kBarPx + 5);
      double x = 0.0;
      for (TeamColor t : kTeams) {
        const size_t n = goals ? (c.goals.count(t) ? c.goals.at(t) : 0) : (c.shots.count(t) ? c.shots.at(t) : 0);
        if (n == 0 || all == 0) continue;
        const double w = 100.0 * static_cast<double>(n) / static_cast<double>(all);
        const cv::Rect r(cv::Point(a.px(x), by), cv::Point(a.px(x + w), by + kBarPx));
        cv::rectangle(img, r, team_color(t), cv::FILLED);
        cv::rectangle(img, r, goals ? kGoalRed : kInk, goals ? 3 : 1);
        x += w;
      }
      const size_t n = goals ? c.total_goals : c.total_shots;
      if (n == 0) {
        if (!goals) put_text(img, "-", {a.px(0.0) + 10, by + kBarPx + 6}, 0.6, kMuted);
        continue;
      }
      const double pct = all ? 100.0 * static_cast<double>(n) / static_cast<double>(all) : 0.0;
      const std::string label = (goals ? count_text(n, "goal", "goals") : count_text(n, "shot", "shots")) + " (" +
                                format_text("%.0f", pct) + "%)";
      put_text(img, label, {a.px(x) + 10, by + kBarPx - 4}, 0.6, goals ? kGoalRed : kInk);
    }
  }
  std::vector<LegendItem> items = {
      {[](cv::Mat& im, cv::Point c) {
         cv::rectangle(im, c - cv::Point(14, 9), c + cv::Point(14, 9), kBlueTeam, cv::FILLED);
       },
       "shots, " + m.meta.blue_team + " (blue)"},
      {[](cv::Mat& im, cv::Point c) {
         cv::rectangle(im, c - cv::Point(14, 9), c + cv::Point(14, 9), kYellowTeam, cv::FILLED);
         cv::rectangle(im, c - cv::Point(14, 9), c + cv::Point(14, 9), kInk, 1);
       },
       "shots, " + m.meta.yellow_team + " (yellow)"},
      {[](cv::Mat& im, cv::Point c) {
         cv::rectangle(im, c - cv::Point(14, 9), c + cv::Point(14, 9), kGrey, cv::FILLED);
         cv::rectangle(im, c - cv::Point(14, 9), c + cv::Point(14, 9), kGoalRed, 3);
       },
       "goals (lower bar, team colour inside)"}};
  draw_legend(img, items, height - kLegendBandPx);
  if (all_shots == 0) put_text(img, "no shots in this match", {a.area.x + 20, top + 40}, 0.9, kMuted, 1);
  return img;
}

namespace {
std::string cause_label(analysis::StartCause cause) {
  switch (cause) {
    case analysis::StartCause::kWon:
      return "ball won in play";
    case analysis::StartCause::kFreeKick:
      return "free kick";
    case analysis::StartCause::kKickOff:
      return "kick-off";
    case analysis::StartCause::kForceStart:
      return "force start";
    case analysis::StartCause::kPenalty:
      break;
  }
  return std::string(to_string(cause));
}
/// Unknown causes are drawn as won balls.
Marker cause_marker(const std::optional<analysis::StartCause>& cause) {
  if (cause == analysis::StartCause::kFreeKick) return Marker::kSquare;
  if (cause == analysis::StartCause::kKickOff) return Marker::kDiamond;
  if (cause == analysis::StartCause::kPenalty) return Marker::kTriangle;
  if (cause == analysis::StartCause::kForceStart) return Marker::kCross;
  return Marker::kCircle;  // won
}
}  // namespace

cv::Mat attack_start_map(const MatchData& m, TeamColor team) {
  const FieldView v = make_field_view(m.meta.field);
  cv::Mat img = field_canvas(v, true);
  size_t n = 0;
  for (const auto& a : m.attack_starts) {
    if (a.team != team) continue;
    ++n;
    team_marker(img, to_cv(v.to_px(a.pos_m)), cause_marker(a.cause), 12, team);
  }
  draw_title(img,
             "Attack starts: " + team_name(m.meta, team) + " (" + team_label(team) + "), " +
                 count_text(n, "attacking possession phase", "attacking possession phases"),
             match_subtitle(m.meta) + "; field frame, both halves");
  if (n == 0)
    put_text(img, "no attack starts for this team", to_cv(v.to_px({0.0, 0.6})), 1.0, kWhite, 2, Align::kCenter);
  std::vector<LegendItem> items;
  // The legend's order (not the enum's): the open-play cause first, then restarts from the most frequent.
  for (const analysis::StartCause c :
       {analysis::StartCause::kWon, analysis::StartCause::kFreeKick, analysis::StartCause::kKickOff,
        analysis::StartCause::kPenalty, analysis::StartCause::kForceStart}) {
    const Marker shape = cause_marker(c);
    items.push_back({[shape, team](cv::Mat& im, cv::Point p) { team_marker(im, p, shape, 11, team); }, cause_label(c)});
  }
  items.push_back(
      {[](cv::Mat& im, cv::Point c) { dashed_line(im, c - cv::Point(0, 16), c + cv::Point(0, 16), kInk, 2, 6, 4); },
       "third boundary"});
  draw_legend(img, items, v.height_px - kLegendBandPx);
  return img;
}

namespace {
/// Display x of a defending team's offside line: yellow is drawn defending the goal at -x, blue at +x.
double display_x(TeamColor defending, double line_x_m) {
  return defending == TeamColor::kYellow ? -line_x_m : line_x_m;
}
std::vector<double> lines_of(const MatchData& m, TeamColor defending) {
  std::vector<double> v;
  for (const auto& s : m.offside_samples) {
    if (s.defending == defending) v.push_back(s.line_x_m);
  }
  return v;
}
double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}
}  // namespace

cv::Mat offside_map(const MatchData& m) {
  const FieldView v = make_field_view(m.meta.field);
  cv::Mat img = field_canvas(v, false);
  const Rect play = v.field.playing_area();
  for (TeamColor t : kTeams) {
    const auto lines = lines_of(m, t);
    if (lines.empty()) continue;
    const double q1 = display_x(t, quantile(lines, 0.25)), q3 = display_x(t, quantile(lines, 0.75));
    cv::Mat overlay = img.clone();
    cv::rectangle(overlay, to_cv(v.to_px({std::min(q1, q3), play.min_m.y()})),
                  to_cv(v.to_px({std::max(q1, q3), play.max_m.y()})), team_color(t), cv::FILLED);
    cv::addWeighted(overlay, 0.35, img, 0.65, 0.0, img);
  }
  draw_field_lines(img, v);
  int label_row = 0;
  for (TeamColor t : kTeams) {
    const auto lines = lines_of(m, t);
    if (lines.empty()) continue;
    const double avg = mean(lines);
    const double x = display_x(t, avg);
    const cv::Point a = to_cv(v.to_px({x, play.min_m.y()})), b = to_cv(v.to_px({x, play.max_m.y()}));
    cv::line(img, a, b, kInk, 8, cv::LINE_AA);
    cv::line(img, a, b, team_color(t), 4, cv::LINE_AA);
    const std::string label = team_name(m.meta, t) + ": average " + format_text("%.2f", avg) + " m";
    const cv::Point org = to_cv(v.to_px({x, play.max_m.y() - 0.35 - 0.35 * label_row}));
    const Align align = t == TeamColor::kBlue ? Align::kLeft : Align::kRight;
    const cv::Point shifted = org + cv::Point(t == TeamColor::kBlue ? 12 : -12, 0);
    put_text(img, label, shifted, 0.8, kInk, 5, align);
    put_text(img, label, shifted, 0.8, kWhite, 2, align);
    ++label_row;
  }
  draw_title(img, "Offside line: average and interquartile range per defending team",
             match_subtitle(m.meta) + "; orientation normalised: yellow defends the left goal, blue the right");
  if (m.offside_samples.empty()) {
    put_text(img, "no offside-line samples in this match", to_cv(v.to_px({0.0, 0.6})), 1.0, kWhite, 2, Align::kCenter);
  }
  std::vector<LegendItem> items;
  for (TeamColor t : kTeams) {
    items.push_back({[t](cv::Mat& im, cv::Point c) {
                       cv::line(im, c - cv::Point(0, 16), c + cv::Point(0, 16), kInk, 8, cv::LINE_AA);
                       cv::line(im, c - cv::Point(0, 16), c + cv::Point(0, 16), team_color(t), 4, cv::LINE_AA);
                     },
                     team_name(m.meta, t) + " defending: average line"});
    items.push_back({[t](cv::Mat& im, cv::Point c) {
                       cv::rectangle(im, c - cv::Point(14, 12), c + cv::Point(14, 12), team_color(t), cv::FILLED);
                       cv::rectangle(im, c - cv::Point(14, 12), c + cv::Point(14, 12), kInk, 1);
                     },
                     "middle half of the samples"});
  }
  draw_legend(img, items, v.height_px - kLegendBandPx);
  return img;
}

cv::Mat offside_histogram(const MatchData& m) {
  constexpr int kWidth = 1600, kHeight = 760;
  cv::Mat img(kHeight, kWidth, CV_8UC3, kWhite);
  draw_title(img, "Offside line distribution per defending team", match_subtitle(m.meta) + "; sampled in running play");
  const double half = m.meta.field.half_length();
  constexpr double kBin_m = 0.25;
  const int bins = static_cast<int>(std::ceil(2.0 * half / kBin_m));
  std::map<TeamColor, std::vector<double>> share;
  double y_max = 0.0;
  for (TeamColor t : kTeams) {
    const auto lines = lines_of(m, t);
    std::vector<double> h(static_cast<size_t>(bins), 0.0);
    for (double x : lines) {
      const int b = std::clamp(static_cast<int>(std::floor((x + half) / kBin_m)), 0, bins - 1);
      h[static_cast<size_t>(b)] += 1.0;
    }
    for (double& c : h) {
      c = lines.empty() ? 0.0 : 100.0 * c / static_cast<double>(lines.size());
      y_max = std::max(y_max, c);
    }
    share[t] = std::move(h);
  }
  Axes a;
  a.area = cv::Rect(140, kTitleBandPx + 30, kWidth - 190, kHeight - kTitleBandPx - 30 - 100 - kLegendBandPx + 20);
  a.x0 = -half;
  a.x1 = half;
  a.y0 = 0.0;
  const auto y_ticks = covering_ticks(0.0, std::max(5.0, y_max * 1.05), 6);
  a.y1 = y_ticks.back();
  // From the rearmost line seen (or the centre line) to the goal line: lines behind the centre are rare.
  double lo = 0.0;
  for (const auto& s : m.offside_samples) lo = std::min(lo, s.line_x_m);
  a.x0 = std::max(-half, std::floor(lo / 0.5) * 0.5 - 0.5);
  draw_axes(img, a, nice_ticks(a.x0, half, 12), y_ticks,
            "offside line (m from the centre line towards the defended goal)", "share of samples (%)");
  // Defense area starts and the centre line, for orientation.
  const double d = half - m.meta.field.defense_depth_m;
  dashed_line(img, a.pt(0.0, a.y0), a.pt(0.0, a.y1), kMuted, 1, 8, 6);
  dashed_line(img, a.pt(d, a.y0), a.pt(d, a.y1), kMuted, 1, 8, 6);
  put_text(img, "defense area", a.pt(d, a.y1) + cv::Point(6, 24), 0.55, kMuted);
  int k = 0;
  for (TeamColor t : kTeams) {
    const auto& h = share[t];
    for (int b = 0; b < bins; ++b) {
      if (h[static_cast<size_t>(b)] <= 0.0 || -half + (b + 1) * kBin_m <= a.x0) continue;
      const double x0 = -half + b * kBin_m + (k == 0 ? 0.02 : 0.5 * kBin_m);
      const double x1 = -half + b * kBin_m + (k == 0 ? 0.5 * kBin_m : kBin_m - 0.02);
      const cv::Rect r(a.pt(x0, h[static_cast<size_t>(b)]), a.pt(x1, 0.0));
      cv::rectangle(img, r, team_color(t), cv::FILLED);
      cv::rectangle(img, r, kInk, 1);
    }
    const auto lines = lines_of(m, t);
    if (!lines.empty()) {
      const double avg = mean(lines);
      cv::line(img, a.pt(avg, a.y0), a.pt(avg, a.y1), kInk, 4, cv::LINE_AA);
      cv::line(img, a.pt(avg, a.y0), a.pt(avg, a.y1), team_color(t), 2, cv::LINE_AA);
    }
    ++k;
  }
  if (m.offside_samples.empty())
    put_text(img, "no offside-line samples", a.pt(-half * 0.3, a.y1 * 0.5), 1.0, kMuted, 2);
  std::vector<LegendItem> items;
  for (TeamColor t : kTeams) {
    const auto lines = lines_of(m, t);
    items.push_back({[t](cv::Mat& im, cv::Point c) {
                       cv::rectangle(im, c - cv::Point(12, 12), c + cv::Point(12, 12), team_color(t), cv::FILLED);
                       cv::rectangle(im, c - cv::Point(12, 12), c + cv::Point(12, 12), kInk, 1);
                     },
                     team_name(m.meta, t) + " defending: " + std::to_string(lines.size()) + " samples, average " +
                         format_text("%.2f", mean(lines)) + " m (vertical line)"});
  }
  draw_legend(img, items, kHeight - kLegendBandPx + 20);
  return img;
}

cv::Mat possession_timeline(const MatchData& m) {
  constexpr int kWidth = 1600, kHeight = 530;
  cv::Mat img(kHeight, kWidth, CV_8UC3, kWhite);
  const double t0 = m.meta.t_start_s;
  const double dur_min = std::max(m.meta.duration_s, 1.0) / 60.0;
  std::map<TeamColor, double> held_s;
  for (const auto& p : m.possessions) held_s[p.team] += p.t_end_s - p.t_start_s;
  const double total_s = std::max(m.meta.duration_s, 1e-9);
  draw_title(img, "Possession over the match", match_subtitle(m.meta));
  Axes a;
  a.area = cv::Rect(140, kTitleBandPx + 60, kWidth - 190, 140);
  a.x0 = 0.0;
  a.x1 = dur_min;
  a.y0 = 0.0;
  a.y1 = 1.0;
  cv::rectangle(img, a.area, cv::Scalar(245, 245, 245), cv::FILLED);
  for (const auto& p : m.possessions) {
    const double x0 = (p.t_start_s - t0) / 60.0, x1 = (p.t_end_s - t0) / 60.0;
    const cv::Rect r(a.pt(x0, 0.92), a.pt(x1, 0.08));
    cv::rectangle(img, r, team_color(p.team), cv::FILLED);
    if (p.team == TeamColor::kYellow && r.width > 2) cv::rectangle(img, r, kInk, 1);
  }
  draw_axes(img, a, nice_ticks(0.0, dur_min, 12), {}, "match time (min)", "");
  put_text(img, "ball held", {a.area.x - 14, a.area.y + a.area.height / 2 + 8}, 0.65, kInk, 1, Align::kRight);
  for (const auto& g : m.goals) {
    const cv::Point c = a.pt((g.t_s - t0) / 60.0, 1.0) - cv::Point(0, 22);
    cv::line(img, c, a.pt((g.t_s - t0) / 60.0, 0.0), kGoalRed, 2, cv::LINE_AA);
    draw_marker(img, c, Marker::kStar, 11, g.revoked ? kGrey : kGoalRed, team_color(g.team), 3);
  }
  std::vector<LegendItem> items;
  for (TeamColor t : kTeams) {
    items.push_back({[t](cv::Mat& im, cv::Point c) {
                       cv::rectangle(im, c - cv::Point(14, 10), c + cv::Point(14, 10), team_color(t), cv::FILLED);
                       cv::rectangle(im, c - cv::Point(14, 10), c + cv::Point(14, 10), kInk, 1);
                     },
                     team_name(m.meta, t) + " " + format_text("%.0f", 100.0 * held_s[t] / total_s) + "% of the time"});
  }
  items.push_back({[](cv::Mat& im, cv::Point c) {
                     cv::rectangle(im, c - cv::Point(14, 10), c + cv::Point(14, 10), cv::Scalar(245, 245, 245),
                                   cv::FILLED);
                     cv::rectangle(im, c - cv::Point(14, 10), c + cv::Point(14, 10), kInk, 1);
                   },
                   "nobody / stoppage"});
  items.push_back({[](cv::Mat& im, cv::Point c) { draw_marker(im, c, Marker::kStar, 11, kGoalRed, kInk, 2); },
                   "goal (ring: scoring team)"});
  draw_legend(img, items, kHeight - kLegendBandPx);
  return img;
}

namespace {

// Phase colours by command group (BGR); the groups of kickscope::analysis::CommandGroup.
const PhaseStyle kPhaseStyles[] = {
    {"running", cv::Scalar(80, 175, 76)},        {"stop", cv::Scalar(0, 165, 255)},
    {"halt", cv::Scalar(60, 60, 200)},           {"halt (robot substitution)", cv::Scalar(160, 60, 140)},
    {"ball placement", cv::Scalar(200, 190, 0)}, {"free kick (and play after)", cv::Scalar(150, 220, 150)},
    {"kick-off", cv::Scalar(230, 160, 80)},      {"penalty", cv::Scalar(200, 80, 230)},
    {"timeout", cv::Scalar(150, 150, 150)},
};

/// Index into kPhaseStyles; a goal command and an unknown one are drawn as a stop.
size_t phase_style(const PhaseRow& p) {
  if (!p.command) return 1;
  switch (*p.command) {
    case Command::kNormalStart:
    case Command::kForceStart:
      return 0;
    case Command::kHalt:
      return p.robot_substitution ? 3 : 2;
    case Command::kBallPlacementYellow:
    case Command::kBallPlacementBlue:
      return 4;
    case Command::kDirectFreeYellow:
    case Command::kDirectFreeBlue:
    case Command::kIndirectFreeYellow:
    case Command::kIndirectFreeBlue:
      return 5;
    case Command::kPrepareKickoffYellow:
    case Command::kPrepareKickoffBlue:
      return 6;
    case Command::kPreparePenaltyYellow:
    case Command::kPreparePenaltyBlue:
      return 7;
    case Command::kTimeoutYellow:
    case Command::kTimeoutBlue:
      return 8;
    case Command::kStop:
    case Command::kGoalYellow:
    case Command::kGoalBlue:
      break;
  }
  return 1;
}

}  // namespace

const PhaseStyle& phase_group(const PhaseRow& phase) {
  return kPhaseStyles[phase_style(phase)];
}

cv::Mat phase_timeline(const MatchData& m) {
  constexpr int kWidth = 1600, kHeight = 540;
  cv::Mat img(kHeight, kWidth, CV_8UC3, kWhite);
  draw_title(img, "Game phases (referee commands)", match_subtitle(m.meta));
  if (m.phases.empty()) return img;
  const double t0 = m.phases.front().start_t_s;
  const double t1 = m.phases.back().start_t_s + m.phases.back().duration_s;
  const double dur_min = std::max(t1 - t0, 1.0) / 60.0;
  Axes a;
  a.area = cv::Rect(170, kTitleBandPx + 60, kWidth - 220, 190);
  a.x0 = 0.0;
  a.x1 = dur_min;
  a.y0 = 0.0;
  a.y1 = 2.0;
  cv::rectangle(img, a.area, cv::Scalar(245, 245, 245), cv::FILLED);
  std::array<double, std::size(kPhaseStyles)> time_s{};
  // Stage bands (consecutive phases of one stage), alternately shaded, named where there is room.
  struct Band {
    std::string stage;
    double x0, x1;
  };
  std::vector<Band> bands;
  for (const auto& p : m.phases) {
    const size_t k = phase_style(p);
    time_s[k] += p.duration_s;
    const double x0 = (p.start_t_s - t0) / 60.0, x1 = (p.start_t_s + p.duration_s - t0) / 60.0;
    cv::rectangle(img, cv::Rect(a.pt(x0, 1.9), a.pt(x1, 1.1)), kPhaseStyles[k].color, cv::FILLED);
    if (bands.empty() || bands.back().stage != p.stage) bands.push_back({p.stage, x0, x1});
    bands.back().x1 = x1;
  }
  for (size_t i = 0; i < bands.size(); ++i) {
    const Band& b = bands[i];
    const cv::Rect r(a.pt(b.x0, 0.95), a.pt(b.x1, 0.15));
    cv::rectangle(img, r, i % 2 ? cv::Scalar(215, 215, 215) : cv::Scalar(235, 235, 235), cv::FILLED);
    std::string name = b.stage;
    for (const char* prefix : {"NORMAL_", "EXTRA_"}) {
      if (name.rfind(prefix, 0) == 0 && std::string(prefix) == "NORMAL_") name = name.substr(7);
    }
    if (r.width >= 14 * static_cast<int>(name.size())) {
      put_text(img, name, {r.x + r.width / 2, a.py(0.55) + 7}, 0.5, kInk, 1, Align::kCenter);
    }
  }
  draw_axes(img, a, nice_ticks(0.0, dur_min, 12), {}, "log time (min)", "");
  put_text(img, "command", {a.area.x - 14, a.py(1.5) + 8}, 0.65, kInk, 1, Align::kRight);
  put_text(img, "stage", {a.area.x - 14, a.py(0.55) + 8}, 0.65, kInk, 1, Align::kRight);
  const double total = std::max(t1 - t0, 1e-9);
  std::vector<LegendItem> items;
  for (size_t k = 0; k < std::size(kPhaseStyles); ++k) {
    if (time_s[k] <= 0.0) continue;
    const cv::Scalar color = kPhaseStyles[k].color;
    items.push_back({[color](cv::Mat& im, cv::Point c) {
                       cv::rectangle(im, c - cv::Point(14, 10), c + cv::Point(14, 10), color, cv::FILLED);
                       cv::rectangle(im, c - cv::Point(14, 10), c + cv::Point(14, 10), kInk, 1);
                     },
                     std::string(kPhaseStyles[k].label) + " " + format_text("%.0f", 100.0 * time_s[k] / total) + "%"});
  }
  draw_legend(img, items, kHeight - kLegendBandPx);
  return img;
}

cv::Mat ball_heatmap(const MatchData& m) {
  const FieldView v = make_field_view(m.meta.field);
  cv::Mat img = field_canvas(v, false);
  const Rect wall = v.field.wall_area();
  constexpr double kCell_m = 0.25;
  const int nx = static_cast<int>(std::ceil((wall.max_m.x() - wall.min_m.x()) / kCell_m));
  const int ny = static_cast<int>(std::ceil((wall.max_m.y() - wall.min_m.y()) / kCell_m));
  std::vector<double> dwell_s(static_cast<size_t>(nx * ny), 0.0);
  // Each sample stands for the time to the next one (capped: gaps in the track are not dwell time).
  for (size_t i = 0; i + 1 < m.ball.size(); ++i) {
    const double dt = std::min(m.ball[i + 1].t_s - m.ball[i].t_s, 0.5);
    const Vec2& p = m.ball[i].pos_m;
    const int cx = static_cast<int>(std::floor((p.x() - wall.min_m.x()) / kCell_m));
    const int cy = static_cast<int>(std::floor((p.y() - wall.min_m.y()) / kCell_m));
    if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) continue;
    dwell_s[static_cast<size_t>(cy * nx + cx)] += dt;
  }
  const double max_s = *std::max_element(dwell_s.begin(), dwell_s.end());
  const cv::Rect wall_px(to_cv(v.to_px({wall.min_m.x(), wall.max_m.y()})),
                         to_cv(v.to_px({wall.max_m.x(), wall.min_m.y()})));
  cv::Mat lut_in(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) lut_in.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
  cv::Mat lut;
  cv::applyColorMap(lut_in, lut, cv::COLORMAP_INFERNO);
  auto color_of = [&](double frac) {
    const int i = std::clamp(static_cast<int>(std::lround(frac * 255.0)), 0, 255);
    const cv::Vec3b c = lut.at<cv::Vec3b>(0, i);
    return cv::Scalar(c[0], c[1], c[2]);
  };
  if (max_s > 0.0) {
    for (int cy = 0; cy < ny; ++cy) {
      for (int cx = 0; cx < nx; ++cx) {
        const double d = dwell_s[static_cast<size_t>(cy * nx + cx)];
        if (d <= 0.0) continue;
        // Square-root scale so that cells crossed briefly remain visible next to the kick-off spot.
        const double frac = 0.15 + 0.85 * std::sqrt(d / max_s);
        const Vec2 lo(wall.min_m.x() + cx * kCell_m, wall.min_m.y() + cy * kCell_m);
        const cv::Rect cell(to_cv(v.to_px({lo.x(), lo.y() + kCell_m})), to_cv(v.to_px({lo.x() + kCell_m, lo.y()})));
        cv::rectangle(img, cell & wall_px, color_of(frac), cv::FILLED);
      }
    }
  }
  draw_field_lines(img, v);
  draw_title(
      img, "Ball position heatmap (" + std::to_string(m.ball.size()) + " tracked ball samples)",
      match_subtitle(m.meta) + "; " + format_text("%.2f", kCell_m) + " m cells, every tracked sample (stoppages too)");
  if (m.ball.empty())
    put_text(img, "no ball track in this match", to_cv(v.to_px({0.0, 0.6})), 1.0, kWhite, 2, Align::kCenter);
  // Colour bar legend.
  const int top = v.height_px - kLegendBandPx + 20;
  const int x0 = kFieldMarginPx + 420, x1 = v.width_px - kFieldMarginPx - 120;
  put_text(img, "time the ball spent in a cell:", {kFieldMarginPx, top + 22}, 0.72, kInk);
  for (int x = x0; x < x1; ++x) {
    const double frac = static_cast<double>(x - x0) / (x1 - x0);
    cv::line(img, {x, top}, {x, top + 30}, color_of(0.15 + 0.85 * frac), 1);
  }
  cv::rectangle(img, {x0, top}, {x1, top + 30}, kInk, 1);
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const int x = x0 + static_cast<int>(std::lround(f * (x1 - x0)));
    cv::line(img, {x, top + 30}, {x, top + 38}, kInk, 2);
    put_text(img, format_text("%.1f s", f * f * max_s), {x, top + 64}, 0.6, kInk, 1, Align::kCenter);
  }
  return img;
}

cv::Mat velocity_plot(const MatchData& m, const VelocityRobot& r) {
  constexpr int kWidth = 1600, kPlotPx = 260, kGapPx = 110;
  const int n_axes = static_cast<int>(r.axes.size());
  const int height = kTitleBandPx + 30 + n_axes * (kPlotPx + kGapPx) + kLegendBandPx - 40;
  cv::Mat img(height, kWidth, CV_8UC3, kWhite);
  const cv::Scalar palette[] = {kInk, kBlueTeam, kOrange, cv::Scalar(160, 60, 160), cv::Scalar(60, 160, 60)};
  const double t0 = r.t_s.empty() ? 0.0 : r.t_s.front();
  const double t1 = r.t_s.empty() ? 1.0 : std::max(r.t_s.back(), t0 + 1e-3);
  draw_title(img,
             "Velocity tracking: " + team_name(m.meta, r.team) + " (" + team_label(r.team) + ") robot " +
                 std::to_string(r.robot_id),
             match_subtitle(m.meta) + "; " + std::to_string(r.t_s.size()) + " samples");
  std::vector<std::string> legend_names;
  for (int k = 0; k < n_axes; ++k) {
    const VelocityAxis& ax = r.axes[static_cast<size_t>(k)];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& s : ax.values) {
      for (double x : s) {
        if (std::isfinite(x)) {
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
      }
    }
    if (!std::isfinite(lo)) lo = -1.0, hi = 1.0;
    if (hi - lo < 1e-6) lo -= 0.5, hi += 0.5;
    const double pad = 0.08 * (hi - lo);
    Axes a;
    a.area = cv::Rect(170, kTitleBandPx + 30 + k * (kPlotPx + kGapPx), kWidth - 220, kPlotPx);
    a.x0 = 0.0;
    a.x1 = t1 - t0;
    const auto y_ticks = nice_ticks(lo - pad, hi + pad, 5);
    a.y0 = std::min(lo - pad, y_ticks.front());
    a.y1 = std::max(hi + pad, y_ticks.back());
    draw_axes(img, a, nice_ticks(a.x0, a.x1, 10), y_ticks, "time since the robot's first sample (s)",
              ax.name + (ax.unit.empty() ? "" : " (" + ax.unit + ")"));
    cv::Mat plot = img(a.area);
    for (size_t s = 0; s < ax.values.size(); ++s) {
      std::vector<cv::Point> pts;
      auto flush = [&] {
        if (pts.size() > 1)
          cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, false, palette[s % 5], s == 0 ? 3 : 2,
                        cv::LINE_AA);
        pts.clear();
      };
      for (size_t i = 0; i < r.t_s.size(); ++i) {
        const double y = ax.values[s][i];
        if (!std::isfinite(y)) {
          flush();
          continue;
        }
        pts.push_back(a.pt(r.t_s[i] - t0, y));
      }
      flush();
      if (std::find(legend_names.begin(), legend_names.end(), ax.series_names[s]) == legend_names.end()) {
        legend_names.push_back(ax.series_names[s]);
      }
    }
    (void)plot;
  }
  std::vector<LegendItem> items;
  for (size_t s = 0; s < legend_names.size(); ++s) {
    const cv::Scalar c = palette[s % 5];
    const std::string& n = legend_names[s];
    const std::string label = n == "cmd"                                          ? "commanded"
                              : (n == "meas" || n == "measured" || n == "vision") ? "measured (" + n + ")"
                                                                                  : n;
    items.push_back({[c, s](cv::Mat& im, cv::Point p) {
                       cv::line(im, p - cv::Point(16, 0), p + cv::Point(16, 0), c, s == 0 ? 3 : 2, cv::LINE_AA);
                     },
                     label});
  }
  draw_legend(img, items, height - kLegendBandPx + 20);
  return img;
}

cv::Mat velocity_metrics_chart(const MatchData& m) {
  // Rows: (team, robot, reference, signal); columns: the axes.
  struct Key {
    TeamColor team;
    int64_t robot;
    std::string reference, signal;
    bool operator<(const Key& o) const {
      return std::tie(team, robot, reference, signal) < std::tie(o.team, o.robot, o.reference, o.signal);
    }
  };
  const std::vector<std::string> axes = {"forward", "left", "angular"};
  std::map<Key, std::map<std::string, const VelocityMetricRow*>> rows;
  std::map<std::string, double> max_rmse;
  for (const auto& r : m.velocity_metrics) {
    rows[{r.team, r.robot_id, r.reference, r.signal}][r.axis] = &r;
    if (std::isfinite(r.rmse)) max_rmse[r.axis] = std::max(max_rmse[r.axis], r.rmse);
  }
  constexpr int kRowPx = 40, kLabelPx = 420, kWidth = 1600;
  const int col_px = (kWidth - kLabelPx - kFieldMarginPx) / static_cast<int>(axes.size());
  const int top = kTitleBandPx + 50;
  const int height = top + static_cast<int>(rows.size()) * kRowPx + 30 + kLegendBandPx;
  cv::Mat img(height, kWidth, CV_8UC3, kWhite);
  draw_title(img, "Velocity tracking: RMSE, dead time and response per robot and axis",
             match_subtitle(m.meta) + "; from the velocity analysis (velocity_tracking)");
  for (size_t a = 0; a < axes.size(); ++a) {
    const int x = kLabelPx + static_cast<int>(a) * col_px;
    const std::string unit = axes[a] == "angular" ? "rad/s" : "m/s";
    put_text(img, axes[a] + " RMSE (" + unit + ")", {x + 10, top - 16}, 0.72, kInk, 1);
    cv::line(img, {x, top - 6}, {x, top + static_cast<int>(rows.size()) * kRowPx}, kInk, 1);
  }
  int i = 0;
  for (const auto& [key, by_axis] : rows) {
    const int y = top + i * kRowPx;
    if (i % 2 == 1)
      cv::rectangle(img, {kFieldMarginPx, y}, {kWidth - kFieldMarginPx, y + kRowPx}, cv::Scalar(246, 246, 246),
                    cv::FILLED);
    team_marker(img, {kFieldMarginPx + 14, y + kRowPx / 2}, Marker::kCircle, 9, key.team);
    put_text(img, "robot " + std::to_string(key.robot) + ": " + key.signal + " vs " + key.reference,
             {kFieldMarginPx + 34, y + kRowPx / 2 + 8}, 0.65, kInk);
    for (size_t a = 0; a < axes.size(); ++a) {
      const auto it = by_axis.find(axes[a]);
      const int x = kLabelPx + static_cast<int>(a) * col_px;
      if (it == by_axis.end() || !std::isfinite(it->second->rmse)) {
        put_text(img, "-", {x + 10, y + kRowPx / 2 + 8}, 0.65, kMuted);
        continue;
      }
      const VelocityMetricRow& r = *it->second;
      const double full = max_rmse[axes[a]] > 0.0 ? max_rmse[axes[a]] : 1.0;
      const int w = static_cast<int>(std::lround((col_px - 260) * r.rmse / full));
      cv::rectangle(img, {x + 1, y + 8}, {x + 1 + std::max(w, 1), y + kRowPx - 8}, team_color(key.team), cv::FILLED);
      if (key.team == TeamColor::kYellow)
        cv::rectangle(img, {x + 1, y + 8}, {x + 1 + std::max(w, 1), y + kRowPx - 8}, kInk, 1);
      std::string label = format_text("%.3f", r.rmse);
      // (Against vision as the reference, the firmware rows' dead time is the vision delay.)
      const char* dead = key.reference == "vision" ? ", vision delay " : ", dead ";
      if (std::isfinite(r.dead_time_s)) {
        label += dead + format_text("%.0f", 1000.0 * r.dead_time_s);
        if (std::isfinite(r.response_s)) label += " + " + format_text("%.0f", 1000.0 * r.response_s);
        label += " ms";
      } else if (!r.dead_time_reason.empty()) {
        label += std::string(dead) + "n/a";
      }
      put_text(img, label, {x + 8 + std::max(w, 1), y + kRowPx / 2 + 7}, 0.55, kInk);
    }
    ++i;
  }
  std::vector<LegendItem> items = {team_item(m.meta, TeamColor::kBlue),
                                   team_item(m.meta, TeamColor::kYellow),
                                   {[](cv::Mat& im, cv::Point c) {
                                      cv::rectangle(im, c - cv::Point(14, 8), c + cv::Point(14, 8), kGrey, cv::FILLED);
                                    },
                                    "bar: RMSE (scaled per axis); dead D + R ms: dead time + response; vision delay: "
                                    "behind the IMU; n/a: see the table"}};
  draw_legend(img, items, height - kLegendBandPx);
  return img;
}

}  // namespace kickscope::reports::detail
