// `kickscope vision FRAMES... --hsv LOWER UPPER | --scan`: the thesis's colour-beacon pipeline or the KIKS
// wall scan on image files, one record per frame, optionally written as tracking-CSV detections
// (evaluation/vision_frames.h).
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "kickscope/core/text.h"
#include "kickscope/evaluation/vision_frames.h"
#include "options.h"

namespace kickscope::cli {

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
      "cam-height", po::value<double>(&cam_height)->default_value(cam_height, format_text("%g", cam_height)),
      "camera height above the floor, m")("json", po::bool_switch(&json), "one JSON object per frame")(
      "csv", po::bool_switch(&csv), "CSV with header")(
      "out-csv", po::value<std::string>(&out_csv),
      "write the found targets as a ball tracking CSV (timestamp,position_x,position_y in mm)")(
      "poses", po::value<std::string>(&poses_path),
      "frames.csv from `kickscope camera`: frame times and robot poses, so --out-csv is in the field frame")(
      "fps", po::value<double>(&fps)->default_value(fps), "without --poses: frame rate for the timestamps")(
      "target-height",
      po::value<double>(&target_height)->default_value(target_height, format_text("%g", target_height)),
      "height of the target's centre above the floor, m (placing it for --out-csv; default: a golf ball)")(
      "scan", po::bool_switch(&scan_mode), "wall detection into a pseudo laser scan instead of --hsv")(
      "step", po::value<int>(&step)->default_value(step), "--scan: image columns per ray")(
      "max-range", po::value<double>(&max_range)->default_value(max_range, format_text("%g", max_range)),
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
    return usage("--hfov: must be in (0, 180) degrees, got " + format_text("%g", hfov_deg));
  if (step < 1) return usage("--step: must be at least 1");
  if (!(fps > 0.0)) return usage("--fps: must be positive");
  if (scan_mode && !out_csv.empty()) return usage("--out-csv needs --hsv");
  evaluation::VisionFramesSpec spec;
  if (!scan_mode) {
    if (hsv_text.size() != 2) {
      return usage("--hsv: expected two values LOWER UPPER (H,S,V each), got " + std::to_string(hsv_text.size()));
    }
    auto lo = vision::parse_hsv(hsv_text[0], "--hsv");
    if (!lo) return usage(lo.error().message);
    auto hi = vision::parse_hsv(hsv_text[1], "--hsv");
    if (!hi) return usage(hi.error().message);
    spec.range = {*lo, *hi};
    if (auto s = vision::validate(spec.range, "--hsv"); !s) return usage(s.error().message);
  }
  spec.files = files;
  spec.scan = scan_mode;
  spec.blob = {min_area, morphology};
  spec.scan_options.column_step_px = step;
  spec.scan_options.max_range_m = max_range;
  spec.hfov_deg = hfov_deg;
  spec.tilt_deg = tilt_deg;
  spec.cam_height_m = cam_height;
  spec.format = json  ? evaluation::FrameFormat::kJson
                : csv ? evaluation::FrameFormat::kCsv
                      : evaluation::FrameFormat::kText;
  spec.out_csv = out_csv;
  spec.poses_path = poses_path;
  spec.fps = fps;
  spec.target_height_m = target_height;
  const evaluation::VisionFramesRun run = evaluation::run_vision_frames(spec, std::cout, std::cerr);
  if (run.error) {
    std::cerr << run.error->message << "\n";
    return run.unreadable_input ? kExitUnreadable : kExitFailure;
  }
  return run.frame_problems ? kExitInputProblems : kExitOk;
}

}  // namespace kickscope::cli
