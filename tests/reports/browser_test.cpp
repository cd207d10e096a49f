// index.html in headless Chromium (skipped where chromium is absent): every referenced image exists and loads; the
// replay loads with no console message and no network request, draws the ball where tracked_samples has it, plays,
// and seeks from its timeline, its shots list, the keyboard and a permalink.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fixture.h"
#include "kickscope/reports/report.h"
#include "support/run.h"
#include "support/sql_rows.h"

namespace kickscope::reports {
namespace {

namespace fs = std::filesystem;

std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (fs::exists(p)) return p;
  }
  return {};
}

std::string run_command(const std::string& cmd) {
  struct Closer {
    void operator()(std::FILE* f) const { pclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> pipe(popen(cmd.c_str(), "r"));
  if (!pipe) return {};
  std::string out;
  std::array<char, 4096> buf;
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe.get())) > 0;) out.append(buf.data(), n);
  return out;
}

TEST(browser_test, every_image_of_index_html_loads) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium): browser check skipped";
  const fs::path dir = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports_browser";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "matches.db").string();
  fixture::write_sample_db(db);
  auto files = write_report({db, std::nullopt, (dir / "out").string()});
  ASSERT_TRUE(files.ok()) << files.error().message;

  std::ifstream in(files->index_html);
  std::stringstream html;
  html << in.rdbuf();
  const std::string page = html.str();
  const std::regex img_re("<img src=\"([^\"]+)\"");
  size_t referenced = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), img_re); it != std::sregex_iterator(); ++it) {
    ++referenced;
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / (*it)[1].str())) << (*it)[1].str();
  }
  ASSERT_EQ(referenced, files->images.size());

  auto dump = [&](const fs::path& index) {
    const fs::path profile = dir / "profile";
    fs::remove_all(profile);
    return run_command(chromium +
                       " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
                       "--disable-component-update --disable-sync --allow-file-access-from-files "
                       "--virtual-time-budget=10000 --user-data-dir=" +
                       profile.string() + " --dump-dom 'file://" + fs::absolute(index).string() + "' 2>/dev/null");
  };
  const std::string dom = dump(files->index_html);
  ASSERT_NE(dom.find("data-images-loaded"), std::string::npos) << "the page's load script did not run:\n"
                                                               << dom.substr(0, 500);
  EXPECT_NE(dom.find("data-images-loaded=\"" + std::to_string(referenced) + "\""), std::string::npos);
  EXPECT_NE(dom.find("data-images-failed=\"0\""), std::string::npos);

  // Remove one image: the same page now reports it.
  fs::remove(files->images.front());
  const std::string broken = dump(files->index_html);
  EXPECT_NE(broken.find("data-images-failed=\"1\""), std::string::npos);
  EXPECT_NE(broken.find("image missing: " + fs::path(files->images.front()).filename().string()), std::string::npos);
}

/// Put first into <head> of the probed page: records every error event (scripts, resources), unhandled
/// rejection and console.error/warn call of the page.
constexpr const char* kErrorHook = R"js(<script>
window.probeErrors = [];
window.addEventListener('error', function (e) {
  window.probeErrors.push(e.message || ('resource failed: ' + (e.target && (e.target.src || e.target.href))));
}, true);
window.addEventListener('unhandledrejection', function (e) { window.probeErrors.push('rejection: ' + e.reason); });
['error', 'warn'].forEach(function (k) {
  var f = console[k];
  console[k] = function () { window.probeErrors.push(k + ': ' + Array.prototype.join.call(arguments, ' ')); f.apply(console, arguments); };
});
</script>
)js";

/// Put last into <body> (after the replay's script): drives the replays as a user would and writes what it saw as
/// JSON into <body data-probe>. The page is opened at #match=1&t=10.3.
/// The end of every probe: after 2 s of play the replay is paused and the results, the errors and every resource
/// the page loaded go into the body's data-probe attribute.
constexpr const char* kProbeEnd = R"js(  } catch (e) {
    window.probeErrors.push('probe: ' + e);
  }
  setTimeout(function () {
    try {
      R.pause(1);
      out.after_play = R.state(1).t;
    } catch (e) {
      window.probeErrors.push('probe: ' + e);
    }
    out.errors = window.probeErrors;
    out.resources = performance.getEntriesByType('resource').map(function (e) { return e.name; });
    document.body.setAttribute('data-probe', JSON.stringify(out));
  }, 2000);
});
</script>
)js";

constexpr const char* kProbe = R"js(<script>
window.addEventListener('load', function () {
  var R = window.kickscopeReplay, out = {};
  try {
    out.matches = R.matches();
    var s = R.state(1);
    out.at_hash = { t: s.t, ball: s.ball, gap: s.gap };
    if (s.ball) {
      var p = R.toPx(1, s.ball.x_m, s.ball.y_m);
      var px = document.querySelector('#replay1 canvas').getContext('2d')
                   .getImageData(Math.round(p[0]), Math.round(p[1]), 1, 1).data;
      out.ball_pixel = [px[0], px[1], px[2]];
    }
    document.getElementById('replay1').focus();
    document.dispatchEvent(new KeyboardEvent('keydown', { key: '.', bubbles: true }));
    out.after_frame_key = R.state(1).t;
    var g = R.seek(1, 40);
    out.in_gap = { gap: g.gap, ball: g.ball };
    var goal = document.querySelector('#replay1 [data-event="goal"]');
    out.goal_data_t = goal ? parseFloat(goal.getAttribute('data-t')) : null;
    if (goal) goal.click();
    out.after_goal_click = R.state(1).t;
    var row = document.querySelectorAll('#replay1 tr.rp-seek')[1];
    if (row) row.click();
    out.after_row_click = R.state(1).t;
    out.link = document.querySelector('#replay1 .rp-link').getAttribute('href');
    out.robots_2 = R.seek(2, 5).robots;
    out.robots_2_unseen = R.seek(2, 2.5).robots;
    R.seek(1, 10);
    R.play(1);
    out.playing = R.state(1).playing;
)js";

std::string unescape_attribute(std::string s) {
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
      s.replace(at, from.size(), to);
    }
  }
  return s;
}

/// Opens a copy of `index_html` with kErrorHook and `probe` (which writes <body data-probe>) at `hash` in headless
/// Chromium, checks that the page logged no console message, hit no error and made no network request, and returns
/// what the probe wrote (null when it did not finish).
nlohmann::json run_probe(const std::string& chromium, const std::string& index_html, const std::string& probe,
                         const std::string& hash, const fs::path& dir) {
  std::ifstream in(index_html);
  std::stringstream text;
  text << in.rdbuf();
  std::string page = text.str();
  const size_t head = page.find("<head>\n");
  const size_t body_end = page.rfind("</body>");
  if (head == std::string::npos || body_end == std::string::npos) {
    ADD_FAILURE() << index_html << ": no <head> or </body>";
    return nullptr;
  }
  page.insert(body_end, probe);
  page.insert(head + 7, kErrorHook);
  // Beside index.html, so that its images load the same way.
  const fs::path probe_html = fs::path(index_html).parent_path() / "probe.html";
  std::ofstream(probe_html, std::ios::binary) << page;

  const fs::path log = dir / "chromium.log", net = dir / "net.json", profile = dir / "profile";
  fs::remove_all(profile);
  const std::string dom = run_command(
      chromium +
      " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
      "--disable-component-update --disable-sync --allow-file-access-from-files --virtual-time-budget=20000 "
      "--window-size=1100,900 --enable-logging=stderr --v=0 --log-net-log=" +
      net.string() + " --user-data-dir=" + profile.string() + " --dump-dom 'file://" +
      fs::absolute(probe_html).string() + hash + "' 2>" + log.string());
  const size_t at = dom.find("data-probe=\"");
  if (at == std::string::npos) {
    ADD_FAILURE() << "the probe did not finish:\n" << dom.substr(0, 800);
    return nullptr;
  }
  const size_t end = dom.find('"', at + 12);
  auto result = nlohmann::json::parse(unescape_attribute(dom.substr(at + 12, end - at - 12)));

  // No console message, no error, no network request (the page's own requests are the files beside it).
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump();
  std::ifstream log_in(log);
  for (std::string line; std::getline(log_in, line);) {
    EXPECT_EQ(line.find(":CONSOLE"), std::string::npos) << line;
  }
  for (const auto& r : result["resources"]) EXPECT_EQ(r.get<std::string>().rfind("file:", 0), 0u) << r;
  std::ifstream net_in(net);
  const auto net_log = nlohmann::json::parse(net_in, nullptr, false);
  EXPECT_FALSE(net_log.is_discarded()) << "chromium wrote no network log";
  if (net_log.is_discarded()) return result;
  const int start_job = net_log["constants"]["logEventTypes"]["URL_REQUEST_START_JOB"].get<int>();
  for (const auto& e : net_log["events"]) {
    if (e["type"] != start_job || !e.contains("params")) continue;
    // Chromium's own requests (updates, time) have no page; the page's would carry its file:// origin.
    EXPECT_EQ(e["params"].value("network_isolation_key", "").find("file://"), std::string::npos)
        << "the page made a network request: " << e["params"].value("url", "");
  }
  return result;
}

TEST(browser_test, the_replay_draws_the_tracked_samples_plays_and_seeks) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium): browser check skipped";
  const fs::path dir = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports_browser_replay";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db_path = (dir / "matches.db").string();
  fixture::write_replay_db(db_path);
  auto files = write_report({db_path, std::nullopt, (dir / "out").string()});
  ASSERT_TRUE(files.ok()) << files.error().message;

  const auto probe = run_probe(chromium, files->index_html, std::string(kProbe) + kProbeEnd, "#match=1&t=10.3", dir);
  ASSERT_TRUE(probe.is_object());

  // The ball at the permalink's time is where tracked_samples has it (mm), and the canvas draws it there.
  auto db = analysis::MatchDatabase::open(db_path, analysis::DbAccess::kRead);
  ASSERT_TRUE(db.ok()) << db.error().message;
  const auto ball = kickscope::testing::sql_rows(
      db->connection(), "SELECT x_m, y_m FROM tracked_samples WHERE match_id = 1 AND object = 'ball' AND abs(t_s - " +
                            std::to_string(fixture::kT0_s + 10.3) + ") < 1e-6");
  ASSERT_EQ(ball.size(), 1u);
  const double bx = std::stod(ball[0].substr(0, ball[0].find('|'))),
               by = std::stod(ball[0].substr(ball[0].find('|') + 1));
  EXPECT_EQ(probe["matches"], nlohmann::json::array({1, 2}));
  EXPECT_NEAR(probe["at_hash"]["t"].get<double>(), 10.3, 1e-9);
  ASSERT_TRUE(probe["at_hash"]["ball"].is_object()) << probe.dump();
  EXPECT_NEAR(probe["at_hash"]["ball"]["x_m"].get<double>(), bx, 5e-4);
  EXPECT_NEAR(probe["at_hash"]["ball"]["y_m"].get<double>(), by, 5e-4);
  const auto& rgb = probe["ball_pixel"];
  ASSERT_EQ(rgb.size(), 3u) << probe.dump();
  EXPECT_GT(rgb[0].get<int>(), 230) << rgb;  // the ball's orange, #ff8c00
  EXPECT_NEAR(rgb[1].get<int>(), 140, 25) << rgb;
  EXPECT_LT(rgb[2].get<int>(), 40) << rgb;

  // '.' steps one frame (10 Hz); in a gap nothing is drawn; the first goal and the second shot's row seek to them.
  EXPECT_NEAR(probe["after_frame_key"].get<double>(), 10.4, 1e-9);
  EXPECT_EQ(probe["in_gap"]["gap"], true);
  EXPECT_TRUE(probe["in_gap"]["ball"].is_null());
  const auto goal =
      kickscope::testing::sql_rows(db->connection(), "SELECT t_s FROM goals WHERE match_id = 1 ORDER BY t_s");
  ASSERT_FALSE(goal.empty());
  EXPECT_NEAR(probe["goal_data_t"].get<double>(), std::stod(goal[0]) - fixture::kT0_s, 1e-3);
  EXPECT_NEAR(probe["after_goal_click"].get<double>(), std::stod(goal[0]) - fixture::kT0_s, 1e-3);
  EXPECT_NEAR(probe["after_row_click"].get<double>(), 30.0, 1e-9);
  EXPECT_EQ(probe["link"], "#match=1&t=30.0");

  // Robots of match 2 where tracked_samples has them; blue 0, unseen at 2.5 s, is not drawn then.
  const auto robots = kickscope::testing::sql_rows(
      db->connection(),
      "SELECT object, robot_id, x_m, y_m FROM tracked_samples WHERE match_id = 2 AND object != 'ball' "
      "AND abs(t_s - " +
          std::to_string(fixture::kT0_s + 5.0) + ") < 1e-6 ORDER BY object DESC, robot_id");
  ASSERT_EQ(robots.size(), 3u);
  ASSERT_EQ(probe["robots_2"].size(), 3u) << probe["robots_2"];
  for (size_t i = 0; i < robots.size(); ++i) {
    std::stringstream row(robots[i]);
    std::string object, id, x, y;
    std::getline(row, object, '|');
    std::getline(row, id, '|');
    std::getline(row, x, '|');
    std::getline(row, y, '|');
    const auto& r = probe["robots_2"][i];
    EXPECT_EQ(r["team"], object);
    EXPECT_EQ(r["id"], std::stoi(id));
    EXPECT_NEAR(r["x_m"].get<double>(), std::stod(x), 5e-4) << robots[i];
    EXPECT_NEAR(r["y_m"].get<double>(), std::stod(y), 5e-4) << robots[i];
  }
  EXPECT_EQ(probe["robots_2_unseen"].size(), 2u) << probe["robots_2_unseen"];

  // It plays: 2 s of (virtual) time at 1x moves the replay on from 10 s.
  EXPECT_EQ(probe["playing"], true);
  EXPECT_GT(probe["after_play"].get<double>(), 10.5);
  EXPECT_LT(probe["after_play"].get<double>(), 12.5);
}

}  // namespace
}  // namespace kickscope::reports

namespace kickscope::reports {
namespace {

/// Drives the replay of the real dataset's match: the state at the permalink, a click on the first shot of the
/// timeline, the middle of the first gap, and playing from the shot.
constexpr const char* kRealProbe = R"js(<script>
window.addEventListener('load', function () {
  var R = window.kickscopeReplay, out = {};
  try {
    var s = R.state(1);
    out.at_hash = { t: s.t, ball: s.ball, robots: s.robots.length, gap: s.gap };
    var shot = document.querySelector('#replay1 [data-event="shot"]');
    out.shot_data_t = parseFloat(shot.getAttribute('data-t'));
    shot.click();
    out.after_shot_click = R.state(1).t;
    var gap = document.querySelector('#replay1 .rp-gap');
    out.gaps = document.querySelectorAll('#replay1 .rp-gap').length;
    var mid = (parseFloat(gap.getAttribute('data-gap-start')) + parseFloat(gap.getAttribute('data-gap-end'))) / 2;
    out.in_gap = R.seek(1, mid).gap;
    R.seek(1, out.shot_data_t);
    R.play(1);
)js";

TEST(browser_test, the_real_dataset_replays_and_seeks_from_its_timeline) {
  const fs::path dataset = fs::path(KICKSCOPE_SHARED_DIR) / "data" / "real" / "robocin-div-a" / "robocin-vs-tigers";
  if (!fs::exists(dataset)) GTEST_SKIP() << "real data not available: " << dataset;
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium): browser check skipped";
  const fs::path dir = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports_browser_real";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db_path = (dir / "real.db").string();
  const auto imported = kickscope::testing::run_kickscope("import '" + dataset.string() + "' --db '" + db_path + "'");
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  auto files = write_report({db_path, std::nullopt, (dir / "out").string()});
  ASSERT_TRUE(files.ok()) << files.error().message;

  // The ball of the 500th ball sample, in the replay at its time.
  auto db = analysis::MatchDatabase::open(db_path, analysis::DbAccess::kRead);
  ASSERT_TRUE(db.ok()) << db.error().message;
  const auto ball = kickscope::testing::sql_rows(
      db->connection(),
      "SELECT printf('%.6f', s.t_s - m.t_start_s), s.x_m, s.y_m FROM tracked_samples s JOIN matches m ON m.id = "
      "s.match_id WHERE s.match_id = 1 AND s.object = 'ball' ORDER BY s.t_s LIMIT 1 OFFSET 500");
  ASSERT_EQ(ball.size(), 1u);
  std::stringstream row(ball[0]);
  std::string t, x, y;
  std::getline(row, t, '|');
  std::getline(row, x, '|');
  std::getline(row, y, '|');
  const auto probe =
      run_probe(chromium, files->index_html, std::string(kRealProbe) + kProbeEnd, "#match=1&t=" + t, dir);
  ASSERT_TRUE(probe.is_object());
  EXPECT_NEAR(probe["at_hash"]["t"].get<double>(), std::stod(t), 1e-6);
  ASSERT_TRUE(probe["at_hash"]["ball"].is_object()) << probe.dump();
  // Within 2 cm: the sample may lie a few ms from the replay's frames (second-camera rows are thinned out).
  EXPECT_NEAR(probe["at_hash"]["ball"]["x_m"].get<double>(), std::stod(x), 0.02);
  EXPECT_NEAR(probe["at_hash"]["ball"]["y_m"].get<double>(), std::stod(y), 0.02);
  EXPECT_GT(probe["at_hash"]["robots"].get<int>(), 10);
  // Windows around the kicks: the time between them is a gap, and nothing is drawn there.
  EXPECT_GT(probe["gaps"].get<int>(), 100);
  EXPECT_EQ(probe["in_gap"], true);
  EXPECT_NEAR(probe["after_shot_click"].get<double>(), probe["shot_data_t"].get<double>(), 1e-9);
  EXPECT_GT(probe["after_play"].get<double>(), probe["shot_data_t"].get<double>() + 0.5);
}

}  // namespace
}  // namespace kickscope::reports
