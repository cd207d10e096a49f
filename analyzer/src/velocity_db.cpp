// Storage and text tables of velocity-tracking results (see velocity_db.h).
#include "kickscope/analyzer/velocity_db.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <sqlite3.h>

#include "kickscope/core/text.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {

namespace {

constexpr const char* kVelocitySchema = R"sql(
CREATE TABLE IF NOT EXISTS velocity_tracking (
  match_id INTEGER NOT NULL, team TEXT NOT NULL, robot_id INTEGER NOT NULL,
  reference TEXT NOT NULL, signal TEXT NOT NULL, axis TEXT NOT NULL,
  samples INTEGER NOT NULL, rmse REAL, max_abs_error REAL, latency_s REAL, peak_correlation REAL,
  rmse_aligned REAL,
  PRIMARY KEY (match_id, team, robot_id, reference, signal, axis));
CREATE TABLE IF NOT EXISTS velocity_segments (
  match_id INTEGER NOT NULL, team TEXT NOT NULL, robot_id INTEGER NOT NULL, signal TEXT NOT NULL,
  axis TEXT NOT NULL, t_start_s REAL NOT NULL, t_end_s REAL NOT NULL, from_value REAL NOT NULL,
  to_value REAL NOT NULL, cmd_rise_time_s REAL, rise_time_s REAL, overshoot REAL, settling_time_s REAL);
CREATE INDEX IF NOT EXISTS velocity_segments_robot ON velocity_segments (match_id, team, robot_id, signal);
)sql";

void bind_real(sqlite3_stmt* st, int col, double v) {
  if (std::isnan(v)) {
    sqlite3_bind_null(st, col);
  } else {
    sqlite3_bind_double(st, col, v);
  }
}

void bind_text(sqlite3_stmt* st, int col, std::string_view s) {
  sqlite3_bind_text(st, col, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
}

double real_col(sqlite3_stmt* st, int col) {
  return sqlite3_column_type(st, col) == SQLITE_NULL ? kNaN : sqlite3_column_double(st, col);
}

std::string text_col(sqlite3_stmt* st, int col) {
  const unsigned char* t = sqlite3_column_text(st, col);
  return t == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(t));
}

Axis axis_from(const std::string& s) {
  if (s == "left") return Axis::kLeft;
  if (s == "angular") return Axis::kAngular;
  return Axis::kForward;
}

Error step_error(MatchDatabase& db) {
  return Error{db.path() + ": sqlite: " + sqlite3_errmsg(db.handle())};
}

std::string ms(double s) {
  return std::isnan(s) ? "-" : format_text("%.1f", s * 1e3);
}

std::string num(double v, const char* format) {
  return std::isnan(v) ? "-" : format_text(format, v);
}

}  // namespace

Status ensure_velocity_tables(MatchDatabase& db) {
  return db.exec(kVelocitySchema);
}

Status store_velocity(MatchDatabase& db, int64_t match_id, std::string_view team, int64_t robot_id,
                      std::string_view reference, std::string_view signal, const TrackingReport& report) {
  if (Status s = ensure_velocity_tables(db); !s) return s;
  // A savepoint: on its own a transaction, inside an import part of the match's transaction.
  if (Status s = db.exec("SAVEPOINT store_velocity"); !s) return s;
  auto fail = [&db](Error e) {
    (void)db.exec("ROLLBACK TO store_velocity");
    (void)db.exec("RELEASE store_velocity");
    return Status(std::move(e));
  };
  {
    auto del = db.prepare(
        "DELETE FROM velocity_tracking WHERE match_id=?1 AND team=?2 AND robot_id=?3 AND reference=?4 AND "
        "signal=?5");
    if (!del) return fail(del.error());
    sqlite3_bind_int64(del->get(), 1, match_id);
    bind_text(del->get(), 2, team);
    sqlite3_bind_int64(del->get(), 3, robot_id);
    bind_text(del->get(), 4, reference);
    bind_text(del->get(), 5, signal);
    if (sqlite3_step(del->get()) != SQLITE_DONE) return fail(step_error(db));
  }
  {
    auto ins = db.prepare("INSERT INTO velocity_tracking VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12)");
    if (!ins) return fail(ins.error());
    for (Axis axis : kAxes) {
      const AxisMetrics& m = report.axes[static_cast<size_t>(axis)];
      sqlite3_stmt* st = ins->get();
      sqlite3_reset(st);
      sqlite3_bind_int64(st, 1, match_id);
      bind_text(st, 2, team);
      sqlite3_bind_int64(st, 3, robot_id);
      bind_text(st, 4, reference);
      bind_text(st, 5, signal);
      bind_text(st, 6, to_string(axis));
      sqlite3_bind_int64(st, 7, m.samples);
      bind_real(st, 8, m.rmse);
      bind_real(st, 9, m.max_abs_error);
      bind_real(st, 10, m.latency_s);
      bind_real(st, 11, m.peak_correlation);
      bind_real(st, 12, m.rmse_aligned);
      if (sqlite3_step(st) != SQLITE_DONE) return fail(step_error(db));
    }
  }
  if (reference == "command") {
    auto del = db.prepare("DELETE FROM velocity_segments WHERE match_id=?1 AND team=?2 AND robot_id=?3 AND signal=?4");
    if (!del) return fail(del.error());
    sqlite3_bind_int64(del->get(), 1, match_id);
    bind_text(del->get(), 2, team);
    sqlite3_bind_int64(del->get(), 3, robot_id);
    bind_text(del->get(), 4, signal);
    if (sqlite3_step(del->get()) != SQLITE_DONE) return fail(step_error(db));
    auto ins = db.prepare("INSERT INTO velocity_segments VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13)");
    if (!ins) return fail(ins.error());
    for (const StepSegment& seg : report.segments) {
      sqlite3_stmt* st = ins->get();
      sqlite3_reset(st);
      sqlite3_bind_int64(st, 1, match_id);
      bind_text(st, 2, team);
      sqlite3_bind_int64(st, 3, robot_id);
      bind_text(st, 4, signal);
      bind_text(st, 5, to_string(seg.axis));
      sqlite3_bind_double(st, 6, seg.t_start_s);
      sqlite3_bind_double(st, 7, seg.t_end_s);
      sqlite3_bind_double(st, 8, seg.from);
      sqlite3_bind_double(st, 9, seg.to);
      bind_real(st, 10, seg.cmd_rise_time_s);
      bind_real(st, 11, seg.rise_time_s);
      bind_real(st, 12, seg.overshoot);
      bind_real(st, 13, seg.settling_time_s);
      if (sqlite3_step(st) != SQLITE_DONE) return fail(step_error(db));
    }
  }
  return db.exec("RELEASE store_velocity");
}

Result<VelocityTables> load_velocity(MatchDatabase& db, std::optional<int64_t> match_id,
                                     std::optional<int64_t> robot_id) {
  // Created where the connection may; a reader's is query-only (see MatchDatabase::open), and a database stored
  // before velocity tracking was then reads as one with no velocity rows.
  auto present = db.query_int(
      "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('velocity_tracking', "
      "'velocity_segments')");
  if (!present) return present.error();
  if (*present != 2 && !ensure_velocity_tables(db)) return VelocityTables{};
  VelocityTables out;
  const std::string where = " WHERE (?1 IS NULL OR match_id=?1) AND (?2 IS NULL OR robot_id=?2)";
  auto bind_filters = [&](sqlite3_stmt* st) {
    if (match_id) sqlite3_bind_int64(st, 1, *match_id);
    if (robot_id) sqlite3_bind_int64(st, 2, *robot_id);
  };
  {
    auto q = db.prepare(
        "SELECT match_id, team, robot_id, reference, signal, axis, samples, rmse, max_abs_error, latency_s, "
        "peak_correlation, rmse_aligned FROM velocity_tracking" +
        where +
        " ORDER BY match_id, team, robot_id, reference DESC, signal, CASE axis WHEN 'forward' THEN 0 WHEN 'left' "
        "THEN 1 ELSE 2 END");
    if (!q) return q.error();
    sqlite3_stmt* st = q->get();
    bind_filters(st);
    int rc = 0;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      VelocityRow r;
      r.match_id = sqlite3_column_int64(st, 0);
      r.team = text_col(st, 1);
      r.robot_id = sqlite3_column_int64(st, 2);
      r.reference = text_col(st, 3);
      r.signal = text_col(st, 4);
      r.axis = axis_from(text_col(st, 5));
      r.metrics.samples = sqlite3_column_int64(st, 6);
      r.metrics.rmse = real_col(st, 7);
      r.metrics.max_abs_error = real_col(st, 8);
      r.metrics.latency_s = real_col(st, 9);
      r.metrics.peak_correlation = real_col(st, 10);
      r.metrics.rmse_aligned = real_col(st, 11);
      out.rows.push_back(std::move(r));
    }
    if (rc != SQLITE_DONE) return step_error(db);
  }
  {
    auto q = db.prepare(
        "SELECT match_id, team, robot_id, signal, axis, t_start_s, t_end_s, from_value, to_value, cmd_rise_time_s, "
        "rise_time_s, overshoot, settling_time_s FROM velocity_segments" +
        where + " ORDER BY match_id, team, robot_id, signal, t_start_s");
    if (!q) return q.error();
    sqlite3_stmt* st = q->get();
    bind_filters(st);
    int rc = 0;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      VelocitySegmentRow r;
      r.match_id = sqlite3_column_int64(st, 0);
      r.team = text_col(st, 1);
      r.robot_id = sqlite3_column_int64(st, 2);
      r.signal = text_col(st, 3);
      r.segment.axis = axis_from(text_col(st, 4));
      r.segment.t_start_s = sqlite3_column_double(st, 5);
      r.segment.t_end_s = sqlite3_column_double(st, 6);
      r.segment.from = sqlite3_column_double(st, 7);
      r.segment.to = sqlite3_column_double(st, 8);
      r.segment.cmd_rise_time_s = real_col(st, 9);
      r.segment.rise_time_s = real_col(st, 10);
      r.segment.overshoot = real_col(st, 11);
      r.segment.settling_time_s = real_col(st, 12);
      out.segments.push_back(std::move(r));
    }
    if (rc != SQLITE_DONE) return step_error(db);
  }
  return out;
}

std::string format_velocity_tables(const VelocityTables& tables) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-6s %-8s %-5s %-9s %-9s %-8s %7s %8s %8s %9s %6s %9s\n", "match", "team", "robot",
                "reference", "signal", "axis", "samples", "rmse", "max_abs", "latency", "corr", "rmse_lag");
  out += line;
  for (const VelocityRow& r : tables.rows) {
    const AxisMetrics& m = r.metrics;
    std::snprintf(line, sizeof line, "%-6lld %-8s %-5lld %-9s %-9s %-8s %7lld %8s %8s %9s %6s %9s\n",
                  static_cast<long long>(r.match_id), r.team.c_str(), static_cast<long long>(r.robot_id),
                  r.reference.c_str(), r.signal.c_str(), std::string(to_string(r.axis)).c_str(),
                  static_cast<long long>(m.samples), num(m.rmse, "%.3f").c_str(), num(m.max_abs_error, "%.3f").c_str(),
                  (ms(m.latency_s) + (std::isnan(m.latency_s) ? "" : "ms")).c_str(),
                  num(m.peak_correlation, "%.2f").c_str(), num(m.rmse_aligned, "%.3f").c_str());
    out += line;
  }
  if (!tables.segments.empty()) {
    out += "\n";
    std::snprintf(line, sizeof line, "%-6s %-8s %-5s %-9s %-8s %9s %7s %7s %9s %9s %9s %9s\n", "match", "team", "robot",
                  "signal", "axis", "t_start", "from", "to", "cmd_rise", "rise", "overshoot", "settling");
    out += line;
    for (const VelocitySegmentRow& r : tables.segments) {
      const StepSegment& s = r.segment;
      std::snprintf(line, sizeof line, "%-6lld %-8s %-5lld %-9s %-8s %9.3f %7.2f %7.2f %9s %9s %9s %9s\n",
                    static_cast<long long>(r.match_id), r.team.c_str(), static_cast<long long>(r.robot_id),
                    r.signal.c_str(), std::string(to_string(s.axis)).c_str(), s.t_start_s, s.from, s.to,
                    ms(s.cmd_rise_time_s).c_str(), ms(s.rise_time_s).c_str(),
                    (num(100.0 * s.overshoot, "%.1f") + (std::isnan(s.overshoot) ? "" : "%")).c_str(),
                    ms(s.settling_time_s).c_str());
      out += line;
    }
  }
  return out;
}

}  // namespace kickscope::analysis
