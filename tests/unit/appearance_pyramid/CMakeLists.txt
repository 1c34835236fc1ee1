# Unit tests of farsight::appearance_pyramid (N's learner).
farsight_add_test(farsight-test-appearance-pyramid
  SOURCES
    pyramid_geometry_test.cpp
    view_quad_tree_test.cpp
    online_learning_test.cpp
    features_test.cpp
    pyramid_learner_test.cpp
  DEPS farsight::appearance_pyramid farsight::config opencv_imgproc
  LABELS unit
  TIMEOUT 120)
