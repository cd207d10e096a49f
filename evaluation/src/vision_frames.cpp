// The vision pipeline over image files (see vision_frames.h).
#include "kickscope/evaluation/vision_frames.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "kickscope/core/text.h"
#include "kickscope/core/units.h"
#include "kickscope/reports/image_io.h"

namespace kickscope::evaluation {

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

void write_scan(const std::string& file, const vision::PseudoScan& scan, FrameFormat format, std::ostream& out) {
  if (format == FrameFormat::kJson) {
    nlohmann::json rays = nlohmann::json::array();
    for (const auto& r : scan.rays)
      rays.push_back({{"bearing_deg", r.bearing_rad * kDegPerRad}, {"range_m", r.range_m}});
    out << nlohmann::json{{"file", file}, {"max_range_m", scan.max_range_m}, {"rays", rays}}.dump(
               -1, ' ', false, nlohmann::json::error_handler_t::replace)  // a file name need not be UTF-8
        << "\n";
  } else if (format == FrameFormat::kCsv) {
    for (size_t k = 0; k < scan.rays.size(); ++k) {
      out << format_text("%s,%zu,%.3f,%.4f\n", file.c_str(), k, scan.rays[k].bearing_rad * kDegPerRad,
                         scan.rays[k].range_m);
    }
  } else {
    std::string line = file + ":";
    for (const auto& r : scan.rays) {
      line += " " + format_text("%.1f", r.bearing_rad * kDegPerRad) + "/" + format_text("%.3f", r.range_m);
    }
    out << line << "\n";
  }
}

void write_detection(const std::string& file, const vision::BlobDetection& d, FrameFormat format, std::ostream& out) {
  const double bearing_deg = d.bearing_rad * kDegPerRad;
  if (format == FrameFormat::kJson) {
    nlohmann::json j{{"file", file}, {"found", d.found}};
    if (d.found) {
      j["cx"] = d.cx_px;
      j["cy"] = d.cy_px;
      j["area"] = d.area_px;
      j["bearing_deg"] = bearing_deg;
    }
    out << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";  // (file names)
  } else if (format == FrameFormat::kCsv) {
    if (d.found) {
      out << format_text("%s,1,%.1f,%.1f,%.1f,%.3f\n", file.c_str(), d.cx_px, d.cy_px, d.area_px, bearing_deg);
    } else {
      out << format_text("%s,0,,,,\n", file.c_str());
    }
  } else if (d.found) {
    out << format_text("%s: found cx=%.1f cy=%.1f area=%.1f bearing_deg=%.3f\n", file.c_str(), d.cx_px, d.cy_px,
                       d.area_px, bearing_deg);
  } else {
    out << file << ": not found\n";
  }
}

}  // namespace

VisionFramesRun run_vision_frames(const VisionFramesSpec& spec, std::ostream& out, std::ostream& err) {
  VisionFramesRun run;
  std::map<std::string, FramePose> poses;
  if (!spec.poses_path.empty()) {
    auto p = read_poses(spec.poses_path);
    if (!p) {
      run.error = p.error();
      run.unreadable_input = true;
      return run;
    }
    poses = std::move(p).value();
  }
  std::ofstream out_file;
  if (!spec.out_csv.empty()) {
    out_file.open(spec.out_csv);
    if (!out_file) {
      run.error = Error{spec.out_csv + ": cannot create the file"};
      return run;
    }
    out_file << "timestamp,position_x,position_y,file,bearing_deg\n";
  }

  if (spec.format == FrameFormat::kCsv)
    out << (spec.scan ? "file,ray,bearing_deg,range_m" : "file,found,cx,cy,area,bearing_deg") << "\n";
  for (size_t i = 0; i < spec.files.size(); ++i) {
    const std::string& f = spec.files[i];
    const auto read = reports::read_image(f);
    if (!read) {
      err << read.error().message << "\n";  // "path: what was wrong"
      run.frame_problems = true;
      continue;
    }
    const cv::Mat& img = *read;
    vision::Camera camera;
    camera.intrinsics = vision::intrinsics_from_hfov(img.cols, img.rows, spec.hfov_deg / kDegPerRad);
    camera.mount.height_m = spec.cam_height_m;
    camera.mount.tilt_rad = spec.tilt_deg / kDegPerRad;
    if (spec.scan) {
      write_scan(f, vision::wall_scan(img, camera, spec.scan_options, static_cast<double>(i) / spec.fps), spec.format,
                 out);
      continue;
    }
    const vision::BlobDetection d = vision::find_beacon(img, spec.range, spec.blob, camera);
    write_detection(f, d, spec.format, out);
    if (!out_file.is_open() || !d.found) continue;
    double t_s = static_cast<double>(i) / spec.fps;
    vision::Pose2 pose;  // identity: positions in the robot frame
    if (!poses.empty()) {
      auto it = poses.find(std::filesystem::path(f).filename().string());
      if (it == poses.end()) {
        err << f << ": no pose for this frame in " << spec.poses_path << "\n";
        run.frame_problems = true;
        continue;
      }
      t_s = it->second.t_s;
      pose = it->second.pose;
    }
    const auto p = vision::pixel_to_floor(camera, Vec2(d.cx_px, d.cy_px), spec.target_height_m);
    if (!p) {
      err << f << ": target at or above the camera's horizon, not placed\n";
      continue;
    }
    const Vec2 q = vision::robot_to_field(pose, *p);
    out_file << format_text("%.6f", t_s) << "," << format_text("%.1f", q.x() * 1000.0) << ","
             << format_text("%.1f", q.y() * 1000.0) << "," << f << ","
             << format_text("%.3f", d.bearing_rad * kDegPerRad) << "\n";
  }
  if (out_file.is_open()) {
    out_file.close();
    if (!out_file) run.error = Error{spec.out_csv + ": cannot write the file"};
  }
  return run;
}

}  // namespace kickscope::evaluation
