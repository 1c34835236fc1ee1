# farsight::sim_test_scoring - the harness's uses of the simulator's truth:
# scores against it (LayerScore, PixelScore and pixelTruth, StereoTruthScore, TrapWatch, the
# truth route) and the far-field oracle built from it, kept apart to be
# unit-tested.
farsight_add_library(sim_test_scoring
  SOURCES far_field_oracle.cpp layer_score.cpp pixel_score.cpp pixel_truth.cpp stereo_truth_score.cpp trap_watch.cpp truth_route.cpp
  PUBLIC_DEPS farsight::sim_core farsight::bus farsight::convert farsight::grid farsight::planner_core farsight::appearance_core
  PRIVATE_DEPS opencv_imgcodecs)

# farsight::map_plan_check - planning on a saved map as farsight-planner
# would, and what walls the start in when it cannot (`farsight map plan`).
farsight_add_library(map_plan_check
  SOURCES plan_on_map.cpp
  PUBLIC_DEPS farsight::map_core farsight::planner_core)

farsight_add_executable(farsight
  SOURCES
    main.cpp
    cli_options.cpp
    cmd_demo.cpp
    cmd_eval_stereo.cpp
    cmd_geometry.cpp
    cmd_map.cpp
    cmd_health.cpp
    cmd_sim_snapshot.cpp
    cmd_sim_test.cpp
    closed_loop.cpp
    cmd_predict_appearance.cpp
    cmd_eval_appearance.cpp
    appearance_run.cpp
    appearance_report.cpp
    appearance_sim_frames.cpp
    local_system.cpp
  DEPS farsight::runtime farsight::sim_test_scoring farsight::convert farsight::sim_core farsight::stereo_core farsight::offline_labelling farsight::offline_geometry_eval farsight::offline_hand_labels farsight::geometry_dds
    farsight::map_core farsight::appearance_core farsight::offline_near_geometry farsight::map_plan_check farsight::planner_core opencv_imgcodecs opencv_imgproc)
target_compile_definitions(farsight PRIVATE FARSIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The demo starts these; build them with the tool.
add_dependencies(farsight farsight-sim farsight-stereo farsight-geometry farsight-appearance farsight-map
  farsight-planner)
