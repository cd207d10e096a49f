// Loads the rows a report draws from the match database, reading only the columns it needs, by name.
#include "match_data.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

namespace kickscope::reports::detail {
namespace {

std::string match_filter(int64_t id) {
  return " WHERE match_id = " + std::to_string(id);
}

bool has_columns(const std::vector<std::string>& have, std::initializer_list<const char*> want) {
  return std::all_of(want.begin(), want.end(),
                     [&](const char* w) { return std::find(have.begin(), have.end(), w) != have.end(); });
}

std::string missing_columns_error(const analysis::Connection& db, const std::string& table,
                                  std::initializer_list<const char*> want) {
  const auto have = db.columns(table);
  std::string missing;
  for (const char* w : want) {
    if (std::find(have.begin(), have.end(), w) == have.end()) missing += std::string(missing.empty() ? "" : ", ") + w;
  }
  if (have.empty()) return db.path() + ": table " + table + " is missing";
  return db.path() + ": table " + table + " has no column " + missing;
}

/// Runs `sql` over `table` after checking that the table has the `want` columns; calls `row` for each row.
template <class F>
Status each_row(const analysis::Connection& db, const std::string& table, std::initializer_list<const char*> want,
                const std::string& tail, F&& row) {
  if (!has_columns(db.columns(table), want)) return Error{missing_columns_error(db, table, want)};
  std::string sql = "SELECT ";
  bool first = true;
  for (const char* w : want) {
    sql += (first ? "" : ", ") + std::string(w);
    first = false;
  }
  sql += " FROM " + table + tail;
  auto q = db.prepare(sql);
  if (!q) return q.error();
  while (q->next()) row(*q);
  return q->status();
}

std::string unit_of(const std::string& suffix) {
  auto ends = [&](const std::string& s) {
    return suffix.size() >= s.size() && suffix.rfind(s) == suffix.size() - s.size();
  };
  if (ends("_mps")) return "m/s";
  if (ends("_radps")) return "rad/s";
  if (ends("_mps2")) return "m/s^2";
  return "";
}

struct TouchRow {
  double t_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  int64_t robot_id = 0;
  Vec2 pos_m = Vec2::Zero();
};

/// Where a shot's ball ended, whichever comes first: the first ball sample outside the playing area; the next
/// touch (ball at the contact's start) by another robot, or by the kicker itself more than 0.15 s after the kick
/// (its own contact ends within that); where the ball stopped (< 5 mm between samples after 0.3 s); 4 s after.
std::optional<Vec2> shot_end_from_track(const std::vector<BallSample>& ball, const std::vector<TouchRow>& touches,
                                        const FieldGeometry& field, const ShotRow& shot) {
  constexpr double kMaxFlight_s = 4.0;
  constexpr double kOwnContact_s = 0.15;
  double t_stop = shot.t_s + kMaxFlight_s;
  std::optional<Vec2> touch_pos;
  auto it_touch =
      std::upper_bound(touches.begin(), touches.end(), shot.t_s, [](double t, const TouchRow& r) { return t < r.t_s; });
  for (; it_touch != touches.end() && it_touch->t_s <= t_stop; ++it_touch) {
    const bool kicker = it_touch->team == shot.team && shot.robot_id && it_touch->robot_id == *shot.robot_id;
    if (kicker && it_touch->t_s <= shot.t_s + kOwnContact_s) continue;
    t_stop = it_touch->t_s;
    touch_pos = it_touch->pos_m;
    break;
  }
  auto it =
      std::lower_bound(ball.begin(), ball.end(), shot.t_s, [](const BallSample& b, double t) { return b.t_s < t; });
  std::optional<Vec2> last;
  for (; it != ball.end() && it->t_s <= t_stop; ++it) {
    if (last && it->t_s - shot.t_s > 0.3 && (it->pos_m - *last).norm() < 0.005) return last;
    last = it->pos_m;
    if (!field.inside_field(it->pos_m)) return last;
  }
  return touch_pos ? touch_pos : last;
}

}  // namespace

TeamColor team_from_text(const std::string& s) {
  return analysis::from_text<TeamColor>(s).value_or(TeamColor::kUnknown);
}

FieldGeometry field_for_division(const std::string& division) {
  const auto kind = analysis::from_text<FieldKind>(division);
  if (kind == FieldKind::kSslDivisionA) return ssl_2024::division_a();
  if (kind == FieldKind::kRoboCupJunior) return rcj_2024::soccer_field();
  return ssl_2024::division_b();
}

Result<analysis::Connection> open_database(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{path + ": no such database"};
  // Read-write but query-only where the file allows it: the last connection to a WAL database then removes the
  // -wal and -shm files when it closes (a read-only one cannot), and nothing here can write.
  auto db = analysis::Connection::open(path, analysis::OpenMode::kReadWrite);
  if (!db) db = analysis::Connection::open(path, analysis::OpenMode::kReadOnly);
  if (!db) return Error{path + ": sqlite: " + db.error().message};
  db->set_busy_timeout(5000);
  if (Status st = db->exec("PRAGMA query_only = 1"); !st) return st.error();
  // A file that is not a database fails on its first read, not at open: read the schema now.
  if (Status st = db->exec("SELECT count(*) FROM sqlite_master"); !st) return st.error();
  return db;
}

Result<std::vector<MatchMeta>> load_matches(const analysis::Connection& db, std::optional<int64_t> only_id) {
  const auto cols = db.columns("matches");
  const std::initializer_list<const char*> want = {"id",          "file_name", "division",
                                                   "yellow_team", "blue_team", "yellow_score",
                                                   "blue_score",  "t_start_s", "duration_s"};
  if (!has_columns(cols, want)) return Error{missing_columns_error(db, "matches", want)};
  // The log's own geometry, when the analyzer stores it (optional columns, metres).
  const bool geometry = has_columns(cols, {"field_length_m", "field_width_m", "goal_width_m"});
  std::vector<MatchMeta> out;
  auto st = each_row(db, "matches", want, " ORDER BY id", [&](const analysis::Statement& q) {
    MatchMeta m;
    m.id = q.integer(0);
    m.file_name = q.text(1);
    m.division = q.text(2);
    m.yellow_team = q.text(3);
    m.blue_team = q.text(4);
    m.yellow_score = q.integer(5);
    m.blue_score = q.integer(6);
    m.t_start_s = q.real(7);
    m.duration_s = q.real(8);
    m.field = field_for_division(m.division);
    if (!only_id || *only_id == m.id) out.push_back(std::move(m));
  });
  if (!st) return st.error();
  if (geometry) {
    for (auto& m : out) {
      auto q = db.prepare("SELECT * FROM matches WHERE id = " + std::to_string(m.id));
      if (!q) return q.error();
      if (!q->next()) continue;
      auto get = [&](const char* name, double& v) {
        const int i = q->column_index(name);
        if (i >= 0 && !q->is_null(i) && q->real(i) > 0.0) {
          v = q->real(i);
          m.field_from_log = true;
        }
      };
      get("field_length_m", m.field.length_m);
      get("field_width_m", m.field.width_m);
      get("goal_width_m", m.field.goal_width_m);
      get("goal_depth_m", m.field.goal_depth_m);
      get("boundary_width_m", m.field.boundary_width_m);
      get("defense_depth_m", m.field.defense_depth_m);
      get("defense_width_m", m.field.defense_width_m);
      get("center_circle_radius_m", m.field.center_circle_radius_m);
      if (m.field_from_log) m.field.boundary_goal_line_m = m.field.boundary_width_m;
    }
  }
  if (only_id && out.empty()) return Error{db.path() + ": no match " + std::to_string(*only_id)};
  return out;
}

namespace {

/// The first table named velocity* with match_id, robot_id, t_s and at least one cmd_<axis> column that has a
/// partner <prefix>_<axis> column; the axes are read generically so the velocity analysis may name them freely.
Status load_velocity(const analysis::Connection& db, MatchData& m) {
  const auto tables = db.tables_with_prefix("velocity");
  for (const auto& table : tables) {
    const auto cols = db.columns(table);
    if (!has_columns(cols, {"match_id", "robot_id", "t_s"})) continue;
    const bool has_team = has_columns(cols, {"team"});
    std::map<std::string, std::vector<std::string>> axis_prefixes;  // suffix -> prefixes (cmd first)
    for (const auto& c : cols) {
      if (c.rfind("cmd_", 0) == 0) axis_prefixes[c.substr(4)];
    }
    for (const auto& c : cols) {
      const auto us = c.find('_');
      if (us == std::string::npos || c.rfind("cmd_", 0) == 0) continue;
      const std::string suffix = c.substr(us + 1);
      auto it = axis_prefixes.find(suffix);
      if (it != axis_prefixes.end()) it->second.push_back(c.substr(0, us));
    }
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    for (auto& [suffix, prefixes] : axis_prefixes) {
      if (!prefixes.empty()) axes.emplace_back(suffix, prefixes);
    }
    if (axes.empty()) continue;
    // Forward, left, then angular, whatever the column names' alphabetical order.
    auto rank = [](const std::string& suffix) {
      if (suffix.find("vx") != std::string::npos || suffix.find("forward") != std::string::npos) return 0;
      if (suffix.find("vy") != std::string::npos || suffix.find("left") != std::string::npos) return 1;
      if (suffix.find("omega") != std::string::npos || suffix.find("angular") != std::string::npos) return 2;
      return 3;
    };
    std::stable_sort(axes.begin(), axes.end(),
                     [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
    std::string sql = "SELECT " + std::string(has_team ? "team" : "''") + ", robot_id, t_s";
    for (const auto& [suffix, prefixes] : axes) {
      sql += ", cmd_" + suffix;
      for (const auto& p : prefixes) sql += ", " + p + "_" + suffix;
    }
    sql += " FROM " + table + match_filter(m.meta.id) + " ORDER BY " + (has_team ? "team, " : "") + "robot_id, t_s";
    auto q = db.prepare(sql);
    if (!q) return q.error();
    while (q->next()) {
      const TeamColor team = team_from_text(q->text(0));
      const int64_t id = q->integer(1);
      if (m.velocity.empty() || m.velocity.back().team != team || m.velocity.back().robot_id != id) {
        VelocityRobot r;
        r.team = team;
        r.robot_id = id;
        for (const auto& [suffix, prefixes] : axes) {
          VelocityAxis a;
          a.name = suffix;
          for (const char* u : {"_mps2", "_mps", "_radps"}) {
            const std::string us(u);
            if (a.name.size() > us.size() && a.name.compare(a.name.size() - us.size(), us.size(), us) == 0) {
              a.name.resize(a.name.size() - us.size());
              break;
            }
          }
          a.unit = unit_of(suffix);
          a.series_names.push_back("cmd");
          for (const auto& p : prefixes) a.series_names.push_back(p);
          a.values.resize(a.series_names.size());
          r.axes.push_back(std::move(a));
        }
        m.velocity.push_back(std::move(r));
      }
      VelocityRobot& r = m.velocity.back();
      r.t_s.push_back(q->real(2));
      int col = 3;
      for (auto& a : r.axes) {
        for (auto& series : a.values) {
          series.push_back(q->is_null(col) ? std::numeric_limits<double>::quiet_NaN() : q->real(col));
          ++col;
        }
      }
    }
    if (!q->status()) return q->status();
    m.velocity_table = table;
    if (m.velocity.empty()) m.velocity_note = "the table " + table + " has no samples for this match";
    return Ok{};
  }
  m.velocity_note = tables.empty() ? "the database has no velocity table (velocity-tracking analysis not run)"
                                   : "the database has no velocity time series (a velocity_* table with match_id, "
                                     "robot_id, t_s and cmd_<axis> columns)";
  return Ok{};
}

}  // namespace

/// The referee phases and per-team statistics, when the database has them (older ones do not: no figure, no
/// note).
Status load_referee(const analysis::Connection& db, const std::string& where, MatchData& m) {
  if (db.has_table("referee_phases")) {
    auto ph = each_row(db, "referee_phases", {"stage", "command", "start_t_s", "duration_s", "robot_substitution"},
                       where + " ORDER BY idx", [&](const analysis::Statement& q) {
                         m.phases.push_back({q.text(0), analysis::from_text<Command>(q.text(1)), q.real(2), q.real(3),
                                             q.integer(4) != 0});
                       });
    if (!ph) return ph;
  }
  if (db.has_table("referee_team_stats")) {
    auto tr = each_row(db, "referee_team_stats",
                       {"team", "goals", "conceded_goals", "fouls", "yellow_cards", "red_cards", "timeouts_taken",
                        "timeout_time_s", "penalty_shots", "penalty_goals", "ball_placements", "ball_placement_time_s"},
                       where + " ORDER BY team DESC", [&](const analysis::Statement& q) {
                         RefereeTeamRow r;
                         r.team = team_from_text(q.text(0));
                         r.goals = q.integer(1);
                         r.conceded = q.integer(2);
                         r.fouls = q.integer(3);
                         r.yellow_cards = q.integer(4);
                         r.red_cards = q.integer(5);
                         r.timeouts_taken = q.integer(6);
                         r.timeout_time_s = q.real(7);
                         r.penalty_shots = q.integer(8);
                         r.penalty_goals = q.integer(9);
                         r.ball_placements = q.integer(10);
                         r.ball_placement_time_s = q.real(11);
                         m.referee_teams.push_back(r);
                       });
    if (!tr) return tr;
  }

  return Ok{};
}

/// The velocity figure's series and the per-robot, per-axis metrics.
Status load_velocity_figures(const analysis::Connection& db, const std::string& where, MatchData& m) {
  Status st = load_velocity(db, m);
  if (!st) return st;
  const std::initializer_list<const char*> metric_cols = {"team",    "robot_id", "reference",     "signal",   "axis",
                                                          "samples", "rmse",     "max_abs_error", "latency_s"};
  if (db.has_table("velocity_tracking") && has_columns(db.columns("velocity_tracking"), metric_cols)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    st = each_row(db, "velocity_tracking", metric_cols, where + " ORDER BY team, robot_id, reference, signal, axis",
                  [&](const analysis::Statement& q) {
                    VelocityMetricRow r;
                    r.team = team_from_text(q.text(0));
                    r.robot_id = q.integer(1);
                    r.reference = q.text(2);
                    r.signal = q.text(3);
                    r.axis = q.text(4);
                    r.samples = q.integer(5);
                    r.rmse = q.is_null(6) ? nan : q.real(6);
                    r.max_abs_error = q.is_null(7) ? nan : q.real(7);
                    r.latency_s = q.is_null(8) ? nan : q.real(8);
                    m.velocity_metrics.push_back(std::move(r));
                  });
    if (!st) return st;
    // The dead-time columns, where the table has them (rows in the same order).
    const std::initializer_list<const char*> dead_cols = {"latency_reason",   "dead_time_s",     "dead_time_spread_s",
                                                          "dead_time_events", "response_s",      "rmse_dead_time",
                                                          "dead_time_basis",  "dead_time_reason"};
    if (has_columns(db.columns("velocity_tracking"), dead_cols)) {
      size_t k = 0;
      const auto text = [](const analysis::Statement& q, int c) { return q.is_null(c) ? std::string() : q.text(c); };
      st = each_row(db, "velocity_tracking", dead_cols, where + " ORDER BY team, robot_id, reference, signal, axis",
                    [&](const analysis::Statement& q) {
                      if (k >= m.velocity_metrics.size()) return;
                      VelocityMetricRow& r = m.velocity_metrics[k++];
                      r.latency_reason = text(q, 0);
                      r.dead_time_s = q.is_null(1) ? nan : q.real(1);
                      r.dead_time_spread_s = q.is_null(2) ? nan : q.real(2);
                      r.dead_time_events = q.is_null(3) ? 0 : q.integer(3);
                      r.response_s = q.is_null(4) ? nan : q.real(4);
                      r.rmse_dead_time = q.is_null(5) ? nan : q.real(5);
                      r.dead_time_basis = text(q, 6);
                      r.dead_time_reason = text(q, 7);
                    });
      if (!st) return st;
    }
  }
  return Ok{};
}

/// The shots, each with where the ball ended: stored, or found from the ball's track and the touches.
template <class RowsOf>
Status load_shots(const analysis::Connection& db, const std::string& where, const MatchMeta& meta,
                  const std::vector<TouchRow>& touches, RowsOf&& rows_of, MatchData& m) {
  const auto shot_cols = db.columns("shots");
  const bool stored_end = has_columns(shot_cols, {"end_x_m", "end_y_m"});
  Status st = rows_of("shots", {"team", "robot_id", "t_s", "x_m", "y_m", "speed_mps", "outcome", "zone"},
                      where + " ORDER BY shot_idx", [&](const analysis::Statement& q) {
                        ShotRow s;
                        s.team = team_from_text(q.text(0));
                        if (!q.is_null(1)) s.robot_id = q.integer(1);
                        s.t_s = q.real(2);
                        s.pos_m = Vec2(q.real(3), q.real(4));
                        s.speed_mps = q.real(5);
                        s.outcome = analysis::from_text<analysis::ShotOutcome>(q.text(6));
                        s.zone = q.text(7);
                        m.shots.push_back(std::move(s));
                      });
  if (!st) return st;
  if (stored_end) {
    size_t i = 0;
    st = each_row(db, "shots", {"end_x_m", "end_y_m"}, where + " ORDER BY shot_idx", [&](const analysis::Statement& q) {
      if (i < m.shots.size() && !q.is_null(0) && !q.is_null(1)) m.shots[i].end_m = Vec2(q.real(0), q.real(1));
      ++i;
    });
    if (!st) return st;
  }
  for (auto& s : m.shots) {
    if (!s.end_m) s.end_m = shot_end_from_track(m.ball, touches, meta.field, s);
  }

  return Ok{};
}

Result<MatchData> load_match(const analysis::Connection& db, const MatchMeta& meta) {
  MatchData m;
  m.meta = meta;
  const std::string where = match_filter(meta.id);
  // An event table absent from an older database leaves its figures empty, with a note; a table that is present
  // but lacks a column the report reads is an error.
  auto rows_of = [&](const std::string& table, std::initializer_list<const char*> want, const std::string& tail,
                     auto&& row) -> Status {
    if (!db.has_table(table)) {
      m.notes.push_back("the database has no table " + table);
      return Ok{};
    }
    return each_row(db, table, want, tail, row);
  };

  if (Status s = load_referee(db, where, m); !s) return s.error();

  auto st = rows_of("tracked_samples", {"t_s", "x_m", "y_m"}, where + " AND object = 'ball' ORDER BY t_s",
                    [&](const analysis::Statement& q) {
                      m.ball.push_back({q.real(0), Vec2(q.real(1), q.real(2))});
                    });
  if (!st) return st.error();

  std::vector<TouchRow> touches;
  if (db.has_table("touches")) {
    st = each_row(db, "touches", {"t_start_s", "team", "robot_id", "x_m", "y_m"}, where + " ORDER BY t_start_s",
                  [&](const analysis::Statement& q) {
                    touches.push_back({q.real(0), team_from_text(q.text(1)), q.integer(2), Vec2(q.real(3), q.real(4))});
                  });
    if (!st) return st.error();
  }

  st = load_shots(db, where, meta, touches, rows_of, m);
  if (!st) return st.error();

  st = rows_of("possessions", {"team", "t_start_s", "t_end_s"}, where + " ORDER BY possession_idx",
               [&](const analysis::Statement& q) {
                 m.possessions.push_back({team_from_text(q.text(0)), q.real(1), q.real(2)});
               });
  if (!st) return st.error();

  st = rows_of("attack_starts", {"team", "t_s", "x_m", "y_m", "cause", "zone"}, where + " ORDER BY possession_idx",
               [&](const analysis::Statement& q) {
                 m.attack_starts.push_back({team_from_text(q.text(0)), q.real(1), Vec2(q.real(2), q.real(3)),
                                            analysis::from_text<analysis::StartCause>(q.text(4)), q.text(5)});
               });
  if (!st) return st.error();

  st = rows_of("offside_samples", {"defending_team", "line_x_m"}, where + " ORDER BY t_s, defending_team",
               [&](const analysis::Statement& q) {
                 m.offside_samples.push_back({team_from_text(q.text(0)), q.real(1)});
               });
  if (!st) return st.error();

  st = rows_of("offside", {"team", "line_x_m", "receiver_x_m", "offside"}, where + " ORDER BY pass_idx",
               [&](const analysis::Statement& q) {
                 m.offside_decisions.push_back({team_from_text(q.text(0)), q.real(1), q.real(2), q.integer(3) != 0});
               });
  if (!st) return st.error();

  st = rows_of("goals", {"team", "t_s", "revoked"}, where + " ORDER BY goal_idx", [&](const analysis::Statement& q) {
    m.goals.push_back({team_from_text(q.text(0)), q.real(1), q.integer(2) != 0});
  });
  if (!st) return st.error();

  if (Status s = load_velocity_figures(db, where, m); !s) return s.error();
  return m;
}

}  // namespace kickscope::reports::detail
