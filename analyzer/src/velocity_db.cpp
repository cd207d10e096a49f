// Storage and text tables of velocity-tracking results (see velocity_db.h).
#include "kickscope/analyzer/velocity_db.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "kickscope/core/text.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {

namespace {

/// Binds NaN as NULL.
void bind_real(Statement& st, int col, double v) {
  if (std::isnan(v)) {
    st.bind_null(col);
  } else {
    st.bind_real(col, v);
  }
}

constexpr const char* kAtSearchBound = "at the search bound";

/// Binds "" as NULL.
void bind_text_or_null(Statement& st, int col, std::string_view v) {
  if (v.empty()) {
    st.bind_null(col);
  } else {
    st.bind_text(col, v);
  }
}

/// NULL reads as NaN.
double real_col(const Statement& st, int col) {
  return st.is_null(col) ? kNaN : st.real(col);
}

Axis axis_from(const std::string& s) {
  return from_text<Axis>(s).value_or(Axis::kForward);
}

std::string ms(double s) {
  return std::isnan(s) ? "-" : format_text("%.1f", s * 1e3);
}

std::string num(double v, const char* format) {
  return std::isnan(v) ? "-" : format_text(format, v);
}

}  // namespace

namespace {

/// The columns of velocity_tracking after rmse_aligned (a table made by an earlier kickscope has none of them),
/// with their types.
constexpr std::array<std::pair<const char*, const char*>, 8> kDeadTimeColumns = {{{"latency_reason", "TEXT"},
                                                                                  {"dead_time_s", "REAL"},
                                                                                  {"dead_time_spread_s", "REAL"},
                                                                                  {"dead_time_events", "INTEGER"},
                                                                                  {"response_s", "REAL"},
                                                                                  {"rmse_dead_time", "REAL"},
                                                                                  {"dead_time_basis", "TEXT"},
                                                                                  {"dead_time_reason", "TEXT"}}};

Result<bool> has_dead_time_columns(MatchDatabase& db) {
  auto n = db.query_int("SELECT count(*) FROM pragma_table_info('velocity_tracking') WHERE name = 'dead_time_s'");
  if (!n) return n.error();
  return *n > 0;
}

}  // namespace

Status ensure_velocity_tables(MatchDatabase& db) {
  if (Status s = db.exec(std::string(velocity_tables_sql())); !s) return s;
  auto have = has_dead_time_columns(db);
  if (!have) return have.error();
  if (*have) return Ok{};
  for (const auto& [name, type] : kDeadTimeColumns) {
    if (Status s = db.exec(std::string("ALTER TABLE velocity_tracking ADD COLUMN ") + name + " " + type); !s) return s;
  }
  return Ok{};
}

Status ensure_velocity_samples_table(MatchDatabase& db) {
  return db.exec(std::string(velocity_samples_sql()));
}

Status store_velocity(MatchDatabase& db, int64_t match_id, std::string_view team, int64_t robot_id,
                      std::string_view reference, std::string_view signal, const TrackingReport& report) {
  if (Status s = ensure_velocity_tables(db); !s) return s;
  // A savepoint: on its own a transaction, inside an import part of the match's transaction.
  auto savepoint = Savepoint::begin(db.connection(), "store_velocity");
  if (!savepoint) return savepoint.error();
  // Returning an error destroys the savepoint, which rolls back to where it began.
  auto fail = [](Error e) { return Status(std::move(e)); };
  {
    auto del = db.prepare(
        "DELETE FROM velocity_tracking WHERE match_id=?1 AND team=?2 AND robot_id=?3 AND reference=?4 AND "
        "signal=?5");
    if (!del) return fail(del.error());
    del->bind_int(1, match_id);
    del->bind_text(2, team);
    del->bind_int(3, robot_id);
    del->bind_text(4, reference);
    del->bind_text(5, signal);
    if (del->step() != StepResult::kDone) return fail(del->error());
  }
  {
    auto ins = db.prepare(
        "INSERT INTO velocity_tracking VALUES "
        "(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17,?18,?19,?20)");
    if (!ins) return fail(ins.error());
    for (Axis axis : kAxes) {
      const AxisMetrics& m = report.axes[static_cast<size_t>(axis)];
      Statement& st = *ins;
      st.reset();
      st.bind_int(1, match_id);
      st.bind_text(2, team);
      st.bind_int(3, robot_id);
      st.bind_text(4, reference);
      st.bind_text(5, signal);
      st.bind_text(6, to_string(axis));
      st.bind_int(7, m.samples);
      bind_real(st, 8, m.rmse);
      bind_real(st, 9, m.max_abs_error);
      bind_real(st, 10, m.latency_s);
      bind_real(st, 11, m.peak_correlation);
      bind_real(st, 12, m.rmse_aligned);
      const DeadTime& d = m.dead_time;
      bind_text_or_null(st, 13, m.latency_at_bound ? kAtSearchBound : "");
      bind_real(st, 14, d.dead_time_s);
      bind_real(st, 15, d.spread_s);
      st.bind_int(16, d.events);
      bind_real(st, 17, d.response_s);
      bind_real(st, 18, d.rmse);
      bind_text_or_null(st, 19, d.basis);
      bind_text_or_null(st, 20, d.reason);
      if (st.step() != StepResult::kDone) return fail(st.error());
    }
  }
  if (reference == "command") {
    auto del = db.prepare("DELETE FROM velocity_segments WHERE match_id=?1 AND team=?2 AND robot_id=?3 AND signal=?4");
    if (!del) return fail(del.error());
    del->bind_int(1, match_id);
    del->bind_text(2, team);
    del->bind_int(3, robot_id);
    del->bind_text(4, signal);
    if (del->step() != StepResult::kDone) return fail(del->error());
    auto ins = db.prepare("INSERT INTO velocity_segments VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13)");
    if (!ins) return fail(ins.error());
    for (const StepSegment& seg : report.segments) {
      Statement& st = *ins;
      st.reset();
      st.bind_int(1, match_id);
      st.bind_text(2, team);
      st.bind_int(3, robot_id);
      st.bind_text(4, signal);
      st.bind_text(5, to_string(seg.axis));
      st.bind_real(6, seg.t_start_s);
      st.bind_real(7, seg.t_end_s);
      st.bind_real(8, seg.from);
      st.bind_real(9, seg.to);
      bind_real(st, 10, seg.cmd_rise_time_s);
      bind_real(st, 11, seg.rise_time_s);
      bind_real(st, 12, seg.overshoot);
      bind_real(st, 13, seg.settling_time_s);
      if (st.step() != StepResult::kDone) return fail(st.error());
    }
  }
  return savepoint->release();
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
  // A table of an earlier kickscope that a reader cannot extend reads with no dead times.
  auto dead_time_columns = has_dead_time_columns(db);
  if (!dead_time_columns) return dead_time_columns.error();
  VelocityTables out;
  const std::string where = " WHERE (?1 IS NULL OR match_id=?1) AND (?2 IS NULL OR robot_id=?2)";
  auto bind_filters = [&](Statement& st) {
    if (match_id) st.bind_int(1, *match_id);
    if (robot_id) st.bind_int(2, *robot_id);
  };
  {
    auto q = db.prepare(
        "SELECT match_id, team, robot_id, reference, signal, axis, samples, rmse, max_abs_error, latency_s, "
        "peak_correlation, rmse_aligned, " +
        std::string(*dead_time_columns ? "latency_reason, dead_time_s, dead_time_spread_s, dead_time_events, "
                                         "response_s, rmse_dead_time, dead_time_basis, dead_time_reason"
                                       : "NULL, NULL, NULL, 0, NULL, NULL, NULL, NULL") +
        " FROM velocity_tracking" + where +
        " ORDER BY match_id, team, robot_id, reference DESC, signal, CASE axis WHEN 'forward' THEN 0 WHEN 'left' "
        "THEN 1 ELSE 2 END");
    if (!q) return q.error();
    Statement& st = *q;
    bind_filters(st);
    while (st.next()) {
      VelocityRow r;
      r.match_id = st.integer(0);
      r.team = st.text(1);
      r.robot_id = st.integer(2);
      r.reference = st.text(3);
      r.signal = st.text(4);
      r.axis = axis_from(st.text(5));
      r.metrics.samples = st.integer(6);
      r.metrics.rmse = real_col(st, 7);
      r.metrics.max_abs_error = real_col(st, 8);
      r.metrics.latency_s = real_col(st, 9);
      r.metrics.peak_correlation = real_col(st, 10);
      r.metrics.rmse_aligned = real_col(st, 11);
      r.metrics.latency_at_bound = !st.is_null(12) && st.text(12) == kAtSearchBound;
      DeadTime& d = r.metrics.dead_time;
      d.dead_time_s = real_col(st, 13);
      d.spread_s = real_col(st, 14);
      d.events = st.is_null(15) ? 0 : st.integer(15);
      d.response_s = real_col(st, 16);
      d.rmse = real_col(st, 17);
      d.basis = st.is_null(18) ? "" : st.text(18);
      d.reason = st.is_null(19) ? "" : st.text(19);
      out.rows.push_back(std::move(r));
    }
    if (!st.status()) return st.status().error();
  }
  {
    auto q = db.prepare(
        "SELECT match_id, team, robot_id, signal, axis, t_start_s, t_end_s, from_value, to_value, cmd_rise_time_s, "
        "rise_time_s, overshoot, settling_time_s FROM velocity_segments" +
        where + " ORDER BY match_id, team, robot_id, signal, t_start_s");
    if (!q) return q.error();
    Statement& st = *q;
    bind_filters(st);
    while (st.next()) {
      VelocitySegmentRow r;
      r.match_id = st.integer(0);
      r.team = st.text(1);
      r.robot_id = st.integer(2);
      r.signal = st.text(3);
      r.segment.axis = axis_from(st.text(4));
      r.segment.t_start_s = st.real(5);
      r.segment.t_end_s = st.real(6);
      r.segment.from = st.real(7);
      r.segment.to = st.real(8);
      r.segment.cmd_rise_time_s = real_col(st, 9);
      r.segment.rise_time_s = real_col(st, 10);
      r.segment.overshoot = real_col(st, 11);
      r.segment.settling_time_s = real_col(st, 12);
      out.segments.push_back(std::move(r));
    }
    if (!st.status()) return st.status().error();
  }
  return out;
}

std::string format_velocity_tables(const VelocityTables& tables) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-6s %-8s %-5s %-9s %-9s %-8s %7s %8s %8s %9s %6s %9s %9s %8s %6s %9s %8s  %s\n",
                "match", "team", "robot", "reference", "signal", "axis", "samples", "rmse", "max_abs", "latency",
                "corr", "rmse_lag", "dead_time", "spread", "events", "response", "rmse_dt", "not identified");
  out += line;
  std::vector<std::string> bases;
  for (const VelocityRow& r : tables.rows) {
    const AxisMetrics& m = r.metrics;
    const DeadTime& d = m.dead_time;
    std::string why;
    if (m.latency_at_bound) why = "latency: " + std::string(kAtSearchBound);
    if (!d.reason.empty()) why += (why.empty() ? "" : "; ") + std::string("dead time: ") + d.reason;
    if (!d.basis.empty() &&
        std::find(bases.begin(), bases.end(), r.reference + " " + r.signal + ": " + d.basis) == bases.end()) {
      bases.push_back(r.reference + " " + r.signal + ": " + d.basis);
    }
    const auto with_ms = [](double s) { return ms(s) + (std::isnan(s) ? "" : "ms"); };
    std::snprintf(
        line, sizeof line, "%-6lld %-8s %-5lld %-9s %-9s %-8s %7lld %8s %8s %9s %6s %9s %9s %8s %6lld %9s %8s  %s\n",
        static_cast<long long>(r.match_id), r.team.c_str(), static_cast<long long>(r.robot_id), r.reference.c_str(),
        r.signal.c_str(), std::string(to_string(r.axis)).c_str(), static_cast<long long>(m.samples),
        num(m.rmse, "%.3f").c_str(), num(m.max_abs_error, "%.3f").c_str(), with_ms(m.latency_s).c_str(),
        num(m.peak_correlation, "%.2f").c_str(), num(m.rmse_aligned, "%.3f").c_str(), with_ms(d.dead_time_s).c_str(),
        with_ms(d.spread_s).c_str(), static_cast<long long>(d.events), with_ms(d.response_s).c_str(),
        num(d.rmse, "%.3f").c_str(), why.c_str());
    out += line;
  }
  out +=
      "(speeds and errors in m/s, rad/s for angular; latency: the cross-correlation peak (in command rows the "
      "link's delay plus the robot's slow response to commands it cannot follow: an upper bound on the link); "
      "dead_time: one fit "
      "over `events` onsets, spread its "
      "bootstrap interquartile range, response the first-order time constant, rmse_dt the error with both "
      "removed; vision firmware rows: dead_time is the vision delay, vision's positions behind the IMU over "
      "`events` windows of 2 s, positive: vision later)\n";
  for (const std::string& b : bases) out += "dead time of " + b + "\n";
  if (!tables.rows.empty() && std::none_of(tables.rows.begin(), tables.rows.end(),
                                           [](const VelocityRow& r) { return r.reference == "vision"; })) {
    out += "no vision delay: no telemetry with the firmware's estimate and IMU (nothing to compare vision with)\n";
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
