agvsim_library(policies DEPS agvsim::core Eigen3::Eigen fmt::fmt)
