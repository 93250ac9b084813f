agvsim_library(reports DEPS agvsim::io agvsim::core fmt::fmt)
