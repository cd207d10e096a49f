// Switch cases type <-> oneof field (ssl-game-controller's ssl_gc_game_event.proto; the field numbers that differ
// from the type values are listed in docs/formats.md, Game events).
case ::GameEvent::kBallLeftFieldTouchLine:
  e.type = GameEventType::kBallLeftFieldTouchLine;
  from_pb(ev.ball_left_field_touch_line(), e);
  break;
case ::GameEvent::kBallLeftFieldGoalLine:
  e.type = GameEventType::kBallLeftFieldGoalLine;
  from_pb(ev.ball_left_field_goal_line(), e);
  break;
case ::GameEvent::kAimlessKick:
  e.type = GameEventType::kAimlessKick;
  from_pb(ev.aimless_kick(), e);
  break;
case ::GameEvent::kAttackerTooCloseToDefenseArea:
  e.type = GameEventType::kAttackerTooCloseToDefenseArea;
  from_pb(ev.attacker_too_close_to_defense_area(), e);
  break;
case ::GameEvent::kDefenderInDefenseArea:
  e.type = GameEventType::kDefenderInDefenseArea;
  from_pb(ev.defender_in_defense_area(), e);
  break;
case ::GameEvent::kBoundaryCrossing:
  e.type = GameEventType::kBoundaryCrossing;
  from_pb(ev.boundary_crossing(), e);
  break;
case ::GameEvent::kKeeperHeldBall:
  e.type = GameEventType::kKeeperHeldBall;
  from_pb(ev.keeper_held_ball(), e);
  break;
case ::GameEvent::kBotDribbledBallTooFar:
  e.type = GameEventType::kBotDribbledBallTooFar;
  from_pb(ev.bot_dribbled_ball_too_far(), e);
  break;
case ::GameEvent::kBotPushedBot:
  e.type = GameEventType::kBotPushedBot;
  from_pb(ev.bot_pushed_bot(), e);
  break;
case ::GameEvent::kBotHeldBallDeliberately:
  e.type = GameEventType::kBotHeldBallDeliberately;
  from_pb(ev.bot_held_ball_deliberately(), e);
  break;
case ::GameEvent::kBotTippedOver:
  e.type = GameEventType::kBotTippedOver;
  from_pb(ev.bot_tipped_over(), e);
  break;
case ::GameEvent::kBotDroppedParts:
  e.type = GameEventType::kBotDroppedParts;
  from_pb(ev.bot_dropped_parts(), e);
  break;
case ::GameEvent::kAttackerTouchedBallInDefenseArea:
  e.type = GameEventType::kAttackerTouchedBallInDefenseArea;
  from_pb(ev.attacker_touched_ball_in_defense_area(), e);
  break;
case ::GameEvent::kBotKickedBallTooFast:
  e.type = GameEventType::kBotKickedBallTooFast;
  from_pb(ev.bot_kicked_ball_too_fast(), e);
  break;
case ::GameEvent::kBotCrashUnique:
  e.type = GameEventType::kBotCrashUnique;
  from_pb(ev.bot_crash_unique(), e);
  break;
case ::GameEvent::kBotCrashDrawn:
  e.type = GameEventType::kBotCrashDrawn;
  from_pb(ev.bot_crash_drawn(), e);
  break;
case ::GameEvent::kDefenderTooCloseToKickPoint:
  e.type = GameEventType::kDefenderTooCloseToKickPoint;
  from_pb(ev.defender_too_close_to_kick_point(), e);
  break;
case ::GameEvent::kBotTooFastInStop:
  e.type = GameEventType::kBotTooFastInStop;
  from_pb(ev.bot_too_fast_in_stop(), e);
  break;
case ::GameEvent::kBotInterferedPlacement:
  e.type = GameEventType::kBotInterferedPlacement;
  from_pb(ev.bot_interfered_placement(), e);
  break;
case ::GameEvent::kExcessiveBotSubstitution:
  e.type = GameEventType::kExcessiveBotSubstitution;
  from_pb(ev.excessive_bot_substitution(), e);
  break;
case ::GameEvent::kPossibleGoal:
  e.type = GameEventType::kPossibleGoal;
  from_pb(ev.possible_goal(), e);
  break;
case ::GameEvent::kGoal:
  e.type = GameEventType::kGoal;
  from_pb(ev.goal(), e);
  break;
case ::GameEvent::kInvalidGoal:
  e.type = GameEventType::kInvalidGoal;
  from_pb(ev.invalid_goal(), e);
  break;
case ::GameEvent::kAttackerDoubleTouchedBall:
  e.type = GameEventType::kAttackerDoubleTouchedBall;
  from_pb(ev.attacker_double_touched_ball(), e);
  break;
case ::GameEvent::kPlacementSucceeded:
  e.type = GameEventType::kPlacementSucceeded;
  from_pb(ev.placement_succeeded(), e);
  break;
case ::GameEvent::kPenaltyKickFailed:
  e.type = GameEventType::kPenaltyKickFailed;
  from_pb(ev.penalty_kick_failed(), e);
  break;
case ::GameEvent::kNoProgressInGame:
  e.type = GameEventType::kNoProgressInGame;
  from_pb(ev.no_progress_in_game(), e);
  break;
case ::GameEvent::kPlacementFailed:
  e.type = GameEventType::kPlacementFailed;
  from_pb(ev.placement_failed(), e);
  break;
case ::GameEvent::kMultipleCards:
  e.type = GameEventType::kMultipleCards;
  from_pb(ev.multiple_cards(), e);
  break;
case ::GameEvent::kMultipleFouls:
  e.type = GameEventType::kMultipleFouls;
  from_pb(ev.multiple_fouls(), e);
  break;
case ::GameEvent::kBotSubstitution:
  e.type = GameEventType::kBotSubstitution;
  from_pb(ev.bot_substitution(), e);
  break;
case ::GameEvent::kTooManyRobots:
  e.type = GameEventType::kTooManyRobots;
  from_pb(ev.too_many_robots(), e);
  break;
case ::GameEvent::kChallengeFlag:
  e.type = GameEventType::kChallengeFlag;
  from_pb(ev.challenge_flag(), e);
  break;
case ::GameEvent::kChallengeFlagHandled:
  e.type = GameEventType::kChallengeFlagHandled;
  from_pb(ev.challenge_flag_handled(), e);
  break;
case ::GameEvent::kEmergencyStop:
  e.type = GameEventType::kEmergencyStop;
  from_pb(ev.emergency_stop(), e);
  break;
case ::GameEvent::kUnsportingBehaviorMinor:
  e.type = GameEventType::kUnsportingBehaviorMinor;
  from_pb(ev.unsporting_behavior_minor(), e);
  break;
case ::GameEvent::kUnsportingBehaviorMajor:
  e.type = GameEventType::kUnsportingBehaviorMajor;
  from_pb(ev.unsporting_behavior_major(), e);
  break;
case ::GameEvent::kPrepared:
  e.type = GameEventType::kPrepared;
  from_pb(ev.prepared(), e);
  break;
case ::GameEvent::kIndirectGoal:
  e.type = GameEventType::kIndirectGoal;
  from_pb(ev.indirect_goal(), e);
  break;
case ::GameEvent::kChippedGoal:
  e.type = GameEventType::kChippedGoal;
  from_pb(ev.chipped_goal(), e);
  break;
case ::GameEvent::kKickTimeout:
  e.type = GameEventType::kKickTimeout;
  from_pb(ev.kick_timeout(), e);
  break;
case ::GameEvent::kAttackerTouchedOpponentInDefenseArea:
  e.type = GameEventType::kAttackerTouchedOpponentInDefenseArea;
  from_pb(ev.attacker_touched_opponent_in_defense_area(), e);
  break;
case ::GameEvent::kAttackerTouchedOpponentInDefenseAreaSkipped:
  e.type = GameEventType::kAttackerTouchedOpponentInDefenseAreaSkipped;
  from_pb(ev.attacker_touched_opponent_in_defense_area_skipped(), e);
  break;
case ::GameEvent::kBotCrashUniqueSkipped:
  e.type = GameEventType::kBotCrashUniqueSkipped;
  from_pb(ev.bot_crash_unique_skipped(), e);
  break;
case ::GameEvent::kBotPushedBotSkipped:
  e.type = GameEventType::kBotPushedBotSkipped;
  from_pb(ev.bot_pushed_bot_skipped(), e);
  break;
case ::GameEvent::kDefenderInDefenseAreaPartially:
  e.type = GameEventType::kDefenderInDefenseAreaPartially;
  from_pb(ev.defender_in_defense_area_partially(), e);
  break;
case ::GameEvent::kMultiplePlacementFailures:
  e.type = GameEventType::kMultiplePlacementFailures;
  from_pb(ev.multiple_placement_failures(), e);
  break;
