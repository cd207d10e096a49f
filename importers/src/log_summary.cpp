// One-pass log summary behind `kickscope info` (see log_summary.h).
#include "kickscope/importers/log_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <unordered_set>

#include "kickscope/core/text.h"
#include "kickscope/importers/ssl_messages.h"

namespace kickscope::ssl_log {

double CameraSummary::rate_hz() const {
  const double span = last_capture_s - first_capture_s;
  return frames >= 2 && span > 0 ? static_cast<double>(frames - 1) / span : 0.0;
}

double LogSummary::duration_s() const {
  if (!first_receiver_ns || !last_receiver_ns) return 0.0;
  return static_cast<double>(*last_receiver_ns - *first_receiver_ns) * 1e-9;
}

namespace {

struct CameraState {
  CameraSummary summary;
  std::optional<uint32_t> last_frame_number;
};

void add_problem(LogSummary& s, std::string message) {
  ++s.problem_count;
  if (s.problems.size() < LogSummary::kMaxProblems) s.problems.push_back(std::move(message));
}

}  // namespace

Result<LogSummary> summarize_log(const std::string& path, const ReaderOptions& options) {
  auto reader = LogReader::open(path, options);
  if (!reader) return reader.error();
  return summarize_log(*reader);
}

LogSummary summarize_log(LogReader& r) {
  LogReader* reader = &r;
  const std::string& path = r.path();
  LogSummary s;
  s.path = path;
  s.version = reader->version();
  s.compressed = reader->compressed();
  s.file_bytes = reader->file_size();

  MessageDecoder decoder;
  VisionPacket vision;
  RefereeMessage referee;
  TrackedFrame tracked;
  std::vector<RobotTelemetry> telemetry;
  std::map<uint32_t, CameraState> cameras;
  std::unordered_set<std::string> seen_events;

  Record rec;
  while (reader->next(rec)) {
    ++s.records;
    ++s.records_per_type[rec.type];
    if (rec.type != kIndex2021) {
      if (!s.first_receiver_ns) s.first_receiver_ns = rec.receiver_ns;
      s.last_receiver_ns = rec.receiver_ns;
    }
    auto bad = [&](const Status& st) {
      ++s.bad_records;
      add_problem(s, path + ":" + std::to_string(rec.offset) + ": " + type_name(rec.type) +
                         " record: " + st.error().message + "; skipped");
    };
    switch (rec.type) {
      case kVision2010:
      case kVision2014: {
        const Status st = decoder.decode_vision(rec.payload, rec.type == kVision2010, vision);
        if (!st) {
          bad(st);
          break;
        }
        if (vision.detection) {
          const auto& d = *vision.detection;
          auto& cam = cameras[d.camera_id];
          cam.summary.camera_id = d.camera_id;
          if (cam.summary.frames == 0) cam.summary.first_capture_s = d.t_capture_s;
          cam.summary.last_capture_s = std::max(cam.summary.last_capture_s, d.t_capture_s);
          if (cam.last_frame_number && d.frame_number > *cam.last_frame_number + 1) {
            cam.summary.frame_number_gaps += d.frame_number - *cam.last_frame_number - 1;
          }
          cam.last_frame_number = d.frame_number;
          ++cam.summary.frames;
        }
        if (vision.geometry) s.field = vision.geometry->field;
        break;
      }
      case kRefbox2013: {
        const Status st = decoder.decode_referee(rec.payload, referee);
        if (!st) {
          bad(st);
          break;
        }
        if (!referee.yellow.name.empty()) s.yellow_name = referee.yellow.name;
        if (!referee.blue.name.empty()) s.blue_name = referee.blue.name;
        s.yellow_score = referee.yellow.score;
        s.blue_score = referee.blue.score;
        if (std::find(s.stages.begin(), s.stages.end(), referee.stage) == s.stages.end()) {
          s.stages.push_back(referee.stage);
        }
        for (const auto& e : referee.game_events) {
          if (seen_events.insert(game_event_key(e)).second) ++s.game_events[e.type];
        }
        break;
      }
      case kTracker2020: {
        const Status st = decoder.decode_tracker(rec.payload, tracked);
        if (!st) bad(st);
        break;
      }
      case kKickscopeTelemetry: {
        const Status st = decoder.decode_telemetry(rec.payload, telemetry);
        if (!st) bad(st);
        break;
      }
      case kIndex2021:
        s.indexed = true;
        break;
      case kBlank:
      case kUnknown:
        break;
      default:
        ++s.unknown_type_records;
        break;
    }
  }
  s.end = reader->end();
  if (reader->error()) add_problem(s, reader->error()->message);
  s.log_bytes = reader->offset();
  for (auto& [id, cam] : cameras) s.cameras.push_back(cam.summary);
  return s;
}

namespace {

std::string duration_text(double s) {
  const auto total = static_cast<long>(std::lround(s));
  return format_text("%ld:%02ld", total / 60, total % 60);
}

}  // namespace

std::string to_text(const LogSummary& s) {
  std::string o;
  o += s.path + "\n";
  o += "  format      " + s.format + " version " + std::to_string(s.version) + (s.compressed ? ", gzip" : ", plain") +
       (s.indexed ? ", indexed" : ", not indexed") + "\n";
  o += "  size        " + format_text("%.1f", static_cast<double>(s.file_bytes) / 1e6) + " MB on disk, " +
       format_text("%.1f", static_cast<double>(s.log_bytes) / 1e6) + " MB of log\n";
  o += "  duration    " + duration_text(s.duration_s()) + " (" + format_text("%.1f", s.duration_s()) + " s), " +
       std::to_string(s.records) + " records\n";
  o += "  records    ";
  for (const auto& [type, n] : s.records_per_type) o += " " + type_name(type) + "=" + std::to_string(n);
  o += "\n";
  if (s.bad_records > 0) o += "  bad records " + std::to_string(s.bad_records) + " (skipped)\n";
  o += "  cameras     " + std::to_string(s.cameras.size());
  for (const auto& c : s.cameras) {
    o += "\n    camera " + std::to_string(c.camera_id) + ": " + std::to_string(c.frames) + " frames, " +
         format_text("%.1f", c.rate_hz()) + " Hz";
    if (c.frame_number_gaps > 0) o += ", " + std::to_string(c.frame_number_gaps) + " frames missing";
  }
  o += "\n";
  if (s.field) {
    o += "  field       " + std::string(to_string(s.field->kind)) + " " + format_text("%.2f", s.field->length_m) +
         " x " + format_text("%.2f", s.field->width_m) + " m\n";
  }
  if (s.yellow_score || s.blue_score) {
    o += "  teams       yellow '" + s.yellow_name + "' vs blue '" + s.blue_name + "'\n";
    o += "  score       " + std::to_string(s.yellow_score.value_or(0)) + " : " +
         std::to_string(s.blue_score.value_or(0)) + " (yellow : blue)\n";
  } else {
    o += "  teams       no referee messages\n";
  }
  if (!s.stages.empty()) {
    o += "  stages     ";
    for (Stage st : s.stages) o += " " + std::string(to_string(st));
    o += "\n";
  }
  if (!s.game_events.empty()) {
    o += "  game events";
    for (const auto& [type, n] : s.game_events) o += "\n    " + std::string(to_string(type)) + " " + std::to_string(n);
    o += "\n";
  }
  o += "  end         " + std::string(to_string(s.end)) + "\n";
  for (const auto& p : s.problems) o += "  problem     " + p + "\n";
  if (s.problem_count > s.problems.size()) {
    o += "  problem     ... and " + std::to_string(s.problem_count - s.problems.size()) + " more\n";
  }
  return o;
}

std::string to_json(const LogSummary& s) {
  nlohmann::ordered_json j;
  j["path"] = s.path;
  j["format"] = s.format;
  j["version"] = s.version;
  j["compressed"] = s.compressed;
  j["indexed"] = s.indexed;
  j["file_bytes"] = s.file_bytes;
  j["log_bytes"] = s.log_bytes;
  j["records"] = s.records;
  j["duration_s"] = s.duration_s();
  j["first_receiver_ns"] = s.first_receiver_ns ? nlohmann::ordered_json(*s.first_receiver_ns) : nullptr;
  j["last_receiver_ns"] = s.last_receiver_ns ? nlohmann::ordered_json(*s.last_receiver_ns) : nullptr;
  auto& types = j["records_per_type"] = nlohmann::ordered_json::object();
  for (const auto& [type, n] : s.records_per_type) types[type_name(type)] = n;
  j["unknown_type_records"] = s.unknown_type_records;
  j["bad_records"] = s.bad_records;
  auto& cams = j["cameras"] = nlohmann::ordered_json::array();
  for (const auto& c : s.cameras) {
    cams.push_back({{"camera_id", c.camera_id},
                    {"frames", c.frames},
                    {"rate_hz", c.rate_hz()},
                    {"frame_number_gaps", c.frame_number_gaps}});
  }
  if (s.field) {
    j["field"] = {{"kind", to_string(s.field->kind)}, {"length_m", s.field->length_m}, {"width_m", s.field->width_m}};
  } else {
    j["field"] = nullptr;
  }
  j["teams"] = {{"yellow", s.yellow_name}, {"blue", s.blue_name}};
  if (s.yellow_score || s.blue_score) {
    j["score"] = {{"yellow", s.yellow_score.value_or(0)}, {"blue", s.blue_score.value_or(0)}};
  } else {
    j["score"] = nullptr;
  }
  auto& stages = j["stages"] = nlohmann::ordered_json::array();
  for (Stage st : s.stages) stages.push_back(to_string(st));
  auto& events = j["game_events"] = nlohmann::ordered_json::object();
  for (const auto& [type, n] : s.game_events) events[std::string(to_string(type))] = n;
  j["end"] = to_string(s.end);
  j["problems"] = s.problems;
  j["problem_count"] = s.problem_count;
  // Names and messages carry the log's bytes: invalid UTF-8 is replaced, not an exception.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace kickscope::ssl_log
