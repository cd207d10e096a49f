// Summary tables from the match database (SQL aggregates), as text tables or JSON.
#include "kickscope/analyzer/summary.h"

#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "kickscope/analyzer/referee_stats_db.h"

namespace kickscope::analysis {

namespace {

/// SQL for the team name of a colour column `col` of a table joined with matches as m.
std::string team_name_sql(const std::string& col) {
  return "CASE WHEN " + col +
         " = 'yellow' THEN (CASE WHEN m.yellow_team = '' THEN 'yellow' ELSE m.yellow_team END) "
         "WHEN " +
         col + " = 'blue' THEN (CASE WHEN m.blue_team = '' THEN 'blue' ELSE m.blue_team END) ELSE " + col + " END";
}

}  // namespace

Result<MatchSummary> summarize(MatchDatabase& db, std::optional<int64_t> match_id) {
  MatchSummary out;
  auto rows = db.matches();
  if (!rows) return rows.error();
  for (auto& r : *rows) {
    if (!match_id || r.id == *match_id) out.matches.push_back(r);
  }
  if (match_id && out.matches.empty()) return Error{db.path() + ": no match with id " + std::to_string(*match_id)};
  const std::string where = match_id ? " AND m.id = " + std::to_string(*match_id) : std::string();

  auto run = [&](const std::string& sql, auto&& on_row) -> Status {
    auto st = db.prepare(sql);
    if (!st) return st.error();
    while (st->next()) on_row(*st);
    return st->status();
  };

  // Goals per team: from the matches' final scores, so that goals without a matched kick count too.
  std::map<std::string, int64_t> goals;
  for (const auto& m : out.matches) {
    goals[m.yellow_team.empty() ? "yellow" : m.yellow_team] += m.yellow_score;
    goals[m.blue_team.empty() ? "blue" : m.blue_team] += m.blue_score;
  }
  for (const auto& [team, n] : goals) out.goals.push_back(TeamCount{team, n});

  Status s = run("SELECT " + team_name_sql("s.team") +
                     " AS t, s.zone, COUNT(*), SUM(s.outcome = 'goal'), SUM(s.outcome = 'wide') FROM shots s JOIN "
                     "matches m ON m.id = "
                     "s.match_id WHERE 1" +
                     where + " GROUP BY t, s.zone ORDER BY t, s.zone",
                 [&](const Statement& st) {
                   ShotZoneRow r;
                   r.team = st.text(0);
                   r.zone = st.text(1);
                   r.shots = st.integer(2);
                   r.goals = st.integer(3);
                   r.wide = st.integer(4);
                   r.success_rate = r.shots ? static_cast<double>(r.goals) / static_cast<double>(r.shots) : 0.0;
                   out.shots.push_back(r);
                 });
  if (!s) return s.error();
  s = run("SELECT " + team_name_sql("a.team") +
              " AS t, a.zone, COUNT(*) FROM attack_starts a JOIN matches m ON m.id = a.match_id WHERE 1" + where +
              " GROUP BY t, a.zone ORDER BY t, a.zone",
          [&](const Statement& st) {
            out.attack_starts.push_back(AttackZoneRow{st.text(0), st.text(1), st.integer(2), 0});
          });
  if (!s) return s.error();
  // Percentages within each team.
  std::map<std::string, int64_t> shot_totals, start_totals;
  for (const auto& r : out.shots) shot_totals[r.team] += r.shots;
  for (const auto& r : out.attack_starts) start_totals[r.team] += r.starts;
  for (auto& r : out.shots) r.percent = 100.0 * static_cast<double>(r.shots) / static_cast<double>(shot_totals[r.team]);
  for (auto& r : out.attack_starts) {
    r.percent = 100.0 * static_cast<double>(r.starts) / static_cast<double>(start_totals[r.team]);
  }

  std::map<std::string, OffsideRow> offside;
  s = run("SELECT " + team_name_sql("o.team") +
              " AS t, COUNT(*), SUM(o.offside) FROM offside o JOIN matches m ON m.id = o.match_id WHERE 1" + where +
              " GROUP BY t",
          [&](const Statement& st) {
            OffsideRow& r = offside[st.text(0)];
            r.team = st.text(0);
            r.passes = st.integer(1);
            r.offside = st.integer(2);
          });
  if (!s) return s.error();
  // The line a team faces is the one its opponent defends: samples of the other colour.
  s = run("SELECT " + team_name_sql("CASE o.defending_team WHEN 'yellow' THEN 'blue' ELSE 'yellow' END") +
              " AS t, AVG(o.line_x_m) FROM offside_samples o JOIN matches m ON m.id = o.match_id WHERE 1" + where +
              " GROUP BY t",
          [&](const Statement& st) {
            OffsideRow& r = offside[st.text(0)];
            r.team = st.text(0);
            r.average_line_x_m = st.real(1);
          });
  if (!s) return s.error();
  for (auto& [team, row] : offside) out.offside.push_back(row);
  return out;
}

std::string to_text(const MatchSummary& s) {
  std::string out;
  char line[512];
  auto add = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    out += line;
  };
  add("%-5s %-12s %-24s %-24s %s\n", "id", "division", "yellow", "blue", "score");
  for (const auto& m : s.matches) {
    add("%-5lld %-12s %-24s %-24s %lld:%lld  (%s, %.0f s)\n", static_cast<long long>(m.id), m.division.c_str(),
        m.yellow_team.c_str(), m.blue_team.c_str(), static_cast<long long>(m.yellow_score),
        static_cast<long long>(m.blue_score), m.file_name.c_str(), m.duration_s);
  }
  out += "\nGoals per team\n";
  for (const auto& g : s.goals) add("  %-24s %lld\n", g.team.c_str(), static_cast<long long>(g.count));
  out += "\nShots per zone\n";
  add("  %-24s %-16s %6s %7s %6s %6s %8s\n", "team", "zone", "shots", "share", "goals", "wide", "success");
  for (const auto& r : s.shots) {
    add("  %-24s %-16s %6lld %6.1f%% %6lld %6lld %7.1f%%\n", r.team.c_str(), r.zone.c_str(),
        static_cast<long long>(r.shots), r.percent, static_cast<long long>(r.goals), static_cast<long long>(r.wide),
        100.0 * r.success_rate);
  }
  out += "\nAttack starts per team and zone\n";
  add("  %-24s %-16s %6s %7s\n", "team", "zone", "starts", "share");
  for (const auto& r : s.attack_starts) {
    add("  %-24s %-16s %6lld %6.1f%%\n", r.team.c_str(), r.zone.c_str(), static_cast<long long>(r.starts), r.percent);
  }
  out += "\nOffside (passing team; line in its attack frame, m)\n";
  add("  %-24s %8s %8s %10s\n", "team", "passes", "offside", "avg line");
  for (const auto& r : s.offside) {
    if (r.average_line_x_m) {
      add("  %-24s %8lld %8lld %10.2f\n", r.team.c_str(), static_cast<long long>(r.passes),
          static_cast<long long>(r.offside), *r.average_line_x_m);
    } else {
      add("  %-24s %8lld %8lld %10s\n", r.team.c_str(), static_cast<long long>(r.passes),
          static_cast<long long>(r.offside), "-");
    }
  }
  return out;
}

std::string to_json(const MatchSummary& s) {
  nlohmann::json j;
  j["matches"] = nlohmann::json::array();
  for (const auto& m : s.matches) {
    j["matches"].push_back({{"id", m.id},
                            {"file_name", m.file_name},
                            {"sha256", m.sha256},
                            {"division", m.division},
                            {"yellow_team", m.yellow_team},
                            {"blue_team", m.blue_team},
                            {"yellow_score", m.yellow_score},
                            {"blue_score", m.blue_score},
                            {"duration_s", m.duration_s},
                            {"kickscope_version", m.kickscope_version}});
  }
  j["goals"] = nlohmann::json::array();
  for (const auto& g : s.goals) j["goals"].push_back({{"team", g.team}, {"goals", g.count}});
  j["shots"] = nlohmann::json::array();
  for (const auto& r : s.shots) {
    j["shots"].push_back({{"team", r.team},
                          {"zone", r.zone},
                          {"shots", r.shots},
                          {"percent", r.percent},
                          {"goals", r.goals},
                          {"wide", r.wide},
                          {"success_rate", r.success_rate}});
  }
  j["attack_starts"] = nlohmann::json::array();
  for (const auto& r : s.attack_starts) {
    j["attack_starts"].push_back({{"team", r.team}, {"zone", r.zone}, {"starts", r.starts}, {"percent", r.percent}});
  }
  j["offside"] = nlohmann::json::array();
  for (const auto& r : s.offside) {
    nlohmann::json o = {{"team", r.team}, {"passes", r.passes}, {"offside", r.offside}};
    o["average_line_x_m"] = r.average_line_x_m ? nlohmann::json(*r.average_line_x_m) : nlohmann::json(nullptr);
    j["offside"].push_back(o);
  }
  // Team and file names are the database's bytes: invalid UTF-8 is replaced, not an exception.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

Result<std::string> summary_text(MatchDatabase& db, const MatchSummary& summary) {
  std::string text = to_text(summary);
  for (const auto& m : summary.matches) {
    auto r = format_referee_stats(db, m.id);
    if (!r) return r.error();
    text += "\nMatch " + std::to_string(m.id) + ": " + *r;
  }
  return text;
}

}  // namespace kickscope::analysis
