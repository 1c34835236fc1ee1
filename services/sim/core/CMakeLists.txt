# farsight::sim_core - procedural off-road world with closed-form ground truth,
# LAGR-like robot, sensors and a ray-cast stereo renderer. No DDS headers.
farsight_add_library(sim_core
  SOURCES
    noise.cpp
    scenario.cpp
    world.cpp
    world_build.cpp
    world_queries.cpp
    world_ray_cast.cpp
    camera.cpp
    renderer.cpp
    robot.cpp
    sensors.cpp
    simulator.cpp
    snapshot.cpp
  PUBLIC_DEPS
    farsight::core farsight::grid
    Eigen3::Eigen
    opencv_core
  PRIVATE_DEPS
    opencv_imgproc
    opencv_imgcodecs
    farsight::config)
target_include_directories(farsight_sim_core PUBLIC ${OpenCV_INCLUDE_DIRS})
# The renderer is the hot path (>= 15 Hz per head on one core): let sqrt and
# friends inline (no errno) and optimise fully even in RelWithDebInfo.
target_compile_options(farsight_sim_core PRIVATE -fno-math-errno $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
target_compile_definitions(farsight_sim_core PUBLIC
  FARSIGHT_SIM_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../scenarios")

