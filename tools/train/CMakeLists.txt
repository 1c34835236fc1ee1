# Offline training of the appearance learners' model files from simulator
# data (`make models`, tools/eval/pyramid_held_out.sh). Tools, not cores: they
# link the simulator core, which no service core may.

# farsight::training_frames - AppearanceFrames rendered at any pose with
# ray-cast truth (also the pyramid and histogram benchmarks' frames).
farsight_add_library(training_frames
  SOURCES training_frames.cpp
  PUBLIC_DEPS farsight::core farsight::grid farsight::appearance_core farsight::sim_core Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgproc)

# Builds the N learner's model file (CNN weights, RBF centres, default weights).
farsight_add_executable(farsight-train-pyramid
  SOURCES train_pyramid.cpp
  DEPS farsight::appearance_pyramid farsight::training_frames farsight::config yaml-cpp CLI11::CLI11
    opencv_imgcodecs opencv_imgproc)
