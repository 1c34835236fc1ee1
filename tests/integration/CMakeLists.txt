# Integration tests: real service processes talking over loopback DDS.
farsight_add_test(echo_process_tests
  SOURCES echo_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::test_support
  LABELS integration
  TIMEOUT 120)
add_dependencies(echo_process_tests farsight-echo)

farsight_add_test(sim_process_tests
  SOURCES sim_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::test_support
  LABELS integration
  TIMEOUT 300)
add_dependencies(sim_process_tests farsight-sim)

farsight_add_test(stereo_process_tests
  SOURCES stereo_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::convert farsight::sim_core farsight::test_support opencv_imgproc
  LABELS integration
  TIMEOUT 300)
add_dependencies(stereo_process_tests farsight-stereo farsight-sim)

farsight_add_test(replay_process_tests
  SOURCES replay_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::convert farsight::test_support opencv_imgcodecs
  LABELS integration
  TIMEOUT 300)
add_dependencies(replay_process_tests farsight-replay farsight-stereo)

farsight_add_test(planner_process_tests
  SOURCES planner_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::planner_dds farsight::test_support
  LABELS integration
  TIMEOUT 180)
add_dependencies(planner_process_tests farsight-planner)

farsight_add_test(geometry_process_tests
  SOURCES geometry_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::convert farsight::geometry_dds farsight::learn farsight::test_support
  LABELS integration
  TIMEOUT 180)
add_dependencies(geometry_process_tests farsight-geometry farsight)

farsight_add_test(map_process_tests
  SOURCES map_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::convert farsight::geometry_dds farsight::test_support
  LABELS integration
  TIMEOUT 180)
add_dependencies(map_process_tests farsight-map)

farsight_add_test(appearance_process_tests
  SOURCES appearance_process_test.cpp
  DEPS farsight::bus farsight::runtime farsight::convert farsight::geometry_dds farsight::geometry_core farsight::learn
       farsight::appearance_dds farsight::test_support opencv_core opencv_imgcodecs opencv_imgproc
  LABELS integration
  TIMEOUT 180)
add_dependencies(appearance_process_tests farsight-appearance farsight)

# The eval and predict commands' output, without DDS (they run the learners in-process).
farsight_add_test(appearance_eval_tests
  SOURCES appearance_eval_test.cpp
  DEPS farsight::test_support opencv_core opencv_imgcodecs
  LABELS integration
  TIMEOUT 120)
add_dependencies(appearance_eval_tests farsight)

# The closed-loop harness end to end (stereo only, a few sim seconds).
farsight_add_test(sim_test_process_tests
  SOURCES sim_test_process_test.cpp
  DEPS farsight::test_support
  LABELS integration
  TIMEOUT 180)
add_dependencies(sim_test_process_tests farsight farsight-sim farsight-stereo farsight-geometry farsight-map farsight-planner)

# An MCAP file from farsight::mcap read by @mcap/core (npm, tests/mcap_js, `make deps`).
farsight_add_test(mcap_js_tests
  SOURCES mcap_js_test.cpp
  DEPS farsight::mcap
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(mcap_js_tests PRIVATE FARSIGHT_MCAP_JS_DIR="${PROJECT_SOURCE_DIR}/tests/mcap_js")
