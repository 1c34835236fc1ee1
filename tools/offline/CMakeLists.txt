# farsight::offline_pipeline - the simulator and stereo cores in one process,
# without the bus, for training-data generation, offline evaluation and benchmarks.
farsight_add_library(offline_pipeline
  SOURCES sim_stereo_run.cpp
  PUBLIC_DEPS farsight::sim_core farsight::stereo_core
  PRIVATE_DEPS opencv_imgproc)
