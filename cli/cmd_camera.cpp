// `kickscope camera LOG --robot yellow:0 --out DIR`: renders what one robot's own camera sees at the robot and
// ball positions of a log's vision frames, as numbered PNGs plus frames.csv with the true target pixels.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "kickscope/core/units.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/reports/image_io.h"
#include "kickscope/vision/render.h"
#include "options.h"

namespace kickscope::cli {

namespace {

/// Objects not seen by any camera for longer than this are left out of the scene.
constexpr double kStaleS = 0.1;

struct RobotKey {
  TeamColor team;
  uint32_t id;
  auto operator<=>(const RobotKey&) const = default;
};

struct SeenRobot {
  Vec2 pos_m;
  double orientation_rad;
  double t_s;
};

std::optional<RobotKey> parse_robot(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string team = text.substr(0, colon);
  const std::string id = text.substr(colon + 1);
  if (id.empty() || id.size() > 3 || id.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  if (team == "yellow") return RobotKey{TeamColor::kYellow, static_cast<uint32_t>(std::stoul(id))};
  if (team == "blue") return RobotKey{TeamColor::kBlue, static_cast<uint32_t>(std::stoul(id))};
  return std::nullopt;
}

/// "x,y,w,h,colour" in metres and a colour name or H:S:V.
Result<vision::Beacon> parse_beacon(const std::string& text) {
  const Error bad{"--beacon: expected x,y,w,h,colour (metres, then a colour), got '" + text + "'"};
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (parts.size() != 5) return bad;
  double v[4];
  for (size_t i = 0; i < 4; ++i) {
    size_t used = 0;
    try {
      v[i] = std::stod(parts[i], &used);
    } catch (const std::exception&) {
      return bad;
    }
    if (used != parts[i].size() || !std::isfinite(v[i])) return bad;
  }
  if (!(v[2] > 0.0 && v[3] > 0.0)) return Error{"--beacon: width and height must be positive, got '" + text + "'"};
  auto colour = vision::parse_colour(parts[4], "--beacon");
  if (!colour) return colour.error();
  vision::Beacon b;
  b.pos_m = Vec2(v[0], v[1]);
  b.width_m = v[2];
  b.height_m = v[3];
  b.color = *colour;
  return b;
}

std::optional<FieldGeometry> named_field(const std::string& name) {
  if (name == "A") return ssl_2024::division_a();
  if (name == "B") return ssl_2024::division_b();
  if (name == "rcj") return rcj_2024::soccer_field();
  return std::nullopt;
}

std::string num(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string view_columns(const std::optional<vision::TargetView>& v) {
  if (!v) return ",,";
  std::string s = v->visible() ? "1," : "0,";
  if (v->in_front)
    s += num("%.2f", v->center_px.x()) + "," + num("%.2f", v->center_px.y());
  else
    s += ",";
  return s;
}

}  // namespace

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
      "field", po::value<std::string>(&field_name), "A, B or rcj instead of the log's geometry packet")(
      "hfov", po::value<double>(&hfov_deg)->default_value(hfov_deg), "horizontal field of view, degrees")(
      "tilt", po::value<double>(&tilt_deg)->default_value(tilt_deg), "camera tilt down, degrees")(
      "cam-height", po::value<double>(&cam_height)->default_value(cam_height, num("%g", cam_height)),
      "camera height above the floor, m")(
      "pixel-noise",
      po::value<double>(&noise.pixel_sigma)->default_value(noise.pixel_sigma, num("%g", noise.pixel_sigma)),
      "gaussian pixel noise, grey levels (sigma)")(
      "brightness",
      po::value<double>(&noise.brightness_sigma)
          ->default_value(noise.brightness_sigma, num("%g", noise.brightness_sigma)),
      "per-frame brightness drift, grey levels (sigma)")(
      "contrast",
      po::value<double>(&noise.contrast_sigma)->default_value(noise.contrast_sigma, num("%g", noise.contrast_sigma)),
      "per-frame contrast drift (sigma of the gain)")(
      "vignetting", po::value<double>(&noise.vignetting)->default_value(noise.vignetting, num("%g", noise.vignetting)),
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
  const auto robot = parse_robot(robot_text);
  if (!robot) return usage("--robot: expected yellow:ID or blue:ID, got '" + robot_text + "'");
  if (every < 1) return usage("--every: must be at least 1");
  if (from_s < 0.0 || (vm.count("to") && !(to_s > from_s))) return usage("--from/--to: need 0 <= from < to");
  if (width < 16 || height < 16 || width > 8192 || height > 8192) return usage("--width/--height: must be in 16..8192");
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) return usage("--hfov: must be in (0, 180) degrees");
  if (!(noise.vignetting >= 0.0 && noise.vignetting <= 1.0)) return usage("--vignetting: must be in [0, 1]");
  if (noise.pixel_sigma < 0.0 || noise.brightness_sigma < 0.0 || noise.contrast_sigma < 0.0) {
    return usage("--pixel-noise/--brightness/--contrast: must not be negative");
  }
  std::optional<FieldGeometry> field;
  if (vm.count("field")) {
    field = named_field(field_name);
    if (!field) return usage("--field: must be A, B or rcj, got '" + field_name + "'");
  }
  std::vector<vision::Beacon> beacons;
  for (const auto& t : beacon_texts) {
    auto b = parse_beacon(t);
    if (!b) return usage(b.error().message);
    beacons.push_back(*b);
  }
  noise.seed = seed;
  vision::Camera camera;
  camera.intrinsics = vision::intrinsics_from_hfov(width, height, hfov_deg / kDegPerRad);
  camera.mount.height_m = cam_height;
  camera.mount.tilt_rad = tilt_deg / kDegPerRad;

  auto reader = ssl_log::LogReader::open(log_path);
  if (!reader) {
    std::fprintf(stderr, "%s\n", reader.error().message.c_str());
    return kExitUnreadable;
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  std::ofstream csv(std::filesystem::path(out_dir) / "frames.csv");
  if (ec || !csv) {
    std::fprintf(stderr, "%s: cannot create the output folder or its frames.csv\n", out_dir.c_str());
    return kExitFailure;
  }
  csv << "frame,t_s,file,robot_x_m,robot_y_m,robot_theta_rad,ball_x_m,ball_y_m,ball_visible,ball_u_px,ball_v_px";
  for (size_t i = 0; i < beacons.size(); ++i) {
    const std::string b = "beacon" + std::to_string(i);
    csv << "," << b << "_visible," << b << "_u_px," << b << "_v_px";
  }
  csv << "\n";

  ssl_log::MessageDecoder decoder;
  ssl_log::Record rec;
  VisionPacket packet;
  std::map<RobotKey, SeenRobot> robots;
  std::optional<std::pair<BallDetection, double>> ball;  // detection, capture time
  std::optional<uint32_t> reference_camera;
  double t_first = 0.0;
  std::vector<std::string> problems;
  int64_t ticks = 0, seen = 0, written = 0;
  bool stop = false;
  while (!stop && reader->next(rec)) {
    if (rec.type != ssl_log::kVision2014 && rec.type != ssl_log::kVision2010) continue;
    if (Status st = decoder.decode_vision(rec.payload, rec.type == ssl_log::kVision2010, packet); !st) {
      problems.push_back(log_path + ":" + std::to_string(rec.offset) + ": " + st.error().message);
      continue;
    }
    if (packet.geometry && !field) field = packet.geometry->field;
    if (!packet.detection) continue;
    const DetectionFrame& d = *packet.detection;
    const double t = d.t_capture_s;
    for (const RobotDetection& r : d.robots) {
      if (!r.id) continue;
      robots[RobotKey{r.team, *r.id}] = SeenRobot{r.pos_m, r.orientation_rad.value_or(0.0), t};
    }
    const BallDetection* best = nullptr;
    for (const BallDetection& b : d.balls) {
      if (best == nullptr || b.confidence > best->confidence) best = &b;
    }
    if (best != nullptr) ball = std::make_pair(*best, t);
    // Frames are the reference camera's (the first one in the log); the scene merges every camera.
    if (!reference_camera) {
      reference_camera = d.camera_id;
      t_first = t;
    }
    if (d.camera_id != *reference_camera) continue;
    if (vm.count("to") && t - t_first > to_s) break;
    if (t - t_first < from_s) continue;
    ++ticks;
    const auto self = robots.find(*robot);
    if (self == robots.end() || t - self->second.t_s > kStaleS || !field) continue;
    if (seen++ % every != 0) continue;

    vision::Scene scene;
    scene.field = *field;
    scene.style = vision::default_style(*field);
    scene.beacons = beacons;
    for (const auto& [key, r] : robots) {
      if (key == *robot || t - r.t_s > kStaleS) continue;
      vision::SceneRobot sr;
      sr.pos_m = r.pos_m;
      sr.orientation_rad = r.orientation_rad;
      sr.radius_m = field->max_robot_radius_m;
      if (key.team == TeamColor::kBlue) sr.top = vision::Bgr{220, 90, 0};
      scene.robots.push_back(sr);
    }
    if (ball && t - ball->second <= kStaleS) {
      vision::SceneBall sb;
      sb.pos_m = ball->first.pos_m;
      sb.z_m = std::max(0.0, ball->first.z_m.value_or(0.0));
      sb.radius_m = field->ball_radius_m;
      scene.ball = sb;
    }
    const vision::Pose2 pose{self->second.pos_m, self->second.orientation_rad};
    const vision::RenderedFrame frame = vision::render_view(scene, camera, pose, noise, static_cast<uint64_t>(written));
    const std::string name = num("frame_%06.0f.png", static_cast<double>(written));
    if (Status s = reports::write_png((std::filesystem::path(out_dir) / name).string(), frame.bgr); !s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      return kExitFailure;
    }
    csv << written << "," << num("%.6f", t) << "," << name << "," << num("%.4f", pose.pos_m.x()) << ","
        << num("%.4f", pose.pos_m.y()) << "," << num("%.4f", pose.theta_rad) << ",";
    if (scene.ball)
      csv << num("%.4f", scene.ball->pos_m.x()) << "," << num("%.4f", scene.ball->pos_m.y()) << ",";
    else
      csv << ",,";
    csv << view_columns(frame.ball);
    for (const auto& b : frame.beacons) csv << "," << view_columns(b);
    csv << "\n";
    ++written;
    if (max_frames > 0 && written >= max_frames) stop = true;
  }
  if (!stop && reader->end() != ssl_log::ReadEnd::kEndOfFile && reader->error()) {
    problems.push_back(reader->error()->message);
  }
  csv.close();
  if (!csv) {
    std::fprintf(stderr, "%s/frames.csv: cannot write the file\n", out_dir.c_str());
    return kExitFailure;
  }
  for (const auto& p : problems) std::fprintf(stderr, "%s\n", p.c_str());
  if (!field) {
    std::fprintf(stderr, "%s: no geometry packet in the log (use --field A|B|rcj)\n", log_path.c_str());
    return kExitInputProblems;
  }
  if (seen == 0) {
    std::fprintf(stderr, "%s: %s %u is in no detection frame\n", log_path.c_str(),
                 std::string(to_string(robot->team)).c_str(), robot->id);
    return kExitInputProblems;
  }
  std::printf("%s: %lld frames to %s (%s %u seen in %lld of %lld frames of camera %u)\n", log_path.c_str(),
              static_cast<long long>(written), out_dir.c_str(), std::string(to_string(robot->team)).c_str(), robot->id,
              static_cast<long long>(seen), static_cast<long long>(ticks), reference_camera.value_or(0));
  return problems.empty() ? kExitOk : kExitInputProblems;
}

}  // namespace kickscope::cli
