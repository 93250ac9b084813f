agvsim_library(reports DEPS agvsim::io agvsim::core fmt::fmt)

# The replay page's HTML, JS and CSS live in reports/assets/ as real files and
# are compiled in as string literals (src/replay_assets.hpp).
set(replay_assets_dir "${CMAKE_CURRENT_SOURCE_DIR}/assets")
set(replay_asset_files "${replay_assets_dir}/replay.html" "${replay_assets_dir}/replay.js"
    "${replay_assets_dir}/replay.css")
set(replay_assets_cpp "${CMAKE_CURRENT_BINARY_DIR}/generated/replay_assets.cpp")
add_custom_command(
  OUTPUT "${replay_assets_cpp}"
  COMMAND "${CMAKE_COMMAND}" -DOUTPUT=${replay_assets_cpp} -DNAMESPACE=agvsim::replay_assets
          "-DASSETS=page_html=${replay_assets_dir}/replay.html|player_js=${replay_assets_dir}/replay.js|player_css=${replay_assets_dir}/replay.css"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_assets.cmake"
  DEPENDS ${replay_asset_files} "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_assets.cmake"
  COMMENT "Embedding the replay page's assets"
  VERBATIM)
target_sources(agvsim_reports PRIVATE "${replay_assets_cpp}")
