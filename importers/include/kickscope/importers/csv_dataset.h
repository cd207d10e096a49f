// Tracking, referee and command CSV datasets read as one match on one time axis: the files of every window
// (overlapping cuts of one recording) merged, each row kept once, gaps kept as gaps. A built-in preset reads the
// RobôCIn layout (kickEventN_raw_ball.csv, _raw_robots.csv, _referee.csv, _commands.csv); any other layout is
// described by a dataset file (JSON, see docs/datasets.md).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/referee.h"
#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"
#include "kickscope/core/world.h"

namespace kickscope::csv {

/// The frame a dataset's commanded velocities are given in.
enum class CommandFrame : uint8_t {
  kRobot,  ///< robot-local: x forward, y left (m/s), omega (rad/s)
  kField,  ///< field frame (m/s); rotated into the robot's frame by its latest vision heading
};

/// Where each kind of file is and which columns it has. A file pattern names files in the dataset's folder and
/// holds at most one '*', which stands for the window (files with the same '*' belong to one window); a pattern
/// "x.csv" also matches "x.csv.gz". An empty pattern: the dataset has no such file.
struct DatasetSpec {
  std::string name;  ///< the match's source name (default: the folder's name)
  std::string dir;
  std::string ball_files = "kickEvent*_raw_ball.csv";
  std::string robot_files = "kickEvent*_raw_robots.csv";
  std::string referee_files = "kickEvent*_referee.csv";
  std::string command_files = "kickEvent*_commands.csv";
  struct Columns {
    std::string time = "timestamp";
    std::string x = "position_x", y = "position_y";
    std::string team = "team", robot_id = "robot_id", orientation = "position_w";
    std::string state = "game_state_name";
    std::string vx = "move_x", vy = "move_y", omega = "move_w";
    std::string kick_speed = "actuation_kick_strength", kick_front = "actuation_front", kick_chip = "actuation_chip";
    std::string dribbler = "actuation_dribbler";
  } columns;
  double length_to_m = 0.001;                  ///< the files' length unit in metres (RobôCIn: millimetres)
  double time_to_s = 1.0;                      ///< the files' time unit in seconds
  std::string yellow_label = "robots_yellow";  ///< value of the team column for yellow robots
  std::string blue_label = "robots_blue";
  /// The colour of the team the referee file calls "Ally" and whose robots the commands are for.
  TeamColor ally = TeamColor::kYellow;
  CommandFrame command_frame = CommandFrame::kRobot;
  /// Whether `ally` and `command_frame` are to be found from the data before the import (the dataset file did not
  /// name them; see pipeline's examine_commands).
  bool ally_from_data = true;
  bool frame_from_data = true;
  FieldKind division = FieldKind::kSslDivisionA;
  std::string yellow_name, blue_name;  ///< empty: the colour
};

/// The RobôCIn preset for `dir` when the folder holds files of that layout (kickEvent*_raw_ball.csv[.gz]).
std::optional<DatasetSpec> detect_preset(const std::string& dir);
/// A dataset file (JSON): {"dir": ..., "files": {"ball": ..., "robots": ..., "referee": ..., "commands": ...},
/// "columns": {...}, "length_unit_m": ..., "time_unit_s": ..., "team_labels": {"yellow": ..., "blue": ...},
/// "ally": "yellow"|"blue"|"auto", "command_frame": "robot"|"field"|"auto" (auto: found from the data), "division":
/// "ssl-div-a"|"ssl-div-b", "names": {"yellow": ..., "blue": ...}}; "dir" is relative to the file's folder (default:
/// that folder). Errors name the file and the key.
Result<DatasetSpec> load_dataset_spec(const std::string& path);

/// The referee command a RobôCIn game state stands for, the ally being `ally`: GameRunning, Stop, Halt,
/// BallPlacementAlly/Enemy, DirectAlly/Enemy, IndirectAlly/Enemy, DefendFreeKick (the enemy's free kick),
/// AttackKickOff/DefendKickOff, AttackPenalty/DefendPenalty, Timeout, TimeoutAlly/Enemy.
std::optional<Command> command_of_state(std::string_view state, TeamColor ally);

/// One item of a dataset in time order.
struct DatasetRecord {
  enum class Kind : uint8_t {
    kDetection,  ///< `frame`: the ball and robot rows of one time
    kReferee,    ///< `referee`: a referee row as a referee message (the counter changes with the state)
    kCommand,    ///< `command`
    kGap,        ///< no data from `gap_from_s` to `t_s` (the next window does not overlap the ones before)
  };
  Kind kind = Kind::kDetection;
  double t_s = 0.0;
  double gap_from_s = 0.0;
  DetectionFrame frame;
  RefereeMessage referee;
  RobotCommand command;
};

/// Reads a dataset's windows in the order they start. Within a window the files are merged by time; a row at or
/// before the latest time already read from a file of its kind (the overlap with earlier windows) is left out.
/// A bad row is a problem ("path:line: what") and is left out; a file that cannot be read or lacks a column is
/// a problem and is left out; the rest is kept.
class DatasetReader {
 public:
  /// Finds the windows. An error when the folder cannot be listed or holds no tracking file.
  static Result<DatasetReader> open(const DatasetSpec& spec);
  DatasetReader(DatasetReader&&) noexcept;
  DatasetReader& operator=(DatasetReader&&) noexcept;
  ~DatasetReader();

  bool next(DatasetRecord& record);
  /// Problems met so far, in the order met.
  std::vector<std::string>& problems();
  size_t windows() const;
  /// Every file of the dataset's windows, in window order (for the dataset's digest).
  std::vector<std::string> files() const;
  /// Seconds covered by windows (the union of their time spans), after the end.
  double covered_s() const;

 private:
  struct Impl;
  explicit DatasetReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace kickscope::csv
