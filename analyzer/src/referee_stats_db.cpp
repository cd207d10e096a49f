// Storing and printing referee statistics (see referee_stats_db.h).
#include "kickscope/analyzer/referee_stats_db.h"

#include <sqlite3.h>

#include <cstdio>
#include <iterator>
#include <nlohmann/json.hpp>
#include <vector>

namespace kickscope::analysis {

namespace {

constexpr const char* kRefereeSchema = R"sql(
CREATE TABLE IF NOT EXISTS referee_match (
  match_id INTEGER PRIMARY KEY, packets INTEGER, repeated_packets INTEGER, start_t_s REAL, duration_s REAL,
  playing_time_s REAL, starts_mid_match INTEGER, extra_time INTEGER, shootout INTEGER, stages TEXT);
CREATE TABLE IF NOT EXISTS referee_phases (
  match_id INTEGER, idx INTEGER, stage TEXT, command TEXT, for_team TEXT, start_t_s REAL, duration_s REAL,
  robot_substitution INTEGER, events TEXT, PRIMARY KEY (match_id, idx));
CREATE TABLE IF NOT EXISTS referee_team_stats (
  match_id INTEGER, team TEXT, name TEXT, goals INTEGER, goals_in_log INTEGER, goals_revoked INTEGER,
  conceded_goals INTEGER, fouls INTEGER, foul_counter INTEGER, yellow_cards INTEGER, red_cards INTEGER,
  max_active_yellow_cards INTEGER, timeouts_taken INTEGER, timeouts_left INTEGER, timeout_time_s REAL,
  penalty_shots INTEGER, penalty_goals INTEGER, ball_placements INTEGER, ball_placements_failed INTEGER,
  ball_placement_time_s REAL, PRIMARY KEY (match_id, team));
CREATE TABLE IF NOT EXISTS referee_fouls (
  match_id INTEGER, team TEXT, category TEXT, event_type TEXT, count INTEGER);
CREATE INDEX IF NOT EXISTS referee_fouls_match ON referee_fouls (match_id);
CREATE TABLE IF NOT EXISTS referee_time (
  match_id INTEGER, command_group TEXT, playing_s REAL, total_s REAL, PRIMARY KEY (match_id, command_group));
)sql";

constexpr const char* kTables[] = {"referee_match", "referee_phases", "referee_team_stats", "referee_fouls",
                                   "referee_time"};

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
    sqlite3_bind_int64(stmt_.get(), ++n_, v);
    return *this;
  }
  RefereeInserter& d(double v) {
    sqlite3_bind_double(stmt_.get(), ++n_, v);
    return *this;
  }
  RefereeInserter& s(const std::string& v) {
    sqlite3_bind_text(stmt_.get(), ++n_, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  RefereeInserter& null() {
    sqlite3_bind_null(stmt_.get(), ++n_);
    return *this;
  }
  Status step() {
    if (error_) return *error_;
    const int rc = sqlite3_step(stmt_.get());
    sqlite3_reset(stmt_.get());
    sqlite3_clear_bindings(stmt_.get());
    n_ = 0;
    if (rc != SQLITE_DONE) return Error{std::string("referee statistics: ") + sqlite3_errmsg(db_.handle())};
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
  for (const char* t : kTables) {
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
  int rc = 0;
  while ((rc = sqlite3_step(st->get())) == SQLITE_ROW) row(st->get());
  if (rc != SQLITE_DONE) return Error{std::string("referee statistics: ") + sqlite3_errmsg(db.handle())};
  return Ok{};
}

std::string col_text(sqlite3_stmt* s, int i) {
  const auto* t = sqlite3_column_text(s, i);
  return t != nullptr ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace

Status ensure_referee_stats_tables(MatchDatabase& db) {
  return db.exec(kRefereeSchema);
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
  if (*n == static_cast<int64_t>(std::size(kTables))) return true;
  return ensure_referee_stats_tables(db).ok();
}

}  // namespace

Status prune_referee_stats(MatchDatabase& db) {
  for (const char* t : kTables) {
    if (auto st = db.exec(std::string("DELETE FROM ") + t + " WHERE match_id NOT IN (SELECT id FROM matches)"); !st) {
      return st;
    }
  }
  return Ok{};
}

Status store_referee_stats(MatchDatabase& db, int64_t match_id, const RefereeStats& stats) {
  if (auto st = ensure_referee_stats_tables(db); !st) return st;
  if (auto st = db.exec("SAVEPOINT referee_stats"); !st) return st;
  if (auto st = store_all(db, match_id, stats); !st) {
    (void)db.exec("ROLLBACK TO referee_stats");
    (void)db.exec("RELEASE referee_stats");
    return st;
  }
  return db.exec("RELEASE referee_stats");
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
      [&](sqlite3_stmt* s) {
        have = true;
        std::snprintf(buf, sizeof buf,
                      "Referee: %.0f s of log, %.0f s in playing stages, %lld packets%s%s%s\n"
                      "  stages: %s\n",
                      sqlite3_column_double(s, 0), sqlite3_column_double(s, 1),
                      static_cast<long long>(sqlite3_column_int64(s, 6)),
                      sqlite3_column_int(s, 2) ? ", starts mid-match" : "",
                      sqlite3_column_int(s, 3) ? ", extra time" : "",
                      sqlite3_column_int(s, 4) ? ", penalty shoot-out" : "", col_text(s, 5).c_str());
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
      [&](sqlite3_stmt* s) {
        const std::string name = col_text(s, 0).empty() ? col_text(s, 1) : col_text(s, 0);
        char to[32], pen[32], pl[32];
        std::snprintf(to, sizeof to, "%d/%d", sqlite3_column_int(s, 8),
                      sqlite3_column_int(s, 8) + sqlite3_column_int(s, 9));
        std::snprintf(pen, sizeof pen, "%d/%d", sqlite3_column_int(s, 11), sqlite3_column_int(s, 12));
        std::snprintf(pl, sizeof pl, "%d %.0fs", sqlite3_column_int(s, 13), sqlite3_column_double(s, 14));
        std::snprintf(buf, sizeof buf, "  %-22.22s %5d %5d %5d %5d %5d %5d %9s %8.0fs %8s %9s%s\n", name.c_str(),
                      sqlite3_column_int(s, 2), sqlite3_column_int(s, 3), sqlite3_column_int(s, 4),
                      sqlite3_column_int(s, 5), sqlite3_column_int(s, 6), sqlite3_column_int(s, 7), to,
                      sqlite3_column_double(s, 10), pen, pl, sqlite3_column_int(s, 15) > 0 ? "  (revoked goals)" : "");
        out += buf;
      });
  if (!st) return st.error();
  bool any_foul = false;
  st = query_rows("SELECT team, category, event_type, count FROM referee_fouls" + where +
                      " ORDER BY team DESC, category, event_type",
                  [&](sqlite3_stmt* s) {
                    if (!any_foul) out += "\nFouls by category\n";
                    any_foul = true;
                    std::snprintf(buf, sizeof buf, "  %-7s %-28s %-40s %3d\n", col_text(s, 0).c_str(),
                                  col_text(s, 1).c_str(), col_text(s, 2).c_str(), sqlite3_column_int(s, 3));
                    out += buf;
                  });
  if (!st) return st.error();
  out += "\nTime per command (playing stages / whole log)\n";
  double playing_total = 0;
  std::vector<std::tuple<std::string, double, double>> rows;
  st = query_rows("SELECT command_group, playing_s, total_s FROM referee_time" + where + " ORDER BY rowid",
                  [&](sqlite3_stmt* s) {
                    rows.emplace_back(col_text(s, 0), sqlite3_column_double(s, 1), sqlite3_column_double(s, 2));
                    playing_total += sqlite3_column_double(s, 1);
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
      [&](sqlite3_stmt* s) {
        j["duration_s"] = sqlite3_column_double(s, 0);
        j["playing_time_s"] = sqlite3_column_double(s, 1);
        j["starts_mid_match"] = sqlite3_column_int(s, 2) != 0;
        j["extra_time"] = sqlite3_column_int(s, 3) != 0;
        j["shootout"] = sqlite3_column_int(s, 4) != 0;
        j["stages"] = col_text(s, 5);
      });
  if (!st) return st.error();
  auto& teams = j["teams"] = nlohmann::ordered_json::object();
  st = query_rows(
      "SELECT team, name, goals, goals_in_log, goals_revoked, conceded_goals, fouls, foul_counter, "
      "yellow_cards, red_cards, max_active_yellow_cards, timeouts_taken, timeouts_left, "
      "timeout_time_s, penalty_shots, penalty_goals, ball_placements, ball_placements_failed, "
      "ball_placement_time_s FROM referee_team_stats" +
          where,
      [&](sqlite3_stmt* s) {
        auto& t = teams[col_text(s, 0)];
        t["name"] = col_text(s, 1);
        const char* ints[] = {"goals", "goals_in_log", "goals_revoked", "conceded_goals", "fouls"};
        for (int k = 0; k < 5; ++k) t[ints[k]] = sqlite3_column_int(s, 2 + k);
        t["foul_counter"] = sqlite3_column_type(s, 7) == SQLITE_NULL ? nlohmann::ordered_json(nullptr)
                                                                     : nlohmann::ordered_json(sqlite3_column_int(s, 7));
        const char* more[] = {"yellow_cards", "red_cards", "max_active_yellow_cards", "timeouts_taken",
                              "timeouts_left"};
        for (int k = 0; k < 5; ++k) t[more[k]] = sqlite3_column_int(s, 8 + k);
        t["timeout_time_s"] = sqlite3_column_double(s, 13);
        t["penalty_shots"] = sqlite3_column_int(s, 14);
        t["penalty_goals"] = sqlite3_column_int(s, 15);
        t["ball_placements"] = sqlite3_column_int(s, 16);
        t["ball_placements_failed"] = sqlite3_column_int(s, 17);
        t["ball_placement_time_s"] = sqlite3_column_double(s, 18);
        t["fouls_by_type"] = nlohmann::ordered_json::object();
      });
  if (!st) return st.error();
  st = query_rows("SELECT team, event_type, count FROM referee_fouls" + where, [&](sqlite3_stmt* s) {
    teams[col_text(s, 0)]["fouls_by_type"][col_text(s, 1)] = sqlite3_column_int(s, 2);
  });
  if (!st) return st.error();
  auto& time = j["time_per_command"] = nlohmann::ordered_json::object();
  st = for_each_row(
      db, "SELECT command_group, playing_s, total_s FROM referee_time" + where + " ORDER BY rowid",
      [&](sqlite3_stmt* s) {
        time[col_text(s, 0)] = {{"playing_s", sqlite3_column_double(s, 1)}, {"total_s", sqlite3_column_double(s, 2)}};
      });
  if (!st) return st.error();
  auto& phases = j["phases"] = nlohmann::ordered_json::array();
  st = query_rows(
      "SELECT stage, command, for_team, start_t_s, duration_s, robot_substitution, events FROM "
      "referee_phases" +
          where + " ORDER BY idx",
      [&](sqlite3_stmt* s) {
        phases.push_back({{"stage", col_text(s, 0)},
                          {"command", col_text(s, 1)},
                          {"for_team", col_text(s, 2)},
                          {"start_t_s", sqlite3_column_double(s, 3)},
                          {"duration_s", sqlite3_column_double(s, 4)},
                          {"robot_substitution", sqlite3_column_int(s, 5) != 0},
                          {"events", col_text(s, 6)}});
      });
  if (!st) return st.error();
  // Team names are the file's bytes: invalid UTF-8 is replaced, not an exception.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace kickscope::analysis
