# One folder per service: core/ (pure algorithms, no DDS), dds/ (message
# adapters), app/ (main). Every folder is listed: a missing one is an error.
add_subdirectory(echo)
add_subdirectory(sim)
add_subdirectory(stereo)
add_subdirectory(replay)
add_subdirectory(geometry)
add_subdirectory(appearance)
add_subdirectory(map)
add_subdirectory(planner)
