// The replay page: one self-contained HTML file that animates a stored run
// over its warehouse. The map is the layout map (layout_map.hpp) inlined as
// SVG; the run is embedded as JSON in a non-executed <script> block, escaped
// so that no id from a user's file can end that block; the player's JS and
// CSS (reports/assets/) are inlined too, so the page needs no network.
//
// The page reports its own state for tests and scripts: <body> gets
// data-replay-state ("loading", "ready", "playing", "paused", "ended" or
// "error"), data-replay-time-s, data-replay-frames, data-replay-moved-agvs
// and data-replay-errors; window.agvsimReplay offers play(), pause(),
// seek(time_s), setSpeed(factor) and state(). Opened with #autoplay in the
// URL it plays at once (100x, or #autoplay&speed=N); #t=S opens it at S s.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/reports/replay_run.hpp"

#include <string>

namespace agvsim {

// Throws std::runtime_error when an event or conflict names a node the
// layout does not have (the run was stored with another layout).
std::string render_replay_page(const ReplayRun& run, const Layout& layout);

// Where render_replay_page puts the run's data: the text of the
// <script type="application/json" id="replay-data"> block (valid JSON).
// Empty when the page has no such block.
std::string replay_page_data_json(const std::string& page);

}  // namespace agvsim
