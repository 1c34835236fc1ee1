# The closed-loop harness's scoring of cost layers against simulator truth, and its far-field oracle.
farsight_add_test(sim_test_scoring_test
  SOURCES far_field_oracle_test.cpp layer_score_test.cpp pixel_score_test.cpp stereo_truth_score_test.cpp trap_watch_test.cpp
    truth_route_test.cpp
  DEPS farsight::sim_test_scoring farsight::convert
  LABELS unit
  TIMEOUT 60)

# Planning on a saved map, and what walls the start in.
farsight_add_test(map_plan_check_test
  SOURCES plan_on_map_test.cpp
  DEPS farsight::map_plan_check
  LABELS unit
  TIMEOUT 60)
