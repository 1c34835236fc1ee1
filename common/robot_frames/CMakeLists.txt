# farsight::robot_frames - the pose estimate and tf_static from the bus, for
# the services that place sensor data in map.
farsight_add_library(robot_frames
  SOURCES robot_frames.cpp
  PUBLIC_DEPS farsight::bus farsight::convert farsight::spatial
  PRIVATE_DEPS farsight::runtime)
