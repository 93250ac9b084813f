agvsim_library(graph DEPS Boost::graph)
