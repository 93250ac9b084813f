agvsim_library(io DEPS agvsim::core SQLite::SQLite3 fmt::fmt)
