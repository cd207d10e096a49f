// Switch cases type <-> oneof field (ssl-game-controller's ssl_gc_game_event.proto; the field numbers that differ
// from the type values are listed in docs/formats.md, Game events).
case GameEventType::kBallLeftFieldTouchLine:
  to_pb(e, ev->mutable_ball_left_field_touch_line());
  break;
case GameEventType::kBallLeftFieldGoalLine:
  to_pb(e, ev->mutable_ball_left_field_goal_line());
  break;
case GameEventType::kAimlessKick:
  to_pb(e, ev->mutable_aimless_kick());
  break;
case GameEventType::kAttackerTooCloseToDefenseArea:
  to_pb(e, ev->mutable_attacker_too_close_to_defense_area());
  break;
case GameEventType::kDefenderInDefenseArea:
  to_pb(e, ev->mutable_defender_in_defense_area());
  break;
case GameEventType::kBoundaryCrossing:
  to_pb(e, ev->mutable_boundary_crossing());
  break;
case GameEventType::kKeeperHeldBall:
  to_pb(e, ev->mutable_keeper_held_ball());
  break;
case GameEventType::kBotDribbledBallTooFar:
  to_pb(e, ev->mutable_bot_dribbled_ball_too_far());
  break;
case GameEventType::kBotPushedBot:
  to_pb(e, ev->mutable_bot_pushed_bot());
  break;
case GameEventType::kBotHeldBallDeliberately:
  to_pb(e, ev->mutable_bot_held_ball_deliberately());
  break;
case GameEventType::kBotTippedOver:
  to_pb(e, ev->mutable_bot_tipped_over());
  break;
case GameEventType::kBotDroppedParts:
  to_pb(e, ev->mutable_bot_dropped_parts());
  break;
case GameEventType::kAttackerTouchedBallInDefenseArea:
  to_pb(e, ev->mutable_attacker_touched_ball_in_defense_area());
  break;
case GameEventType::kBotKickedBallTooFast:
  to_pb(e, ev->mutable_bot_kicked_ball_too_fast());
  break;
case GameEventType::kBotCrashUnique:
  to_pb(e, ev->mutable_bot_crash_unique());
  break;
case GameEventType::kBotCrashDrawn:
  to_pb(e, ev->mutable_bot_crash_drawn());
  break;
case GameEventType::kDefenderTooCloseToKickPoint:
  to_pb(e, ev->mutable_defender_too_close_to_kick_point());
  break;
case GameEventType::kBotTooFastInStop:
  to_pb(e, ev->mutable_bot_too_fast_in_stop());
  break;
case GameEventType::kBotInterferedPlacement:
  to_pb(e, ev->mutable_bot_interfered_placement());
  break;
case GameEventType::kExcessiveBotSubstitution:
  to_pb(e, ev->mutable_excessive_bot_substitution());
  break;
case GameEventType::kPossibleGoal:
  to_pb(e, ev->mutable_possible_goal());
  break;
case GameEventType::kGoal:
  to_pb(e, ev->mutable_goal());
  break;
case GameEventType::kInvalidGoal:
  to_pb(e, ev->mutable_invalid_goal());
  break;
case GameEventType::kAttackerDoubleTouchedBall:
  to_pb(e, ev->mutable_attacker_double_touched_ball());
  break;
case GameEventType::kPlacementSucceeded:
  to_pb(e, ev->mutable_placement_succeeded());
  break;
case GameEventType::kPenaltyKickFailed:
  to_pb(e, ev->mutable_penalty_kick_failed());
  break;
case GameEventType::kNoProgressInGame:
  to_pb(e, ev->mutable_no_progress_in_game());
  break;
case GameEventType::kPlacementFailed:
  to_pb(e, ev->mutable_placement_failed());
  break;
case GameEventType::kMultipleCards:
  to_pb(e, ev->mutable_multiple_cards());
  break;
case GameEventType::kMultipleFouls:
  to_pb(e, ev->mutable_multiple_fouls());
  break;
case GameEventType::kBotSubstitution:
  to_pb(e, ev->mutable_bot_substitution());
  break;
case GameEventType::kTooManyRobots:
  to_pb(e, ev->mutable_too_many_robots());
  break;
case GameEventType::kChallengeFlag:
  to_pb(e, ev->mutable_challenge_flag());
  break;
case GameEventType::kChallengeFlagHandled:
  to_pb(e, ev->mutable_challenge_flag_handled());
  break;
case GameEventType::kEmergencyStop:
  to_pb(e, ev->mutable_emergency_stop());
  break;
case GameEventType::kUnsportingBehaviorMinor:
  to_pb(e, ev->mutable_unsporting_behavior_minor());
  break;
case GameEventType::kUnsportingBehaviorMajor:
  to_pb(e, ev->mutable_unsporting_behavior_major());
  break;
case GameEventType::kPrepared:
  to_pb(e, ev->mutable_prepared());
  break;
case GameEventType::kIndirectGoal:
  to_pb(e, ev->mutable_indirect_goal());
  break;
case GameEventType::kChippedGoal:
  to_pb(e, ev->mutable_chipped_goal());
  break;
case GameEventType::kKickTimeout:
  to_pb(e, ev->mutable_kick_timeout());
  break;
case GameEventType::kAttackerTouchedOpponentInDefenseArea:
  to_pb(e, ev->mutable_attacker_touched_opponent_in_defense_area());
  break;
case GameEventType::kAttackerTouchedOpponentInDefenseAreaSkipped:
  to_pb(e, ev->mutable_attacker_touched_opponent_in_defense_area_skipped());
  break;
case GameEventType::kBotCrashUniqueSkipped:
  to_pb(e, ev->mutable_bot_crash_unique_skipped());
  break;
case GameEventType::kBotPushedBotSkipped:
  to_pb(e, ev->mutable_bot_pushed_bot_skipped());
  break;
case GameEventType::kDefenderInDefenseAreaPartially:
  to_pb(e, ev->mutable_defender_in_defense_area_partially());
  break;
case GameEventType::kMultiplePlacementFailures:
  to_pb(e, ev->mutable_multiple_placement_failures());
  break;
