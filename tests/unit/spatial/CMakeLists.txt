farsight_add_test(spatial_test
  SOURCES pose_history_test.cpp
  DEPS farsight::spatial
  LABELS unit)
