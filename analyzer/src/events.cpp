// The names and zones of the match events (events.h).
#include "kickscope/analyzer/events.h"

namespace kickscope::analysis {

Zone zone_of(const FieldGeometry& field, const Vec2& pos_m, int attack_dir) {
  return Zone{field.third(pos_m, attack_dir), field.lane(pos_m, attack_dir), field.in_near_band(pos_m, attack_dir)};
}

std::string zone_name(const Zone& zone) {
  std::string s(to_string(zone.third));
  if (zone.near) s += "-Near";
  s += "-";
  s += to_string(zone.lane);
  return s;
}

std::string_view to_string(StartCause cause) {
  switch (cause) {
    case StartCause::kWon:
      return "won";
    case StartCause::kKickOff:
      return "kick_off";
    case StartCause::kFreeKick:
      return "free_kick";
    case StartCause::kPenalty:
      return "penalty";
    case StartCause::kForceStart:
      return "force_start";
  }
  return "?";
}

std::string_view to_string(EndCause cause) {
  switch (cause) {
    case EndCause::kLost:
      return "lost";
    case EndCause::kStoppage:
      return "stoppage";
    case EndCause::kMatchEnd:
      return "match_end";
  }
  return "?";
}

std::string_view to_string(PassOutcome outcome) {
  switch (outcome) {
    case PassOutcome::kCompleted:
      return "completed";
    case PassOutcome::kIntercepted:
      return "intercepted";
    case PassOutcome::kUnreceived:
      return "unreceived";
    case PassOutcome::kRetouched:
      return "retouched";
  }
  return "?";
}

std::string_view to_string(ShotOutcome outcome) {
  switch (outcome) {
    case ShotOutcome::kGoal:
      return "goal";
    case ShotOutcome::kSaved:
      return "saved";
    case ShotOutcome::kBlocked:
      return "blocked";
    case ShotOutcome::kMissed:
      return "missed";
  }
  return "?";
}

}  // namespace kickscope::analysis
