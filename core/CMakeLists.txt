agvsim_library(core DEPS agvsim::graph fmt::fmt)
