// `kickscope camera LOG --robot yellow:0 --out DIR`: renders what one robot's own camera sees at the robot and
// ball positions of a log's vision frames, as numbered PNGs plus frames.csv with the true target pixels
// (evaluation/camera_log.h).
#include <boost/program_options.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "kickscope/core/field.h"
#include "kickscope/core/text.h"
#include "kickscope/core/units.h"
#include "kickscope/evaluation/camera_log.h"
#include "options.h"

namespace kickscope::cli {

int cmd_camera(const Args& args) {
  namespace po = boost::program_options;
  std::string log_path, robot_text, out_dir, field_name;
  std::vector<std::string> beacon_texts;
  int every = 6;
  int width = 640, height = 480;
  uint64_t seed = 1;
  double hfov_deg = vision::kDefaultHfovDeg;
  double tilt_deg = vision::kDefaultTiltDeg;
  double cam_height = vision::kDefaultCameraHeightM;
  vision::LightingNoise noise{4.0, 0.04, 3.0, 0.15, 1};
  int max_frames = 0;
  double from_s = 0.0;
  double to_s = -1.0;
  po::options_description opts("kickscope camera LOG --robot yellow:ID|blue:ID --out DIR [options]");
  opts.add_options()("help,h", "show this help")("robot", po::value<std::string>(&robot_text),
                                                 "whose camera: yellow:ID or blue:ID")(
      "out", po::value<std::string>(&out_dir), "output folder (created): frame_NNNNNN.png and frames.csv")(
      "every", po::value<int>(&every)->default_value(every),
      "render every Nth camera frame in which the robot is seen (60 Hz in the simulator)")(
      "beacon", po::value<std::vector<std::string>>(&beacon_texts),
      "x,y,w,h,colour: a coloured rectangle on the wall nearest to (x, y); repeatable")(
      "width", po::value<int>(&width)->default_value(width), "image width, pixels")(
      "height", po::value<int>(&height)->default_value(height), "image height, pixels")(
      "seed", po::value<uint64_t>(&seed)->default_value(seed), "lighting-noise seed")(
      "field", po::value<std::string>(&field_name),
      "ssl-div-a, ssl-div-b or rcj (older spellings: A or diva, B or divb) instead of the log's geometry packet")(
      "hfov", po::value<double>(&hfov_deg)->default_value(hfov_deg), "horizontal field of view, degrees")(
      "tilt", po::value<double>(&tilt_deg)->default_value(tilt_deg), "camera tilt down, degrees")(
      "cam-height", po::value<double>(&cam_height)->default_value(cam_height, format_text("%g", cam_height)),
      "camera height above the floor, m")(
      "pixel-noise",
      po::value<double>(&noise.pixel_sigma)->default_value(noise.pixel_sigma, format_text("%g", noise.pixel_sigma)),
      "gaussian pixel noise, grey levels (sigma)")(
      "brightness",
      po::value<double>(&noise.brightness_sigma)
          ->default_value(noise.brightness_sigma, format_text("%g", noise.brightness_sigma)),
      "per-frame brightness drift, grey levels (sigma)")(
      "contrast",
      po::value<double>(&noise.contrast_sigma)
          ->default_value(noise.contrast_sigma, format_text("%g", noise.contrast_sigma)),
      "per-frame contrast drift (sigma of the gain)")(
      "vignetting",
      po::value<double>(&noise.vignetting)->default_value(noise.vignetting, format_text("%g", noise.vignetting)),
      "brightness loss in the corners, 0..1")("max-frames", po::value<int>(&max_frames)->default_value(0),
                                              "stop after this many frames (0: no limit)")(
      "from", po::value<double>(&from_s)->default_value(0.0),
      "start this many seconds after the log's first detection frame")(
      "to", po::value<double>(&to_s), "stop this many seconds after the log's first detection frame")(
      "log", po::value<std::string>(&log_path), "SSL log (.log or .log.gz)");
  po::positional_options_description pos;
  pos.add("log", 1);
  po::variables_map vm;
  if (auto rc = parse_options("camera", args, opts, vm, &pos)) return *rc;
  auto usage = [](const std::string& m) {
    std::fprintf(stderr, "kickscope camera: %s\n", m.c_str());
    return static_cast<int>(kExitUsage);
  };
  if (log_path.empty() || robot_text.empty() || out_dir.empty())
    return usage("need LOG, --robot and --out (see --help)");
  const auto robot = evaluation::parse_robot(robot_text);
  if (!robot) return usage("--robot: expected yellow:ID or blue:ID, got '" + robot_text + "'");
  if (every < 1) return usage("--every: must be at least 1");
  if (from_s < 0.0 || (vm.count("to") && !(to_s > from_s))) return usage("--from/--to: need 0 <= from < to");
  if (width < 16 || height < 16 || width > 8192 || height > 8192) return usage("--width/--height: must be in 16..8192");
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) return usage("--hfov: must be in (0, 180) degrees");
  if (!(noise.vignetting >= 0.0 && noise.vignetting <= 1.0)) return usage("--vignetting: must be in [0, 1]");
  if (noise.pixel_sigma < 0.0 || noise.brightness_sigma < 0.0 || noise.contrast_sigma < 0.0) {
    return usage("--pixel-noise/--brightness/--contrast: must not be negative");
  }
  evaluation::CameraLogSpec spec;
  if (vm.count("field")) {
    const auto kind = parse_field_name(field_name);
    if (!kind) return usage("--field: " + kind.error().message);
    spec.field = field_geometry(*kind);
  }
  for (const auto& t : beacon_texts) {
    auto b = evaluation::parse_beacon(t);
    if (!b) return usage(b.error().message);
    spec.beacons.push_back(*b);
  }
  noise.seed = seed;
  spec.camera.intrinsics = vision::intrinsics_from_hfov(width, height, hfov_deg / kDegPerRad);
  spec.camera.mount.height_m = cam_height;
  spec.camera.mount.tilt_rad = tilt_deg / kDegPerRad;
  spec.log_path = log_path;
  spec.robot = *robot;
  spec.out_dir = out_dir;
  spec.every = every;
  spec.noise = noise;
  spec.max_frames = max_frames;
  spec.from_s = from_s;
  if (vm.count("to")) spec.to_s = to_s;

  const evaluation::CameraLogRun run = evaluation::render_camera_log(spec);
  if (run.error) {
    std::fprintf(stderr, "%s\n", run.error->message.c_str());
    return run.unreadable_log ? kExitUnreadable : kExitFailure;
  }
  for (const auto& p : run.problems) std::fprintf(stderr, "%s\n", p.c_str());
  if (!run.have_field) {
    std::fprintf(stderr, "%s: no geometry packet in the log (use --field ssl-div-a|ssl-div-b|rcj)\n", log_path.c_str());
    return kExitInputProblems;
  }
  const std::string team(to_string(robot->team));
  if (run.seen == 0) {
    std::fprintf(stderr, "%s: %s %u is in no detection frame\n", log_path.c_str(), team.c_str(), robot->id);
    return kExitInputProblems;
  }
  std::printf("%s: %lld frames to %s (%s %u seen in %lld of %lld frames of camera %u)\n", log_path.c_str(),
              static_cast<long long>(run.written), out_dir.c_str(), team.c_str(), robot->id,
              static_cast<long long>(run.seen), static_cast<long long>(run.ticks), run.reference_camera.value_or(0));
  return run.problems.empty() ? kExitOk : kExitInputProblems;
}

}  // namespace kickscope::cli
