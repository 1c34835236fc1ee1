# Conversions between bus messages of shared ROS types and core types
# (cv::Mat, Eigen), and farsight CostGrid_ from grid cells, used by every
# service's dds/ adapter.
farsight_add_library(convert
  SOURCES camera_info.cpp cost_grid.cpp image.cpp point_cloud.cpp pose.cpp transforms.cpp
  PUBLIC_DEPS farsight::bus farsight::core farsight::grid Eigen3::Eigen opencv_core)
