# farsight::disparity - disparity -> depth and 3-D points in a rectified
# camera's optical frame: the one rule the stereo core's point clouds and the
# appearance core's per-pixel points both use. OpenCV core only.
farsight_add_library(disparity
  SOURCES disparity_points.cpp
  PUBLIC_DEPS farsight::core Eigen3::Eigen opencv_core)
