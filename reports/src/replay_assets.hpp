// The replay page's template, script and style sheet, embedded at build time
// from reports/assets/ (reports/cmake/embed_assets.cmake writes their
// definitions into the build tree), so the page needs no files at run time.
#pragma once

#include <string_view>

namespace agvsim::replay_assets {

std::string_view page_html();   // reports/assets/replay.html
std::string_view player_js();   // reports/assets/replay.js
std::string_view player_css();  // reports/assets/replay.css

}  // namespace agvsim::replay_assets
