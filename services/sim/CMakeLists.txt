# Simulator service: core/ is the pure world, robot, sensor and renderer
# library (no DDS); dds/ adapts it to the bus and app/ holds main().
add_subdirectory(core)
add_subdirectory(dds)
add_subdirectory(app)
