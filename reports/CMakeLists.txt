agvsim_library(reports DEPS agvsim::core fmt::fmt)
