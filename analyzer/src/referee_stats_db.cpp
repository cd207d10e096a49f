// Storing and printing referee statistics (see referee_stats_db.h).
#include "kickscope/analyzer/referee_stats_db.h"

#include <cstdio>
#include <iterator>
#include <nlohmann/json.hpp>
#include <vector>

namespace kickscope::analysis {

namespace {

// Binds and steps one prepared statement per row.
class RefereeInserter {
 public:
  RefereeInserter(MatchDatabase& db, const char* sql) : db_(db) {
    auto st = db.prepare(sql);
    if (st)
      stmt_ = std::move(*st);
    else
      error_ = st.error();
  }
  RefereeInserter& i(int64_t v) {
    stmt_.bind_int(++n_, v);
    return *this;
  }
  RefereeInserter& d(double v) {
    stmt_.bind_real(++n_, v);
    return *this;
  }
  RefereeInserter& s(const std::string& v) {
    stmt_.bind_text(++n_, v);
    return *this;
  }
  RefereeInserter& null() {
    stmt_.bind_null(++n_);
    return *this;
  }
  Status step() {
    if (error_) return *error_;
    n_ = 0;
    if (!stmt_.run()) return Error{db_.connection().sqlite_message()};
    return Ok{};
  }

 private:
  MatchDatabase& db_;
  Statement stmt_;
  std::optional<Error> error_;
  int n_ = 0;
};

std::string team_name(TeamColor c) {
  return std::string(to_string(c));
}

Status store_all(MatchDatabase& db, int64_t id, const RefereeStats& s) {
  for (const char* t : referee_table_names()) {
    if (auto st = db.exec(std::string("DELETE FROM ") + t + " WHERE match_id = " + std::to_string(id)); !st) return st;
  }
  std::string stages;
  for (Stage st : s.stages) stages += (stages.empty() ? "" : " ") + std::string(to_string(st));
  RefereeInserter m(db, "INSERT INTO referee_match VALUES (?,?,?,?,?,?,?,?,?,?)");
  m.i(id).i(static_cast<int64_t>(s.packets)).i(static_cast<int64_t>(s.repeated_packets));
  if (s.start_t_s)
    m.d(*s.start_t_s);
  else
    m.null();
  m.d(s.duration_s).d(s.playing_time_s).i(s.starts_mid_match).i(s.extra_time).i(s.shootout).s(stages);
  if (auto st = m.step(); !st) return st;

  RefereeInserter p(db, "INSERT INTO referee_phases VALUES (?,?,?,?,?,?,?,?,?)");
  for (size_t k = 0; k < s.phases.size(); ++k) {
    const GamePhase& ph = s.phases[k];
    std::string events;
    for (const auto& e : ph.events) events += (events.empty() ? "" : " ") + std::string(to_string(e.type));
    p.i(id).i(static_cast<int64_t>(k)).s(std::string(to_string(ph.stage))).s(std::string(to_string(ph.command)));
    p.s(team_name(ph.for_team)).d(ph.start_t_s).d(ph.duration_s).i(ph.robot_substitution).s(events);
    if (auto st = p.step(); !st) return st;
  }

  RefereeInserter t(db, "INSERT INTO referee_team_stats VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  RefereeInserter f(db, "INSERT INTO referee_fouls VALUES (?,?,?,?,?)");
  for (TeamColor c : {TeamColor::kYellow, TeamColor::kBlue}) {
    const TeamRefereeStats& ts = s.team(c);
    t.i(id).s(team_name(c)).s(ts.name).i(ts.goals).i(ts.goals_in_log).i(ts.goals_revoked).i(ts.conceded_goals);
    t.i(ts.fouls);
    if (ts.foul_counter)
      t.i(*ts.foul_counter);
    else
      t.null();
    t.i(ts.yellow_cards).i(ts.red_cards).i(ts.max_active_yellow_cards).i(ts.timeouts_taken).i(ts.timeouts_left);
    t.d(ts.timeout_time_s).i(ts.penalty_shots).i(ts.penalty_goals).i(ts.ball_placements);
    t.i(ts.ball_placements_failed).d(ts.ball_placement_time_s);
    if (auto st = t.step(); !st) return st;
    for (const auto& [type, n] : ts.fouls_by_type) {
      f.i(id).s(team_name(c)).s(std::string(to_string(category_of(type)))).s(std::string(to_string(type))).i(n);
      if (auto st = f.step(); !st) return st;
    }
  }

  RefereeInserter g(db, "INSERT INTO referee_time VALUES (?,?,?,?)");
  for (size_t k = 0; k < kCommandGroups; ++k) {
    g.i(id).s(std::string(to_string(static_cast<CommandGroup>(k)))).d(s.time_playing_s[k]).d(s.time_total_s[k]);
    if (auto st = g.step(); !st) return st;
  }
  return Ok{};
}

// Runs a query and calls `row` for each result row.
template <class F>
Status for_each_row(MatchDatabase& db, const std::string& sql, F row) {
  auto st = db.prepare(sql);
  if (!st) return st.error();
  while (st->next()) row(*st);
  if (!st->status()) return Error{st->message()};
  return Ok{};
}

}  // namespace

Status ensure_referee_stats_tables(MatchDatabase& db) {
  return db.exec(std::string(referee_tables_sql()));
}

namespace {

/// True when the referee tables exist, after creating them where the connection may: a reader's connection is
/// query-only (see MatchDatabase::open), and a database stored before referee statistics were then reads as one
/// with none stored.
Result<bool> referee_tables_present(MatchDatabase& db) {
  auto n = db.query_int(
      "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('referee_match', 'referee_phases', "
      "'referee_team_stats', 'referee_fouls', 'referee_time')");
  if (!n) return n.error();
  if (*n == static_cast<int64_t>(referee_table_names().size())) return true;
  return ensure_referee_stats_tables(db).ok();
}

}  // namespace

Status prune_referee_stats(MatchDatabase& db) {
  for (const char* t : referee_table_names()) {
    if (auto st = db.exec(std::string("DELETE FROM ") + t + " WHERE match_id NOT IN (SELECT id FROM matches)"); !st) {
      return st;
    }
  }
  return Ok{};
}

Status store_referee_stats(MatchDatabase& db, int64_t match_id, const RefereeStats& stats) {
  if (auto st = ensure_referee_stats_tables(db); !st) return st;
  auto savepoint = Savepoint::begin(db.connection(), "referee_stats");
  if (!savepoint) return savepoint.error();
  if (auto st = store_all(db, match_id, stats); !st) return st;  // the savepoint rolls back
  return savepoint->release();
}

Result<std::string> format_referee_stats(MatchDatabase& db, int64_t id) {
  auto present = referee_tables_present(db);
  if (!present) return present.error();
  const auto query_rows = [&](const std::string& sql, auto&& row) -> Status {
    return *present ? for_each_row(db, sql, row) : Status(Ok{});
  };
  const std::string where = " WHERE match_id = " + std::to_string(id);
  std::string out;
  char buf[512];
  bool have = false;
  auto st = query_rows(
      "SELECT duration_s, playing_time_s, starts_mid_match, extra_time, shootout, stages, "
      "packets FROM referee_match" +
          where,
      [&](const Statement& s) {
        have = true;
        std::snprintf(buf, sizeof buf,
                      "Referee: %.0f s of log, %.0f s in playing stages, %lld packets%s%s%s\n"
                      "  stages: %s\n",
                      s.real(0), s.real(1), static_cast<long long>(s.integer(6)),
                      static_cast<int>(s.integer(2)) ? ", starts mid-match" : "",
                      static_cast<int>(s.integer(3)) ? ", extra time" : "",
                      static_cast<int>(s.integer(4)) ? ", penalty shoot-out" : "", s.text(5).c_str());
        out += buf;
      });
  if (!st) return st.error();
  if (!have) return std::string("Referee: no referee statistics stored for this match\n");
  out += "\nReferee statistics per team\n";
  std::snprintf(buf, sizeof buf, "  %-22s %5s %5s %5s %5s %5s %5s %9s %9s %8s %9s\n", "team", "goals", "conc", "fouls",
                "yell", "red", "maxYC", "timeouts", "TO time", "penalty", "placement");
  out += buf;
  st = query_rows(
      "SELECT name, team, goals, conceded_goals, fouls, yellow_cards, red_cards, "
      "max_active_yellow_cards, timeouts_taken, timeouts_left, timeout_time_s, penalty_goals, "
      "penalty_shots, ball_placements, ball_placement_time_s, goals_revoked FROM referee_team_stats" +
          where + " ORDER BY team DESC",
      [&](const Statement& s) {
        const std::string name = s.text(0).empty() ? s.text(1) : s.text(0);
        char to[32], pen[32], pl[32];
        std::snprintf(to, sizeof to, "%d/%d", static_cast<int>(s.integer(8)),
                      static_cast<int>(s.integer(8)) + static_cast<int>(s.integer(9)));
        std::snprintf(pen, sizeof pen, "%d/%d", static_cast<int>(s.integer(11)), static_cast<int>(s.integer(12)));
        std::snprintf(pl, sizeof pl, "%d %.0fs", static_cast<int>(s.integer(13)), s.real(14));
        std::snprintf(buf, sizeof buf, "  %-22.22s %5d %5d %5d %5d %5d %5d %9s %8.0fs %8s %9s%s\n", name.c_str(),
                      static_cast<int>(s.integer(2)), static_cast<int>(s.integer(3)), static_cast<int>(s.integer(4)),
                      static_cast<int>(s.integer(5)), static_cast<int>(s.integer(6)), static_cast<int>(s.integer(7)),
                      to, s.real(10), pen, pl, static_cast<int>(s.integer(15)) > 0 ? "  (revoked goals)" : "");
        out += buf;
      });
  if (!st) return st.error();
  bool any_foul = false;
  st = query_rows("SELECT team, category, event_type, count FROM referee_fouls" + where +
                      " ORDER BY team DESC, category, event_type",
                  [&](const Statement& s) {
                    if (!any_foul) out += "\nFouls by category\n";
                    any_foul = true;
                    std::snprintf(buf, sizeof buf, "  %-7s %-28s %-40s %3d\n", s.text(0).c_str(), s.text(1).c_str(),
                                  s.text(2).c_str(), static_cast<int>(s.integer(3)));
                    out += buf;
                  });
  if (!st) return st.error();
  out += "\nTime per command (playing stages / whole log)\n";
  double playing_total = 0;
  std::vector<std::tuple<std::string, double, double>> rows;
  st = query_rows("SELECT command_group, playing_s, total_s FROM referee_time" + where + " ORDER BY rowid",
                  [&](const Statement& s) {
                    rows.emplace_back(s.text(0), s.real(1), s.real(2));
                    playing_total += s.real(1);
                  });
  if (!st) return st.error();
  for (const auto& [group, playing, total] : rows) {
    std::snprintf(buf, sizeof buf, "  %-26s %8.1f s %6.1f %%   %8.1f s\n", group.c_str(), playing,
                  playing_total > 0 ? 100.0 * playing / playing_total : 0.0, total);
    out += buf;
  }
  return out;
}

Result<std::string> referee_stats_json(MatchDatabase& db, int64_t id) {
  auto present = referee_tables_present(db);
  if (!present) return present.error();
  const auto query_rows = [&](const std::string& sql, auto&& row) -> Status {
    return *present ? for_each_row(db, sql, row) : Status(Ok{});
  };
  const std::string where = " WHERE match_id = " + std::to_string(id);
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  auto st = query_rows(
      "SELECT duration_s, playing_time_s, starts_mid_match, extra_time, shootout, stages "
      "FROM referee_match" +
          where,
      [&](const Statement& s) {
        j["duration_s"] = s.real(0);
        j["playing_time_s"] = s.real(1);
        j["starts_mid_match"] = static_cast<int>(s.integer(2)) != 0;
        j["extra_time"] = static_cast<int>(s.integer(3)) != 0;
        j["shootout"] = static_cast<int>(s.integer(4)) != 0;
        j["stages"] = s.text(5);
      });
  if (!st) return st.error();
  auto& teams = j["teams"] = nlohmann::ordered_json::object();
  st = query_rows(
      "SELECT team, name, goals, goals_in_log, goals_revoked, conceded_goals, fouls, foul_counter, "
      "yellow_cards, red_cards, max_active_yellow_cards, timeouts_taken, timeouts_left, "
      "timeout_time_s, penalty_shots, penalty_goals, ball_placements, ball_placements_failed, "
      "ball_placement_time_s FROM referee_team_stats" +
          where,
      [&](const Statement& s) {
        auto& t = teams[s.text(0)];
        t["name"] = s.text(1);
        const char* ints[] = {"goals", "goals_in_log", "goals_revoked", "conceded_goals", "fouls"};
        for (int k = 0; k < 5; ++k) t[ints[k]] = static_cast<int>(s.integer(2 + k));
        t["foul_counter"] =
            s.is_null(7) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(static_cast<int>(s.integer(7)));
        const char* more[] = {"yellow_cards", "red_cards", "max_active_yellow_cards", "timeouts_taken",
                              "timeouts_left"};
        for (int k = 0; k < 5; ++k) t[more[k]] = static_cast<int>(s.integer(8 + k));
        t["timeout_time_s"] = s.real(13);
        t["penalty_shots"] = static_cast<int>(s.integer(14));
        t["penalty_goals"] = static_cast<int>(s.integer(15));
        t["ball_placements"] = static_cast<int>(s.integer(16));
        t["ball_placements_failed"] = static_cast<int>(s.integer(17));
        t["ball_placement_time_s"] = s.real(18);
        t["fouls_by_type"] = nlohmann::ordered_json::object();
      });
  if (!st) return st.error();
  st = query_rows("SELECT team, event_type, count FROM referee_fouls" + where, [&](const Statement& s) {
    teams[s.text(0)]["fouls_by_type"][s.text(1)] = static_cast<int>(s.integer(2));
  });
  if (!st) return st.error();
  auto& time = j["time_per_command"] = nlohmann::ordered_json::object();
  st = for_each_row(db, "SELECT command_group, playing_s, total_s FROM referee_time" + where + " ORDER BY rowid",
                    [&](const Statement& s) {
                      time[s.text(0)] = {{"playing_s", s.real(1)}, {"total_s", s.real(2)}};
                    });
  if (!st) return st.error();
  auto& phases = j["phases"] = nlohmann::ordered_json::array();
  st = query_rows(
      "SELECT stage, command, for_team, start_t_s, duration_s, robot_substitution, events FROM "
      "referee_phases" +
          where + " ORDER BY idx",
      [&](const Statement& s) {
        phases.push_back({{"stage", s.text(0)},
                          {"command", s.text(1)},
                          {"for_team", s.text(2)},
                          {"start_t_s", s.real(3)},
                          {"duration_s", s.real(4)},
                          {"robot_substitution", static_cast<int>(s.integer(5)) != 0},
                          {"events", s.text(6)}});
      });
  if (!st) return st.error();
  // Team names are the file's bytes: invalid UTF-8 is replaced, not an exception.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace kickscope::analysis
