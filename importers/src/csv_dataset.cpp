// CSV datasets (see csv_dataset.h): window discovery, the per-kind row parsers, and the merge of a window's files.
#include "kickscope/importers/csv_dataset.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <utility>

#include "kickscope/core/json_reader.h"
#include "kickscope/importers/csv_stream.h"

namespace kickscope::csv {

namespace fs = std::filesystem;

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

enum Kind : size_t { kBall, kRobots, kReferee, kCommands, kKinds };
constexpr const char* kKindNames[kKinds] = {"ball", "robots", "referee", "commands"};

/// The window key of `name` under `pattern` (see DatasetSpec), if it matches.
std::optional<std::string> window_key(const std::string& pattern, const std::string& name) {
  for (const std::string& n : {name, name.size() > 3 && name.ends_with(".gz") ? name.substr(0, name.size() - 3) : ""}) {
    if (n.empty()) continue;
    const size_t star = pattern.find('*');
    if (star == std::string::npos) {
      if (n == pattern) return std::string();
      continue;
    }
    const std::string prefix = pattern.substr(0, star), suffix = pattern.substr(star + 1);
    if (n.size() >= prefix.size() + suffix.size() && n.starts_with(prefix) && n.ends_with(suffix)) {
      return n.substr(prefix.size(), n.size() - prefix.size() - suffix.size());
    }
  }
  return std::nullopt;
}

std::optional<bool> parse_flag(std::string_view v) {
  if (v == "True" || v == "true" || v == "1" || v == "TRUE") return true;
  if (v == "False" || v == "false" || v == "0" || v == "FALSE" || v.empty()) return false;
  return std::nullopt;
}

/// One parsed row of any kind.
struct DatasetRow {
  double t_s = 0.0;
  BallDetection ball;
  RobotDetection robot;
  Command command = Command::kHalt;
  RobotCommand cmd;
};

/// One file of a window, read a row ahead.
class KindReader {
 public:
  KindReader(Kind kind, const DatasetSpec& spec, std::vector<std::string>& problems)
      : kind_(kind), spec_(&spec), problems_(&problems) {}

  /// Opens the file and finds its columns; a failure is a problem and leaves the reader empty.
  void open(const std::string& path) {
    auto s = CsvStream::open(path);
    if (!s) {
      problems_->push_back(s.error().message);
      return;
    }
    const auto& c = spec_->columns;
    std::vector<std::pair<const std::string*, size_t*>> wanted{{&c.time, &col_time_}};
    switch (kind_) {
      case kBall:
        wanted.insert(wanted.end(), {{&c.x, &col_x_}, {&c.y, &col_y_}});
        break;
      case kRobots:
        wanted.insert(wanted.end(), {{&c.x, &col_x_}, {&c.y, &col_y_}, {&c.team, &col_team_}, {&c.robot_id, &col_id_}});
        break;
      case kReferee:
        wanted.push_back({&c.state, &col_state_});
        break;
      case kCommands:
        wanted.insert(wanted.end(),
                      {{&c.robot_id, &col_id_}, {&c.vx, &col_vx_}, {&c.vy, &col_vy_}, {&c.omega, &col_omega_}});
        break;
      default:
        break;
    }
    for (auto [name, index] : wanted) {
      auto col = s->column(*name);
      if (!col) {
        problems_->push_back(path + ":1: no column '" + *name + "' (the " + kKindNames[kind_] + " file is left out)");
        return;
      }
      *index = *col;
    }
    width_ = s->header().size();
    const auto optional_column = [&](const std::string& name) -> std::optional<size_t> {
      return name.empty() ? std::nullopt : s->column(name);
    };
    col_orientation_ = kind_ == kRobots ? optional_column(c.orientation) : std::nullopt;
    if (kind_ == kCommands) {
      col_kick_ = optional_column(c.kick_speed);
      col_front_ = optional_column(c.kick_front);
      col_chip_ = optional_column(c.kick_chip);
      col_dribbler_ = optional_column(c.dribbler);
    }
    stream_.emplace(std::move(*s));
    advance();
  }

  bool has_row() const { return have_; }
  const DatasetRow& row() const { return row_; }
  /// Reads the next good row (bad rows are problems and are skipped).
  void advance() {
    have_ = false;
    if (!stream_) return;
    while (stream_->next(fields_)) {
      if (parse()) {
        have_ = true;
        return;
      }
    }
    if (stream_->fault()) problems_->push_back(*stream_->fault() + " (the rest of the file is left out)");
    stream_.reset();
  }

 private:
  std::string where() const { return stream_->path() + ":" + std::to_string(stream_->line()) + ": "; }
  bool bad(const std::string& message) {
    problems_->push_back(where() + message);
    return false;
  }
  std::optional<double> number(size_t col, const std::string& name) {
    auto v = parse_number(fields_[col]);
    if (!v) bad("column '" + name + "': not a number: '" + shown(fields_[col]) + "'");
    return v;
  }

  bool parse() {
    const auto& c = spec_->columns;
    if (fields_.size() != width_) {
      return bad("expected " + std::to_string(width_) + " fields, found " + std::to_string(fields_.size()));
    }
    auto t = number(col_time_, c.time);
    if (!t) return false;
    const double t_s = *t * spec_->time_to_s;
    // Commands are in time order per robot (a recorder writes each robot's command with its own timestamp, a
    // few ms out of step with the others'); every other file is in time order.
    if (kind_ != kCommands && t_s < last_t_s_) {
      return bad("the time goes back (" + shown(fields_[col_time_]) + " after a later row)");
    }
    DatasetRow r;
    r.t_s = t_s;
    switch (kind_) {
      case kBall: {
        auto x = number(col_x_, c.x), y = x ? number(col_y_, c.y) : std::nullopt;
        if (!x || !y) return false;
        r.ball.confidence = 1.0;
        r.ball.pos_m = Vec2(*x, *y) * spec_->length_to_m;
        break;
      }
      case kRobots: {
        auto x = number(col_x_, c.x), y = x ? number(col_y_, c.y) : std::nullopt;
        if (!x || !y) return false;
        const std::string& team = fields_[col_team_];
        if (team == spec_->yellow_label) {
          r.robot.team = TeamColor::kYellow;
        } else if (team == spec_->blue_label) {
          r.robot.team = TeamColor::kBlue;
        } else {
          return bad("column '" + c.team + "': unknown team '" + shown(team) + "' (expected '" + spec_->yellow_label +
                     "' or '" + spec_->blue_label + "')");
        }
        auto id = number(col_id_, c.robot_id);
        if (!id) return false;
        if (*id < 0 || *id != std::floor(*id) || *id > 1e6) {
          return bad("column '" + c.robot_id + "': not a robot id: '" + shown(fields_[col_id_]) + "'");
        }
        r.robot.id = static_cast<uint32_t>(*id);
        r.robot.confidence = 1.0;
        r.robot.pos_m = Vec2(*x, *y) * spec_->length_to_m;
        if (col_orientation_ && !fields_[*col_orientation_].empty()) {
          auto w = number(*col_orientation_, c.orientation);
          if (!w) return false;
          r.robot.orientation_rad = *w;
        }
        break;
      }
      case kReferee: {
        auto command = command_of_state(fields_[col_state_], spec_->ally);
        if (!command) return bad("column '" + c.state + "': unknown game state '" + shown(fields_[col_state_]) + "'");
        r.command = *command;
        break;
      }
      case kCommands: {
        auto id = number(col_id_, c.robot_id);
        if (!id) return false;
        if (*id < 0 || *id != std::floor(*id) || *id > 1e6) {
          return bad("column '" + c.robot_id + "': not a robot id: '" + shown(fields_[col_id_]) + "'");
        }
        auto vx = number(col_vx_, c.vx), vy = vx ? number(col_vy_, c.vy) : std::nullopt;
        auto w = vy ? number(col_omega_, c.omega) : std::nullopt;
        if (!w) return false;
        const auto [last, inserted] = last_command_t_s_.try_emplace(static_cast<uint32_t>(*id), t_s);
        if (!inserted && t_s < last->second) {
          return bad("the time goes back for robot " + shown(fields_[col_id_]) + " (" + shown(fields_[col_time_]) +
                     " after a later row)");
        }
        last->second = t_s;
        r.cmd.t_s = t_s;
        r.cmd.team = spec_->ally;
        r.cmd.robot_id = static_cast<uint32_t>(*id);
        r.cmd.vel_local = Vec3(*vx, *vy, *w);
        const auto flag = [&](const std::optional<size_t>& col, const std::string& name) -> std::optional<bool> {
          if (!col) return false;
          auto f = parse_flag(fields_[*col]);
          if (!f) bad("column '" + name + "': not a flag: '" + shown(fields_[*col]) + "'");
          return f;
        };
        auto front = flag(col_front_, c.kick_front), chip = front ? flag(col_chip_, c.kick_chip) : std::nullopt;
        auto dribbler = chip ? flag(col_dribbler_, c.dribbler) : std::nullopt;
        if (!dribbler) return false;
        double kick = 0.0;
        if (col_kick_) {
          auto k = number(*col_kick_, c.kick_speed);
          if (!k) return false;
          kick = *k;
        }
        // A kick is asked for when a kicker is armed with a strength (RobôCIn: m/s); the flags say which one.
        const bool armed = col_front_ || col_chip_ ? (*front || *chip) : kick > 0.0;
        r.cmd.kick_speed_mps = armed ? std::max(0.0, kick) : 0.0;
        r.cmd.chip = *chip;
        r.cmd.dribbler = *dribbler;
        break;
      }
      default:
        break;
    }
    last_t_s_ = t_s;
    row_ = r;
    return true;
  }

  Kind kind_;
  const DatasetSpec* spec_;
  std::vector<std::string>* problems_;
  std::optional<CsvStream> stream_;
  std::vector<std::string> fields_;
  size_t width_ = 0;
  size_t col_time_ = 0, col_x_ = 0, col_y_ = 0, col_team_ = 0, col_id_ = 0, col_state_ = 0;
  size_t col_vx_ = 0, col_vy_ = 0, col_omega_ = 0;
  std::optional<size_t> col_orientation_, col_kick_, col_front_, col_chip_, col_dribbler_;
  double last_t_s_ = kNever;
  std::map<uint32_t, double> last_command_t_s_;  ///< per robot
  bool have_ = false;
  DatasetRow row_;
};

struct Window {
  std::string key;
  std::array<std::string, kKinds> files;  ///< empty: none
  double start_s = 0.0;
};

/// The time of the first good row of a file, if any (problems of the file are reported when it is read).
std::optional<double> first_time(const std::string& path, const DatasetSpec& spec) {
  auto s = CsvStream::open(path);
  if (!s) return std::nullopt;
  auto col = s->column(spec.columns.time);
  if (!col) return std::nullopt;
  std::vector<std::string> fields;
  while (s->next(fields)) {
    if (*col < fields.size()) {
      if (auto t = parse_number(fields[*col])) return *t * spec.time_to_s;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Command> command_of_state(std::string_view s, TeamColor ally) {
  const auto team = [&](bool of_ally, Command yellow, Command blue) {
    return (of_ally ? ally : other(ally)) == TeamColor::kYellow ? yellow : blue;
  };
  if (s == "GameRunning") return Command::kNormalStart;
  if (s == "Stop") return Command::kStop;
  if (s == "Halt") return Command::kHalt;
  if (s == "BallPlacementAlly" || s == "BallPlacementEnemy") {
    return team(s.ends_with("Ally"), Command::kBallPlacementYellow, Command::kBallPlacementBlue);
  }
  if (s == "DirectAlly" || s == "DirectEnemy" || s == "AttackFreeKick" || s == "DefendFreeKick") {
    return team(s == "DirectAlly" || s == "AttackFreeKick", Command::kDirectFreeYellow, Command::kDirectFreeBlue);
  }
  if (s == "IndirectAlly" || s == "IndirectEnemy") {
    return team(s.ends_with("Ally"), Command::kIndirectFreeYellow, Command::kIndirectFreeBlue);
  }
  if (s == "AttackKickOff" || s == "DefendKickOff") {
    return team(s.starts_with("Attack"), Command::kPrepareKickoffYellow, Command::kPrepareKickoffBlue);
  }
  if (s == "AttackPenalty" || s == "DefendPenalty") {
    return team(s.starts_with("Attack"), Command::kPreparePenaltyYellow, Command::kPreparePenaltyBlue);
  }
  // A timeout whose team is not named is counted as the ally's (the recording team's own view).
  if (s == "Timeout" || s == "TimeoutAlly" || s == "TimeoutEnemy") {
    return team(s != "TimeoutEnemy", Command::kTimeoutYellow, Command::kTimeoutBlue);
  }
  return std::nullopt;
}

std::optional<DatasetSpec> detect_preset(const std::string& dir) {
  std::error_code ec;
  DatasetSpec spec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (window_key(spec.ball_files, e.path().filename().string())) {
      spec.dir = dir;
      spec.name = fs::path(dir).lexically_normal().filename().string();
      if (spec.name.empty()) spec.name = fs::path(dir).lexically_normal().parent_path().filename().string();
      return spec;
    }
  }
  return std::nullopt;
}

Result<DatasetSpec> load_dataset_spec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the dataset file"};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return json::read_document(text, path, "dataset file", [&](const json::Json& j) -> Result<DatasetSpec> {
    if (!j.is_object()) throw json::ContentError{"", "expected an object"};
    json::ObjectReader r(j, "");
    DatasetSpec spec;
    spec.dir = fs::path(path).parent_path().string();
    std::string dir;
    r.string("dir", dir);
    if (!dir.empty()) spec.dir = (fs::path(spec.dir) / dir).string();
    if (spec.dir.empty()) spec.dir = ".";
    spec.name = fs::path(spec.dir).lexically_normal().filename().string();
    r.string("name", spec.name);
    if (const json::Json* f = r.find("files")) {
      json::ObjectReader files(*f, "files");
      spec.ball_files = spec.robot_files = spec.referee_files = spec.command_files = "";
      for (auto [key, out] : {std::pair{"ball", &spec.ball_files},
                              {"robots", &spec.robot_files},
                              {"referee", &spec.referee_files},
                              {"commands", &spec.command_files}}) {
        files.string(key, *out);
        if (std::count(out->begin(), out->end(), '*') > 1) files.fail(key, "may hold one '*' (the window), not more");
      }
      files.finish();
      if (spec.ball_files.empty() && spec.robot_files.empty()) r.fail("files", "names no ball or robots file");
    }
    if (const json::Json* c = r.find("columns")) {
      json::ObjectReader cols(*c, "columns");
      auto& k = spec.columns;
      for (auto [key, out] : {std::pair{"time", &k.time},
                              {"x", &k.x},
                              {"y", &k.y},
                              {"team", &k.team},
                              {"robot_id", &k.robot_id},
                              {"orientation", &k.orientation},
                              {"state", &k.state},
                              {"vx", &k.vx},
                              {"vy", &k.vy},
                              {"omega", &k.omega},
                              {"kick_speed", &k.kick_speed},
                              {"kick_front", &k.kick_front},
                              {"kick_chip", &k.kick_chip},
                              {"dribbler", &k.dribbler}}) {
        cols.string(key, *out);
      }
      cols.finish();
    }
    for (auto [key, out] : {std::pair{"length_unit_m", &spec.length_to_m}, {"time_unit_s", &spec.time_to_s}}) {
      r.number(key, *out);
      if (!(*out > 0.0)) r.fail(key, "expected a positive number");
    }
    if (const json::Json* t = r.find("team_labels")) {
      json::ObjectReader labels(*t, "team_labels");
      labels.string("yellow", spec.yellow_label);
      labels.string("blue", spec.blue_label);
      labels.finish();
    }
    if (const json::Json* t = r.find("names")) {
      json::ObjectReader names(*t, "names");
      names.string("yellow", spec.yellow_name);
      names.string("blue", spec.blue_name);
      names.finish();
    }
    std::string ally, frame, division;
    r.string("ally", ally);
    if (!ally.empty() && ally != "auto") {
      if (ally != "yellow" && ally != "blue") r.fail("ally", "expected yellow, blue or auto, got '" + ally + "'");
      spec.ally = ally == "yellow" ? TeamColor::kYellow : TeamColor::kBlue;
      spec.ally_from_data = false;
    }
    r.string("command_frame", frame);
    if (!frame.empty() && frame != "auto") {
      if (frame != "robot" && frame != "field") {
        r.fail("command_frame", "expected robot, field or auto, got '" + frame + "'");
      }
      spec.command_frame = frame == "robot" ? CommandFrame::kRobot : CommandFrame::kField;
      spec.frame_from_data = false;
    }
    r.string("division", division);
    if (!division.empty()) {
      const auto kind = parse_field_name(division);
      if (!kind) r.fail("division", kind.error().message);
      if (*kind == FieldKind::kRoboCupJunior)
        r.fail("division", "a dataset is an SSL match: expected ssl-div-a or ssl-div-b");
      spec.division = *kind;
    }
    r.finish();
    return spec;
  });
}

struct DatasetReader::Impl {
  DatasetSpec spec;
  std::vector<Window> windows;
  size_t next_window = 0;
  std::vector<std::string> problems;
  std::vector<KindReader> readers;  // of the current window, indexed by Kind
  std::array<double, kKinds> covered_until{kNever, kNever, kNever, kNever};
  double latest_s = kNever;         // latest time read, all kinds
  double segment_start_s = kNever;  // first time of the current segment
  double covered_s = 0.0;
  // The referee file as messages: the counter changes with the command.
  uint32_t counter = 0;
  std::optional<Command> last_command;
  double command_t_s = 0.0;
  // Field-frame commands are rotated by the robot's latest heading from vision.
  std::map<uint32_t, double> heading_rad;
  uint64_t commands_without_heading = 0;

  bool open_next_window(DatasetRecord& gap) {
    if (next_window >= windows.size()) return false;
    const Window& w = windows[next_window++];
    readers.clear();
    for (size_t k = 0; k < kKinds; ++k) {
      readers.emplace_back(static_cast<Kind>(k), spec, problems);
      if (!w.files[k].empty()) readers.back().open(w.files[k]);
    }
    const bool new_segment = latest_s != kNever && w.start_s > latest_s;
    if (new_segment) {
      covered_s += latest_s - segment_start_s;
      gap.kind = DatasetRecord::Kind::kGap;
      gap.gap_from_s = latest_s;
      gap.t_s = w.start_s;
      segment_start_s = kNever;
    }
    return true;
  }

  /// Skips the rows of kind k already read from an earlier window.
  void skip_covered(size_t k) {
    while (readers[k].has_row() && readers[k].row().t_s <= covered_until[k]) readers[k].advance();
  }

  void took(size_t k, double t) {
    covered_until[k] = std::max(covered_until[k], t);
    if (segment_start_s == kNever) segment_start_s = t;
    latest_s = std::max(latest_s, t);
  }

  /// The next record of the current window, if any.
  bool next_in_window(DatasetRecord& out) {
    for (;;) {
      if (readers.empty()) return false;
      for (size_t k = 0; k < kKinds; ++k) skip_covered(k);
      double t = std::numeric_limits<double>::infinity();
      size_t pick = kKinds;
      for (size_t k = 0; k < kKinds; ++k) {
        if (readers[k].has_row() && readers[k].row().t_s < t) {
          t = readers[k].row().t_s;
          pick = k;
        }
      }
      if (pick == kKinds) return false;
      if (pick == kBall || pick == kRobots) {
        out.kind = DatasetRecord::Kind::kDetection;
        out.t_s = t;
        DetectionFrame& f = out.frame;
        f = DetectionFrame{};
        f.frame_number = frames_++;
        f.t_capture_s = f.t_sent_s = t;
        while (readers[kBall].has_row() && readers[kBall].row().t_s == t) {
          f.balls.push_back(readers[kBall].row().ball);
          readers[kBall].advance();
        }
        while (readers[kRobots].has_row() && readers[kRobots].row().t_s == t) {
          const RobotDetection& r = readers[kRobots].row().robot;
          f.robots.push_back(r);
          if (r.team == spec.ally && r.orientation_rad) heading_rad[r.id.value_or(0)] = *r.orientation_rad;
          readers[kRobots].advance();
        }
        // Yellow before blue, as on the wire.
        std::stable_sort(f.robots.begin(), f.robots.end(), [](const RobotDetection& a, const RobotDetection& b) {
          return a.team == TeamColor::kYellow && b.team != TeamColor::kYellow;
        });
        if (!f.balls.empty()) took(kBall, t);
        if (!f.robots.empty()) took(kRobots, t);
        return true;
      }
      const DatasetRow row = readers[pick].row();
      readers[pick].advance();
      took(pick, t);
      if (pick == kReferee) {
        out.kind = DatasetRecord::Kind::kReferee;
        out.t_s = t;
        RefereeMessage& m = out.referee;
        m = RefereeMessage{};
        if (row.command != last_command) {
          ++counter;
          last_command = row.command;
          command_t_s = t;
        }
        m.packet_t_s = t;
        m.stage = Stage::kNormalFirstHalf;  // not in the data: counted as playing time
        m.command = row.command;
        m.command_counter = counter;
        m.command_t_s = command_t_s;
        m.yellow.name = spec.yellow_name.empty() ? "Yellow" : spec.yellow_name;
        m.blue.name = spec.blue_name.empty() ? "Blue" : spec.blue_name;
        return true;
      }
      RobotCommand c = row.cmd;
      if (spec.command_frame == CommandFrame::kField) {
        const auto h = heading_rad.find(c.robot_id);
        if (h == heading_rad.end()) {
          ++commands_without_heading;
          continue;
        }
        const double cs = std::cos(h->second), sn = std::sin(h->second);
        c.vel_local = Vec3(cs * c.vel_local.x() + sn * c.vel_local.y(), -sn * c.vel_local.x() + cs * c.vel_local.y(),
                           c.vel_local.z());
      }
      out.kind = DatasetRecord::Kind::kCommand;
      out.t_s = t;
      out.command = c;
      return true;
    }
  }

  uint32_t frames_ = 0;
};

DatasetReader::DatasetReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DatasetReader::DatasetReader(DatasetReader&&) noexcept = default;
DatasetReader& DatasetReader::operator=(DatasetReader&&) noexcept = default;
DatasetReader::~DatasetReader() = default;

Result<DatasetReader> DatasetReader::open(const DatasetSpec& spec) {
  auto impl = std::make_unique<Impl>();
  impl->spec = spec;
  std::error_code ec;
  std::map<std::string, Window> windows;
  const std::array<const std::string*, kKinds> patterns{&spec.ball_files, &spec.robot_files, &spec.referee_files,
                                                        &spec.command_files};
  fs::directory_iterator it(spec.dir, ec);
  if (ec) return Error{spec.dir + ": cannot list the dataset's folder: " + ec.message()};
  std::vector<fs::path> names;
  for (const auto& e : it) names.push_back(e.path());
  std::sort(names.begin(), names.end());
  for (const auto& p : names) {
    for (size_t k = 0; k < kKinds; ++k) {
      if (patterns[k]->empty()) continue;
      auto key = window_key(*patterns[k], p.filename().string());
      if (!key) continue;
      Window& w = windows[*key];
      w.key = *key;
      // A plain file wins over its .gz twin.
      if (w.files[k].empty() || !p.string().ends_with(".gz")) w.files[k] = p.string();
    }
  }
  for (auto& [key, w] : windows) {
    if (w.files[kBall].empty() && w.files[kRobots].empty()) continue;  // no tracking: nothing to analyse
    std::optional<double> start;
    for (const auto& f : w.files) {
      if (f.empty()) continue;
      if (auto t = first_time(f, spec)) start = std::min(start.value_or(*t), *t);
    }
    if (!start) {
      for (const auto& f : w.files) {
        if (!f.empty()) impl->problems.push_back(f + ": no row with a time: the window is left out");
      }
      continue;
    }
    w.start_s = *start;
    impl->windows.push_back(std::move(w));
  }
  if (impl->windows.empty()) {
    return Error{spec.dir + ": no tracking file of the dataset (ball '" + spec.ball_files + "', robots '" +
                 spec.robot_files + "') with a row"};
  }
  // Windows that start at the same time keep the order of their keys.
  std::stable_sort(impl->windows.begin(), impl->windows.end(),
                   [](const Window& a, const Window& b) { return a.start_s < b.start_s; });
  return DatasetReader(std::move(impl));
}

bool DatasetReader::next(DatasetRecord& record) {
  Impl& m = *impl_;
  for (;;) {
    if (m.next_in_window(record)) return true;
    DatasetRecord gap;
    if (!m.open_next_window(gap)) {
      if (m.segment_start_s != kNever) {
        m.covered_s += m.latest_s - m.segment_start_s;
        m.segment_start_s = kNever;
      }
      if (m.commands_without_heading > 0) {
        m.problems.push_back(m.spec.dir + ": " + std::to_string(m.commands_without_heading) +
                             " field-frame commands before their robot was first seen were left out");
        m.commands_without_heading = 0;
      }
      return false;
    }
    if (gap.kind == DatasetRecord::Kind::kGap) {
      record = std::move(gap);
      return true;
    }
  }
}

std::vector<std::string>& DatasetReader::problems() {
  return impl_->problems;
}
size_t DatasetReader::windows() const {
  return impl_->windows.size();
}

std::vector<std::string> DatasetReader::files() const {
  std::vector<std::string> out;
  for (const Window& w : impl_->windows) {
    for (const auto& f : w.files) {
      if (!f.empty()) out.push_back(f);
    }
  }
  return out;
}
double DatasetReader::covered_s() const {
  return impl_->covered_s;
}

}  // namespace kickscope::csv
