agvsim_library(io DEPS agvsim::core SQLite::SQLite3 fmt::fmt PRIVATE_DEPS nlohmann_json::nlohmann_json pugixml::pugixml)
