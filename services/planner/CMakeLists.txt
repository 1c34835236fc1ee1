# farsight-planner: core/ is the pure planning and path-following library (no
# DDS); dds/ adapts it to the bus and app/ holds main().
add_subdirectory(core)
add_subdirectory(dds)
add_subdirectory(app)
