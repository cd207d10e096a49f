// A dataset's robot commands kept in a temporary file until its match is stored (a full match has millions).
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/analyzer/temp_file.h"
#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"

namespace kickscope::pipeline {

class CommandSpool {
 public:
  /// Adding never fails; a failure of the file is reported by replay().
  void add(const RobotCommand& c) {
    if (failure_) return;
    if (!file_) {
      std::string error;
      file_.reset(analysis::open_temporary(error));
      if (!file_) {
        failure_ = error;
        return;
      }
    }
    const Row row{c.t_s,
                  c.vel_local.x(),
                  c.vel_local.y(),
                  c.vel_local.z(),
                  c.kick_speed_mps,
                  c.robot_id,
                  static_cast<int32_t>(c.team),
                  static_cast<int32_t>((c.chip ? 1 : 0) | (c.dribbler ? 2 : 0))};
    if (!file_ || std::fwrite(&row, sizeof row, 1, file_.get()) != 1) {
      failure_ = std::strerror(errno);
      return;
    }
    ++count_;
  }
  uint64_t size() const { return count_; }

  /// Calls `store` with a reader of every command in the order added.
  Status replay(const std::function<Status(const std::function<bool(RobotCommand&)>&)>& store) {
    if (failure_) return Error{"cannot keep the robot commands in a temporary file: " + *failure_};
    if (!file_) return store([](RobotCommand&) { return false; });
    if (std::fflush(file_.get()) != 0 || std::fseek(file_.get(), 0, SEEK_SET) != 0) {
      return Error{std::string("cannot read the robot commands back from a temporary file: ") + std::strerror(errno)};
    }
    uint64_t left = count_;
    bool short_read = false;
    Status st = store([&](RobotCommand& c) {
      Row r;
      if (left == 0) return false;
      if (std::fread(&r, sizeof r, 1, file_.get()) != 1) {
        short_read = true;
        return false;
      }
      --left;
      c = RobotCommand{r.t_s,
                       static_cast<TeamColor>(r.team),
                       r.id,
                       Vec3(r.vx, r.vy, r.omega),
                       r.kick,
                       (r.flags & 1) != 0,
                       (r.flags & 2) != 0};
      return true;
    });
    if (!st) return st;
    if (short_read)
      return Error{"cannot read the robot commands back from a temporary file: it is shorter than written"};
    file_.reset();
    return Ok{};
  }

 private:
  struct Row {
    double t_s, vx, vy, omega, kick;
    uint32_t id;
    int32_t team;
    int32_t flags;
  };
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> file_;
  uint64_t count_ = 0;
  std::optional<std::string> failure_;
};

}  // namespace kickscope::pipeline
