// Writes the figures of each match and index.html, the offline match report (see report.h).
#include "kickscope/reports/report.h"

#include "kickscope/core/text.h"
#include "kickscope/reports/image_io.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "figures.h"
#include "match_data.h"
#include "replay.h"
#include "replay_script.h"

namespace kickscope::reports {
namespace {

using detail::MatchData;

struct Figure {
  std::string file;  ///< name inside out_dir
  std::string caption;
  cv::Mat image;
};

/// The files of one report, each written under a temporary name in its folder and renamed to its own name only
/// once every file has been written: a report that fails (a file that cannot be written, a folder or other
/// non-file in the way of one) leaves the files of the previous report as they were and no temporary file.
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  /// Removes the temporary files not renamed by commit().
  ~StagedFiles() {
    std::error_code ec;
    for (const auto& f : files_) std::filesystem::remove(f.temporary, ec);
  }

  /// The temporary name to write `path` under: ".NAME.tmp-PID" in the same folder (a rename within one file
  /// system replaces the target in one step; the pid keeps two reports into one folder apart).
  std::string add(const std::string& path) {
    const std::filesystem::path p(path);
    const std::string temporary =
        (p.parent_path() / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
    files_.push_back({path, temporary});
    return temporary;
  }

  /// Renames every file to its name, in the order added, after checking that none of the names is taken by
  /// anything but a regular file (renaming onto a folder fails, and then the files renamed before it would be
  /// the new report's). Errors: "path: cannot write: ...".
  Status commit() {
    for (const auto& f : files_) {
      std::error_code ec;
      const auto status = std::filesystem::symlink_status(f.path, ec);
      if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
        return Error{f.path + ": cannot write: a " +
                     (std::filesystem::is_directory(status) ? std::string("folder") : std::string("non-file")) +
                     " of that name is in the way"};
      }
    }
    for (auto& f : files_) {
      std::error_code ec;
      std::filesystem::rename(f.temporary, f.path, ec);
      if (ec) return Error{f.path + ": cannot write: " + ec.message()};
      f.temporary.clear();
    }
    return Ok{};
  }

 private:
  struct File {
    std::string path;
    std::string temporary;  ///< empty once renamed
  };
  std::vector<File> files_;
};

std::string html_escape(std::string_view s) {
  return escape_markup(s);
}

std::string pct(size_t n, size_t total) {
  return total == 0 ? "-" : format_text("%.1f%%", 100.0 * static_cast<double>(n) / static_cast<double>(total));
}

constexpr TeamColor kTeams[] = {TeamColor::kBlue, TeamColor::kYellow};

std::string team_cell(const detail::MatchMeta& meta, TeamColor t) {
  return "<td><span class=\"sw " + std::string(detail::team_label(t)) + "\"></span>" +
         html_escape(detail::team_name(meta, t)) + "</td>";
}

/// A table folded under a one-line summary.
std::string folded(const std::string& title, const std::string& table) {
  return "<details><summary>" + title + "</summary>\n" + table + "</details>\n";
}

/// The summary of one match (per team: the referee's figures; goals, shots, possession), from the same rows as
/// the figures.
std::string summary_html(const MatchData& m) {
  std::ostringstream h;
  const auto& meta = m.meta;
  if (!m.referee_teams.empty()) {
    h << "<table><caption>Referee statistics</caption><tr><th>team</th><th>goals</th><th>conceded</th>"
         "<th>fouls</th><th>yellow</th><th>red</th><th>timeouts</th><th>timeout time</th><th>penalties</th>"
         "<th>placements</th><th>placement time</th></tr>\n";
    for (const auto& r : m.referee_teams) {
      h << "<tr>" << team_cell(meta, r.team) << "<td class=\"n\">" << r.goals << "</td><td class=\"n\">" << r.conceded
        << "</td><td class=\"n\">" << r.fouls << "</td><td class=\"n\">" << r.yellow_cards << "</td><td class=\"n\">"
        << r.red_cards << "</td><td class=\"n\">" << r.timeouts_taken << "</td><td class=\"n\">"
        << format_text("%.0f s", r.timeout_time_s) << "</td><td class=\"n\">" << r.penalty_goals << "/"
        << r.penalty_shots << "</td><td class=\"n\">" << r.ball_placements << "</td><td class=\"n\">"
        << format_text("%.0f s", r.ball_placement_time_s) << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<table><caption>Goals and possession</caption><tr><th>team</th><th>colour</th><th>goals</th><th>shots</th>"
       "<th>possession (time)</th></tr>\n";
  std::map<TeamColor, double> held;
  for (const auto& p : m.possessions) held[p.team] += p.t_end_s - p.t_start_s;
  for (TeamColor t : kTeams) {
    size_t shots = 0;
    for (const auto& s : m.shots) shots += s.team == t;
    const int64_t score = t == TeamColor::kBlue ? meta.blue_score : meta.yellow_score;
    h << "<tr>" << team_cell(meta, t) << "<td>" << detail::team_label(t) << "</td><td class=\"n\">" << score
      << "</td><td class=\"n\">" << shots << "</td><td class=\"n\">"
      << (meta.duration_s > 0 ? format_text("%.1f%%", 100.0 * held[t] / meta.duration_s) : "-") << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

/// The other tables of one match, each folded (the figures show the same rows).
std::string tables_html(const MatchData& m) {
  std::ostringstream out;
  std::ostringstream h;
  const auto& meta = m.meta;
  h << "<table class=\"sortable\"><caption>Shots per "
       "zone</caption><tr><th>team</th><th>zone</th><th>shots</th><th>share</th>"
       "<th>goals</th><th>wide</th><th>success</th></tr>\n";
  for (TeamColor t : kTeams) {
    struct ZoneCounts {
      size_t shots = 0, goals = 0, wide = 0;
    };
    std::map<std::string, ZoneCounts> zones;
    size_t total = 0;
    for (const auto& s : m.shots) {
      if (s.team != t) continue;
      auto& z = zones[s.zone];
      ++z.shots;
      z.goals += s.outcome == analysis::ShotOutcome::kGoal;
      z.wide += s.outcome == analysis::ShotOutcome::kWide;
      ++total;
    }
    for (const auto& [zone, c] : zones) {
      h << "<tr>" << team_cell(meta, t) << "<td>" << html_escape(zone) << "</td><td class=\"n\">" << c.shots
        << "</td><td class=\"n\">" << pct(c.shots, total) << "</td><td class=\"n\">" << c.goals
        << "</td><td class=\"n\">" << c.wide << "</td><td class=\"n\">" << pct(c.goals, c.shots) << "</td></tr>\n";
    }
  }
  if (m.shots.empty()) h << "<tr><td colspan=\"7\">no shots</td></tr>\n";
  h << "</table>\n";
  out << folded("Shots per zone", h.str());
  h.str("");

  h << "<table class=\"sortable\"><caption>Attack starts per "
       "zone</caption><tr><th>team</th><th>zone</th><th>starts</th><th>share</th>"
       "</tr>\n";
  for (TeamColor t : kTeams) {
    std::map<std::string, size_t> zones;
    size_t total = 0;
    for (const auto& a : m.attack_starts) {
      if (a.team != t) continue;
      ++zones[a.zone];
      ++total;
    }
    for (const auto& [zone, n] : zones) {
      h << "<tr>" << team_cell(meta, t) << "<td>" << html_escape(zone) << "</td><td class=\"n\">" << n
        << "</td><td class=\"n\">" << pct(n, total) << "</td></tr>\n";
    }
  }
  if (m.attack_starts.empty()) h << "<tr><td colspan=\"4\">no attack starts</td></tr>\n";
  h << "</table>\n";
  out << folded("Attack starts per zone", h.str());
  h.str("");

  h << "<table><caption>Offside (line in the attackers' frame, m from the centre line towards the defended goal)"
       "</caption><tr><th>passing team</th><th>completed passes judged</th><th>offside</th><th>average line at the "
       "passes</th><th>defending team's average line (samples)</th></tr>\n";
  for (TeamColor t : kTeams) {
    size_t n = 0, off = 0;
    double sum = 0.0;
    for (const auto& d : m.offside_decisions) {
      if (d.team != t) continue;
      ++n;
      off += d.offside;
      sum += d.line_x_m;
    }
    size_t ns = 0;
    double ssum = 0.0;
    for (const auto& s : m.offside_samples) {
      if (s.defending != other(t)) continue;
      ++ns;
      ssum += s.line_x_m;
    }
    h << "<tr>" << team_cell(meta, t) << "<td class=\"n\">" << n << "</td><td class=\"n\">" << off
      << "</td><td class=\"n\">" << (n ? format_text("%.2f", sum / static_cast<double>(n)) : "-")
      << "</td><td class=\"n\">"
      << (ns ? format_text("%.2f", ssum / static_cast<double>(ns)) + " (" + std::to_string(ns) + ")" : "-")
      << "</td></tr>\n";
  }
  h << "</table>\n";
  out << folded("Offside", h.str());
  h.str("");
  if (!m.velocity_metrics.empty()) {
    h << "<table class=\"sortable\"><caption>Velocity tracking (m/s; rad/s for angular; times in ms). Latency: the "
         "cross-correlation peak; in the command rows it adds the robot's slow response to commands it cannot "
         "follow to the link's delay, so it is an upper bound on the link. Dead time: "
         "the delay from a command onset to the first response, one first-order-plus-dead-time fit over the onsets "
         "(events: the onsets it rests on; spread: the bootstrap interquartile range); response: its time "
         "constant; error: RMSE with both removed. For the firmware estimate against vision, the dead time column "
         "is the vision delay in ms (vision's positions behind the IMU integrated; positive: vision later; events: "
         "2 s windows with motion; one figure per robot, in the forward and left rows; none without the firmware's "
         "estimate and IMU in the telemetry). &ldquo;not identified&rdquo; says why a value is missing."
         "</caption><tr><th>team</th>"
         "<th>robot</th><th>signal</th><th>reference</th><th>axis</th><th>samples</th><th>RMSE</th>"
         "<th>max |error|</th><th>latency (ms)</th><th>dead time (ms)</th><th>spread (ms)</th><th>events</th>"
         "<th>response (ms)</th><th>error after dead time</th><th>compared with</th><th>not identified</th></tr>\n";
    auto num = [](double v, const char* f) { return std::isfinite(v) ? format_text(f, v) : std::string("-"); };
    for (const auto& r : m.velocity_metrics) {
      std::string why;
      if (!r.latency_reason.empty()) why = "latency: " + r.latency_reason;
      if (!r.dead_time_reason.empty())
        why += (why.empty() ? "" : "; ") + std::string("dead time: ") + r.dead_time_reason;
      h << "<tr>" << team_cell(meta, r.team) << "<td class=\"n\">" << r.robot_id << "</td><td>" << html_escape(r.signal)
        << "</td><td>" << html_escape(r.reference) << "</td><td>" << html_escape(r.axis) << "</td><td class=\"n\">"
        << r.samples << "</td><td class=\"n\">" << num(r.rmse, "%.3f") << "</td><td class=\"n\">"
        << num(r.max_abs_error, "%.3f") << "</td><td class=\"n\">" << num(1000.0 * r.latency_s, "%.0f")
        << "</td><td class=\"n\">" << num(1000.0 * r.dead_time_s, "%.1f") << "</td><td class=\"n\">"
        << num(1000.0 * r.dead_time_spread_s, "%.1f") << "</td><td class=\"n\">" << r.dead_time_events
        << "</td><td class=\"n\">" << num(1000.0 * r.response_s, "%.1f") << "</td><td class=\"n\">"
        << num(r.rmse_dead_time, "%.3f") << "</td><td>" << html_escape(r.dead_time_basis) << "</td><td>"
        << html_escape(why) << "</td></tr>\n";
    }
    h << "</table>\n";
    out << folded("Velocity tracking (" + std::to_string(m.velocity_metrics.size()) + " rows)", h.str());
  }
  return out.str();
}

constexpr const char* kStyle = R"css(
body { font-family: sans-serif; margin: 2em auto; padding: 0 1em; max-width: 1700px; color: #282828; }
table { border-collapse: collapse; margin: 1em 2em 1em 0; display: inline-table; vertical-align: top; }
caption { font-weight: bold; text-align: left; padding-bottom: .3em; }
th, td { border: 1px solid #ccc; padding: .25em .6em; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
.sw { display: inline-block; width: .9em; height: .9em; margin-right: .4em; border: 1px solid #282828; vertical-align: middle; }
.sw.blue { background: #146edc; } .sw.yellow { background: #ffd700; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; height: auto; box-sizing: border-box; border: 1px solid #ddd; }
figcaption { color: #555; }
.note { background: #fff6d5; border-left: 4px solid #e0b000; padding: .5em 1em; }
.broken { background: #fde0e0; border-left: 4px solid #d03030; padding: .5em 1em; }
)css";

/// Marks images that failed to load and records the counts on <body> (data-images-loaded/-failed), which the
/// headless-browser test reads.
constexpr const char* kScript = R"js(
window.addEventListener('load', function () {
  var ok = 0, bad = 0;
  document.querySelectorAll('img').forEach(function (img) {
    if (img.complete && img.naturalWidth > 0) { ok++; return; }
    bad++;
    var p = document.createElement('p');
    p.className = 'broken';
    p.textContent = 'image missing: ' + img.getAttribute('src');
    img.parentNode.insertBefore(p, img);
  });
  document.body.setAttribute('data-images-loaded', ok);
  document.body.setAttribute('data-images-failed', bad);
});
)js";

}  // namespace

Result<ReportFiles> write_report(const ReportOptions& options, const ProgressFn& progress) {
  auto db = detail::open_database(options.db_path);
  if (!db) return db.error();
  auto matches = detail::load_matches(*db, options.match_id);
  if (!matches) return matches.error();
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) return Error{options.out_dir + ": cannot create: " + ec.message()};

  std::vector<MatchData> data;
  for (const auto& meta : *matches) {
    auto d = detail::load_match(*db, meta);
    if (!d) return d.error();
    data.push_back(std::move(*d));
  }
  size_t total = 0;
  for (const auto& d : data)
    total += 8 + (d.phases.empty() ? 0 : 1) + d.velocity.size() + (d.velocity_metrics.empty() ? 0 : 1);
  size_t done = 0;

  ReportFiles files;
  StagedFiles staged;
  std::ostringstream body;
  for (const auto& d : data) {
    const std::string prefix = "match" + std::to_string(d.meta.id) + "_";
    std::vector<Figure> figs;
    figs.push_back({prefix + "shot_map.png",
                    "Shot map: kick positions by outcome, ball path, attacking-third boundaries", detail::shot_map(d)});
    figs.push_back({prefix + "zones.png", "Share of shots and goals per zone", detail::zone_chart(d)});
    figs.push_back({prefix + "attack_starts_blue.png", "Attack starting points, " + d.meta.blue_team + " (blue)",
                    detail::attack_start_map(d, TeamColor::kBlue)});
    figs.push_back({prefix + "attack_starts_yellow.png", "Attack starting points, " + d.meta.yellow_team + " (yellow)",
                    detail::attack_start_map(d, TeamColor::kYellow)});
    figs.push_back({prefix + "offside_lines.png", "Average offside line per defending team", detail::offside_map(d)});
    figs.push_back(
        {prefix + "offside_distribution.png", "Distribution of the offside line", detail::offside_histogram(d)});
    figs.push_back({prefix + "possession.png", "Possession timeline", detail::possession_timeline(d)});
    figs.push_back({prefix + "ball_heatmap.png", "Ball position heatmap", detail::ball_heatmap(d)});
    if (!d.phases.empty()) {
      figs.push_back(
          {prefix + "phases.png", "Game phases: referee commands and stages over the log", detail::phase_timeline(d)});
    }
    for (const auto& r : d.velocity) {
      figs.push_back({prefix + "velocity_" + detail::team_label(r.team) + "_" + std::to_string(r.robot_id) + ".png",
                      "Velocity tracking, " + detail::team_name(d.meta, r.team) + " robot " +
                          std::to_string(r.robot_id) + " (from table " + d.velocity_table + ")",
                      detail::velocity_plot(d, r)});
    }
    if (!d.velocity_metrics.empty()) {
      figs.push_back({prefix + "velocity_tracking.png",
                      "Velocity tracking metrics per robot and axis (velocity_tracking)",
                      detail::velocity_metrics_chart(d)});
    }
    body << "<section id=\"match" << d.meta.id << "\">\n<h2>Match " << d.meta.id << ": "
         << html_escape(d.meta.yellow_team) << " (yellow) " << d.meta.yellow_score << ":" << d.meta.blue_score << " "
         << html_escape(d.meta.blue_team) << " (blue)</h2>\n<p>" << html_escape(d.meta.file_name) << ", "
         << format_text("%.0f", d.meta.duration_s) << " s, " << html_escape(d.meta.division) << " field "
         << format_text("%.2f", d.meta.field.length_m) << " x " << format_text("%.2f", d.meta.field.width_m) << " m"
         << (d.meta.field_from_log ? " (geometry from the log)" : "") << "</p>\n";
    body << summary_html(d);
    auto replay = detail::replay_html(*db, d);
    if (!replay) return replay.error();
    body << *replay;
    for (const auto& f : figs) {
      const std::string path = (std::filesystem::path(options.out_dir) / f.file).string();
      const std::string temporary = staged.add(path);
      if (Status s = write_png(temporary, f.image); !s) {
        // The folder exists and nothing is in the way: a disk that is full or fails is an environment failure
        // (exit 4 from main), and the staged files go with the unwinding.
        const std::string& m = s.error().message;  // "temporary: cannot write the image: ..."
        throw std::runtime_error(path + (m.rfind(temporary, 0) == 0 ? m.substr(temporary.size()) : ": " + m));
      }
      files.images.push_back(path);
      body << "<figure><img src=\"" << html_escape(f.file) << "\" alt=\"" << html_escape(f.caption) << "\" width=\""
           << f.image.cols << "\" height=\"" << f.image.rows << "\"><figcaption>" << html_escape(f.caption)
           << "</figcaption></figure>\n";
      if (progress) progress(++done, total);
    }
    body << tables_html(d);
    for (const auto& n : d.notes) {
      const std::string note = "Match " + std::to_string(d.meta.id) + ": " + n;
      body << "<p class=\"note\">" << html_escape(note) << ".</p>\n";
      files.notes.push_back(note);
    }
    if (d.velocity.empty()) {
      const std::string note =
          "Match " + std::to_string(d.meta.id) + ": no velocity time-series figures: " + d.velocity_note;
      body << "<p class=\"note\">" << html_escape(note) << ".</p>\n";
      files.notes.push_back(note);
    }
    body << "</section>\n";
  }

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>kickscope match "
          "report</title>\n"
       << "<style>" << kStyle << detail::kReplayStyle << "</style>\n<script>" << kScript
       << "</script>\n</head>\n<body>\n"
       << "<h1>kickscope match report</h1>\n<p>"
       << html_escape(std::filesystem::path(options.db_path).filename().string()) << ", " << data.size()
       << (data.size() == 1 ? " match" : " matches") << ". Field frame: SSL, metres, origin at the centre spot.</p>\n";
  if (data.size() > 1) {
    html << "<ul>\n";
    for (const auto& d : data) {
      html << "<li><a href=\"#match" << d.meta.id << "\">Match " << d.meta.id << ": " << html_escape(d.meta.yellow_team)
           << " " << d.meta.yellow_score << ":" << d.meta.blue_score << " " << html_escape(d.meta.blue_team)
           << "</a></li>\n";
    }
    html << "</ul>\n";
  }
  if (data.empty()) html << "<p class=\"note\">The database holds no matches.</p>\n";
  html << body.str() << "<script>" << detail::kReplayScript << detail::kTableSortScript
       << "</script>\n</body>\n</html>\n";
  files.index_html = (std::filesystem::path(options.out_dir) / "index.html").string();
  std::ofstream out(staged.add(files.index_html), std::ios::binary);
  out << html.str();
  out.close();
  if (!out) throw std::runtime_error(files.index_html + ": cannot write (the disk is full or failed)");
  if (Status s = staged.commit(); !s) return s.error();
  return files;
}

}  // namespace kickscope::reports
