// Team messages in the legacy framing and the attacker/defender assignment (see radio.h).
#include "kickscope/firmware/rcj/radio.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace kickscope::firmware::rcj {

namespace {

constexpr float kXOffsetCm = 123.0f;
constexpr float kYOffsetCm = 92.0f;
constexpr uint8_t kFlagMarker = 0x80;
constexpr uint8_t kFlagPos = 1u << 0;
constexpr uint8_t kFlagBall = 1u << 1;
constexpr uint8_t kFlagDefender = 1u << 2;
constexpr uint8_t kFlagMouth = 1u << 3;

uint8_t to_byte(float v) {
  return static_cast<uint8_t>(std::clamp(std::round(v), 1.0f, 255.0f));
}

}  // namespace

void team_message_values(const TeamMessage& msg, std::span<uint8_t, kTeamMessageValues> values) {
  values[0] = to_byte(msg.x_m * 100.0f + kXOffsetCm);
  values[1] = to_byte(msg.y_m * 100.0f + kYOffsetCm);
  values[2] = to_byte(msg.ball_x_m * 100.0f + kXOffsetCm);
  values[3] = to_byte(msg.ball_y_m * 100.0f + kYOffsetCm);
  values[4] = to_byte(msg.ball_distance_m * 50.0f + 1.0f);
  uint8_t flags = kFlagMarker;
  if (msg.pos_valid) flags |= kFlagPos;
  if (msg.ball_valid) flags |= kFlagBall;
  if (msg.role == Role::kDefender) flags |= kFlagDefender;
  if (msg.ball_in_mouth) flags |= kFlagMouth;
  values[5] = flags;
}

bool parse_team_message(std::span<const uint8_t> values, TeamMessage* msg) {
  if (values.size() != kTeamMessageValues || (values[5] & kFlagMarker) == 0) return false;
  msg->x_m = (static_cast<float>(values[0]) - kXOffsetCm) / 100.0f;
  msg->y_m = (static_cast<float>(values[1]) - kYOffsetCm) / 100.0f;
  msg->ball_x_m = (static_cast<float>(values[2]) - kXOffsetCm) / 100.0f;
  msg->ball_y_m = (static_cast<float>(values[3]) - kYOffsetCm) / 100.0f;
  msg->ball_distance_m = (static_cast<float>(values[4]) - 1.0f) / 50.0f;
  msg->pos_valid = (values[5] & kFlagPos) != 0;
  msg->ball_valid = (values[5] & kFlagBall) != 0;
  msg->role = (values[5] & kFlagDefender) != 0 ? Role::kDefender : Role::kAttacker;
  msg->ball_in_mouth = (values[5] & kFlagMouth) != 0;
  return true;
}

size_t encode_team_message(uint8_t address, const TeamMessage& msg, std::span<uint8_t> out) {
  std::array<uint8_t, kTeamMessageValues> values{};
  team_message_values(msg, values);
  return wire::encode_legacy(address, values, out);
}

wire::LegacyLayout team_layout(uint8_t address) {
  wire::LegacyLayout layout;
  layout.values_per_address[address] = static_cast<uint8_t>(kTeamMessageValues);
  return layout;
}

Role RoleAssigner::update(float t_s, bool my_ball_valid, float my_ball_distance_m, uint8_t my_address, bool have_mate,
                          float mate_t_s, const TeamMessage& mate, uint8_t mate_address) {
  if (!have_mate || t_s - mate_t_s > config_.teammate_timeout_s) {
    role_ = Role::kAttacker;
    return role_;
  }
  if (!my_ball_valid && !mate.ball_valid) return role_;
  if (my_ball_valid != mate.ball_valid) {
    role_ = my_ball_valid ? Role::kAttacker : Role::kDefender;
    return role_;
  }
  // Compare at the resolution of the message, so both robots see the same two numbers.
  const float mine = (static_cast<float>(to_byte(my_ball_distance_m * 50.0f + 1.0f)) - 1.0f) / 50.0f;
  const float theirs = mate.ball_distance_m;
  if (mate.role == role_) {
    const bool i_attack = mine < theirs || (mine == theirs && my_address < mate_address);
    role_ = i_attack ? Role::kAttacker : Role::kDefender;
  } else if (role_ == Role::kDefender && mine < theirs - config_.hysteresis_m) {
    role_ = Role::kAttacker;
  } else if (role_ == Role::kAttacker && theirs < mine - config_.hysteresis_m) {
    role_ = Role::kDefender;
  }
  return role_;
}

}  // namespace kickscope::firmware::rcj
