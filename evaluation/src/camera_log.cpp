// A robot's own camera over a log (see camera_log.h).
#include "kickscope/evaluation/camera_log.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include "kickscope/core/text.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/reports/image_io.h"

namespace kickscope::evaluation {

namespace {

/// Objects not seen by any camera for longer than this are left out of the scene.
constexpr double kStaleS = 0.1;

struct SeenRobot {
  Vec2 pos_m;
  double orientation_rad;
  double t_s;
};

std::string view_columns(const std::optional<vision::TargetView>& v) {
  if (!v) return ",,";
  std::string s = v->visible() ? "1," : "0,";
  if (v->in_front)
    s += format_text("%.2f", v->center_px.x()) + "," + format_text("%.2f", v->center_px.y());
  else
    s += ",";
  return s;
}

}  // namespace

std::optional<RobotKey> parse_robot(std::string_view text) {
  const size_t colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const std::string_view team = text.substr(0, colon);
  const std::string id(text.substr(colon + 1));
  if (id.empty() || id.size() > 3 || id.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  if (team == "yellow") return RobotKey{TeamColor::kYellow, static_cast<uint32_t>(std::stoul(id))};
  if (team == "blue") return RobotKey{TeamColor::kBlue, static_cast<uint32_t>(std::stoul(id))};
  return std::nullopt;
}

Result<vision::Beacon> parse_beacon(std::string_view text_view) {
  const std::string text(text_view);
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

CameraLogRun render_camera_log(const CameraLogSpec& spec) {
  CameraLogRun run;
  auto reader = ssl_log::LogReader::open(spec.log_path);
  if (!reader) {
    run.error = reader.error();
    run.unreadable_log = true;
    return run;
  }
  std::error_code ec;
  std::filesystem::create_directories(spec.out_dir, ec);
  std::ofstream csv(std::filesystem::path(spec.out_dir) / "frames.csv");
  if (ec || !csv) {
    run.error = Error{spec.out_dir + ": cannot create the output folder or its frames.csv"};
    return run;
  }
  csv << "frame,t_s,file,robot_x_m,robot_y_m,robot_theta_rad,ball_x_m,ball_y_m,ball_visible,ball_u_px,ball_v_px";
  for (size_t i = 0; i < spec.beacons.size(); ++i) {
    const std::string b = "beacon" + std::to_string(i);
    csv << "," << b << "_visible," << b << "_u_px," << b << "_v_px";
  }
  csv << "\n";

  std::optional<FieldGeometry> field = spec.field;
  ssl_log::MessageDecoder decoder;
  ssl_log::Record rec;
  VisionPacket packet;
  std::map<RobotKey, SeenRobot> robots;
  std::optional<std::pair<BallDetection, double>> ball;  // detection, capture time
  double t_first = 0.0;
  bool stop = false;
  while (!stop && reader->next(rec)) {
    if (rec.type != ssl_log::kVision2014 && rec.type != ssl_log::kVision2010) continue;
    if (Status st = decoder.decode_vision(rec.payload, rec.type == ssl_log::kVision2010, packet); !st) {
      run.problems.push_back(spec.log_path + ":" + std::to_string(rec.offset) + ": " + st.error().message);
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
    if (!run.reference_camera) {
      run.reference_camera = d.camera_id;
      t_first = t;
    }
    if (d.camera_id != *run.reference_camera) continue;
    if (spec.to_s && t - t_first > *spec.to_s) break;
    if (t - t_first < spec.from_s) continue;
    ++run.ticks;
    const auto self = robots.find(spec.robot);
    if (self == robots.end() || t - self->second.t_s > kStaleS || !field) continue;
    if (run.seen++ % spec.every != 0) continue;

    vision::Scene scene;
    scene.field = *field;
    scene.style = vision::default_style(*field);
    scene.beacons = spec.beacons;
    for (const auto& [key, r] : robots) {
      if (key == spec.robot || t - r.t_s > kStaleS) continue;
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
    const vision::RenderedFrame frame =
        vision::render_view(scene, spec.camera, pose, spec.noise, static_cast<uint64_t>(run.written));
    const std::string name = format_text("frame_%06.0f.png", static_cast<double>(run.written));
    if (Status s = reports::write_png((std::filesystem::path(spec.out_dir) / name).string(), frame.bgr); !s) {
      run.error = s.error();
      return run;
    }
    csv << run.written << "," << format_text("%.6f", t) << "," << name << "," << format_text("%.4f", pose.pos_m.x())
        << "," << format_text("%.4f", pose.pos_m.y()) << "," << format_text("%.4f", pose.theta_rad) << ",";
    if (scene.ball)
      csv << format_text("%.4f", scene.ball->pos_m.x()) << "," << format_text("%.4f", scene.ball->pos_m.y()) << ",";
    else
      csv << ",,";
    csv << view_columns(frame.ball);
    for (const auto& b : frame.beacons) csv << "," << view_columns(b);
    csv << "\n";
    ++run.written;
    if (spec.max_frames > 0 && run.written >= spec.max_frames) stop = true;
  }
  if (!stop && reader->end() != ssl_log::ReadEnd::kEndOfFile && reader->error()) {
    run.problems.push_back(reader->error()->message);
  }
  csv.close();
  if (!csv) {
    run.error = Error{spec.out_dir + "/frames.csv: cannot write the file"};
    return run;
  }
  run.have_field = field.has_value();
  return run;
}

}  // namespace kickscope::evaluation
