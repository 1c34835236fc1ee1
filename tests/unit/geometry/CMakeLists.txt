# Unit tests of farsight::geometry_core on analytic clouds with closed-form answers.
farsight_add_test(geometry_core_test
  SOURCES
    ray_trace_test.cpp
    confidence_test.cpp
    cell_features_test.cpp
    frame_processor_test.cpp
    negative_obstacle_test.cpp
    voxel_classifier_test.cpp
    lethal_threshold_test.cpp
    cell_classifier_test.cpp
    cell_costing_test.cpp
  DEPS farsight::geometry_core
  LABELS unit
  TIMEOUT 120)
