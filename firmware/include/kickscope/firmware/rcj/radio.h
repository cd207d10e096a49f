// The two robots' radio (docs/sources.md, "Communication"): one message per tick in the legacy RoboCupJunior
// framing of core/control/wire.h (start byte 0, address byte, value bytes never 0, checksum), carrying the own
// position, the ball estimate and the role; and the attacker/defender assignment built on it.
//
// Values (6 bytes, each kept in 1..255 so the framing's "0 sent as 1" loses nothing): x + 123 cm, y + 92 cm,
// ball x + 123 cm, ball y + 92 cm (centimetres rounded, clamped to the field), the distance robot-to-ball in
// 2 cm units + 1 (max 255, i.e. 5.08 m), flags 0x80 | pos_valid | ball_valid << 1 | defender << 2 |
// ball_in_mouth << 3.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "kickscope/core/control/wire.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

inline constexpr size_t kTeamMessageValues = 6;
/// Start byte + address + values + checksum.
inline constexpr size_t kTeamMessageBytes = kTeamMessageValues + 3;

struct TeamMessage {
  bool pos_valid = false;
  float x_m = 0.0f;
  float y_m = 0.0f;
  bool ball_valid = false;
  float ball_x_m = 0.0f;
  float ball_y_m = 0.0f;
  float ball_distance_m = 0.0f;  ///< meaningful when ball_valid
  Role role = Role::kAttacker;
  bool ball_in_mouth = false;
};

/// The six value bytes of `msg` (see the file comment); each in 1..255.
void team_message_values(const TeamMessage& msg, std::span<uint8_t, kTeamMessageValues> values);
/// Parses six value bytes; false when the flags byte lacks its 0x80 marker.
bool parse_team_message(std::span<const uint8_t> values, TeamMessage* msg);

/// A whole frame (start, `address`, values, checksum) into `out`; returns its size or 0 (see wire::encode_legacy).
size_t encode_team_message(uint8_t address, const TeamMessage& msg, std::span<uint8_t> out);

/// The legacy layout that expects team messages from `address`.
wire::LegacyLayout team_layout(uint8_t address);

struct RoleConfig {
  float hysteresis_m = 0.15f;       ///< the other must be this much nearer the ball before roles swap
  float teammate_timeout_s = 0.5f;  ///< silent longer: play alone as attacker
};

/// Attacker/defender assignment: the robot nearer the ball attacks. Distinct roles swap only when the other robot
/// is nearer by more than the hysteresis; when both claim the same role (startup, a lost message) the nearer
/// one attacks (equal distances: the lower address). A robot that does not know the ball defers to one that
/// does; when neither knows it, roles stay. A silent teammate (timeout) makes this robot the attacker.
class RoleAssigner {
 public:
  explicit RoleAssigner(Role initial = Role::kAttacker, const RoleConfig& config = {})
      : config_(config), role_(initial) {}
  /// `t_s` now; the teammate's last message (if any arrived at `mate_t_s`, `have_mate`).
  Role update(float t_s, bool my_ball_valid, float my_ball_distance_m, uint8_t my_address, bool have_mate,
              float mate_t_s, const TeamMessage& mate, uint8_t mate_address);
  Role role() const { return role_; }

 private:
  RoleConfig config_;
  Role role_;
};

}  // namespace kickscope::firmware::rcj
