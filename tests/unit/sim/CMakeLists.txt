# Simulator core tests: closed-form worlds (STYLE.md §7).
farsight_add_test(farsight-test-sim-core
  SOURCES
    scenario_test.cpp
    world_test.cpp
    render_test.cpp
    robot_test.cpp
    simulator_test.cpp
  DEPS farsight::sim_core opencv_imgproc
  LABELS unit sim
  TIMEOUT 300)
