# farsight::appearance_core: near-to-far appearance learning (issue #7) -
# frames from files, near-range labels and geometry, ground fit, evaluation, placement
# into the cost grid, the J learners and the learner factory. Pure
# algorithms: OpenCV, Eigen, yaml-cpp; no DDS header.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs ximgproc)

# The N learner (distance-normalised pyramid) lives in its own library; the
# factory offers it.
add_subdirectory(pyramid)

farsight_add_library(appearance_core
  SOURCES
    frame_io.cpp
    ground_fit.cpp
    near_range_labeler.cpp
    label_certainty.cpp
    horizon_prior.cpp
    evaluation.cpp
    placement.cpp
    cell_fusion.cpp
    chromaticity.cpp
    colour_models.cpp
    kmeans_learner.cpp
    mog_learner.cpp
    histogram_learner.cpp
    learner_factory.cpp
    combined_learner.cpp
    superpixel_smoothing.cpp
    frame_assembly.cpp
    appearance_pipeline.cpp
    appearance_service_config.cpp
  PUBLIC_DEPS
    farsight::core farsight::disparity farsight::config farsight::grid farsight::learn farsight::geometry_core
    farsight::appearance_pyramid Eigen3::Eigen opencv_core
  PRIVATE_DEPS
    opencv_imgproc opencv_imgcodecs opencv_ximgproc yaml-cpp)
target_include_directories(farsight_appearance_core PUBLIC ${OpenCV_INCLUDE_DIRS})

