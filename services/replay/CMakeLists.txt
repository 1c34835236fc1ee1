# farsight-replay: real recorded data on the same topics as the simulator.
add_subdirectory(core)
add_subdirectory(dds)
add_subdirectory(app)
