// Builds the replay block of a match's section in index.html from the match database (see replay.h).
#include "replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "canvas.h"
#include "figures.h"
#include "kickscope/core/text.h"

namespace kickscope::reports::detail {
namespace {

using Json = nlohmann::ordered_json;

/// An object's sample within this of a frame's time is its position in that frame (the import writes every object
/// of a tracked frame at the frame's time).
constexpr double kSameTime_s = 1e-3;
/// An object's position at a frame time between two of its samples at most this far apart is interpolated between
/// them (sources that sample each object at its own times); farther apart, the object is absent from the frame.
constexpr double kBridge_s = 0.2;
/// Frames farther apart than this, or than 2.5 times their usual spacing if that is more, bound a gap: the replay
/// shows nothing between them and the scrubber marks it.
constexpr double kMinGap_s = 0.25;
/// How long a pass that nobody received is drawn (its kick direction), s.
constexpr double kUnreceivedPassShown_s = 1.0;
/// Width of the field canvas, px (its height follows the field's aspect).
constexpr int kCanvasWidthPx = 1000;

struct Sample {
  double t_s = 0.0;  ///< from the match start
  Vec2 pos_m = Vec2::Zero();
};

/// An object of tracked_samples: the ball (rank 0), a yellow (1) or a blue (2) robot, another object text (3).
struct ObjectKey {
  int rank = 0;
  std::string object;
  int64_t id = -1;  ///< -1 for the ball (robot_id NULL)
  bool operator<(const ObjectKey& o) const { return std::tie(rank, object, id) < std::tie(o.rank, o.object, o.id); }
};
using Samples = std::map<ObjectKey, std::vector<Sample>>;

struct Frames {
  std::vector<double> t_s;                ///< from the match start, ascending
  double spacing_s = 1.0 / kReplayMaxHz;  ///< the median spacing
  double gap_s = kMinGap_s;
};

/// One element of the timeline strip.
struct Entry {
  std::string event;  ///< data-event; also the row
  double t_s = 0.0;
  double t_end_s = std::numeric_limits<double>::quiet_NaN();  ///< drawn as a bar up to here when finite
  std::string classes;
  std::string color;  ///< background, when not the classes'
  std::string title;
};

double to_ms(double v_s) {
  return std::round(v_s * 1000.0) / 1000.0;
}

int64_t to_mm(double v_m) {
  return std::llround(v_m * 1000.0);
}

/// "m:ss.s" of seconds from the match start.
std::string clock_text(double t_s) {
  const long long tenths = std::llround(std::max(0.0, t_s) * 10.0);
  return format_text("%lld:%02lld.%lld", tenths / 600, tenths % 600 / 10, tenths % 10);
}

std::string css_color(const cv::Scalar& bgr) {
  return format_text("#%02x%02x%02x", static_cast<unsigned>(bgr[2]), static_cast<unsigned>(bgr[1]),
                     static_cast<unsigned>(bgr[0]));
}

std::string team_text(const MatchMeta& meta, TeamColor t) {
  return team_name(meta, t) + " (" + team_label(t) + ")";
}

std::string team_class(TeamColor t) {
  return std::string(" rp-") + team_label(t);
}

Status require_columns(const analysis::Connection& db, const std::string& table,
                       std::initializer_list<const char*> want) {
  const auto have = db.columns(table);
  std::string missing;
  for (const char* w : want) {
    if (std::find(have.begin(), have.end(), w) == have.end()) missing += (missing.empty() ? "" : ", ") + std::string(w);
  }
  if (missing.empty()) return Ok{};
  return Error{db.path() + ": table " + table + " has no column " + missing};
}

Result<Samples> load_samples(const analysis::Connection& db, const MatchMeta& meta) {
  Samples out;
  if (!db.has_table("tracked_samples")) return out;
  if (Status s = require_columns(db, "tracked_samples", {"match_id", "t_s", "object", "robot_id", "x_m", "y_m"}); !s) {
    return s.error();
  }
  auto q = db.prepare("SELECT object, robot_id, t_s, x_m, y_m FROM tracked_samples WHERE match_id = " +
                      std::to_string(meta.id) + " ORDER BY t_s, object, robot_id");
  if (!q) return q.error();
  while (q->next()) {
    ObjectKey k;
    k.object = q->text(0);
    k.rank = k.object == "ball" ? 0 : k.object == "yellow" ? 1 : k.object == "blue" ? 2 : 3;
    k.id = q->is_null(1) ? -1 : q->integer(1);
    out[k].push_back({q->real(2) - meta.t_start_s, Vec2(q->real(3), q->real(4))});
  }
  if (Status s = q->status(); !s) return s.error();
  return out;
}

/// The frame times: every sample time, thinned so that frames lie at least 0.75 / kReplayMaxHz apart.
Frames pick_frames(const Samples& samples) {
  std::vector<double> all;
  for (const auto& [key, v] : samples) {
    for (const auto& s : v) all.push_back(s.t_s);
  }
  std::sort(all.begin(), all.end());
  Frames f;
  const double min_spacing_s = 0.75 / kReplayMaxHz;
  for (double t : all) {
    if (f.t_s.empty() || t >= f.t_s.back() + min_spacing_s - 1e-9) f.t_s.push_back(t);
  }
  std::vector<double> d;
  for (size_t i = 0; i + 1 < f.t_s.size(); ++i) d.push_back(f.t_s[i + 1] - f.t_s[i]);
  if (!d.empty()) {
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    f.spacing_s = d[d.size() / 2];
  }
  f.gap_s = std::max(kMinGap_s, 2.5 * f.spacing_s);
  return f;
}

/// An object's position in each frame: its sample at the frame's time, else between its samples around it when
/// they are at most kBridge_s apart, else none.
std::vector<std::optional<Vec2>> at_frames(const std::vector<Sample>& s, const std::vector<double>& frames) {
  std::vector<std::optional<Vec2>> out(frames.size());
  size_t j = 0;
  for (size_t i = 0; i < frames.size() && !s.empty(); ++i) {
    const double t = frames[i];
    while (j + 1 < s.size() && s[j + 1].t_s <= t + kSameTime_s) ++j;
    const Sample& a = s[j];
    if (std::abs(a.t_s - t) <= kSameTime_s) {
      out[i] = a.pos_m;
      continue;
    }
    if (a.t_s > t || j + 1 >= s.size()) continue;
    const Sample& b = s[j + 1];
    if (b.t_s - a.t_s > kBridge_s) continue;
    out[i] = a.pos_m + (b.pos_m - a.pos_m) * ((t - a.t_s) / (b.t_s - a.t_s));
  }
  return out;
}

/// Each object with its runs of consecutive frames: [first frame index, x0_mm, y0_mm, x1_mm, y1_mm, ...].
Json tracks_json(const Samples& samples, const Frames& frames) {
  Json tracks = Json::array();
  for (const auto& [key, v] : samples) {
    const auto pos = at_frames(v, frames.t_s);
    Json runs = Json::array();
    Json run;
    for (size_t i = 0; i < pos.size(); ++i) {
      if (!pos[i]) {
        if (!run.is_null()) runs.push_back(std::move(run));
        run = nullptr;
        continue;
      }
      if (run.is_null()) run = Json::array({i});
      run.push_back(to_mm(pos[i]->x()));
      run.push_back(to_mm(pos[i]->y()));
    }
    if (!run.is_null()) runs.push_back(std::move(run));
    if (runs.empty()) continue;
    Json t = {{"object", key.object}, {"id", nullptr}, {"runs", std::move(runs)}};
    if (key.id >= 0) t["id"] = key.id;
    tracks.push_back(std::move(t));
  }
  return tracks;
}

Json field_json(const FieldGeometry& f, const std::string& division) {
  return {{"division", division},
          {"length_m", f.length_m},
          {"width_m", f.width_m},
          {"goal_width_m", f.goal_width_m},
          {"goal_depth_m", f.goal_depth_m},
          {"boundary_width_m", f.boundary_width_m},
          {"boundary_goal_line_m", f.boundary_goal_line_m},
          {"defense_depth_m", f.defense_depth_m},
          {"defense_width_m", f.defense_width_m},
          {"center_circle_radius_m", f.center_circle_radius_m},
          {"line_width_m", f.line_width_m},
          {"ball_radius_m", f.ball_radius_m},
          {"robot_radius_m", f.max_robot_radius_m}};
}

Json colors_json() {
  return {{"blue", css_color(kBlueTeam)}, {"yellow", css_color(kYellowTeam)}, {"ink", css_color(kInk)},
          {"grass", css_color(kGrass)},   {"goal_net", css_color(kGoalNet)},  {"line", css_color(kWhite)},
          {"goal", css_color(kGoalRed)},  {"ball", css_color(kOrange)},       {"muted", css_color(kGrey)}};
}

/// The replay's data and timeline entries of one match, collected table by table.
class ReplayBuilder {
 public:
  ReplayBuilder(const analysis::Connection& db, const MatchData& m) : db_(db), m_(m) {}

  Status add_tracks() {
    auto samples = load_samples(db_, m_.meta);
    if (!samples) return samples.error();
    frames_ = pick_frames(*samples);
    Json frames_ms = Json::array();
    for (double t : frames_.t_s) frames_ms.push_back(std::llround(t * 1000.0));
    data_["frame_spacing_s"] = to_ms(frames_.spacing_s);
    data_["gap_s"] = to_ms(frames_.gap_s);
    data_["frames_ms"] = std::move(frames_ms);
    data_["tracks"] = tracks_json(*samples, frames_);
    for (const auto& [key, v] : *samples) {
      if (key.rank != 0) has_robots_ = true;
    }
    return Ok{};
  }

  void add_phases() {
    Json out = Json::array();
    for (const auto& p : m_.phases) {
      const PhaseStyle& g = phase_group(p);
      const double t = p.start_t_s - m_.meta.t_start_s;
      out.push_back({{"t", to_ms(t)},
                     {"end", to_ms(t + p.duration_s)},
                     {"command", stored_text(p.command)},
                     {"stage", p.stage},
                     {"group", g.label}});
      entries_.push_back({"phase", t, t + p.duration_s, "", css_color(g.color),
                          clock_text(t) + "-" + clock_text(t + p.duration_s) + " " + stored_text(p.command) + " (" +
                              g.label + ", " + p.stage + ")"});
    }
    data_["phases"] = std::move(out);
  }

  Status add_kicks() {
    Json out = Json::array();
    if (db_.has_table("kicks")) {
      const auto cols = {"match_id", "kick_idx", "t_s", "x_m", "y_m", "team", "robot_id", "speed_mps", "chipped"};
      if (Status s = require_columns(db_, "kicks", cols); !s) return s;
      auto q = db_.prepare("SELECT t_s, x_m, y_m, team, robot_id, speed_mps, chipped FROM kicks" + where() +
                           " ORDER BY kick_idx");
      if (!q) return q.error();
      while (q->next()) {
        const double t = q->real(0) - m_.meta.t_start_s;
        const TeamColor team = team_from_text(q->text(3));
        Json k = {
            {"t", to_ms(t)},    {"x", to_ms(q->real(1))},         {"y", to_ms(q->real(2))},       {"team", q->text(3)},
            {"robot", nullptr}, {"speed_mps", to_ms(q->real(5))}, {"chipped", q->integer(6) != 0}};
        std::string who = team_text(m_.meta, team);
        if (!q->is_null(4)) {
          k["robot"] = q->integer(4);
          who += " robot " + std::to_string(q->integer(4));
        }
        out.push_back(std::move(k));
        entries_.push_back({"kick", t, std::numeric_limits<double>::quiet_NaN(), team_class(team), "",
                            clock_text(t) + " kick, " + who + ", " + format_text("%.1f", q->real(5)) + " m/s" +
                                (q->integer(6) != 0 ? ", chipped" : "")});
      }
      if (Status s = q->status(); !s) return s;
    }
    data_["kicks"] = std::move(out);
    return Ok{};
  }

  Status add_passes() {
    Json out = Json::array();
    if (db_.has_table("passes") && db_.has_table("kicks")) {
      if (Status s = require_columns(db_, "passes",
                                     {"match_id", "pass_idx", "kick_idx", "team", "kicker_id", "outcome",
                                      "receiver_team", "receiver_id", "t_receive_s", "receive_x_m", "receive_y_m"});
          !s) {
        return s;
      }
      if (Status s = require_columns(db_, "kicks", {"dir_x", "dir_y"}); !s) return s;
      auto q = db_.prepare(
          "SELECT p.team, p.kicker_id, p.outcome, p.receiver_team, p.receiver_id, p.t_receive_s, p.receive_x_m, "
          "p.receive_y_m, k.t_s, k.x_m, k.y_m, k.dir_x, k.dir_y FROM passes p JOIN kicks k ON k.match_id = "
          "p.match_id AND k.kick_idx = p.kick_idx WHERE p.match_id = " +
          std::to_string(m_.meta.id) + " ORDER BY p.pass_idx");
      if (!q) return q.error();
      while (q->next()) {
        const TeamColor team = team_from_text(q->text(0));
        const double t = q->real(8) - m_.meta.t_start_s;
        const bool received = !q->is_null(5) && !q->is_null(6) && !q->is_null(7);
        const double t_end = received ? q->real(5) - m_.meta.t_start_s : t + kUnreceivedPassShown_s;
        Json p = {{"t", to_ms(t)},           {"end", to_ms(t_end)},   {"team", q->text(0)},
                  {"kicker", q->integer(1)}, {"outcome", q->text(2)}, {"x", to_ms(q->real(9))},
                  {"y", to_ms(q->real(10))}, {"received", received}};
        std::string to;
        if (received) {
          p["to_x"] = to_ms(q->real(6));
          p["to_y"] = to_ms(q->real(7));
          if (!q->is_null(4)) {
            to = " to " + team_text(m_.meta, team_from_text(q->text(3))) + " robot " + std::to_string(q->integer(4));
          }
        } else {
          p["dir_x"] = to_ms(q->real(11));
          p["dir_y"] = to_ms(q->real(12));
        }
        out.push_back(std::move(p));
        entries_.push_back({"pass", t, t_end, team_class(team) + " rp-o-" + q->text(2), "",
                            clock_text(t) + " pass, " + team_text(m_.meta, team) + " robot " +
                                std::to_string(q->integer(1)) + to + ": " + q->text(2)});
      }
      if (Status s = q->status(); !s) return s;
    }
    data_["passes"] = std::move(out);
    return Ok{};
  }

  /// The offside line at each judged pass, in the field frame: the table holds it in the passing team's attack
  /// frame, whose direction follows from the receiver's (or else the ball's) position in both frames.
  Status add_offside() {
    Json out = Json::array();
    if (db_.has_table("offside") && db_.has_table("passes") && db_.has_table("kicks")) {
      if (Status s = require_columns(db_, "offside",
                                     {"match_id", "pass_idx", "team", "line_x_m", "receiver_x_m", "ball_x_m",
                                      "receiver_field_x_m", "receiver_field_y_m", "offside"});
          !s) {
        return s;
      }
      auto q = db_.prepare(
          "SELECT o.team, o.line_x_m, o.receiver_x_m, o.ball_x_m, o.receiver_field_x_m, o.receiver_field_y_m, "
          "o.offside, k.t_s, k.x_m, p.t_receive_s FROM offside o JOIN passes p ON p.match_id = o.match_id AND "
          "p.pass_idx = o.pass_idx JOIN kicks k ON k.match_id = p.match_id AND k.kick_idx = p.kick_idx WHERE "
          "o.match_id = " +
          std::to_string(m_.meta.id) + " ORDER BY o.pass_idx");
      if (!q) return q.error();
      while (q->next()) {
        const TeamColor team = team_from_text(q->text(0));
        const double t = q->real(7) - m_.meta.t_start_s;
        const double t_end = q->is_null(9) ? t + kUnreceivedPassShown_s : q->real(9) - m_.meta.t_start_s;
        const double rx = q->real(2), rfx = q->real(4), bx = q->real(3), kx = q->real(8);
        int dir = 0;
        if (std::abs(rx) > 1e-6 && std::abs(rfx) > 1e-6) {
          dir = rx * rfx > 0 ? 1 : -1;
        } else if (std::abs(bx) > 1e-6 && std::abs(kx) > 1e-6) {
          dir = bx * kx > 0 ? 1 : -1;
        }
        const bool offside = q->integer(6) != 0;
        Json o = {{"t", to_ms(t)},
                  {"end", to_ms(t_end)},
                  {"team", q->text(0)},
                  {"line_x", nullptr},
                  {"offside", offside},
                  {"receiver_x", to_ms(rfx)},
                  {"receiver_y", to_ms(q->real(5))}};
        if (dir != 0) o["line_x"] = to_ms(dir * q->real(1));
        out.push_back(std::move(o));
        entries_.push_back({"offside", t, std::numeric_limits<double>::quiet_NaN(),
                            team_class(team) + (offside ? " rp-offside-yes" : ""), "",
                            clock_text(t) + " pass of " + team_text(m_.meta, team) + ": offside line " +
                                format_text("%.2f", q->real(1)) + " m from the centre line, receiver " +
                                (offside ? "offside" : "onside")});
      }
      if (Status s = q->status(); !s) return s;
    }
    data_["offside"] = std::move(out);
    return Ok{};
  }

  void add_shots() {
    Json out = Json::array();
    for (const auto& s : m_.shots) {
      const double t = s.t_s - m_.meta.t_start_s;
      Json j = {{"t", to_ms(t)},           {"team", team_label(s.team)},     {"robot", nullptr},
                {"x", to_ms(s.pos_m.x())}, {"y", to_ms(s.pos_m.y())},        {"outcome", stored_text(s.outcome)},
                {"zone", s.zone},          {"speed_mps", to_ms(s.speed_mps)}};
      if (s.robot_id) j["robot"] = *s.robot_id;
      if (s.end_m) {
        j["to_x"] = to_ms(s.end_m->x());
        j["to_y"] = to_ms(s.end_m->y());
      }
      out.push_back(std::move(j));
      entries_.push_back({"shot", t, std::numeric_limits<double>::quiet_NaN(),
                          team_class(s.team) + " rp-o-" + stored_text(s.outcome), "",
                          clock_text(t) + " shot, " + team_text(m_.meta, s.team) +
                              (s.robot_id ? " robot " + std::to_string(*s.robot_id) : std::string()) + ": " +
                              stored_text(s.outcome) + ", " + s.zone + ", " + format_text("%.1f", s.speed_mps) +
                              " m/s"});
    }
    data_["shots"] = std::move(out);
  }

  void add_goals() {
    Json out = Json::array();
    for (const auto& g : m_.goals) {
      const double t = g.t_s - m_.meta.t_start_s;
      out.push_back({{"t", to_ms(t)}, {"team", team_label(g.team)}, {"revoked", g.revoked}});
      entries_.push_back({"goal", t, std::numeric_limits<double>::quiet_NaN(),
                          team_class(g.team) + (g.revoked ? " rp-revoked" : ""), "",
                          clock_text(t) + " goal, " + team_text(m_.meta, g.team) + (g.revoked ? " (revoked)" : "")});
    }
    data_["goals"] = std::move(out);
  }

  void add_attack_starts() {
    Json out = Json::array();
    for (const auto& a : m_.attack_starts) {
      const double t = a.t_s - m_.meta.t_start_s;
      out.push_back({{"t", to_ms(t)},
                     {"team", team_label(a.team)},
                     {"x", to_ms(a.pos_m.x())},
                     {"y", to_ms(a.pos_m.y())},
                     {"cause", stored_text(a.cause)},
                     {"zone", a.zone}});
      entries_.push_back({"attack", t, std::numeric_limits<double>::quiet_NaN(), team_class(a.team), "",
                          clock_text(t) + " attack start, " + team_text(m_.meta, a.team) + ": " + stored_text(a.cause) +
                              ", " + a.zone});
    }
    data_["attack_starts"] = std::move(out);
  }

  /// The whole block; call after the add_* functions.
  std::string html() {
    double duration = std::max(m_.meta.duration_s, 1.0);
    if (!frames_.t_s.empty()) duration = std::max(duration, frames_.t_s.back());
    for (const auto& e : entries_) duration = std::max(duration, std::isfinite(e.t_end_s) ? e.t_end_s : e.t_s);
    duration = std::ceil(duration * 10.0) / 10.0;
    Json head = {{"match", m_.meta.id},
                 {"duration_s", duration},
                 {"max_hz", kReplayMaxHz},
                 {"teams", {{"yellow", m_.meta.yellow_team}, {"blue", m_.meta.blue_team}}},
                 {"field", field_json(m_.meta.field, m_.meta.division)},
                 {"colors", colors_json()}};
    head.update(data_);
    const Rect wall = m_.meta.field.wall_area();
    const int height_px = static_cast<int>(
        std::lround(kCanvasWidthPx * (wall.max_m.y() - wall.min_m.y()) / (wall.max_m.x() - wall.min_m.x())));
    const std::string id = std::to_string(m_.meta.id);
    std::ostringstream h;
    h << "<div class=\"replay\" id=\"replay" << id << "\" data-match=\"" << id << "\" tabindex=\"0\">\n"
      << "<h3>Replay</h3>\n<canvas class=\"rp-field\" width=\"" << kCanvasWidthPx << "\" height=\"" << height_px
      << "\">The replay needs JavaScript and a canvas.</canvas>\n"
      << controls_html(duration) << timeline_html(duration) << legend_html() << shots_html()
      << "<script type=\"application/json\" class=\"rp-data\">" << script_safe(head.dump()) << "</script>\n</div>\n";
    return h.str();
  }

 private:
  std::string where() const { return " WHERE match_id = " + std::to_string(m_.meta.id); }

  /// JSON inside <script>: '<' only occurs in strings there, where \u003c reads the same.
  static std::string script_safe(const std::string& json) {
    std::string out;
    out.reserve(json.size());
    for (char c : json) {
      if (c == '<') {
        out += "\\u003c";
      } else {
        out += c;
      }
    }
    return out;
  }

  static std::string pct(double t, double duration) { return format_text("%.3f", 100.0 * t / duration) + "%"; }

  std::string controls_html(double duration) const {
    std::ostringstream h;
    h << "<div class=\"rp-controls\"><button type=\"button\" data-action=\"play\" title=\"play / pause (space)\">"
         "play</button>"
         "<button type=\"button\" data-action=\"back\" title=\"5 s back (left arrow)\">-5 s</button>"
         "<button type=\"button\" data-action=\"frame-back\" title=\"one frame back (,)\">&lt; frame</button>"
         "<button type=\"button\" data-action=\"frame-forward\" title=\"one frame on (.)\">frame &gt;</button>"
         "<button type=\"button\" data-action=\"forward\" title=\"5 s on (right arrow)\">+5 s</button>"
         "<label>speed <select data-action=\"speed\" title=\"up / down arrow\">";
    for (const char* s : {"0.25", "0.5", "1", "2", "4", "8"}) {
      h << "<option value=\"" << s << "\"" << (std::string(s) == "1" ? " selected" : "") << ">" << s << "x</option>";
    }
    h << "</select></label> <span class=\"rp-time\">" << clock_text(0.0) << " / " << clock_text(duration)
      << "</span> <a class=\"rp-link\" href=\"#match=" << m_.meta.id << "&amp;t=0.0\">link to this moment</a></div>\n";
    return h.str();
  }

  /// Minute ticks (or coarser for long matches) along the scrubber.
  static std::vector<double> ticks(double duration) {
    double step = 600.0;
    for (double s : {15.0, 30.0, 60.0, 120.0, 300.0}) {
      if (duration / s <= 12.0) {
        step = s;
        break;
      }
    }
    std::vector<double> out;
    for (double t = 0.0; t <= duration + 1e-9; t += step) out.push_back(t);
    return out;
  }

  std::string timeline_html(double duration) const {
    std::ostringstream h;
    h << "<div class=\"rp-timeline\">\n<div class=\"rp-row\"><span class=\"rp-label\">time</span><div "
         "class=\"rp-track rp-scrub\" role=\"slider\" tabindex=\"0\" aria-label=\"match time\" aria-valuemin=\"0\" "
         "aria-valuemax=\""
      << format_text("%.1f", duration) << "\" aria-valuenow=\"0\">";
    for (double t : ticks(duration)) {
      const std::string label = clock_text(t);
      h << "<span class=\"rp-tick\" style=\"left:" << pct(t, duration) << "\">" << label.substr(0, label.size() - 2)
        << "</span>";
    }
    // Gaps: before the first frame, between frames farther apart than gap_s, after the last.
    std::vector<std::pair<double, double>> gaps;
    const auto& f = frames_.t_s;
    if (f.empty()) {
      gaps.emplace_back(0.0, duration);
    } else {
      if (f.front() > frames_.gap_s) gaps.emplace_back(0.0, f.front());
      for (size_t i = 0; i + 1 < f.size(); ++i) {
        if (f[i + 1] - f[i] > frames_.gap_s) gaps.emplace_back(f[i], f[i + 1]);
      }
      if (duration - f.back() > frames_.gap_s) gaps.emplace_back(f.back(), duration);
    }
    for (const auto& [a, b] : gaps) {
      h << "<span class=\"rp-gap\" data-gap-start=\"" << format_text("%.3f", a) << "\" data-gap-end=\""
        << format_text("%.3f", b) << "\" style=\"left:" << pct(a, duration) << ";width:" << pct(b - a, duration)
        << "\" title=\"no tracked "
        << "samples " << clock_text(a) << "-" << clock_text(b) << "\"></span>";
    }
    h << "<span class=\"rp-cursor\"></span></div></div>\n";
    const std::pair<const char*, const char*> rows[] = {
        {"phase", "referee"}, {"kick", "kicks"}, {"pass", "passes"},         {"offside", "offside lines"},
        {"shot", "shots"},    {"goal", "goals"}, {"attack", "attack starts"}};
    for (const auto& [event, label] : rows) {
      h << "<div class=\"rp-row\"><span class=\"rp-label\">" << label << "</span><div class=\"rp-track\" data-row=\""
        << event << "\">";
      for (const auto& e : entries_) {
        if (e.event != event) continue;
        h << "<button type=\"button\" class=\"rp-ev rp-" << e.event << e.classes << "\" data-event=\"" << e.event
          << "\" data-t=\"" << format_text("%.3f", e.t_s) << "\" style=\"left:" << pct(e.t_s, duration);
        if (std::isfinite(e.t_end_s)) h << ";width:" << pct(std::max(e.t_end_s - e.t_s, 0.0), duration);
        if (!e.color.empty()) h << ";background:" << e.color;
        h << "\" title=\"" << escape_markup(e.title) << "\"></button>";
      }
      h << "<span class=\"rp-cursor\"></span></div></div>\n";
    }
    h << "</div>\n";
    return h.str();
  }

  std::string legend_html() const {
    std::ostringstream h;
    if (!m_.phases.empty()) {
      h << "<p class=\"rp-legend\">Referee:";
      std::vector<std::string> seen;
      for (const auto& p : m_.phases) {
        const PhaseStyle& g = phase_group(p);
        if (std::find(seen.begin(), seen.end(), g.label) != seen.end()) continue;
        seen.push_back(g.label);
        h << "<span class=\"rp-swatch\" style=\"background:" << css_color(g.color) << "\"></span>" << g.label;
      }
      h << ".</p>\n";
    }
    h << "<p class=\"rp-legend\">Robots with their id";
    if (has_robots_) {
      h << "; the stroke from a robot's centre is its direction of travel (the match database stores no robot "
           "orientation)";
    } else {
      h << " (none tracked in this match)";
    }
    h << ". Ball orange, with its last second as a trail. Passes are arrows while they travel (dashed in the kick's "
         "direction for "
      << format_text("%.0f", kUnreceivedPassShown_s)
      << " s when nobody received them), offside lines dashed at each judged pass (red: receiver offside), shots "
         "a ring at the kick with a line to where the ball ended, labelled with their outcome (on the timeline: "
         "fill by outcome, goal red, saved orange, blocked grey, missed white, wide purple; ring by team). Frames: "
      << frames_.t_s.size() << ", at most " << format_text("%.0f", kReplayMaxHz)
      << " per second; nothing is drawn across a gap (hatched on the scrubber). Keys: space play/pause, "
         "left/right 5 s, , and . one frame, up/down speed. Click an entry of the timeline to see it.</p>\n";
    return h.str();
  }

  std::string shots_html() const {
    if (m_.shots.empty()) return {};
    std::ostringstream h;
    h << "<details class=\"rp-shots\"" << (m_.shots.size() <= 12 ? " open" : "") << "><summary>Shots ("
      << m_.shots.size()
      << "): click a row to watch it</summary>\n<table class=\"sortable\"><tr><th>time</th><th>team</th><th>robot"
         "</th><th>zone</th><th>outcome</th><th>speed (m/s)</th></tr>\n";
    for (const auto& s : m_.shots) {
      const double t = s.t_s - m_.meta.t_start_s;
      h << "<tr class=\"rp-seek\" data-t=\"" << format_text("%.3f", t) << "\"><td data-sort=\""
        << format_text("%.3f", t) << "\">" << clock_text(t) << "</td><td><span class=\"sw " << team_label(s.team)
        << "\"></span>" << escape_markup(team_name(m_.meta, s.team)) << "</td><td class=\"n\">"
        << (s.robot_id ? std::to_string(*s.robot_id) : std::string("-")) << "</td><td>" << escape_markup(s.zone)
        << "</td><td>" << escape_markup(stored_text(s.outcome)) << "</td><td class=\"n\">"
        << format_text("%.1f", s.speed_mps) << "</td></tr>\n";
    }
    h << "</table></details>\n";
    return h.str();
  }

  const analysis::Connection& db_;
  const MatchData& m_;
  Frames frames_;
  bool has_robots_ = false;
  Json data_ = Json::object();
  std::vector<Entry> entries_;
};

}  // namespace

Result<std::string> replay_html(const analysis::Connection& db, const MatchData& m) {
  ReplayBuilder b(db, m);
  if (Status s = b.add_tracks(); !s) return s.error();
  b.add_phases();
  if (Status s = b.add_kicks(); !s) return s.error();
  if (Status s = b.add_passes(); !s) return s.error();
  if (Status s = b.add_offside(); !s) return s.error();
  b.add_shots();
  b.add_goals();
  b.add_attack_starts();
  return b.html();
}

}  // namespace kickscope::reports::detail
