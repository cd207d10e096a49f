// `kickscope vision FRAMES... --hsv LOWER UPPER | --scan`: the thesis's colour-beacon pipeline or the KIKS
// wall scan on image files, one record per frame, optionally written as tracking-CSV detections.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "kickscope/core/units.h"
#include "kickscope/reports/image_io.h"
#include "kickscope/vision/beacon.h"
#include "kickscope/vision/camera.h"
#include "kickscope/vision/wall_scan.h"
#include "options.h"

namespace kickscope::cli {

namespace {

/// Per-frame time and robot pose from the frames.csv that `kickscope camera` writes, keyed by image file name.
struct FramePose {
  double t_s = 0.0;
  vision::Pose2 pose;
};

Result<std::map<std::string, FramePose>> read_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open the file"};
  std::string line;
  if (!std::getline(in, line)) return Error{path + ":1: empty file (no header)"};
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
  }
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int c_file = col("file"), c_t = col("t_s"), c_x = col("robot_x_m"), c_y = col("robot_y_m"),
            c_th = col("robot_theta_rad");
  if (c_file < 0 || c_t < 0 || c_x < 0 || c_y < 0 || c_th < 0) {
    return Error{path + ":1: need the columns file, t_s, robot_x_m, robot_y_m, robot_theta_rad"};
  }
  std::map<std::string, FramePose> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) f.push_back(v);
    try {
      const auto need = static_cast<size_t>(std::max({c_file, c_t, c_x, c_y, c_th}));
      if (f.size() <= need) throw std::invalid_argument("short row");
      FramePose p;
      p.t_s = std::stod(f[static_cast<size_t>(c_t)]);
      p.pose.pos_m = Vec2(std::stod(f[static_cast<size_t>(c_x)]), std::stod(f[static_cast<size_t>(c_y)]));
      p.pose.theta_rad = std::stod(f[static_cast<size_t>(c_th)]);
      out[f[static_cast<size_t>(c_file)]] = p;
    } catch (const std::exception&) {
      return Error{path + ":" + std::to_string(n) + ": not a frame row: '" + line.substr(0, 60) + "'"};
    }
  }
  return out;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

int cmd_vision(const Args& args) {
  namespace po = boost::program_options;
  std::vector<std::string> files;
  std::vector<std::string> hsv_text;
  double min_area = 0.0;
  int morphology = 0;
  double hfov_deg = vision::kDefaultHfovDeg;
  double tilt_deg = vision::kDefaultTiltDeg;
  double cam_height = vision::kDefaultCameraHeightM;
  bool json = false, csv = false, scan_mode = false;
  std::string out_csv, poses_path;
  double fps = 60.0;
  double target_height = 0.0215;
  int step = vision::WallScanOptions{}.column_step_px;
  double max_range = vision::WallScanOptions{}.max_range_m;
  po::options_description opts("kickscope vision FRAMES... (--hsv H,S,V H,S,V | --scan) [options]");
  opts.add_options()("help,h", "show this help")(
      "hsv", po::value<std::vector<std::string>>(&hsv_text)->multitoken(),
      "LOWER UPPER bounds, each H,S,V (OpenCV: hue 0..179, S and V 0..255); lower hue > upper hue wraps (red)")(
      "min-area", po::value<double>(&min_area)->default_value(min_area),
      "contours must have an area above this (pixels^2)")(
      "morph", po::value<int>(&morphology)->default_value(morphology), "opening+closing kernel side, pixels (0: none)")(
      "hfov", po::value<double>(&hfov_deg)->default_value(hfov_deg), "horizontal field of view, degrees")(
      "tilt", po::value<double>(&tilt_deg)->default_value(tilt_deg), "camera tilt down, degrees")(
      "cam-height", po::value<double>(&cam_height)->default_value(cam_height, fmt("%g", cam_height)),
      "camera height above the floor, m")("json", po::bool_switch(&json), "one JSON object per frame")(
      "csv", po::bool_switch(&csv), "CSV with header")(
      "out-csv", po::value<std::string>(&out_csv),
      "write the found targets as a ball tracking CSV (timestamp,position_x,position_y in mm)")(
      "poses", po::value<std::string>(&poses_path),
      "frames.csv from `kickscope camera`: frame times and robot poses, so --out-csv is in the field frame")(
      "fps", po::value<double>(&fps)->default_value(fps), "without --poses: frame rate for the timestamps")(
      "target-height", po::value<double>(&target_height)->default_value(target_height, fmt("%g", target_height)),
      "height of the target's centre above the floor, m (placing it for --out-csv; default: a golf ball)")(
      "scan", po::bool_switch(&scan_mode), "wall detection into a pseudo laser scan instead of --hsv")(
      "step", po::value<int>(&step)->default_value(step), "--scan: image columns per ray")(
      "max-range", po::value<double>(&max_range)->default_value(max_range, fmt("%g", max_range)),
      "--scan: longest range reported, m")("frame", po::value<std::vector<std::string>>(&files),
                                           "image files (PNG, JPEG)");
  po::positional_options_description pos;
  pos.add("frame", -1);
  po::variables_map vm;
  if (auto rc = parse_options("vision", args, opts, vm, &pos)) return *rc;
  auto usage = [](const std::string& m) {
    std::fprintf(stderr, "kickscope vision: %s\n", m.c_str());
    return static_cast<int>(kExitUsage);
  };
  if (files.empty()) return usage("no input frames (see --help)");
  if (json && csv) return usage("--json and --csv exclude each other");
  if (scan_mode && !hsv_text.empty()) return usage("--scan and --hsv are separate modes");
  if (!scan_mode && hsv_text.empty()) return usage("need --hsv LOWER UPPER or --scan (see --help)");
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0))
    return usage("--hfov: must be in (0, 180) degrees, got " + fmt("%g", hfov_deg));
  if (step < 1) return usage("--step: must be at least 1");
  if (!(fps > 0.0)) return usage("--fps: must be positive");
  if (scan_mode && !out_csv.empty()) return usage("--out-csv needs --hsv");
  vision::HsvRange range;
  if (!scan_mode) {
    if (hsv_text.size() != 2) {
      return usage("--hsv: expected two values LOWER UPPER (H,S,V each), got " + std::to_string(hsv_text.size()));
    }
    auto lo = vision::parse_hsv(hsv_text[0], "--hsv");
    if (!lo) return usage(lo.error().message);
    auto hi = vision::parse_hsv(hsv_text[1], "--hsv");
    if (!hi) return usage(hi.error().message);
    range = {*lo, *hi};
    if (auto s = vision::validate(range, "--hsv"); !s) return usage(s.error().message);
  }
  std::map<std::string, FramePose> poses;
  if (!poses_path.empty()) {
    auto p = read_poses(poses_path);
    if (!p) {
      std::fprintf(stderr, "%s\n", p.error().message.c_str());
      return kExitUnreadable;
    }
    poses = std::move(p).value();
  }
  std::ofstream out_file;
  if (!out_csv.empty()) {
    out_file.open(out_csv);
    if (!out_file) {
      std::fprintf(stderr, "%s: cannot create the file\n", out_csv.c_str());
      return kExitFailure;
    }
    out_file << "timestamp,position_x,position_y,file,bearing_deg\n";
  }

  int rc = kExitOk;
  if (csv) std::puts(scan_mode ? "file,ray,bearing_deg,range_m" : "file,found,cx,cy,area,bearing_deg");
  const vision::BlobOptions blob{min_area, morphology};
  vision::WallScanOptions scan_options;
  scan_options.column_step_px = step;
  scan_options.max_range_m = max_range;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string& f = files[i];
    const auto read = reports::read_image(f);
    if (!read) {
      std::fprintf(stderr, "%s\n", read.error().message.c_str());  // "path: what was wrong"
      rc = kExitInputProblems;
      continue;
    }
    const cv::Mat& img = *read;
    vision::Camera camera;
    camera.intrinsics = vision::intrinsics_from_hfov(img.cols, img.rows, hfov_deg / kDegPerRad);
    camera.mount.height_m = cam_height;
    camera.mount.tilt_rad = tilt_deg / kDegPerRad;
    if (scan_mode) {
      const vision::PseudoScan scan = vision::wall_scan(img, camera, scan_options, static_cast<double>(i) / fps);
      if (json) {
        nlohmann::json rays = nlohmann::json::array();
        for (const auto& r : scan.rays)
          rays.push_back({{"bearing_deg", r.bearing_rad * kDegPerRad}, {"range_m", r.range_m}});
        std::puts(nlohmann::json{{"file", f}, {"max_range_m", scan.max_range_m}, {"rays", rays}}.dump().c_str());
      } else if (csv) {
        for (size_t k = 0; k < scan.rays.size(); ++k) {
          std::printf("%s,%zu,%.3f,%.4f\n", f.c_str(), k, scan.rays[k].bearing_rad * kDegPerRad, scan.rays[k].range_m);
        }
      } else {
        std::string line = f + ":";
        for (const auto& r : scan.rays)
          line += " " + fmt("%.1f", r.bearing_rad * kDegPerRad) + "/" + fmt("%.3f", r.range_m);
        std::puts(line.c_str());
      }
      continue;
    }
    const vision::BlobDetection d = vision::find_beacon(img, range, blob, camera);
    const double bearing_deg = d.bearing_rad * kDegPerRad;
    if (json) {
      nlohmann::json j{{"file", f}, {"found", d.found}};
      if (d.found) {
        j["cx"] = d.cx_px;
        j["cy"] = d.cy_px;
        j["area"] = d.area_px;
        j["bearing_deg"] = bearing_deg;
      }
      std::puts(j.dump().c_str());
    } else if (csv) {
      if (d.found) {
        std::printf("%s,1,%.1f,%.1f,%.1f,%.3f\n", f.c_str(), d.cx_px, d.cy_px, d.area_px, bearing_deg);
      } else {
        std::printf("%s,0,,,,\n", f.c_str());
      }
    } else if (d.found) {
      std::printf("%s: found cx=%.1f cy=%.1f area=%.1f bearing_deg=%.3f\n", f.c_str(), d.cx_px, d.cy_px, d.area_px,
                  bearing_deg);
    } else {
      std::printf("%s: not found\n", f.c_str());
    }
    if (!out_file.is_open() || !d.found) continue;
    double t_s = static_cast<double>(i) / fps;
    vision::Pose2 pose;  // identity: positions in the robot frame
    if (!poses.empty()) {
      auto it = poses.find(std::filesystem::path(f).filename().string());
      if (it == poses.end()) {
        std::fprintf(stderr, "%s: no pose for this frame in %s\n", f.c_str(), poses_path.c_str());
        rc = kExitInputProblems;
        continue;
      }
      t_s = it->second.t_s;
      pose = it->second.pose;
    }
    const auto p = vision::pixel_to_floor(camera, Vec2(d.cx_px, d.cy_px), target_height);
    if (!p) {
      std::fprintf(stderr, "%s: target at or above the camera's horizon, not placed\n", f.c_str());
      continue;
    }
    const Vec2 q = vision::robot_to_field(pose, *p);
    out_file << fmt("%.6f", t_s) << "," << fmt("%.1f", q.x() * 1000.0) << "," << fmt("%.1f", q.y() * 1000.0) << "," << f
             << "," << fmt("%.3f", bearing_deg) << "\n";
  }
  if (out_file.is_open()) {
    out_file.close();
    if (!out_file) {
      std::fprintf(stderr, "%s: cannot write the file\n", out_csv.c_str());
      return kExitFailure;
    }
  }
  return rc;
}

}  // namespace kickscope::cli
