// The replay in index.html: one match's tracked samples and events as a JSON blob embedded in its section, the
// field canvas with its controls, the timeline strip of referee phases and events, and the list of shots; the
// script of replay_script.h draws and drives them.
#pragma once

#include <string>

#include "kickscope/analyzer/sqlite.h"
#include "kickscope/core/result.h"
#include "match_data.h"

namespace kickscope::reports::detail {

/// The replay's frame rate at most: a frame is kept only when it lies at least 0.75 / kReplayMaxHz after the frame
/// kept before it (10 Hz data, the import's default rate, keeps every frame; 60 Hz data keeps every fifth).
/// About 1.7 MB of data per 10 minutes of an 11 v 11 match.
inline constexpr double kReplayMaxHz = 10.0;

/// The replay block of one match: canvas, controls, timeline (each entry an element with data-event = phase,
/// kick, pass, shot, goal, attack or offside, and data-t = seconds from the match start), the shots (each row seeks
/// the replay) and the data as <script type="application/json" class="rp-data">. Positions of the tracks in mm,
/// of the events in m, field frame; no position is made up across a time without samples (a gap, shown on the
/// scrubber). Reads tracked_samples, kicks, passes and offside from `db` (an absent table leaves its part empty)
/// and the rest from `m`. Same rows, same bytes. Errors: "path: table T has no column C", "path: sqlite: ...".
Result<std::string> replay_html(const analysis::Connection& db, const MatchData& m);

}  // namespace kickscope::reports::detail
