# farsight::offline_pipeline - the simulator and stereo cores in one process,
# without the bus, for training-data generation, offline evaluation and benchmarks.
farsight_add_library(offline_pipeline
  SOURCES sim_stereo_run.cpp
  PUBLIC_DEPS farsight::sim_core farsight::stereo_core
  PRIVATE_DEPS opencv_imgproc)

# farsight::offline_labelling - labelled geometry cells from simulator runs
# (farsight label --sim), the training data of the geometry classifier.
farsight_add_library(offline_labelling
  SOURCES sim_cell_labeler.cpp
  PUBLIC_DEPS farsight::offline_pipeline farsight::geometry_core farsight::learn
  PRIVATE_DEPS farsight::grid)

# farsight::offline_geometry_eval - the geometry classifier against simulator
# truth and the height-variation-only baseline (farsight eval geometry).
farsight_add_library(offline_geometry_eval
  SOURCES sim_geometry_eval.cpp
  PUBLIC_DEPS farsight::offline_labelling)

# farsight::offline_hand_labels - labels files applied to captured cells
# (farsight label --relabel), H's expert adding misclassified cells.
farsight_add_library(offline_hand_labels
  SOURCES hand_labels.cpp
  PUBLIC_DEPS farsight::learn
  PRIVATE_DEPS farsight::config)

# farsight::offline_near_geometry - what farsight-geometry would give the
# appearance pipeline, for frames that come without it (files, the
# simulator in-process): the cells of a frame's near-range points, H's
# features and the geometry MLP's cost, per pixel.
farsight_add_library(offline_near_geometry
  SOURCES near_range_geometry.cpp
  PUBLIC_DEPS farsight::appearance_core farsight::geometry_core farsight::learn)
