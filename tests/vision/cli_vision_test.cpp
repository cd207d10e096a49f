// `kickscope vision` on the fixture images and `kickscope camera` on a small simulated log, run as the real
// executable: outputs, error texts and exit codes, and detections read back by the tracking-CSV importer.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "kickscope/core/units.h"
#include "kickscope/importers/csv_tracking.h"
#include "kickscope/reports/image_io.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope {
namespace {

using testing::run_kickscope;
using testing::TempDir;

const std::string kData = std::string(KICKSCOPE_DATA_DIR) + "/vision/";
const std::string kViolet = "--hsv 144,60,70 150,255,255";

std::string fixture(const std::string& name) {
  return "'" + kData + name + "'";
}

/// Rows of a simple CSV (no quoting) as column name -> value.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    if (!l.empty() && l.back() == ',') out.emplace_back();
    return out;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

std::map<std::string, std::map<std::string, std::string>> truth() {
  std::map<std::string, std::map<std::string, std::string>> t;
  for (auto& r : read_csv(kData + "truth.csv")) t[r["file"]] = r;
  return t;
}

TEST(CliVision, FindsTheBeaconInTheFixtures) {
  const auto r = run_kickscope("vision " + fixture("beacon_violet.png") + " " + fixture("beacon_violet.jpg") + " " +
                               fixture("no_beacon.png") + " " + fixture("red_beacon.png") + " " + kViolet + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::stringstream ss(r.out);
  std::vector<nlohmann::json> recs;
  for (std::string line; std::getline(ss, line);) recs.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(recs.size(), 4u);
  auto t = truth();
  for (int i : {0, 1}) {
    ASSERT_TRUE(recs[i]["found"].get<bool>()) << recs[i].dump();
    const std::string name = i == 0 ? "beacon_violet.png" : "beacon_violet.jpg";
    const double du = recs[i]["cx"].get<double>() - std::stod(t[name]["beacon_u_px"]);
    const double dv = recs[i]["cy"].get<double>() - std::stod(t[name]["beacon_v_px"]);
    EXPECT_LT(std::hypot(du, dv), 1.0) << name;
    // Robot at (2.5, 1) facing 0.1 rad; beacon centre at (5.199, 1.2).
    const double bearing = rad_to_deg(std::atan2(0.2, 2.699) - 0.1);
    EXPECT_NEAR(recs[i]["bearing_deg"].get<double>(), bearing, 0.5) << name;
  }
  EXPECT_FALSE(recs[2]["found"].get<bool>());
  EXPECT_EQ(recs[2].size(), 2u);
  EXPECT_FALSE(recs[3]["found"].get<bool>());  // red is not violet
}

TEST(CliVision, RedWrapsAroundAndTextAndCsvFormats) {
  const auto wrap = run_kickscope("vision " + fixture("red_beacon.png") + " " + fixture("no_beacon.png") +
                                  " --hsv 170,100,100 8,255,255");
  ASSERT_EQ(wrap.exit_code, 0) << wrap.err;
  const std::string path = kData + "red_beacon.png";
  ASSERT_EQ(wrap.out.rfind(path + ": found cx=", 0), 0u) << wrap.out;
  EXPECT_NE(wrap.out.find("\n" + kData + "no_beacon.png: not found\n"), std::string::npos) << wrap.out;
  const auto t = truth();
  double cx = 0, cy = 0;
  ASSERT_EQ(std::sscanf(wrap.out.c_str() + path.size(), ": found cx=%lf cy=%lf", &cx, &cy), 2);
  EXPECT_LT(std::hypot(cx - std::stod(t.at("red_beacon.png").at("beacon_u_px")),
                       cy - std::stod(t.at("red_beacon.png").at("beacon_v_px"))),
            1.0);
  const auto csv = run_kickscope("vision " + fixture("no_beacon.png") + " " + kViolet + " --csv");
  ASSERT_EQ(csv.exit_code, 0);
  EXPECT_EQ(csv.out, "file,found,cx,cy,area,bearing_deg\n" + kData + "no_beacon.png,0,,,,\n");
  // The beacon covers about 14 px^2 at 160 x 120: a minimum area of 50 rejects it.
  const auto small = run_kickscope("vision " + fixture("beacon_violet.png") + " " + kViolet + " --min-area 50");
  EXPECT_EQ(small.out, kData + "beacon_violet.png: not found\n");
}

TEST(CliVision, UnreadableFramesAreReportedAndTheOthersProcessed) {
  TempDir dir;
  std::ofstream(dir.file("text.png")) << "not an image\n";
  const auto r = run_kickscope("vision '" + dir.file("missing.png") + "' " + fixture("beacon_violet.png") + " '" +
                               dir.file("text.png") + "' " + kViolet);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, dir.file("missing.png") + ": cannot open the file\n" + dir.file("text.png") +
                       ": not a PNG or JPEG image\n");
  EXPECT_EQ(r.out.rfind(kData + "beacon_violet.png: found cx=", 0), 0u) << r.out;
}

TEST(CliVision, BadArguments) {
  const std::string img = fixture("beacon_violet.png");
  struct Case {
    std::string args;
    std::string err;
  };
  const std::vector<Case> cases{
      {img + " --hsv 180,0,0 10,255,255", "kickscope vision: --hsv: hue must be in 0..179, got 180\n"},
      {img + " --hsv 1,2 10,255,255", "kickscope vision: --hsv: expected H,S,V (three integers), got '1,2'\n"},
      {img + " --hsv 10,255,255", "kickscope vision: --hsv: expected two values LOWER UPPER (H,S,V each), got 1\n"},
      {img + " --hsv 0,200,0 10,100,255", "kickscope vision: --hsv: lower saturation 200 is above upper 100\n"},
      {img, "kickscope vision: need --hsv LOWER UPPER or --scan (see --help)\n"},
      {kViolet, "kickscope vision: no input frames (see --help)\n"},
      {img + " " + kViolet + " --scan", "kickscope vision: --scan and --hsv are separate modes\n"},
      {img + " " + kViolet + " --json --csv", "kickscope vision: --json and --csv exclude each other\n"},
  };
  for (const Case& c : cases) {
    const auto r = run_kickscope("vision " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err, c.err) << c.args;
    EXPECT_EQ(r.out, "") << c.args;
  }
}

TEST(CliVision, ScanOfTheWallFixtureMatchesTheRayCast) {
  const auto r = run_kickscope("vision " + fixture("wall.png") + " --scan --json --step 8 --max-range 4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rays"].size(), 40u);
  // Robot at (0, 2) facing 1.5 rad: the +y wall's inner face is at y = 3.7 (Division B, 0.7 m boundary).
  int returns = 0;
  for (const auto& ray : j["rays"]) {
    const double range = ray["range_m"].get<double>();
    if (range <= 0.0) continue;
    const double a = 1.5 + deg_to_rad(ray["bearing_deg"].get<double>());
    const double truth_m = 1.7 / std::sin(a);
    EXPECT_LT(std::abs(range - truth_m), 0.05 * truth_m) << ray.dump();
    ++returns;
  }
  EXPECT_GE(returns, 30);
}

TEST(CliVision, OutCsvInTheRobotFrameAndPoseErrors) {
  TempDir dir;
  const std::string det = dir.file("det.csv");
  const std::string orange = " --hsv 5,120,80 22,255,255";
  // The fixture's ball at (3.2, 1.3) seen from (2.5, 1.0) facing 0.1 rad: (0.727, 0.229) m in the robot frame.
  const auto r = run_kickscope("vision " + fixture("no_beacon.png") + " " + fixture("beacon_violet.png") + orange +
                               " --fps 30 --out-csv '" + det + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto frames = csv::read_tracking_csv(det, "");
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_EQ(frames->size(), 1u);  // no_beacon.png faces away from the ball
  EXPECT_NEAR((*frames)[0].t_capture_s, 1.0 / 30.0, 1e-6);
  ASSERT_EQ((*frames)[0].balls.size(), 1u);
  const Vec2 p = (*frames)[0].balls[0].pos_m;
  const Vec2 truth(0.7 * std::cos(0.1) + 0.3 * std::sin(0.1), -0.7 * std::sin(0.1) + 0.3 * std::cos(0.1));
  EXPECT_LT((p - truth).norm(), 0.05) << p.transpose();
  // truth.csv has poses but no times: not a frames.csv.
  const auto bad = run_kickscope("vision " + fixture("beacon_violet.png") + orange + " --out-csv '" + det +
                                 "' --poses " + fixture("truth.csv"));
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_EQ(bad.err, kData + "truth.csv:1: need the columns file, t_s, robot_x_m, robot_y_m, robot_theta_rad\n");
  std::ofstream(dir.file("frames.csv")) << "frame,t_s,file,robot_x_m,robot_y_m,robot_theta_rad\n"
                                        << "0,12.5,other.png,0,0,0\n";
  const auto missing = run_kickscope("vision " + fixture("beacon_violet.png") + orange + " --out-csv '" + det +
                                     "' --poses '" + dir.file("frames.csv") + "'");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err, kData + "beacon_violet.png: no pose for this frame in " + dir.file("frames.csv") + "\n");
}

TEST(CliCamera, RendersASimulatedLogAndTheDetectionsImportBack) {
  TempDir dir;
  const std::string log = dir.file("m.log");
  ASSERT_EQ(run_kickscope("sim --duration 5 --seed 2 --out '" + log + "'").exit_code, 0);
  const std::string out = dir.file("cam");
  // 640 x 480: one pixel of the ball's centre row is 0.3 m of floor at 4 m (0.12 m camera height above its centre).
  const auto r = run_kickscope("camera '" + log + "' --robot yellow:2 --out '" + out +
                               "' --every 30 --beacon 5.2,0.8,0.15,0.06,violet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = read_csv(out + "/frames.csv");
  ASSERT_GE(rows.size(), 20u);
  EXPECT_EQ(r.out.rfind(log + ": " + std::to_string(rows.size()) + " frames to " + out + " (yellow 2 seen in ", 0), 0u)
      << r.out;
  {
    std::ifstream in(out + "/frames.csv");
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header,
              "frame,t_s,file,robot_x_m,robot_y_m,robot_theta_rad,ball_x_m,ball_y_m,ball_visible,ball_u_px,"
              "ball_v_px,beacon0_visible,beacon0_u_px,beacon0_v_px");
  }
  std::string frames;
  std::map<std::string, std::map<std::string, std::string>> by_file;
  for (const auto& row : rows) {
    const auto read = reports::read_image(out + "/" + row.at("file"));
    ASSERT_TRUE(read) << read.error().message;
    const cv::Mat& img = *read;
    ASSERT_EQ(img.cols, 640);
    ASSERT_EQ(img.rows, 480);
    by_file[row.at("file")] = row;
    if (row.at("ball_visible") == "1") frames += " '" + out + "/" + row.at("file") + "'";
  }
  ASSERT_FALSE(frames.empty());
  // The orange ball: hue 13 with a highlight up to about 18; the yellow robot tops are at 27.
  const std::string det = dir.file("det.csv");
  const auto v = run_kickscope("vision" + frames + " --hsv 5,120,80 22,255,255 --csv --poses '" + out +
                               "/frames.csv' --out-csv '" + det + "'");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  auto imported = csv::read_tracking_csv(det, "");
  ASSERT_TRUE(imported.ok()) << imported.error().message;
  ASSERT_GE(imported->size(), 20u);
  // Each detection back in the field frame, against the ball position the frame was rendered with.
  std::map<double, const std::map<std::string, std::string>*> by_time;
  for (const auto& [file, row] : by_file) by_time[std::stod(row.at("t_s"))] = &row;
  double max_err = 0.0, max_rel = 0.0;
  for (const DetectionFrame& f : *imported) {
    ASSERT_EQ(f.balls.size(), 1u);
    auto it = by_time.lower_bound(f.t_capture_s - 1e-4);
    ASSERT_NE(it, by_time.end());
    ASSERT_NEAR(it->first, f.t_capture_s, 1e-4);
    const auto& row = *it->second;
    const Vec2 ball(std::stod(row.at("ball_x_m")), std::stod(row.at("ball_y_m")));
    const Vec2 robot(std::stod(row.at("robot_x_m")), std::stod(row.at("robot_y_m")));
    const double err = (f.balls[0].pos_m - ball).norm();
    const double dist = (ball - robot).norm();
    EXPECT_LT(err, 0.03 + 0.05 * dist) << row.at("file") << " at " << dist << " m";
    max_err = std::max(max_err, err);
    max_rel = std::max(max_rel, err / dist);
  }
  std::printf("ball from %zu camera frames back to the field: max error %.3f m (%.1f %% of the distance)\n",
              imported->size(), max_err, 100.0 * max_rel);
}

TEST(CliCamera, BadArguments) {
  TempDir dir;
  struct Case {
    std::string args;
    int code;
    std::string err;
  };
  const std::string out = " --out '" + dir.file("o") + "'";
  const std::vector<Case> cases{
      {"x.log --robot green:1" + out, 2, "kickscope camera: --robot: expected yellow:ID or blue:ID, got 'green:1'\n"},
      {"x.log --robot yellow:0" + out + " --beacon 1,2,3", 2,
       "kickscope camera: --beacon: expected x,y,w,h,colour (metres, then a colour), got '1,2,3'\n"},
      {"x.log --robot yellow:0" + out + " --beacon 1,2,0.1,0.1,pink", 2,
       "kickscope camera: --beacon: unknown colour 'pink' (red, orange, yellow, green, cyan, blue, violet, magenta "
       "or H:S:V)\n"},
      {"x.log --robot yellow:0", 2, "kickscope camera: need LOG, --robot and --out (see --help)\n"},
      {"x.log --robot yellow:0" + out + " --field C", 2,
       "kickscope camera: --field: expected ssl-div-a, ssl-div-b or rcj, got 'C'\n"},
  };
  for (const Case& c : cases) {
    const auto r = run_kickscope("camera " + c.args);
    EXPECT_EQ(r.exit_code, c.code) << c.args;
    EXPECT_EQ(r.err, c.err) << c.args;
  }
  const std::string log = dir.file("m.log");
  ASSERT_EQ(run_kickscope("sim --duration 1 --players 2 --out '" + log + "'").exit_code, 0);
  const auto absent = run_kickscope("camera '" + log + "' --robot blue:7 --out '" + dir.file("absent") + "'");
  EXPECT_EQ(absent.exit_code, 1);
  EXPECT_EQ(absent.err, log + ": blue 7 is in no detection frame\n");
  // A window of the log: the 16 frames (60 Hz) from 0.5 s to 0.75 s after the first, every 5th: 4, 1/12 s apart.
  const std::string win = dir.file("win");
  const auto w = run_kickscope("camera '" + log + "' --robot yellow:0 --out '" + win +
                               "' --from 0.49 --to 0.76 --every 5 --width 64 --height 48");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const auto rows = read_csv(win + "/frames.csv");
  ASSERT_EQ(rows.size(), 4u);
  // Capture times are on the simulator's 5 ms physics steps: 5 frames (83.3 ms) are 80 or 85 ms apart.
  const double apart_s = std::stod(rows[1].at("t_s")) - std::stod(rows[0].at("t_s"));
  EXPECT_TRUE(std::abs(apart_s - 0.080) < 1e-6 || std::abs(apart_s - 0.085) < 1e-6) << apart_s;
  EXPECT_EQ(run_kickscope("camera '" + log + "' --robot yellow:0 --out '" + win + "' --from 2 --to 1").err,
            "kickscope camera: --from/--to: need 0 <= from < to\n");
  const auto missing = run_kickscope("camera '" + dir.file("none.log") + "' --robot blue:3" + out);
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_FALSE(missing.err.empty());
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
}

TEST(CliCamera, FieldTakesTheCanonicalNameAndTheOldSpelling) {
  TempDir dir;
  const std::string log = dir.file("m.log");
  ASSERT_EQ(run_kickscope("sim --duration 1 --players 2 --out '" + log + "'").exit_code, 0);
  const std::string args = "' --robot yellow:0 --max-frames 2 --width 64 --height 48 --field ";
  const auto canonical = run_kickscope("camera '" + log + "' --out '" + dir.file("c") + args + "ssl-div-a");
  ASSERT_EQ(canonical.exit_code, 0) << canonical.err;
  const auto old = run_kickscope("camera '" + log + "' --out '" + dir.file("o") + args + "A");
  ASSERT_EQ(old.exit_code, 0) << old.err;
  const auto from_log = run_kickscope("camera '" + log + "' --out '" + dir.file("l") +
                                      "' --robot yellow:0 --max-frames 2 --width 64 --height 48");
  ASSERT_EQ(from_log.exit_code, 0) << from_log.err;
  EXPECT_EQ(testing::read_bytes(dir.file("c") + "/frame_000001.png"),
            testing::read_bytes(dir.file("o") + "/frame_000001.png"));
  // The log is Division B's: rendered as Division A the walls are elsewhere.
  EXPECT_NE(testing::read_bytes(dir.file("c") + "/frame_000001.png"),
            testing::read_bytes(dir.file("l") + "/frame_000001.png"));
}

}  // namespace
}  // namespace kickscope
