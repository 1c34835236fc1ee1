# farsight::replay_core: dataset folders -> frames. No DDS headers.
farsight_add_library(replay_core
  SOURCES dataset.cpp
  PUBLIC_DEPS farsight::core Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgcodecs)
