agvsim_library(policies DEPS agvsim::core fmt::fmt)
