# One run pipeline (RunSpec -> prepare -> execute) for every command that runs
# simulations: simulate, train, experiment and sweep (docs/engine.md, "Runs").
agvsim_library(runner DEPS agvsim::policies agvsim::io agvsim::core fmt::fmt)
