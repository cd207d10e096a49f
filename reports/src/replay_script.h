// The style and scripts of index.html's replays (replay.h) and of its sortable tables, inline in the page.
#pragma once

namespace kickscope::reports::detail {

/// CSS of the replay block and of sortable tables.
extern const char* const kReplayStyle;

/// Draws every `.replay` block of the page from its embedded data and drives it (controls, keyboard, timeline,
/// permalink `#match=ID&t=SECONDS`). For scripts and tests: window.kickscopeReplay with matches(), state(match)
/// (t, playing, speed, gap, ball {x_m, y_m} or null, robots [{team, id, x_m, y_m}], phase, active events),
/// seek(match, t), play(match), pause(match), setSpeed(match, x), toPx(match, x_m, y_m) (canvas pixels). Plain
/// JavaScript, no network request; runs at the end of <body>.
extern const char* const kReplayScript;

/// Sorts `table.sortable` by a column when its header is clicked (again: the other way); numbers as numbers, a
/// cell's data-sort attribute before its text.
extern const char* const kTableSortScript;

}  // namespace kickscope::reports::detail
